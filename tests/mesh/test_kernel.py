"""The mesh kernel (no exudyn): approach of every pair, generalised forces, tangent.

Node frames: the package's Exudyn model (docs/conventions.md, docs/exudyn.md): global =
Q·S_f with Q = R_y(−π/2), each body's local z along its axis; the maps are built here
with :func:`hypoid_exu.mesh.kernel.body_coordinates` from the reference angles.
"""

import dataclasses
import math

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry.frames import rot_x, rot_y, rot_z
from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point
from hypoid_exu.mesh.force_law import ContactLaw, LinearMeshLaw
from hypoid_exu.mesh.hertz_law import HertzLaw
from hypoid_exu.mesh.kernel import (
    FixedMeshKernel,
    SpinningMeshKernel,
    body_coordinates,
    fixed_mesh_vector,
)
from hypoid_exu.mesh.table import MeshTable, flank_table_from_tca, mean_point_table
from hypoid_exu.tca import run_tca

Q = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # S_f -> global
#: P = [e3, e1, e2]: the Exudyn local axes (x', y', z') = (Z_l, X_l, Y_l) in the paper
#: body frame, so that the body axis Y_l is the local z (docs/exudyn.md)
LOCAL_FROM_PAPER = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
RHO = 10 / 43


def _angles(a):
    """Tait-Bryan angles of A = R_x R_y R_z (no gimbal lock here)."""
    psi1 = math.asin(a[0, 2])
    return np.array([math.atan2(-a[1, 2], a[2, 2]), psi1, math.atan2(-a[0, 1], a[0, 0])])


def _bodies(mv, offset):
    out = {}
    for body, frame, c in (("pinion", mv.pinion_frame, mv.pinion_centroid_f),
                           ("gear", mv.gear_frame, mv.gear_centroid_f)):
        a = Q @ frame @ LOCAL_FROM_PAPER
        psi = _angles(a)
        assert np.allclose(rot_x(psi[0]) @ rot_y(psi[1]) @ rot_z(psi[2]), a, atol=1e-12)
        out[body] = body_coordinates(position=Q @ c, angles=psi, body=body, offset=offset,
                                     global_from_sf=Q)
    return out


@pytest.fixture(scope="module")
def tca_setup():
    design = load_preset("cheng-lim-2001-tca")
    mv = mesh_vectors(design, resolve_mesh_point(design))
    bodies = _bodies(mv, design.offset)
    table = MeshTable(pinion_teeth=10, gear_teeth=43,
                      drive=flank_table_from_tca(run_tca(design), offset=design.offset))
    return design, mv, bodies, table


def test_body_coordinates_refuse_a_wrong_axis_and_an_off_axis_node():
    with pytest.raises(DesignError, match="local z axis"):
        body_coordinates(position=[0, 0.14, 0], angles=[0, 0, 0], body="pinion", offset=0.03,
                         global_from_sf=Q)  # local z = global z = −x_f: the gear's axis
    with pytest.raises(DesignError, match="off the pinion axis"):
        body_coordinates(position=[0.01, 0.14, 0], angles=[-math.pi / 2, 0, 0],
                         body="pinion", offset=0.03, global_from_sf=Q)


def test_small_motion_limit_is_the_paper_mesh_deflection(tca_setup):
    """Linearised about the mean position, the approach of pair 0 is −δ = −b·q with the
    paper's b (eq. 14): at the TCA preset's mean point (the TE apex, λ₁/λ₂ = N₁/N₂) the
    spin coupling λ₂(N₁/N₂ + Δφ₂′) equals λ₁.  Reference: the fixed mesh vector built
    from the mesh point with each body's own lever arm; 1e-9 relative (the spline
    reproduces the TCA samples exactly at the mean position, the apex ratio to ~1e-10)."""
    design, mv, bodies, table = tca_setup
    ker = SpinningMeshKernel(table, ContactLaw(pair_stiffness=1.0), pinion=bodies["pinion"],
                             gear=bodies["gear"])
    row = ker.rows.index(("drive", 0))
    eye = np.eye(12)

    def approach(q):
        return ker._loop(list(q), [0.0] * 12, 0.0, 2)[row][1]

    grad = np.array([(approach(1e-8 * eye[i]) - approach(-1e-8 * eye[i])) / 2e-8
                     for i in range(12)])
    b = fixed_mesh_vector(mv.mesh_point.position, mv.mesh_point.normal,
                          pinion=bodies["pinion"], gear=bodies["gear"], offset=design.offset)
    np.testing.assert_allclose(grad, -b, rtol=0, atol=1e-9 * np.abs(b).max())


def test_fixed_mesh_vector_is_the_model_mesh_vector(tca_setup):
    """fixed_mesh_vector from the node maps equals T₁₄ᵀv restricted to the nodes, the
    mesh vector the linear module's v gives in the Exudyn node coordinates (h₁, h₂ of
    eq. 13 mapped through each node's translation and rotation maps)."""
    design, mv, bodies, _ = tca_setup
    b = fixed_mesh_vector(mv.mesh_point.position, mv.mesh_point.normal,
                          pinion=bodies["pinion"], gear=bodies["gear"], offset=design.offset)
    # independent: δ = h2·q2 − h1·q1 in paper body frames; node u global, node angles ψ
    expected = []
    for h, frame, bc, sign in ((mv.h1, mv.pinion_frame, bodies["pinion"], -1.0),
                               (mv.h2, mv.gear_frame, bodies["gear"], 1.0)):
        u_map = frame.T @ Q.T  # node displacement (global) -> paper body frame
        axis = frame[:, 1]  # S_f
        rot = np.column_stack([bc.tilt[:, 0] + axis * bc.spin_mixing[0],
                               bc.tilt[:, 1] + axis * bc.spin_mixing[1], axis])  # S_f
        w_map = frame.T @ rot  # node angles -> paper small rotations
        expected.append(sign * np.concatenate([h[:3] @ u_map, h[3:] @ w_map]))
    np.testing.assert_allclose(b, np.concatenate(expected), rtol=0, atol=1e-14)


def test_forces_are_the_gradient_of_the_pair_energy(tca_setup):
    """Sharp linear contact law: V = Σ ½ k_p c_j² over pairs in contact; the kernel's
    generalised force must be −∇V (virtual work, the exact derivative of c along the path
    included), so an undamped spinning mesh conserves energy.  Central differences of V
    at a loaded state with the pinion turned 3 rad; 1e-7 relative covers the difference
    error of steps 1e-9."""
    design, mv, bodies, table = tca_setup
    kp = 5.3e8
    ker = SpinningMeshKernel(table, ContactLaw(pair_stiffness=kp, smoothing=0.0),
                             pinion=bodies["pinion"], gear=bodies["gear"])
    q = np.zeros(12)
    q[5] = bodies["pinion"].spin_sign * 3.0
    q[11] = bodies["gear"].spin_sign * (3.0 * RHO - 2e-4)  # the gear lags: loaded
    q[[0, 1, 2, 3, 4, 6, 7, 8, 9, 10]] = np.random.default_rng(1).normal(size=10) * 2e-6

    def energy(qq):
        rows = ker._loop(list(qq), [0.0] * 12, 0.0, 2)
        return sum(0.5 * kp * max(r[1], 0.0) ** 2 for r in rows)

    eye = np.eye(12)
    grad = np.array([(energy(q + 1e-9 * eye[i]) - energy(q - 1e-9 * eye[i])) / 2e-9
                     for i in range(12)])
    f = np.array(ker.generalized_force(q.tolist(), [0.0] * 12, 0.0))
    assert np.abs(f).max() > 1e3  # a loaded mesh
    np.testing.assert_allclose(f, -grad, rtol=0, atol=1e-7 * np.abs(grad).max())


def test_tangent_matches_the_derivative_of_the_force(tca_setup):
    """K = −∂f/∂q up to the geometric stiffness F·∂²c/∂q² the tangent leaves out (small:
    the path varies slowly); 1e-4 relative of max |K|.  D = −∂f/∂q̇ exactly (1e-9)."""
    design, mv, bodies, table = tca_setup
    ker = SpinningMeshKernel(table, ContactLaw(pair_stiffness=5.3e8, pair_damping=2.4e3),
                             pinion=bodies["pinion"], gear=bodies["gear"])
    q = np.zeros(12)
    q[5] = bodies["pinion"].spin_sign * 0.1
    q[11] = bodies["gear"].spin_sign * (0.1 * RHO - 2e-4)
    qd = np.random.default_rng(2).normal(size=12) * 1e-3
    k, d = ker.tangent(q.tolist(), qd.tolist(), 0.0)
    eye = np.eye(12)
    kn = np.column_stack([(np.array(ker.generalized_force((q + 1e-10 * e).tolist(), qd, 0.0))
                           - np.array(ker.generalized_force((q - 1e-10 * e).tolist(), qd, 0.0)))
                          / 2e-10 for e in eye])
    dn = np.column_stack([(np.array(ker.generalized_force(q.tolist(), qd + 1e-6 * e, 0.0))
                           - np.array(ker.generalized_force(q.tolist(), qd - 1e-6 * e, 0.0)))
                          / 2e-6 for e in eye])
    np.testing.assert_allclose(k, -kn, rtol=0, atol=1e-4 * np.abs(k).max())
    np.testing.assert_allclose(d, -dn, rtol=0, atol=1e-9 * np.abs(d).max() + 1e-9)


def test_identical_teeth_a_pitch_later(tca_setup):
    """Turning the pinion one pitch and the gear one gear pitch gives the same mesh
    forces (every pair is pair 0 shifted by whole pitches); to round-off of the angles."""
    design, mv, bodies, table = tca_setup
    ker = SpinningMeshKernel(table, ContactLaw(pair_stiffness=5.3e8),
                             pinion=bodies["pinion"], gear=bodies["gear"])
    s1, s2 = bodies["pinion"].spin_sign, bodies["gear"].spin_sign
    q = np.zeros(12)
    q[5], q[11] = s1 * 0.13, s2 * (0.13 * RHO - 1.5e-4)
    f0 = np.array(ker.generalized_force(q.tolist(), [0.0] * 12, 0.0))
    q2 = q.copy()
    q2[5] += s1 * 2 * math.pi / 10 * 7
    q2[11] += s2 * 2 * math.pi / 43 * 7
    f1 = np.array(ker.generalized_force(q2.tolist(), [0.0] * 12, 0.0))
    np.testing.assert_allclose(f1, f0, rtol=1e-9, atol=1e-6)


def test_fixed_linear_kernel_is_the_paper_law(tca_setup):
    """FixedMeshKernel with the linear law: the compressive force is F = −F_δ with
    F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇) and c = −(δ + ε), so f = −F∇c = −F_δ b (eq. 30);
    closed form written out.  The one-row table of the same mean point in the spinning
    kernel agrees at small motion (the TCA mean point is consistent to 1e-10)."""
    from hypoid_exu.mesh.excitation import HarmonicTE

    design, mv, bodies, _ = tca_setup
    km, cm = 6e8, 2.7e3
    exc = HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,))
    b = fixed_mesh_vector(mv.mesh_point.position, mv.mesh_point.normal,
                          pinion=bodies["pinion"], gear=bodies["gear"], offset=design.offset)
    ker = FixedMeshKernel(LinearMeshLaw(stiffness=km, damping=cm), drive_vector=b,
                          excitation=exc)
    rng = np.random.default_rng(4)
    q, qd, t = rng.normal(size=12) * 1e-6, rng.normal(size=12) * 1e-3, 3.1e-4
    f_delta = km * (b @ q + exc.value(t)) + cm * (b @ qd + exc.rate(t))
    np.testing.assert_allclose(ker.generalized_force(q, qd, t), -f_delta * b, rtol=1e-12,
                               atol=1e-12 * abs(f_delta))
    k, d = ker.tangent(q, qd, t)
    np.testing.assert_allclose(k, km * np.outer(b, b), rtol=1e-14)
    one = mean_point_table(point=mv.mesh_point.position, normal=mv.mesh_point.normal,
                           coast_normal=None, offset=design.offset, pinion_teeth=10,
                           gear_teeth=43)
    spin = SpinningMeshKernel(one, LinearMeshLaw(stiffness=km), pinion=bodies["pinion"],
                              gear=bodies["gear"])
    k_spin, _ = spin.tangent([0.0] * 12, [0.0] * 12, 0.0)
    np.testing.assert_allclose(k_spin, km * np.outer(b, b), rtol=0,
                               atol=1e-8 * km * np.abs(b).max() ** 2)


def test_a_two_sided_law_needs_the_one_row_table(tca_setup):
    design, mv, bodies, table = tca_setup
    with pytest.raises(DesignError, match="two-sided"):
        SpinningMeshKernel(table, LinearMeshLaw(stiffness=6e8), pinion=bodies["pinion"],
                           gear=bodies["gear"])
    with pytest.raises(DesignError, match="backlash"):
        SpinningMeshKernel(table, ContactLaw(pair_stiffness=1.0), pinion=bodies["pinion"],
                           gear=bodies["gear"], backlash=-1e-6)


def _contact_kernel(tca_setup, **law):
    """The contact law on the design's TCA table with both flanks (2 drive, 2 coast rows)."""
    import dataclasses

    from hypoid_exu.mesh.mesh_of_design import design_mesh

    design, mv, bodies, _ = tca_setup
    contact = dataclasses.replace(design, mesh=dataclasses.replace(design.mesh, law="contact"))
    full = design_mesh(contact, load_torque=1355.8).table
    return SpinningMeshKernel(full, ContactLaw(**law), pinion=bodies["pinion"],
                              gear=bodies["gear"], backlash=20e-6)


def _random_states(ker, n, seed):
    """Loaded states around the mean position at random spins (both pairs' ranges)."""
    rng = np.random.default_rng(seed)
    s1, s2 = ker.pinion.spin_sign, ker.gear.spin_sign
    for _ in range(n):
        q = rng.normal(size=12) * 2e-6
        phi1 = rng.uniform(-2 * math.pi / 10, 2 * math.pi / 10)
        q[5], q[11] = s1 * phi1, s2 * (RHO * phi1 - rng.uniform(0.0, 3e-4))
        yield q, rng.normal(size=12) * 1e-2


@pytest.mark.parametrize("law", [{"pair_stiffness": 5.3e8, "pair_damping": 2.4e3},
                                 {"pair_stiffness": 2e10, "exponent": 1.5, "smoothing": 0.0,
                                  "damping_depth": 0.0, "pair_damping": 90.0}])
def test_compiled_loop_is_the_python_loop(tca_setup, law):
    """The compiled pair loop (numba) gives the Python loop's force, tangent and rows: the
    same formulas in the same order, so 1e-12 of the largest entry (round-off of a
    different summation order in the Jacobian) and the rows to 1e-15 m absolute."""
    ker = _contact_kernel(tca_setup, **law)
    assert ker.compiled
    for q, qd in _random_states(ker, 60, 4):
        ql, qdl = q.tolist(), qd.tolist()
        f_py = np.asarray(ker._loop(ql, qdl, 0.0, 0))
        np.testing.assert_allclose(ker.generalized_force(ql, qdl, 0.0), f_py, rtol=0,
                                   atol=1e-12 * max(1.0, np.abs(f_py).max()))
        for a, b in zip(ker.tangent(ql, qdl, 0.0), ker._loop(ql, qdl, 0.0, 1), strict=True):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * max(1.0, np.abs(b).max()))
        rows = ker.states(q, qd, np.array([0.0]))
        py = np.asarray(ker._loop(ql, qdl, 0.0, 2))
        np.testing.assert_allclose(rows.approach[:, 0], py[:, 1], rtol=0, atol=1e-15)
        np.testing.assert_allclose(rows.force[:, 0], py[:, 3], rtol=1e-12,
                                   atol=1e-12 * max(1.0, np.abs(py[:, 3]).max()))
        jac, mask = ker.jacobian_into(ql, qdl, 0.0, 2.0, 0.5)
        k, d = ker._loop(ql, qdl, 0.0, 1)
        np.testing.assert_allclose(jac, 2.0 * k + 0.5 * d, rtol=0,
                                   atol=1e-12 * max(1.0, np.abs(k).max()))
        assert mask == sum(1 << r for r in range(len(ker.rows)) if py[r, 1] > 0.0)


def test_a_law_of_your_own_runs_the_python_loop(tca_setup):
    """Only the shipped laws (exact types) are compiled; any other law object keeps its
    own force() (here: a contact law whose force is doubled)."""

    class Doubled(ContactLaw):
        def force(self, approach, approach_rate, time, pinion_roll):
            return 2.0 * super().force(approach, approach_rate, time, pinion_roll)

    design, mv, bodies, table = tca_setup
    ker = SpinningMeshKernel(table, Doubled(pair_stiffness=5.3e8), pinion=bodies["pinion"],
                             gear=bodies["gear"])
    ref = SpinningMeshKernel(table, ContactLaw(pair_stiffness=5.3e8), pinion=bodies["pinion"],
                             gear=bodies["gear"])
    assert not ker.compiled and ref.compiled
    q, qd = next(_random_states(ref, 1, 7))
    np.testing.assert_allclose(ker.generalized_force(q.tolist(), qd.tolist(), 0.0),
                               2.0 * np.asarray(ref.generalized_force(q, qd, 0.0)),
                               rtol=1e-12, atol=1e-9)


def test_compiled_table_evaluation_takes_extra_columns(tca_setup):
    """A table with more columns than the 12 of the kinematics (e.g. a loaded stiffness
    against roll) evaluates the same mesh, and the extra columns come out interpolated in
    the work buffer (a copy of the λ₂ column gives λ₂ there)."""
    from hypoid_exu.mesh import compiled, compiled_laws

    ker = _contact_kernel(tca_setup, pair_stiffness=5.3e8)
    cp = ker._compiled
    wide = np.concatenate([cp["cells"], cp["cells"][:, :, 10:11]], axis=2)
    packed, views = compiled.blob(cp["data"], wide, len(ker.rows), tuple(cp["relief"]))
    assert views["work"].shape == (3, 13)
    q, qd = next(_random_states(ker, 1, 11))
    views["inp"][:12], views["inp"][12:24] = q, qd
    compiled_laws.evaluate_contact(packed, compiled.MODE_FORCE)
    np.testing.assert_allclose(views["force"], ker.generalized_force(q, qd, 0.0), rtol=0,
                               atol=1e-12 * np.abs(views["force"]).max())
    work = views["work"]
    assert work[0, 12] == work[0, 10] and work[1, 12] == work[1, 10]


def test_hertz_law_in_the_compiled_loop(tca_setup):
    """The Hertz law's compiled form is the Python loop (1e-12 of the largest entry, as
    for the shipped laws: the same formulas, another summation order)."""
    ref = _contact_kernel(tca_setup, pair_stiffness=2e10)
    ker = SpinningMeshKernel(ref.table, HertzLaw(stiffness=6.5e10, damping_factor=1e-5),
                             pinion=ref.pinion, gear=ref.gear, backlash=20e-6)
    assert ker.compiled
    law = ker.law
    # the random states are loaded: some pairs in contact at every state
    assert any(ker.states(q, qd, np.array([0.0])).force.any()
               for q, qd in _random_states(ker, 30, 5))
    ker_py = SpinningMeshKernel(ref.table, law, pinion=ref.pinion, gear=ref.gear,
                                backlash=20e-6)
    ker_py._compiled = None  # the same kernel on its Python loop
    for q, qd in _random_states(ker, 30, 5):
        np.testing.assert_allclose(ker.generalized_force(q.tolist(), qd.tolist(), 0.0),
                                   ker_py.generalized_force(q.tolist(), qd.tolist(), 0.0),
                                   rtol=0, atol=1e-12 * 1e5)  # forces ~1e4 N
        k, d = ker.tangent(q.tolist(), qd.tolist(), 0.0)
        k_py, d_py = ker_py.tangent(q.tolist(), qd.tolist(), 0.0)
        np.testing.assert_allclose(k, k_py, rtol=0, atol=1e-12 * max(1.0, np.abs(k_py).max()))
        np.testing.assert_allclose(d, d_py, rtol=0, atol=1e-12 * max(1.0, np.abs(d_py).max()))


@dataclasses.dataclass(frozen=True)
class _Pushing:
    """A one-sided law of one's own that still pushes at c <= 0: a preloaded spring
    F = k (c + c0) for c > −c0, declared zero below −c0."""

    k: float = 1e8
    c0: float = 5e-6
    two_sided: bool = False

    def force(self, approach, approach_rate, time, pinion_roll):
        return self.k * max(0.0, approach + self.c0)

    def tangent(self, approach, approach_rate, time, pinion_roll):
        return (self.k if approach + self.c0 > 0.0 else 0.0), 0.0

    def zero_below(self):
        return -self.c0


def test_a_law_that_pushes_below_contact_keeps_its_force(tca_setup):
    """The kernel skips a pair only below the law's own bound: a pair at c = −2 µm
    (apart, but inside the law's −5 µm reach) carries k·3 µm, as the law says."""
    design, mv, bodies, _ = tca_setup
    table = mean_point_table(point=mv.mesh_point.position, normal=mv.mesh_point.normal,
                             coast_normal=None, offset=design.offset, pinion_teeth=10,
                             gear_teeth=43)
    law = _Pushing()
    ker = SpinningMeshKernel(table, law, pinion=bodies["pinion"], gear=bodies["gear"])
    assert not ker.compiled
    zeros = [0.0] * 12
    # open the mesh by 2 µm with the gear spin: c = −λ₂·d, d the gear lead
    lam2 = ker.reference_lever_arm2
    q = list(zeros)
    q[11] = ker.gear.spin_sign * 2e-6 / lam2
    rows = ker.states(np.array(q), np.zeros(12), np.array([0.0]))
    assert rows.approach[0, 0] == pytest.approx(-2e-6, rel=1e-6)
    f = np.asarray(ker.generalized_force(q, zeros, 0.0))
    # the force on the gear spin is F·λ₂ with F = k·3 µm (1e-6: the approach above)
    assert abs(f[11]) == pytest.approx(law.k * 3e-6 * abs(lam2), rel=1e-5)
    assert rows.force[0, 0] == pytest.approx(law.k * 3e-6, rel=1e-5)
    q[11] = ker.gear.spin_sign * 6e-6 / lam2  # beyond the bound: skipped, and zero
    assert not np.any(ker.generalized_force(q, zeros, 0.0))
