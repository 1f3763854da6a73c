"""System matrices and mesh vectors: reference numbers, structure, arbitrary designs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hypoid_exu.errors import DesignError
from hypoid_exu.linear import DOF_LABELS, build_linear_system, modal_analysis
from hypoid_exu.mesh import MeshPoint, mesh_vectors


def test_matrix_structure(baseline):
    s = build_linear_system(baseline)
    assert s.dof_labels == DOF_LABELS and s.n_dof == 14
    m, k = s.mass, s.stiffness
    assert np.allclose(m, np.diag(np.diag(m)))
    assert np.diag(m)[0] == 0.0055 and np.diag(m)[5] == 0.0094 and np.diag(m)[12] == 0.5233
    assert np.allclose(k, k.T, atol=0)
    # shaft blocks (C6, C7): only -k coupling, diagonal once
    assert k[0, 5] == -1.0e4 and k[0, 0] == 1.0e4
    assert k[7, 12] == -5.0e5 and k[7, 7] == 5.0e5
    # axial support along each body's own axis (A4); no support of the spin (w_y)
    assert s.support_stiffness_matrix[2, 2] == 1.0e8 and s.support_stiffness_matrix[9, 9] == 1.0e8
    assert s.support_stiffness_matrix[5, 5] == 1.0e4  # only the shaft on w_y1
    assert np.allclose(sum(s.energy_group_matrices), k, rtol=1e-14, atol=1e-6)
    assert np.allclose(s.damping, baseline.damping.beta * k, rtol=1e-14)


def _material_point_displacement(q_body, centroid, frame, point):
    """Small displacement [S_f] of the body point at ``point``: Λ (t + w × R)."""
    r = frame.T @ (point - centroid)
    return frame @ (q_body[:3] + np.cross(q_body[3:], r))


designs = st.fixed_dictionaries({
    "px": st.floats(-0.08, 0.08), "py": st.floats(-0.25, 0.25), "pz": st.floats(-0.05, 0.05),
    "theta": st.floats(0.0, 2 * np.pi), "elev": st.floats(-1.2, 1.2),
    "km": st.floats(1e7, 5e9), "mp": st.floats(1.0, 50.0), "ip": st.floats(1e-3, 0.05),
    "mg": st.floats(5.0, 100.0), "ig": st.floats(0.05, 1.0), "kg": st.floats(1e7, 1e9),
    "off1": st.floats(-0.01, 0.01), "off2": st.floats(-0.01, 0.01),
    "e": st.floats(-0.05, 0.05), "tr": st.floats(0.2, 1.5),
})


def _design_from(baseline, p):
    n = np.array([np.cos(p["elev"]) * np.cos(p["theta"]), np.cos(p["elev"]) * np.sin(p["theta"]),
                  np.sin(p["elev"])])
    mesh = replace(baseline.mesh, point=np.array([p["px"], p["py"], p["pz"]]), normal=n,
                   stiffness=p["km"])
    pin = replace(baseline.pinion, mass=p["mp"], polar_inertia=p["ip"],
                  transverse_inertia=p["ip"] * p["tr"], centroid_axial_offset=p["off1"])
    gear = replace(baseline.gear, centroid_axial_offset=p["off2"], mass=p["mg"],
                   polar_inertia=p["ig"], transverse_inertia=p["ig"] * p["tr"],
                   lateral_stiffness=p["kg"])
    return replace(baseline, mesh=mesh, pinion=pin, gear=gear, gearset=None, offset=p["e"])


@settings(max_examples=40, deadline=None)
@given(designs)
def test_arbitrary_design_mesh_kinematics_and_matrices(baseline, p):
    """For any admissible design: δ = vᵀq equals n·(u2 − u1) at P from rigid-body
    kinematics (independent of eq. 13), K and M symmetric PSD, one rigid mode."""
    d = _design_from(baseline, p)
    # a mesh point on an axis is refused (tested below); keep clear of it here
    assume(np.hypot(p["px"], p["pz"]) > 1e-3 and np.hypot(p["py"], p["pz"] - p["e"]) > 1e-3)
    s = build_linear_system(d)
    mv = s.mesh
    rng = np.random.default_rng(0)
    q = rng.normal(size=14)
    point, n = mv.mesh_point.position, mv.mesh_point.normal
    u1 = _material_point_displacement(q[1:7], mv.pinion_centroid_f, mv.pinion_frame, point)
    u2 = _material_point_displacement(q[8:14], mv.gear_centroid_f, mv.gear_frame, point)
    assert s.v @ q == pytest.approx(n @ (u2 - u1), rel=1e-10, abs=1e-12)
    assert np.allclose(s.stiffness, s.stiffness.T, rtol=0, atol=0)
    ev = np.linalg.eigvalsh(s.stiffness)
    assert ev.min() > -1e-9 * ev.max()
    assert np.all(np.diag(s.mass) > 0)
    m = modal_analysis(s)
    # one rigid mode unless the normal carries (almost) no torque about an axis, which
    # decouples the two torsional chains
    torque_arms = np.abs([mv.h1[4], mv.h2[4]]) / np.array([mv.radii1[1], mv.radii2[1]])
    if torque_arms.min() > 1e-2:
        assert m.n_rigid == 1
    else:
        assert m.n_rigid >= 1
    if torque_arms.min() > 1e-2:
        # FRF level, on well-conditioned designs (both chains geared together): modal sum
        # = direct solve, and F_δ → 0 as ω² below the first elastic mode (free driveline)
        from hypoid_exu.linear import dynamic_compliance, frequency_response

        f1 = m.frequencies_hz[1]
        f = np.array([0.5 * f1, 1.7 * f1, 2000.0])
        hm, hd = dynamic_compliance(s, f), dynamic_compliance(s, f, method="direct")
        # both carry round-off of order cond(K - w²M) * eps; cond <= (f_max/f_1)² here
        cond = (m.frequencies_hz[-1] / f1) ** 2
        assert np.max(np.abs(hm - hd)) <= max(1e-10, 100 * cond * 2.2e-16) * np.abs(hd).max()
        low = frequency_response(s, [1e-3 * f1]).mesh_force_per_te[0]
        assert abs(low) < 1e-4 * s.mesh_stiffness
    assert np.allclose(m.strain_energy[m.n_rigid:].sum(axis=1), 1.0, atol=1e-9)
    assert m.modal_index.max() == pytest.approx(1.0)


def test_rigid_supports_give_torsional_model(baseline):
    """Limiting case: rigid bearings and bending -> 4-DOF torsional chain with the
    torsional mesh stiffness K_m λ_y² (eq. 13 torsional entries)."""
    big = 1e14
    stiff = dict(axial_stiffness=big, lateral_stiffness=big, bending_stiffness=big)
    d = replace(baseline, pinion=replace(baseline.pinion, **stiff),
                gear=replace(baseline.gear, **stiff))
    f = modal_analysis(build_linear_system(d)).frequencies_hz
    mv = mesh_vectors(d)
    l1, l2 = mv.h1[4], mv.h2[4]
    km = d.mesh.stiffness
    k1, k2 = d.pinion.shaft_torsional_stiffness, d.gear.shaft_torsional_stiffness
    vt = np.array([0.0, -l1, 0.0, l2])
    k = km * np.outer(vt, vt)
    k[np.ix_([0, 1], [0, 1])] += k1 * np.array([[1, -1], [-1, 1]])
    k[np.ix_([2, 3], [2, 3])] += k2 * np.array([[1, -1], [-1, 1]])
    m = np.diag([d.engine.inertia, d.pinion.polar_inertia, d.load.inertia, d.gear.polar_inertia])
    import scipy.linalg

    w2 = scipy.linalg.eigh(k, m, eigvals_only=True)
    ft = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    # the three torsional modes are the three lowest; bearing modes are pushed > 1e4 Hz
    assert np.allclose(f[1:4], ft[1:], rtol=1e-4)
    assert f[4] > 1e4


def test_point_on_axis_plane_physical_ok_scaled_rejected(baseline):
    d = replace(baseline, pinion=replace(baseline.pinion, centroid_axial_offset=0.0))
    mp = MeshPoint(position=np.array([-0.04, 0.14, 0.0]), normal=baseline.mesh.normal)
    s = build_linear_system(d, mesh_point=mp)  # physical coordinates need no radius
    assert modal_analysis(s).n_rigid == 1
    with pytest.raises(DesignError, match=r"R-scaling: rotational radius of wx1"):
        build_linear_system(d, mesh_point=mp, scaled=True)


def test_point_on_an_axis_rejected(baseline):
    mp = MeshPoint(position=np.array([0.0, 0.14, 0.0]), normal=baseline.mesh.normal)
    with pytest.raises(DesignError, match="lies on the pinion axis"):
        build_linear_system(baseline, mesh_point=mp)


# --- tooth numbers, spin-consistent mesh vector, gyroscopic matrix -----------------------

N1, N2 = 10, 43  # Table 1


def _dynamics_only(baseline):
    return replace(baseline, gearset=None, gear_machine=None, pinion_machine=None)


@pytest.mark.parametrize("bad", [(0, 43), (10.5, 43), ("10", 43), (10,), 10,
                                 (True, 43)])
def test_invalid_tooth_numbers_rejected(baseline, bad):
    with pytest.raises(DesignError, match="tooth_numbers"):
        build_linear_system(_dynamics_only(baseline), tooth_numbers=bad)


def test_tooth_numbers_from_gearset_or_argument(baseline):
    assert build_linear_system(baseline).tooth_numbers == (N1, N2)
    assert build_linear_system(_dynamics_only(baseline)).tooth_numbers is None
    s = build_linear_system(_dynamics_only(baseline), tooth_numbers=(np.int64(N1), N2))
    assert s.tooth_numbers == (N1, N2)
    assert build_linear_system(baseline, tooth_numbers=(N1, N2)).tooth_numbers == (N1, N2)
    with pytest.raises(DesignError, match=r"differs from the design's \[gearset\]"):
        build_linear_system(baseline, tooth_numbers=(11, 43))


def test_speed_needs_tooth_numbers(baseline):
    s = build_linear_system(_dynamics_only(baseline))
    with pytest.raises(DesignError, match=r"tooth_numbers=\(N1, N2\)"):
        s.gyroscopic(100.0)
    with pytest.raises(DesignError, match=r"spin_consistent=True needs the tooth numbers"):
        build_linear_system(_dynamics_only(baseline), spin_consistent=True)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_speed_rejected(baseline, bad):
    with pytest.raises(DesignError, match="pinion_speed"):
        build_linear_system(baseline).gyroscopic(bad)


@pytest.mark.parametrize("option", ["a", "b"])
@pytest.mark.parametrize("scaled", [False, True], ids=["physical", "scaled"])
def test_gyroscopic_matrix_structure(baseline, option, scaled):
    from hypoid_exu.linear import gyroscopic_matrix

    s = build_linear_system(baseline, gear_frame_option=option, scaled=scaled)
    omega = 200.0
    g = gyroscopic_matrix(s, omega)
    assert np.array_equal(g, s.gyroscopic(omega))
    assert np.array_equal(g, -g.T)  # skew-symmetric, exactly (two entries per body)
    assert not np.any(s.gyroscopic(0.0))  # zero at rest
    assert np.allclose(s.gyroscopic(-omega), -g, rtol=0, atol=0)  # odd in the speed
    # only the tilt pairs (wx, wz) of each body; the spins, w_E, w_o, translations: none
    assert set(zip(*np.nonzero(g), strict=True)) == {(4, 6), (6, 4), (11, 13), (13, 11)}
    # physical values: J_p ω_l [[0, -1], [1, 0]] with ω about +Y_l from the drive senses
    # (pinion about −y_f, Y_1 = +y_f; gear about −x_f, Y_2 = ±x_f for option a/b)
    w1 = -omega
    w2 = (-1.0 if option == "a" else 1.0) * omega * N1 / N2
    gp = build_linear_system(baseline, gear_frame_option=option).gyroscopic(omega)
    assert gp[4, 6] == pytest.approx(-baseline.pinion.polar_inertia * w1, rel=1e-15)
    assert gp[11, 13] == pytest.approx(-baseline.gear.polar_inertia * w2, rel=1e-15)
    if scaled:  # transforms like C: G_s = S⁻¹ G_p S⁻¹ (round-off only)
        sc = s.scaling
        assert np.allclose(g, gp / sc[:, None] / sc[None, :], rtol=1e-14, atol=0)


def _left_jacobian(psi):
    """SO(3) left Jacobian: the angular velocity of exp([ψ]×) is J_l(ψ) ψ̇."""
    a = np.linalg.norm(psi)
    k = np.array([[0, -psi[2], psi[1]], [psi[2], 0, -psi[0]], [-psi[1], psi[0], 0]])
    if a < 1e-12:
        return np.eye(3) + 0.5 * k
    return np.eye(3) + (1 - np.cos(a)) / a**2 * k + (a - np.sin(a)) / a**3 * k @ k


@pytest.mark.parametrize("option", ["a", "b"])
def test_gyroscopic_matrix_from_rigid_body_mechanics(baseline, option):
    """dH/dt of a rigid axisymmetric body spinning at Ω_l about its drive axis (−y_f,
    −x_f) while its axis tilts by small ψ(t) = Λ_l (θ_x, 0, θ_z): the moment about X_l, Z_l
    is J_t θ̈ + G θ̇ to first order in θ, with G the assembled block — independent of the
    docs' derivation (exact kinematics, finite differences only on the smooth H(t))."""
    from scipy.linalg import expm

    s = build_linear_system(baseline, gear_frame_option=option)
    pinion_speed = 3.0  # [rad/s], of the order of the tilt rates so both terms matter
    g = s.gyroscopic(pinion_speed)
    eps = 1e-5  # tilt amplitude [rad]: the linearisation error is O(eps)
    for body, ix, iy, iz, axis, rate in (
        ("pinion", 4, 5, 6, np.array([0.0, -1.0, 0.0]), pinion_speed),
        ("gear", 11, 12, 13, np.array([-1.0, 0.0, 0.0]), pinion_speed * N1 / N2),
    ):
        frame = s.mesh.pinion_frame if body == "pinion" else s.mesh.gear_frame
        jt, jp = s.mass[ix, ix], s.mass[iy, iy]
        inertia0 = frame @ np.diag([jt, jp, jt]) @ frame.T  # in S_f, axisymmetric about axis

        def theta(t):
            return eps * np.array([np.sin(1.3 * t), 0.0, np.cos(0.7 * t) - 0.4])

        def theta_dot(t):
            return eps * np.array([1.3 * np.cos(1.3 * t), 0.0, -0.7 * np.sin(0.7 * t)])

        def theta_ddot(t):
            return eps * np.array([-1.69 * np.sin(1.3 * t), 0.0, -0.49 * np.cos(0.7 * t)])

        def momentum(t, frame=frame, inertia0=inertia0, axis=axis, rate=rate):
            psi = frame @ theta(t)
            a = expm(np.array([[0, -psi[2], psi[1]], [psi[2], 0, -psi[0]],
                               [-psi[1], psi[0], 0]]))
            # R = exp([ψ]×) exp([axis]× rate t): ω = J_l(ψ) ψ̇ + A·axis·rate
            w = _left_jacobian(psi) @ (frame @ theta_dot(t)) + a @ axis * rate
            return a @ inertia0 @ a.T @ w  # the spin does not move the axisymmetric inertia

        t, h = 0.4, 1e-3
        moment = (-momentum(t + h) + 8 * momentum(t + h / 2) - 8 * momentum(t - h / 2)
                  + momentum(t - h)) / (6 * h)  # 4th-order central difference of H
        m_body = frame.T @ moment
        idx = [ix, iz]
        linear = jt * theta_ddot(t)[[0, 2]] + g[np.ix_(idx, idx)] @ theta_dot(t)[[0, 2]]
        # 1e-3: the O(eps) linearisation error; a wrong sign of G would be an O(1) error
        assert np.allclose(m_body[[0, 2]], linear, rtol=0, atol=1e-3 * np.abs(linear).max()), body
        gyro = g[np.ix_(idx, idx)] @ theta_dot(t)[[0, 2]]
        assert np.abs(gyro).max() > 0.3 * np.abs(linear).max()  # the check sees G


def test_spin_consistent_changes_nothing_for_the_tca_mean_point():
    """The TCA mean point is the TE apex: λ₁/λ₂ = N₁/N₂ already (to ~1e-10)."""
    from hypoid_exu.design import load_preset

    d = load_preset("cheng-lim-2001-tca")
    a, b = build_linear_system(d), build_linear_system(d, spin_consistent=True)
    assert b.spin_consistent and not a.spin_consistent
    assert a.mesh.meshing_ratio() == pytest.approx(N1 / N2, rel=1e-9)
    # 1e-9: the TE apex is consistent to ~1e-10 (the TCA tolerance), nothing else changes
    assert np.allclose(b.v, a.v, rtol=0, atol=1e-9 * np.abs(a.v).max())
    assert np.allclose(b.stiffness, a.stiffness, rtol=0, atol=1e-9 * np.abs(a.stiffness).max())
    fa, fb = modal_analysis(a).frequencies_hz, modal_analysis(b).frequencies_hz
    assert np.allclose(fb[1:], fa[1:], rtol=1e-9, atol=0)


@pytest.mark.parametrize("option", ["a", "b"])
def test_spin_consistent_rigid_mode_follows_the_tooth_ratio(baseline, option):
    a = build_linear_system(baseline, gear_frame_option=option)
    s = build_linear_system(baseline, gear_frame_option=option, spin_consistent=True)
    assert a.mesh.meshing_ratio() == pytest.approx(0.2358, abs=1e-4)  # paper model: not 10/43
    # only the pinion-spin entry of h1 changes, to (N1/N2) λ2 (both about the +y_f, +x_f
    # axes: λ = (P × n)·axis); the geometric λ1 of the mean point stays as it was
    assert np.array_equal(np.delete(s.mesh.h1, 4), np.delete(a.mesh.h1, 4))
    assert np.array_equal(s.mesh.h2, a.mesh.h2)
    assert s.mesh.h1[4] == pytest.approx(N1 / N2 * a.mesh.lever_arm2, rel=1e-14)
    assert s.mesh.lever_arm1 == a.mesh.lever_arm1
    # the drive-sense spin φ2 = (N1/N2) φ1 (w_y = −φ about Y_1 = y_f; Y_2 = ±x_f) is
    # strain-free: δ = vᵀq = 0 (independent of the eigensolver)
    phi1 = 1.0
    q = np.zeros(14)
    q[[0, 5]] = -phi1
    q[[7, 12]] = (-1.0 if option == "a" else 1.0) * N1 / N2 * phi1
    assert abs(s.v @ q) < 1e-15 * np.abs(s.v).max()
    assert abs(a.v @ q) > 1e-4 * np.abs(a.v).max()  # the paper model strains it
    rigid = modal_analysis(s).modes[:, 0]
    c2 = -1.0 if option == "a" else 1.0
    ratio = (rigid[12] / c2) / (rigid[5] / -1.0)  # φ2/φ1 in the drive senses
    assert ratio == pytest.approx(N1 / N2, rel=1e-12)  # eigh round-off, ~1e-15 measured
    assert rigid[0] == pytest.approx(rigid[5], rel=1e-12) and rigid[7] == pytest.approx(
        rigid[12], rel=1e-12)


def test_spin_consistent_moves_the_elastic_frequencies_slightly(baseline):
    a = modal_analysis(build_linear_system(baseline)).frequencies_hz
    b = modal_analysis(build_linear_system(baseline, spin_consistent=True)).frequencies_hz
    crit = np.array([2, 4, 8, 12, 14]) - 1
    # measured (this module): 206.348 / 351.083 / 798.968 / 1415.416 / 3118.415 Hz, i.e.
    # -0.08 / -0.35 / -0.15 / -0.28 / -0.09 % from λ1 changing by -1.39 %; 0.005 Hz is
    # the printed precision
    assert np.allclose(b[crit], [206.348, 351.083, 798.968, 1415.416, 3118.415], atol=5e-3,
                       rtol=0)
    shift = np.abs(b[1:] / a[1:] - 1)
    assert shift.max() < 5e-3 and shift.max() > 1e-3  # small, but not nothing
