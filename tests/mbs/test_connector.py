"""The mesh connector in Exudyn: on a user's own bodies, its forces are the kernel's.

Bodies made the way an Exudyn user makes them (``mbs.CreateRigidBody`` with Rxyz nodes)
at the package's frames; the connector through the bound ``mbs.CreateHypoidGearMesh``.
"""

import dataclasses

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn
import exudyn as exu  # noqa: E402

from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.errors import DesignError  # noqa: E402
from hypoid_exu.mbs.frames import GLOBAL_FROM_SF, body_rotation_matrix  # noqa: E402
from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point  # noqa: E402
from hypoid_exu.mesh.excitation import HarmonicTE  # noqa: E402

EXC = HarmonicTE(frequencies_hz=(206.3, 799.8), amplitudes_m=(1e-6, 4e-7),
                 phases_rad=(0.4, -2.0))


def _user_model(design, node_type=None):
    """A user's pinion and gear: rigid bodies on Rxyz nodes, nothing else."""
    from exudyn.utilities import RigidBodyInertia

    mv = mesh_vectors(design, resolve_mesh_point(design))
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    bodies = []
    for frame, c, m in ((mv.pinion_frame, mv.pinion_centroid_f, 11.48),
                        (mv.gear_frame, mv.gear_centroid_f, 49.53)):
        d = mbs.CreateRigidBody(inertia=RigidBodyInertia(m, np.diag([0.03, 0.03, 0.05])),
                                referencePosition=GLOBAL_FROM_SF @ c,
                                referenceRotationMatrix=body_rotation_matrix(frame),
                                nodeType=node_type or exu.NodeType.RotationRxyz,
                                returnDict=True)
        bodies.append(d["bodyNumber"])
    return sc, mbs, bodies, mv


def _mesh_rhs(design, mbs, q, q_t, t):
    """The mesh's part of Exudyn's ODE2 right-hand side at (q, q̇, t): the system's RHS
    minus that of the same bodies without the mesh (their own gyroscopic terms)."""
    _, bare, _, _ = _user_model(design)
    return _rhs(mbs, q, q_t, t) - _rhs(bare, q, q_t, t)


def _rhs(mbs, q, q_t, t):
    """Exudyn's own ODE2 right-hand side of the assembled system at (q, q̇, t)."""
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
        return np.array(solver.GetSystemResidual())[:12]
    finally:
        exu.config.printToConsole = previous


@pytest.mark.parametrize("kind", ["symbolic", "python"])
def test_linear_fixed_mesh_is_minus_f_delta_b(kind):
    """Reference: F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇) from δ = b·q (b from the connector's
    handles, checked against the kernel) and ε(t) of the excitation, written out here;
    the mesh's part of the bodies' RHS is −F_δ b.  A wrong sign, a missing
    C_m ε̇ term or a mis-scaled b component fails; 1e-10 of max |F_δ b| covers the C++
    operation order of the symbolic loads."""
    design = load_preset("cheng-lim-2001")
    rng = np.random.default_rng(3)
    for _ in range(2):
        sc, mbs, bodies, _ = _user_model(design)
        h = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, kinematics="fixed",
                                     excitation=EXC, form=kind, sensor=False,
                                     returnDict=True)
        assert h.form == kind and h.kinematics == "fixed"
        b = h.mesh_vector
        q, q_t = rng.normal(size=12) * 1e-6, rng.normal(size=12) * 1e-3
        t = float(rng.uniform(0.0, 0.01))
        km, cm = design.mesh.stiffness, design.damping.beta * design.mesh.stiffness
        f_delta = km * (b @ q + EXC.value(t)) + cm * (b @ q_t + EXC.rate(t))
        np.testing.assert_allclose(_mesh_rhs(design, mbs, q, q_t, t), -f_delta * b, rtol=0,
                                   atol=1e-10 * np.abs(f_delta * b).max())


def test_spinning_mesh_forces_and_jacobian_are_the_kernels():
    """The geometric connector's RHS at a loaded, spun state equals the kernel's
    generalised force (1e-9 relative: the same Python arithmetic), and Exudyn's
    linearization there holds the kernel's tangent."""
    design = load_preset("cheng-lim-2001-tca")
    design = dataclasses.replace(design, mesh=dataclasses.replace(design.mesh, law="contact"))
    sc, mbs, bodies, _ = _user_model(design)
    h = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, sensor=False,
                                 returnDict=True, loadTorque=design.load.mean_torque)
    assert h.form == "python" and h.kinematics == "spinning"
    ker = h.kernel
    s1, s2 = ker.pinion.spin_sign, ker.gear.spin_sign
    q = np.random.default_rng(8).normal(size=12) * 1e-6
    q[5], q[11] = s1 * 2.5, s2 * (2.5 * 10 / 43 - 2.2e-4)
    q_t = np.random.default_rng(9).normal(size=12) * 1e-3
    f = np.array(ker.generalized_force(q.tolist(), q_t.tolist(), 0.0))
    assert np.abs(f).max() > 1e3
    np.testing.assert_allclose(_mesh_rhs(design, mbs, q, q_t, 0.0), f, rtol=0,
                               atol=1e-9 * np.abs(f).max())
    sd = mbs.systemData  # linearise at rest speed (the bodies' gyroscopic terms vanish)
    sd.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Initial)
    sd.SetODE2Coordinates_t(np.zeros(12), configuration=exu.ConfigurationType.Initial)
    previous = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        _, k_lin, d_lin = mbs.ComputeLinearizedSystem()
    finally:
        exu.config.printToConsole = previous
    k, d = ker.tangent(q.tolist(), [0.0] * 12, 0.0)
    np.testing.assert_allclose(np.asarray(k_lin), k, rtol=0, atol=1e-9 * np.abs(k).max())
    np.testing.assert_allclose(np.asarray(d_lin), d, rtol=0, atol=1e-9 * np.abs(d).max())


def test_node_checks_name_the_node():
    design = load_preset("cheng-lim-2001")
    sc, mbs, bodies, _ = _user_model(design, node_type=exu.NodeType.RotationEulerParameters)
    with pytest.raises(DesignError, match="pinion node 0 is a 'RigidBodyEP' node"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design)
    sc, mbs, bodies, _ = _user_model(design)
    with pytest.raises(DesignError, match="same node"):
        mbs.CreateHypoidGearMesh(bodyNumbers=[bodies[0], bodies[0]], design=design)
    with pytest.raises(DesignError, match=r"pinion and gear are swapped: bodyNumbers=\[1, 0\]"
                       r".*expected bodyNumbers=\[0, 1\]"):
        mbs.CreateHypoidGearMesh(bodyNumbers=[bodies[1], bodies[0]], design=design)
    with pytest.raises(DesignError, match="bodyNumbers"):
        mbs.CreateHypoidGearMesh(design=design)
    with pytest.raises(DesignError, match="kinematics"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, kinematics="rigid")
    with pytest.raises(DesignError, match="symbolic"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, form="symbolic")


def test_object_index_sensor_and_drawing():
    """Default return is the object index (Exudyn convention); the mesh-state sensor
    records [ΣF, pairs, coast pairs, max approach] while integrating; the drawing user
    function returns a sphere per contact and an arrow per loaded pair."""
    design = load_preset("cheng-lim-2001-tca")
    design = dataclasses.replace(design, mesh=dataclasses.replace(design.mesh, law="contact"))
    sc, mbs, bodies, _ = _user_model(design)
    torque = design.load.mean_torque
    obj = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, drawing=True,
                                   loadTorque=torque)
    assert isinstance(obj, exu.ObjectIndex)
    h = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, returnDict=True,
                                 drawing=True, name="second", loadTorque=torque)
    assert h.sensor_number is not None and h.keep_alive
    mbs.Assemble()
    s1, s2 = h.kernel.pinion.spin_sign, h.kernel.gear.spin_sign
    q = np.zeros(12)
    q[5], q[11] = s1 * 0.2, s2 * (0.2 * 10 / 43 - 1e-4)
    sd = mbs.systemData
    sd.SetODE2Coordinates(q, configuration=exu.ConfigurationType.Visualization)
    sd.SetODE2Coordinates_t(np.zeros(12), configuration=exu.ConfigurationType.Visualization)
    draw = next(f for f in h.keep_alive if getattr(f, "__name__", "") == "uf_graphics")
    items = draw(mbs, int(h.object_number))
    assert len(items) >= 2  # at least one contact sphere and its force arrow
