"""The mesh connector applies the mesh force law: its generalised force on the node
coordinates is −F_δ b, with δ = b·q taken from the node states."""

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn
exu = pytest.importorskip("exudyn")

import hypoid_exu.mbs as hm  # noqa: E402
from hypoid_exu.mesh.excitation import HarmonicTE  # noqa: E402

KM, CM = 6.1e8, 2.73e3  # [N/m], [N s/m], of the order of the paper's mesh
EXC = HarmonicTE(frequencies_hz=(206.3, 799.8), amplitudes_m=(1e-6, 4e-7),
                 phases_rad=(0.4, -2.0))


def _connector_force(kind, b, q, q_t, t):
    """Exudyn's own ODE2 right-hand side of a system holding only the connector."""
    from exudyn.itemInterface import NodeRigidBodyRxyz

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    nodes = [mbs.AddNode(NodeRigidBodyRxyz(referenceCoordinates=ref)) for ref in
             ([0.0, 0.14, 0.0, 0.0, 0.0, 0.3], [-0.04, 0.0, 0.03, 0.2, 0.1, 0.0])]
    handles = hm.CreateHypoidGearMesh(mbs, pinionNode=nodes[0], gearNode=nodes[1],
                                      meshVector=b, stiffness=KM, damping=CM,
                                      excitation=EXC, userFunction=kind)
    previous = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        mbs.Assemble()
        solver = exu.MainSolverImplicitSecondOrder()
        settings = exu.SimulationSettings()
        settings.solution.file.write = False  # no files from a test
        solver.InitializeSolver(mbs, settings)
        sd = mbs.systemData
        sd.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Current)
        sd.SetODE2Coordinates_t(q_t, configuration=exu.ConfigurationType.Current)
        sd.SetTime(t)
        solver.ComputeODE2RHS(mbs)
        return np.array(solver.GetSystemResidual())[:12], handles
    finally:
        exu.config.printToConsole = previous


@pytest.mark.parametrize("kind", ["symbolic", "python"])
def test_generalised_force_is_minus_mesh_force_times_b(kind):
    """Reference: F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇) written out here from δ = b·q, δ̇ = b·q̇
    of random node states and ε(t), ε̇(t) of the excitation; the connector's part is
    Exudyn's RHS −(K_m bbᵀ q + C_m bbᵀ q̇) + user function.  A wrong sign, a missing
    C_m ε̇ term or a mis-scaled b component fails.  Tolerance 1e-10 of max |F_δ b|:
    the symbolic user function is evaluated in C++ with its own operation order."""
    rng = np.random.default_rng(3)
    for _ in range(3):
        b = rng.normal(size=12) * np.r_[np.ones(3), 0.1 * np.ones(3), np.ones(3),
                                        0.2 * np.ones(3)]  # [-] and [m] entries
        q, q_t = rng.normal(size=12) * 1e-6, rng.normal(size=12) * 1e-3
        t = float(rng.uniform(0.0, 0.01))
        force, handles = _connector_force(kind, b, q, q_t, t)
        assert handles.kind == kind
        delta, delta_rate = b @ q, b @ q_t
        f_mesh = KM * (delta + EXC.value(t)) + CM * (delta_rate + EXC.rate(t))
        expected = -f_mesh * b
        np.testing.assert_allclose(force, expected, rtol=0,
                                   atol=1e-10 * np.abs(expected).max())
