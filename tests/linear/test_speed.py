"""Modes at speed: the quadratic eigenproblem with the gyroscopic matrix (speed.py)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.linear import build_linear_system, modal_analysis, modal_analysis_at_speed

N1, N2 = 10, 43  # Table 1
SPEED = 200.0  # [rad/s]


@pytest.fixture(scope="module", params=[False, True], ids=["physical", "scaled"])
def system(request, baseline):
    return build_linear_system(baseline, scaled=request.param)


def test_invalid_input(baseline):
    s = build_linear_system(baseline)
    with pytest.raises(DesignError, match="pinion_speed"):
        modal_analysis_at_speed(s, np.inf)
    bare = build_linear_system(replace(baseline, gearset=None, gear_machine=None,
                                       pinion_machine=None))
    with pytest.raises(DesignError, match="tooth_numbers"):
        modal_analysis_at_speed(bare, SPEED)


def test_at_rest_equals_modal_analysis(system):
    rest = modal_analysis(system)
    r = modal_analysis_at_speed(system, 0.0, modal=rest)
    assert r.n_rigid == rest.n_rigid == 1
    # 1e-10: eig of the projected first-order form vs eigh, both at round-off (~1e-14);
    # the rigid mode is exactly 0 here (eigh leaves ~1e-4 rad/s of round-off)
    assert r.frequencies_hz[0] == 0.0
    assert np.allclose(r.frequencies_hz[1:], rest.frequencies_hz[1:], rtol=1e-10, atol=0)
    assert np.allclose(np.abs(r.eigenvalues.real), 0.0, atol=1e-9 * rest.omega.max())
    assert not np.any(r.whirl) and set(r.whirl_direction) == {"none"}
    norm = np.einsum("ir,ij,jr->r", r.modes.conj(), system.mass, r.modes)
    assert np.allclose(norm, 1.0, rtol=0, atol=1e-12)  # u_rᴴ M u_r = 1
    # the undamped modes at rest are the real modes (up to sign)
    overlap = np.abs(np.einsum("ir,ij,jr->r", rest.modes, system.mass, r.modes))
    assert np.allclose(overlap, 1.0, atol=1e-9)


def test_at_rest_with_damping_gives_the_modal_damping_ratios(system):
    rest = modal_analysis(system)
    r = modal_analysis_at_speed(system, 0.0, include_damping=True)
    assert r.includes_damping
    # C = βK is diagonal in the modes: λ = −ξω ± iω√(1−ξ²) exactly, so |λ| = ω_r and
    # −Re λ/|λ| = ξ_r; 1e-9 for the eigensolver round-off
    assert np.allclose(np.abs(r.eigenvalues[1:]), rest.omega[1:], rtol=1e-9, atol=0)
    assert np.allclose(r.damping_ratio, rest.damping_ratio, rtol=1e-9, atol=1e-12)


def test_eigenpairs_solve_the_quadratic_problem(system):
    """(λ²M + λ(C + G) + K) u = 0 in the system's own 14 coordinates, independently of
    the projection used to solve it."""
    for damped in (False, True):
        r = modal_analysis_at_speed(system, 3 * SPEED, include_damping=damped)
        c = system.gyroscopic(3 * SPEED) + (system.damping if damped else 0.0)
        for lam, u in zip(r.eigenvalues, r.modes.T, strict=True):
            terms = (lam**2 * system.mass, lam * c, system.stiffness)
            res = sum(terms) @ u
            scale = sum(np.abs(t).max() for t in terms) * np.abs(u).max()
            assert np.abs(res).max() < 1e-10 * scale  # backward error of eig, ~1e-14


def _no_mesh(system):
    """The two shafts without the mesh: each tilt pair (w_x, w_z) is then a rigid
    symmetric rotor on isotropic tilt springs (k_b on both axes, J_t on both axes)."""
    zero = np.zeros_like(system.stiffness)
    return replace(system, stiffness=system.support_stiffness_matrix, damping=zero,
                   mesh_stiffness_matrix=zero)


@pytest.mark.parametrize("option", ["a", "b"])
def test_single_rotor_whirl_closed_form(baseline, option):
    """J_t ω² ∓ J_p Ω ω − k = 0: ω_f,b = (±J_pΩ + √(J_p²Ω² + 4J_t k)) / (2J_t), the
    pinion at Ω = Ω₁, the gear at Ω₁N₁/N₂; forward = the orbit turns with the spin."""
    s = _no_mesh(build_linear_system(baseline, gear_frame_option=option))
    pinion_speed = 3000.0  # [rad/s]: a split of several % of the pinion tilt frequency
    r = modal_analysis_at_speed(s, pinion_speed)
    assert r.n_rigid == 2  # the engine-pinion and load-gear chains turn freely
    f = r.frequencies_hz
    for body, ix, iz, spec, speed, spin_about_y in (
        ("pinion", 4, 6, baseline.pinion, pinion_speed, -pinion_speed),  # Y_1 = +y_f
        ("gear", 11, 13, baseline.gear, pinion_speed * N1 / N2,
         (-1.0 if option == "a" else 1.0) * pinion_speed * N1 / N2),  # Y_2 = ±x_f
    ):
        jt, jp, k = spec.transverse_inertia, spec.polar_inertia, spec.bending_stiffness
        root = np.sqrt((jp * speed) ** 2 + 4 * jt * k)
        for sense, omega in (("forward", (jp * speed + root) / (2 * jt)),
                             ("backward", (-jp * speed + root) / (2 * jt))):
            i = int(np.argmin(np.abs(f - omega / (2 * np.pi))))
            # 1e-10: the closed form is exact for the decoupled pair
            assert f[i] == pytest.approx(omega / (2 * np.pi), rel=1e-10), (body, sense)
            assert r.whirl_direction[i] == sense, (body, sense)
            u = r.modes[:, i]
            # circular orbit; its sense about +Y_l, Im(ū_x u_z) > 0 (from X_l toward −Z_l),
            # has the sign of the spin for the forward whirl
            orbit = np.imag(np.conj(u[ix]) * u[iz]) / (abs(u[ix]) ** 2 + abs(u[iz]) ** 2)
            assert abs(abs(orbit) - 0.5) < 1e-9
            assert np.sign(orbit) == np.sign(spin_about_y) * (1 if sense == "forward" else -1)
            assert abs(r.whirl[i]) == pytest.approx(1.0, abs=1e-9)


def test_speed_sense_reversal_and_coordinates(baseline):
    """±Ω₁ give the same frequencies and whirl (whirl is relative to the spin); the
    scaled coordinates and S_2 option b describe the same spinning system."""
    ref = modal_analysis_at_speed(build_linear_system(baseline), SPEED)
    for other in (modal_analysis_at_speed(build_linear_system(baseline), -SPEED),
                  modal_analysis_at_speed(build_linear_system(baseline, scaled=True), SPEED),
                  modal_analysis_at_speed(build_linear_system(baseline, gear_frame_option="b"),
                                          SPEED)):
        # 1e-10: round-off of two eigensolves of the same problem
        assert np.allclose(other.frequencies_hz, ref.frequencies_hz, rtol=1e-10, atol=1e-9)
        assert np.allclose(other.whirl, ref.whirl, rtol=0, atol=1e-8)
        assert other.whirl_direction == ref.whirl_direction


def test_baseline_at_speed(baseline):
    s = build_linear_system(baseline)
    rest = modal_analysis(s).frequencies_hz
    r = modal_analysis_at_speed(s, SPEED)
    assert r.spin_rates == pytest.approx((-SPEED, -SPEED * N1 / N2), rel=1e-15)
    crit = np.array([2, 4, 8, 12, 14]) - 1
    # measured (this module): 206.517 / 352.309 / 800.099 / 1419.185 / 3122.306 Hz at
    # 200 rad/s, within 0.04 % of the values at rest; 0.005 Hz = printed precision
    assert np.allclose(r.frequencies_hz[crit], [206.517, 352.309, 800.099, 1419.185, 3122.306],
                       atol=5e-3, rtol=0)
    assert np.all(np.abs(r.frequencies_hz[1:] / rest[1:] - 1) < 1e-2)
    # the gear pitch/yaw pair at 880.0 / 882.9 Hz splits into a backward and a forward
    # whirl (874.35 / 888.66 Hz), nearly circular
    assert np.allclose(r.frequencies_hz[[8, 9]], [874.352, 888.659], atol=5e-3, rtol=0)
    assert r.whirl_direction[8] == "backward" and r.whirl_direction[9] == "forward"
    assert r.whirl[8] < -0.9 and r.whirl[9] > 0.9
    d = r.to_dict()
    assert d["pinion_speed_rad_s"] == SPEED and len(d["frequencies_hz"]) == 14
    assert d["whirl_direction"][9] == "forward"
