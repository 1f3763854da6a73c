"""Forced response: the rank-one identities of docs/linear.md, limits and reciprocity."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.linear import (
    build_linear_system,
    dynamic_compliance,
    frequency_response,
    modal_analysis,
    transfer_matrices,
)

FREQ = np.concatenate([np.linspace(20.0, 4000.0, 400), [206.52, 1419.34, 3121.12]])


@pytest.fixture(scope="module", params=[False, True], ids=["physical", "scaled"])
def system(request, baseline):
    return build_linear_system(baseline, scaled=request.param)


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_modal_sum_equals_direct_solve(system):
    hm = dynamic_compliance(system, FREQ, method="modal")
    hd = dynamic_compliance(system, FREQ, method="direct")
    assert _rel(hm, hd) < 1e-10  # proportional damping: identical (prototype 9e-15)


def test_modal_damping_modal_sum_equals_direct(baseline):
    d = replace(baseline, damping=replace(baseline.damping, model="modal", ratio=0.02))
    s = build_linear_system(d)
    assert _rel(dynamic_compliance(s, FREQ), dynamic_compliance(s, FREQ, method="direct")) < 1e-9


def test_reciprocity(system):
    h = dynamic_compliance(system, FREQ, method="direct")  # modal H is symmetric by form
    assert np.allclose(h, np.transpose(h, (1, 0, 2)), rtol=0, atol=1e-12 * np.abs(h).max())


def test_mesh_force_low_and_high_frequency_limits(baseline, linear_ref):
    s = build_linear_system(baseline)
    km = s.mesh_stiffness
    ref = linear_ref["low_frequency_limit"]
    r = frequency_response(s, [ref["freq_hz"]])
    # prototype 3.96e-4 at 20 Hz (foot-point variant 4.0e-4): 3 %
    assert abs(r.mesh_force_per_te[0]) / km == pytest.approx(ref["value"], rel=0.03)
    f = np.array([0.01, 0.1, 1.0])
    low = np.abs(frequency_response(s, f).mesh_force_per_te) / km
    assert np.all(np.diff(low) > 0) and low[0] < 1e-8  # F_delta -> 0 as w -> 0 (~w^2)
    hi = frequency_response(s, [1e6]).mesh_force_per_te[0]
    dm = km * (1 + 1j * 2 * np.pi * 1e6 * s.beta)
    assert abs(hi / dm - 1) < 1e-2  # F_delta -> D_m as w -> infinity


def test_modal_damping_low_frequency_limit(baseline):
    """With modal damping the TE is still taken up without strain at low frequency:
    F_δ falls as ω² (not the O(ω) floor of a damping that acts on the kinematic motion)."""
    d = replace(baseline, damping=replace(baseline.damping, model="modal", ratio=0.02))
    s = build_linear_system(d)
    f = np.array([0.1, 1.0])
    low = np.abs(frequency_response(s, f).mesh_force_per_te) / s.mesh_stiffness
    assert low[1] / low[0] == pytest.approx(100.0, rel=1e-3)  # ω² law
    ref = np.abs(frequency_response(build_linear_system(baseline), f).mesh_force_per_te)
    # the static (undamped) limit does not depend on the damping model
    assert np.allclose(low * s.mesh_stiffness, ref, rtol=1e-4)


def test_kinematic_te_motion(system):
    from hypoid_exu.linear.frf import kinematic_te_motion

    qk = kinematic_te_motion(system)
    assert system.v @ qk == pytest.approx(-1.0, rel=1e-12)
    assert np.allclose(system.support_stiffness_matrix @ qk, 0.0, atol=1e-9)


def test_rank_one_identities(system):
    frf = frequency_response(system, FREQ)
    tm = transfer_matrices(system, FREQ, h=frf.compliance)
    v = system.v
    h1b = -v[:7]  # padded h1 (0, h1)
    h2b = v[7:]
    fd = frf.mesh_force_per_te
    g1 = fd[None, None, :] * np.outer(h1b, h1b)[:, :, None]
    g2 = -fd[None, None, :] * np.outer(h2b, h1b)[:, :, None]
    assert _rel(tm.g[0], g1) < 1e-10  # G(1) = (F_d/eps) h1ᵀh1 (docs/linear.md)
    assert _rel(tm.g[1], g2) < 1e-10  # G(2) = -(F_d/eps) h2ᵀh1
    omega = 2 * np.pi * FREQ
    dm = system.mesh_stiffness + 1j * omega * system.mesh_damping
    vh = np.einsum("i,ijf->jf", v, frf.compliance)
    r11 = dm[None, None, :] * h1b[:, None, None] * vh[None, :7, :]
    assert _rel(tm.r[0][0], r11) < 1e-10  # R(11) = D_m h1ᵀ (vᵀH)_block1


def test_dte_and_mesh_force_consistent(system):
    frf = frequency_response(system, FREQ)
    omega = 2 * np.pi * FREQ
    dm = system.mesh_stiffness + 1j * omega * system.mesh_damping
    # F_delta = D_m (delta + eps) with delta = vᵀQ
    assert _rel(frf.mesh_force_per_te, dm * (frf.dte_per_te + 1.0)) < 1e-12
    assert _rel(frf.dte_per_te, system.v @ frf.response_per_te) < 1e-12


def test_direct_forced_solution_matches(system):
    """Solve (K − ω²M + iωC) Q = −D_m v at one frequency directly."""
    f = 1419.34
    w = 2 * np.pi * f
    frf = frequency_response(system, [f])
    z = system.stiffness - w**2 * system.mass + 1j * w * system.damping
    dm = system.mesh_stiffness + 1j * w * system.mesh_damping
    q = np.linalg.solve(z, -dm * system.v)
    # the direct solution contains the rigid mode, which produces no mesh deformation
    assert system.v @ q == pytest.approx(frf.dte_per_te[0], rel=1e-9)
    assert np.allclose((-(system.support_stiffness_matrix * (1 + 1j * w * system.beta)) @ q)[1:7],
                       frf.bearing_force_per_te[1:7, 0], rtol=1e-8, atol=1e-9 * np.abs(q).max())


def test_scaling_changes_components_not_physics(baseline):
    phys = build_linear_system(baseline)
    scal = build_linear_system(baseline, scaled=True)
    fp, fs = frequency_response(phys, FREQ), frequency_response(scal, FREQ)
    assert _rel(fs.mesh_force_per_te, fp.mesh_force_per_te) < 1e-10
    tp, ts = transfer_matrices(phys, FREQ), transfer_matrices(scal, FREQ)
    s1 = phys.scaling[:7]
    # G_s = S⁻¹ G_p S⁻¹ (change of coordinates q_s = S q, docs/conventions.md)
    assert _rel(ts.g[0], tp.g[0] / s1[:, None, None] / s1[None, :, None]) < 1e-10


def test_simple_mesh_drive_coast_identical_frf(baseline):
    drive = build_linear_system(baseline, simple_mesh=True, scaled=True)
    coast = build_linear_system(replace(baseline, mesh=replace(baseline.mesh, side="coast")),
                                simple_mesh=True, scaled=True)
    a, b = frequency_response(drive, FREQ), frequency_response(coast, FREQ)
    assert _rel(np.abs(a.mesh_force_per_te), np.abs(b.mesh_force_per_te)) < 1e-10
    ta, tb = transfer_matrices(drive, FREQ), transfer_matrices(coast, FREQ)
    assert _rel(np.abs(ta.g[0]), np.abs(tb.g[0])) < 1e-10


def test_gear_frame_option_same_magnitudes(baseline):
    a = build_linear_system(baseline, gear_frame_option="a")
    b = build_linear_system(baseline, gear_frame_option="b")
    fa, fb = frequency_response(a, FREQ), frequency_response(b, FREQ)
    assert _rel(fa.mesh_force_per_te, fb.mesh_force_per_te) < 1e-10
    assert _rel(np.abs(fa.bearing_force_per_te), np.abs(fb.bearing_force_per_te)) < 1e-10


def test_peaks_at_natural_frequencies(baseline):
    from scipy.signal import find_peaks

    s = build_linear_system(baseline)
    f = np.linspace(100, 4000, 39001)
    fd = np.abs(frequency_response(s, f).mesh_force_per_te)
    pk, _ = find_peaks(fd)
    fn = modal_analysis(s).frequencies_hz
    for r in (2, 4, 8, 12):
        # a lightly damped peak lies within 0.5 % of its natural frequency
        assert np.min(np.abs(f[pk] / fn[r - 1] - 1)) < 5e-3, r


@pytest.mark.parametrize("bad", [[0.0], [-5.0], [np.nan], []])
def test_bad_frequencies(baseline, bad):
    s = build_linear_system(baseline)
    with pytest.raises(DesignError, match="freq_hz"):
        frequency_response(s, bad)


def test_component_lookup(baseline):
    s = build_linear_system(baseline, scaled=True)
    tm = transfer_matrices(s, FREQ[:3])
    assert np.array_equal(tm.component("g", 1, "x", "wy"), tm.g[0][1, 5])
    assert np.array_equal(tm.component("r", 2, "wz", "y", source=1), tm.r[1][0][6, 2])
    with pytest.raises(DesignError, match="out = 'q'"):
        tm.component("g", 1, "q", "wy")


def _generic_eqs_28_29(system, f, pinion_speed=0.0):
    """Eqs 28-29 (as corrected) term by term at one frequency, with full D blocks."""
    w = 2 * np.pi * f
    c = system.damping + system.gyroscopic(pinion_speed)
    z = system.stiffness - w**2 * system.mass + 1j * w * c
    modal = modal_analysis(system)
    phi0 = modal.modes[:, : modal.n_rigid]
    proj = np.eye(14) - system.mass @ phi0 @ phi0.T
    h = proj.T @ np.linalg.solve(z, proj)
    fac = 1 + 1j * w * system.beta
    de, db = system.mesh_stiffness_matrix * fac, system.support_stiffness_matrix * fac
    b = (slice(0, 7), slice(7, 14))
    D = [[de[b[i], b[j]] for j in range(2)] for i in range(2)]  # noqa: N806
    H = [[h[b[i], b[j]] for j in range(2)] for i in range(2)]  # noqa: N806
    out = {}
    for l_ in range(2):
        a1 = D[l_][0] @ H[0][0] + D[l_][1] @ H[1][0]
        a2 = D[l_][0] @ H[0][1] + D[l_][1] @ H[1][1]
        out[("g", l_)] = D[l_][0] - a1 @ D[0][0] - a2 @ D[1][0]
        out[("r", l_, 0)], out[("r", l_, 1)] = -a1, -a2
        dbl = db[b[l_], b[l_]]
        out[("gb", l_)] = -dbl @ (H[l_][0] @ D[0][0] + H[l_][1] @ D[1][0])
        out[("rb", l_, 0)], out[("rb", l_, 1)] = -dbl @ H[l_][0], -dbl @ H[l_][1]
    return out


@pytest.mark.parametrize("f", [35.0, 352.31, 1419.34, 3800.0])
def test_vectorised_transfer_matrices_equal_generic_equations(system, f):
    """The fast path uses the single-mesh closed forms; check it against eqs 28-29."""
    tm = transfer_matrices(system, [f])
    ref = _generic_eqs_28_29(system, f)
    for l_ in range(2):
        assert _rel(tm.g[l_][:, :, 0], ref[("g", l_)]) < 1e-9
        assert _rel(tm.gb[l_][:, :, 0], ref[("gb", l_)]) < 1e-9
        for k in range(2):
            assert _rel(tm.r[l_][k][:, :, 0], ref[("r", l_, k)]) < 1e-9
            assert _rel(tm.rb[l_][k][:, :, 0], ref[("rb", l_, k)]) < 1e-9


# --- at a pinion speed: Z = K − ω²M + iω(C + G), direct solve ------------------------------

SPEED = 200.0  # [rad/s] pinion speed of the checks at speed


def test_frf_at_zero_speed_is_the_paper_model(system, baseline):
    """pinion_speed=0 keeps today's FRF (modal sum, no G); the speed path itself (direct
    solve with C + G) joins it continuously as Ω₁ → 0."""
    rest = frequency_response(system, FREQ)
    zero = frequency_response(system, FREQ, pinion_speed=0.0)
    for name in ("mesh_force_per_te", "dte_per_te", "response_per_te", "bearing_force_per_te",
                 "compliance"):
        assert np.array_equal(getattr(zero, name), getattr(rest, name)), name
    assert zero.pinion_speed == 0.0
    # the speed path at a vanishing speed: only the modal-vs-direct round-off remains
    # (5e-13 measured, 1e-11 leaves room for other BLAS; F_δ is even in Ω₁, so the
    # physics differ by O(Ω₁²) ~ 1e-19)
    tiny = frequency_response(system, FREQ, pinion_speed=1e-6)
    assert _rel(tiny.mesh_force_per_te, rest.mesh_force_per_te) < 1e-11
    assert _rel(tiny.dte_per_te, rest.dte_per_te) < 1e-11
    # a dynamics-only design has no tooth numbers, which the model at rest never needs
    s = build_linear_system(replace(baseline, gearset=None, gear_machine=None,
                                    pinion_machine=None))
    assert np.array_equal(frequency_response(s, FREQ[:5]).mesh_force_per_te,
                          frequency_response(build_linear_system(baseline),
                                             FREQ[:5]).mesh_force_per_te)


def test_modal_sum_refused_at_speed(system):
    with pytest.raises(DesignError, match="method = 'modal' with pinion_speed"):
        dynamic_compliance(system, FREQ[:3], method="modal", pinion_speed=SPEED)
    with pytest.raises(DesignError, match="pinion_speed"):
        frequency_response(system, FREQ[:3], pinion_speed=np.nan)


def test_reciprocity_broken_by_gyroscopics(system):
    """H(Ω₁)ᵀ = H(−Ω₁) (G(−Ω₁) = G(Ω₁)ᵀ), while H(Ω₁) itself is no longer symmetric."""
    hp = dynamic_compliance(system, FREQ, pinion_speed=SPEED)
    hn = dynamic_compliance(system, FREQ, pinion_speed=-SPEED)
    scale = np.abs(hp).max()
    # 1e-12: round-off of the batched inverse (the zero-speed reciprocity test's bound)
    assert np.allclose(np.transpose(hp, (1, 0, 2)), hn, rtol=0, atol=1e-12 * scale)
    asym = np.abs(hp - np.transpose(hp, (1, 0, 2))).max()
    assert asym > 3e-5 * scale  # measured 3e-4 / 8e-4 (physical / scaled): G is skew


def test_frf_at_speed_matches_an_independent_solve(baseline):
    """Per-frequency numpy solve of (K − ω²M + iω(C + G)) Q = −D_m v with G written out
    here from J_p, the drive senses and N1/N2 (C = βK makes −D_m v the exact excitation)."""
    s = build_linear_system(baseline)
    g = np.zeros((14, 14))
    for ix, iz, jp, rate in ((4, 6, baseline.pinion.polar_inertia, -SPEED),
                             (11, 13, baseline.gear.polar_inertia, -SPEED * 10 / 43)):
        g[ix, iz], g[iz, ix] = -jp * rate, jp * rate
    f = np.array([206.52, 880.0, 900.0, 1419.34, 3121.12])
    frf = frequency_response(s, f, pinion_speed=SPEED)
    assert frf.pinion_speed == SPEED and frf.to_dict()["pinion_speed_rad_s"] == SPEED
    for i, fi in enumerate(f):
        w = 2 * np.pi * fi
        z = s.stiffness - w**2 * s.mass + 1j * w * (s.damping + g)
        dm = s.mesh_stiffness + 1j * w * s.mesh_damping
        q = np.linalg.solve(z, -dm * s.v)  # includes the rigid mode, which v does not see
        # 1e-9: conditioning of Z near the resonances (as the zero-speed direct test)
        assert dm * (1 + s.v @ q) == pytest.approx(frf.mesh_force_per_te[i], rel=1e-9)


def test_gyroscopic_effect_on_the_baseline_mesh_force(baseline):
    """At 900 Hz and Ω₁ = 200 rad/s the gyroscopic terms change |F_δ/ε| by -0.54 %."""
    s = build_linear_system(baseline)
    rest = frequency_response(s, [900.0]).mesh_force_per_te[0]
    spin = frequency_response(s, [900.0], pinion_speed=SPEED).mesh_force_per_te[0]
    change = abs(spin) / abs(rest) - 1
    # measured with this module: 40.594 -> 40.375 N/µm, -0.537 %; 0.005 % is the
    # printed precision.  |F_δ| is even in Ω₁ for proportional damping (excitation ∝ v)
    assert change == pytest.approx(-5.37e-3, abs=5e-5)
    back = frequency_response(s, [900.0], pinion_speed=-SPEED).mesh_force_per_te[0]
    assert back == pytest.approx(spin, rel=1e-10)


@pytest.mark.parametrize("f", [352.31, 880.0, 1419.34])
def test_transfer_matrices_at_speed_equal_generic_equations(system, f):
    """At speed H is not symmetric; the fast path must still equal eqs 28-29."""
    tm = transfer_matrices(system, [f], pinion_speed=SPEED)
    ref = _generic_eqs_28_29(system, f, pinion_speed=SPEED)
    rest = transfer_matrices(system, [f])
    for l_ in range(2):
        assert _rel(tm.g[l_][:, :, 0], ref[("g", l_)]) < 1e-9
        assert _rel(tm.gb[l_][:, :, 0], ref[("gb", l_)]) < 1e-9
        for k in range(2):
            assert _rel(tm.r[l_][k][:, :, 0], ref[("r", l_, k)]) < 1e-9
            assert _rel(tm.rb[l_][k][:, :, 0], ref[("rb", l_, k)]) < 1e-9
    # and the speed is seen: R_b of the gear moves by 1.5e-4 ... 2 (measured) here
    assert _rel(tm.rb[1][1], rest.rb[1][1]) > 1e-5
