"""TCA over the mesh cycle: mean point, ratio, meshing equation, TE, path, off-tooth report."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.geometry.blank import OffToothReason
from hypoid_exu.report.paper import TABLE2
from hypoid_exu.tca import ContactSolver, ContactSystem, CorrectorResult, march_contact
from hypoid_exu.units import ARCSEC, DEG, MM

#: an independent prototype's values and our regression values (see its "source")
REF = json.loads((Path(__file__).parents[1] / "data" / "tca_reference.json").read_text())
M2 = REF["tca_m2"]
OURS = REF["tca_ours"]


def _angle(a, b) -> float:
    b = np.asarray(b, float) / np.linalg.norm(b)
    return math.degrees(math.acos(min(1.0, float(np.dot(a, b)))))


# -- reference values ---------------------------------------------------------------------
def test_mean_point_vs_paper(result):
    p_paper, n_paper = TABLE2["tca"]
    # 1.0 mm / 0.5 deg: the printed row is not exactly reachable (with its own normal it
    # would need a ratio of 4.24, docs/tca.md); the tilt fit leaves 0.61 mm / 0.30 deg
    assert np.linalg.norm(result.mean.point / MM - p_paper) < 1.0
    assert _angle(result.mean.normal, n_paper) < 0.5


def test_mean_point_vs_prototype(result):
    # 0.1 mm / 0.05 deg / 0.02 deg: the contact moves ~0.1 mm per 0.001 deg of tilt and
    # the preset stores the tilt to 4 decimals of a radian (the prototype used 18.3918 deg)
    assert np.linalg.norm(result.mean.point / MM - M2["mean_point_mm"]) < 0.1
    assert _angle(result.mean.normal, M2["mean_normal"]) < 0.05
    assert result.mean_pinion_roll / DEG == pytest.approx(M2["phi1_star_deg"], abs=0.02)
    assert result.mean_gear_roll / DEG == pytest.approx(M2["phi2_star_deg"], abs=0.02)


def test_ratio_over_a_mesh_cycle_is_the_transfer_construction(result):
    """``result.ratio`` = N2/N1 holds by construction: transfer_point(+1) and (−1) solve
    the same equation, so b − a = pitch and e_0(a) = e_0(b).  What this still checks is
    that the spline e_0 matches the contacts solved afresh at a and b (1e-8)."""
    assert result.ratio == pytest.approx(43 / 10, abs=1e-8)
    assert result.ratio_at_mean == pytest.approx(43 / 10, abs=1e-9)  # apex by definition
    a, b = result.transfer_rolls
    assert b - a == pytest.approx(36.0 * DEG, abs=1e-12)


def test_instantaneous_ratio_matches_finite_differences(result):
    """The analytic rate dφ2′/dφ1′ (contact tangent, −J⁻¹ ∂F/∂φ1′) equals the central
    difference of the independently solved gear rolls of the march.  This validates the
    tangent that defines the apex, the TE slopes and the predictor."""
    g = np.array([c.gear_roll for c in result.marched])
    p = np.array([c.pinion_roll for c in result.marched])
    rate = np.array([1.0 / c.ratio for c in result.marched])
    fd = (g[2:] - g[:-2]) / (p[2:] - p[:-2])
    # 1e-7: O(h²) truncation, h = 0.5 deg, measured 1.6e-8
    np.testing.assert_allclose(fd, rate[1:-1], rtol=0, atol=1e-7)
    assert 1e-12 < np.max(np.abs(fd - rate[1:-1]))  # two independent quantities


def test_mean_instantaneous_ratio_over_a_cycle(result):
    """The analytic instantaneous ratio, integrated over the working cycle, averages to
    N1/N2: the local kinematics (tangent rates only, no gear positions) reproduce one
    gear pitch per pinion pitch.  It also pins the transfer points of the spline to the
    solved contacts: a wrong a or b shifts the mean by ~1e-3 per degree."""
    from scipy.interpolate import CubicSpline

    a, b = result.transfer_rolls
    rate = np.array([1.0 / c.ratio for c in result.path])
    mean = CubicSpline(result.path_roll, rate).integrate(a, b) / (b - a)
    assert mean == pytest.approx(10 / 43, rel=1e-10)  # measured 2e-14 (cubic, 0.5 deg)


def test_meshing_equation_on_the_path(result):
    """n·v12 = 0 at every contact point, with the instantaneous ratio of the TCA."""
    for cp in result.path + result.marched:
        # 1e-12 m/rad: round-off of ~150 mm lever arms times the 1e-14 residual floor
        assert abs(cp.normal_relative_velocity) < 1e-12
        assert cp.normals_dot == pytest.approx(1.0, abs=1e-12)  # tangency, n_f1 = n_f2
        assert np.linalg.norm(cp.normal) == pytest.approx(1.0, abs=1e-12)
        assert cp.residual < 1e-9


def test_te_is_parabolic_with_reference_peak_to_peak(result):
    pp = result.te_peak_to_peak / ARCSEC
    # within 30 % of the prototype's 12.02 arcsec for the same tilt (the TE amplitude of
    # the calibration variants tried spans 11-15 arcsec); tighter: 0.5 arcsec, the band
    # accepted for this calibration (the prototype's tilt has one more decimal)
    assert abs(pp / M2["te_peak_to_peak_arcsec"] - 1.0) < 0.30
    assert pp == pytest.approx(M2["te_peak_to_peak_arcsec"], abs=0.5)
    # our own regression value (tests/data: "tca_ours"), 1e-3 arcsec
    assert pp == pytest.approx(OURS["te_peak_to_peak_arcsec"], abs=1e-3)
    # parabola per cycle: a quadratic fit of the single-pair TE on the cycle is near exact
    r, e = result.path_roll, result.path_te
    c = np.polyfit(r, e, 2)
    assert c[0] < 0.0
    fit = np.polyval(c, r) - e
    assert np.max(np.abs(fit)) / ARCSEC < 0.05 * pp  # < 5 % of the amplitude: parabolic


def test_peak_to_peak_is_apex_minus_transfer_value(result):
    """p-p = e_0(apex) − e_0(transfer); the TE grid carries the transfer dips."""
    a, b = result.transfer_rolls
    np.testing.assert_allclose(np.array([a, b]) / DEG, OURS["transfer_rolls_deg"], atol=1e-3)
    # both ends of the cycle are the solved contacts; TE there from the path, 1e-9 arcsec
    assert result.path_te[0] / ARCSEC == pytest.approx(result.transfer_te / ARCSEC, abs=1e-6)
    assert result.path_te[-1] / ARCSEC == pytest.approx(result.transfer_te / ARCSEC, abs=1e-6)
    assert result.te_peak_to_peak == pytest.approx(-result.transfer_te, abs=1e-15)  # e_0(0)=0
    for t in (a, b, b + result.pitch):
        k = int(np.argmin(np.abs(result.te_roll - t)))
        assert abs(result.te_roll[k] - t) < 1e-12
        assert result.te[k] == pytest.approx(result.transfer_te, abs=1e-12 * ARCSEC)
    assert result.te.min() == pytest.approx(result.transfer_te, abs=1e-12 * ARCSEC)
    # the uniform 0.5-degree grid alone misses the dips (11.90 arcsec, -1.6 %)
    grid = np.abs(np.round(result.te_roll / (0.5 * DEG)) * 0.5 * DEG - result.te_roll) < 1e-12
    pp_grid = (result.te[grid].max() - result.te[grid].min()) / ARCSEC
    assert pp_grid < result.te_peak_to_peak / ARCSEC - 0.1


def test_te_samples(result):
    roll = result.te_roll / DEG
    for x, ref in zip(M2["te_samples_roll_deg"], M2["te_samples_arcsec"], strict=True):
        if abs(abs(x) - 18) < 1e-9 or abs(abs(x) - 54) < 1e-9:
            continue  # transfer points: our transfer is at -18.36/+17.64, not at ±18
        k = int(np.argmin(np.abs(roll - x)))
        # 0.1 arcsec: the prototype prints 2 decimals and its tilt differs in the 5th digit
        assert result.te[k] / ARCSEC == pytest.approx(ref, abs=0.1)


def test_three_cycles_and_no_nan(result):
    assert result.te_roll[0] / DEG == pytest.approx(-54.0)
    assert result.te_roll[-1] / DEG == pytest.approx(54.0)
    assert np.all(np.isfinite(result.te))
    d = result.to_dict()
    json.dumps(d, allow_nan=False)
    n = len(d["path_pinion_roll_deg"])
    assert n == len(d["path_point_mm"]) == len(d["path_normal"]) == len(d["path_te_arcsec"])


def test_path_against_prototype(result):
    for ref in M2["path"]:
        k = int(np.argmin(np.abs(result.marched_roll / DEG - ref["roll_deg"])))
        cp = result.marched[k]
        # 0.1 mm / 2e-3 / 0.2 arcsec / 0.05 mm: the mean position (apex search) differs
        # from the prototype's by 0.009 deg of roll, which shifts every path point
        np.testing.assert_allclose(cp.point / MM, ref["point_mm"], atol=0.1)
        np.testing.assert_allclose(cp.normal, ref["normal"], atol=2e-3)
        assert result.marched_te[k] / ARCSEC == pytest.approx(ref["te_arcsec"], abs=0.2)
        assert cp.parameters[0] / MM == pytest.approx(ref["u1_mm"], abs=0.05)
        assert cp.parameters[3] / MM == pytest.approx(ref["u2_mm"], abs=0.05)


def test_off_tooth_report(result):
    """This calibration leaves the gear tip before the -18.4 deg transfer (reported)."""
    assert result.off_tooth and all("gear tip" in o.message for o in result.off_tooth)
    assert all(o.reason is OffToothReason.GEAR_TIP for o in result.off_tooth)
    assert all(o.roll < -15.5 * DEG for o in result.off_tooth)
    assert result.mean.blank.inside
    assert len(result.off_tooth) == OURS["off_tooth_points"]
    assert int(np.count_nonzero(~result.path_on_tooth)) == len(result.off_tooth)
    d = result.to_dict()
    assert len(d["warnings"]) == 1 and "off the tooth" in d["warnings"][0]
    assert f"{len(result.off_tooth)} of {len(result.path)}" in d["warnings"][0]
    # the warning lists each reason once, taken from the data (no message parsing)
    assert "(beyond the gear tip)" in d["warnings"][0]
    assert d["off_tooth"][0]["reason"] == result.off_tooth[0].message
    assert replace(result, off_tooth=()).to_dict()["warnings"] == []


# -- the march ----------------------------------------------------------------------------
def _start(design, result):
    from hypoid_exu.geometry.surfaces import tooth_surfaces

    solver = ContactSolver(ContactSystem(tooth_surfaces(design)))
    cp = result.mean
    x = np.array([*(cp.parameters / [MM, 1, 1, MM, 1]), cp.gear_roll])
    solution = CorrectorResult(x=x, nfev=0, residual=cp.residual, message="mean",
                               start_tangent=None)
    return solver, solver.finish(cp.pinion_roll, solution, check_blank=False)


def test_march_contact_reproduces_the_marched_contacts(design, result):
    """march_contact from the mean, as run_tca marches, gives the result's contacts.

    1e-12 m: the start is rebuilt from the SI parameters (u [m] back to mm rounds once);
    the continuation itself is the same code."""
    solver, start = _start(design, result)
    step = result.pitch / 72
    fwd = march_contact(solver, start, step, min_steps=39, max_steps=90)
    i0 = next(i for i, c in enumerate(result.marched) if c is result.mean)
    assert len(fwd.steps) == len(result.marched) - 1 - i0
    for solved, cp in zip(fwd.steps, result.marched[i0 + 1:], strict=True):
        np.testing.assert_allclose(solved.contact.point, cp.point, rtol=0, atol=1e-12)
    assert fwd.n_evaluations == sum(s.n_evaluations for s in fwd.steps)


def test_march_predictors_reach_the_same_contacts(design, result):
    """The paper's continuation (start from the previous solution) and the Hermite
    predictor solve the same system: the same contacts to the solver tolerance (1e-9
    mm, rad), with more corrector evaluations for the plain start."""
    solver, start = _start(design, result)
    step = result.pitch / 72
    hermite = march_contact(solver, start, -step, min_steps=8, max_steps=8)
    previous = march_contact(solver, start, -step, min_steps=8, max_steps=8,
                             predictor="previous")
    for a, b in zip(hermite.steps, previous.steps, strict=True):
        assert a.roll == b.roll
        np.testing.assert_allclose(a.x, b.x, rtol=0, atol=1e-9)
    assert previous.n_evaluations > hermite.n_evaluations
    with pytest.raises(ValueError, match="predictor"):
        march_contact(solver, start, step, min_steps=1, max_steps=1,
                      predictor="linear")  # type: ignore[arg-type]


# -- on the tooth: marched flags, the ends of the on-tooth range ---------------------------
STRICT = REF["tca_strict_ours"]
COAST = REF["coast_eased_off_ours"]


def test_marched_on_tooth_is_the_path_rule(result):
    """u1 >= 0, u2 >= 0 and the blank: the flag of path_on_tooth, for every marched
    contact; read-only like the other arrays."""
    flags = np.array([c.off_tooth is None for c in result.marched])
    np.testing.assert_array_equal(result.marched_on_tooth, flags)
    assert not result.marched_on_tooth.flags.writeable
    on_path = {c.pinion_roll: ok for c, ok in zip(result.path, result.path_on_tooth,
                                                   strict=True)}
    for c, ok in zip(result.marched, result.marched_on_tooth, strict=True):
        if c.pinion_roll in on_path:
            assert on_path[c.pinion_roll] == ok
    assert flags.any() and not flags.all()  # the pair leaves the tooth both ways


def test_on_tooth_range_ends_on_the_limits(design, result):
    """The ends of the on-tooth range are solved contacts on the limit: margin zero to
    1e-12 m (the root tolerance 1e-12 rad times a margin rate of ~0.05 m/rad), on the
    tooth 1e-9 rad inside, off it 1e-9 rad outside."""
    from hypoid_exu.geometry.surfaces import tooth_surfaces

    (lo, hi), = result.on_tooth_intervals
    np.testing.assert_allclose(np.array([lo, hi]) / DEG, STRICT["on_tooth_interval_deg"],
                               atol=1e-3)
    assert lo < result.transfer_rolls[0] + result.pitch and hi > result.transfer_rolls[1]
    blank = tooth_surfaces(design).blank
    solver = ContactSolver(ContactSystem(tooth_surfaces(design)))
    enter, leave = result.on_tooth_boundaries
    assert (enter.entering, leave.entering) == (True, False)
    assert enter.reason is OffToothReason.GEAR_TIP
    assert leave.reason is OffToothReason.PINION_TIP_LINE
    for bnd, inward in ((enter, +1.0), (leave, -1.0)):
        cp = bnd.contact
        assert abs(cp.on_tooth_margin(blank)) < 1e-12
        x = np.array([*(cp.parameters / [MM, 1, 1, MM, 1]), cp.gear_roll])
        for step, on in ((1e-9, True), (-1e-9, False)):
            c, _ = solver.solve(cp.pinion_roll + inward * step, x, check_blank=False)
            assert c.on_tooth is on


# -- the blank rule: the strict TE envelope ------------------------------------------------
def _flag_boundary(solver, res, k):
    """Roll [rad from φ1*] where the on-tooth flag changes between marched contacts k and
    k + 1, by bisection on the flag of fresh solves (no margin function, no spline)."""
    a, b = res.marched[k], res.marched[k + 1]
    x = np.array([*(a.parameters / [MM, 1, 1, MM, 1]), a.gear_roll])
    lo, hi = a.pinion_roll, b.pinion_roll
    for _ in range(40):  # 0.5 deg / 2**40 = 1e-14 rad
        mid = 0.5 * (lo + hi)
        c, x_mid = solver.solve(mid, x, check_blank=False)
        if c.on_tooth == a.on_tooth:
            lo, x = mid, x_mid
        else:
            hi = mid
    return 0.5 * (lo + hi) - res.mean_pinion_roll


def _brute_force_strict_pp(solver, res, sense):
    """Max − min over a 0.0002-degree grid of one mesh cycle of the envelope over the
    pairs k = −3..3 on the tooth: TE from a cubic spline of the marched samples, pair
    presence from the marched flags with each flag change bisected (_flag_boundary)."""
    from scipy.interpolate import CubicSpline

    rolls, flags = res.marched_roll, res.marched_on_tooth
    spline = CubicSpline(rolls, res.marched_te)
    changes = np.flatnonzero(flags[1:] != flags[:-1])
    ends = [_flag_boundary(solver, res, int(k)) for k in changes]
    edges = [rolls[0], *ends, rolls[-1]]
    on_sets = [(edges[i], edges[i + 1]) for i in range(len(edges) - 1)
               if flags[0 if i == 0 else changes[i - 1] + 1]]
    grid = np.arange(-0.5 * res.pitch, 0.5 * res.pitch, 0.0002 * DEG)
    env = np.full(grid.size, -np.inf)
    for k in range(-3, 4):
        s = grid - k * res.pitch
        present = np.zeros(grid.size, bool)
        for lo, hi in on_sets:
            present |= (s >= lo) & (s <= hi)
        env = np.where(present, np.maximum(env, sense * spline(s)), env)
    assert np.all(np.isfinite(env))  # no gap
    return float(env.max() - env.min()), ends


def test_strict_te_of_the_preset(result):
    """Pair 0 is on the tooth from −15.54° (beyond the gear tip before) to +25.07°: the
    previous pair carries on past the transfer point to −15.54°, so the dip deepens from
    12.09 to 16.28 arcsec.  Regression value to 1e-3 arcsec."""
    pp = result.te_peak_to_peak_strict
    assert pp is not None and result.strict_gaps == ()
    assert pp / ARCSEC == pytest.approx(STRICT["te_peak_to_peak_strict_arcsec"], abs=1e-3)
    assert pp > result.te_peak_to_peak
    lo = result.on_tooth_intervals[0][0]
    # the minimum: the previous pair's TE where pair 0 comes onto the tooth
    assert np.nanmin(result.te_strict) == pytest.approx(-pp, abs=1e-15)
    shifts = (result.te_strict_roll[int(np.nanargmin(result.te_strict))] - lo) / result.pitch
    assert abs(shifts - round(shifts)) < 1e-11  # at lo + k·pitch
    # the jump there: the roll twice, the TE before (low) and after (high)
    twice = np.flatnonzero(np.abs(result.te_strict_roll - lo) < 1e-12)
    assert twice.size == 2 and result.te_strict[twice[0]] < result.te_strict[twice[1]]
    assert np.nanmax(result.te_strict) == pytest.approx(0.0, abs=1e-15)  # the apex


@pytest.mark.parametrize("side", ["drive", "coast"])
def test_strict_te_against_brute_force(design, result, coast, coast_settings, side):
    """An independent calculation: fresh solves bisected to the flag change, a cubic
    spline of the marched TE, the envelope by brute force on a fine grid.  5e-4 arcsec:
    the grid step 0.0002° times the TE slope at the dip (≈ 1.5 arcsec/deg), plus the
    spline difference (< 1e-5 arcsec)."""
    from hypoid_exu.geometry.surfaces import tooth_surfaces

    res = result if side == "drive" else coast
    settings = None if side == "drive" else coast_settings
    solver = ContactSolver(ContactSystem(tooth_surfaces(design, side=side,
                                                        pinion_settings=settings)))
    pp, ends = _brute_force_strict_pp(solver, res, 1.0 if side == "drive" else -1.0)
    assert res.te_peak_to_peak_strict is not None
    assert res.te_peak_to_peak_strict / ARCSEC == pytest.approx(pp / ARCSEC, abs=5e-4)
    # the bisected flag changes are the solved ends (1e-11 rad: the bisection's 1e-14
    # and the root tolerance 1e-12, both on rolls of ~0.3 rad)
    np.testing.assert_allclose(ends, [b.roll for b in res.on_tooth_boundaries], rtol=0,
                               atol=1e-11)


def test_strict_gap_is_reported(result):
    """A pair on the tooth for less than one pitch leaves a gap: no number, a warning,
    JSON null (result with its on-tooth range cut to 30°, through the public function)."""
    from hypoid_exu.tca import SinglePairTE, strict_envelope

    e0 = SinglePairTE(roll=result.marched_roll, te=result.marched_te,
                      slope=np.array([1 / c.ratio - 10 / 43 for c in result.marched]))
    cut = strict_envelope(e0, result.pitch, [(-15 * DEG, 15 * DEG)], result.te_roll)
    assert cut.peak_to_peak is None
    np.testing.assert_allclose(np.array(cut.gaps) / DEG, [[-18.0, -15.0], [15.0, 18.0]],
                               atol=1e-9)
    gapped = replace(result, te_strict_roll=cut.roll, te_strict=cut.te,
                     te_peak_to_peak_strict=None, strict_gaps=cut.gaps)
    d = gapped.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["te_peak_to_peak_strict_arcsec"] is None and None in d["te_strict_arcsec"]
    assert d["strict_gaps_deg"][0] == pytest.approx([-18.0, -15.0], abs=1e-9)
    assert any("gap in contact" in w for w in d["warnings"])


# -- coast: the convex pinion flank (eased-off mate of the concave gear flank) -------------
def test_coast_te_is_parabolic_with_its_minimum_at_the_mean(coast):
    """Coast flanks hold the gear back: the TE is the lowest pair and, for eased-off
    flanks, has its minimum at the mean position (the mirror of drive)."""
    assert coast.side == "coast"
    pp = coast.te_peak_to_peak / ARCSEC
    assert 1.0 < pp < 10.0  # a few arcsec for a 3 mm modification
    assert pp == pytest.approx(COAST["te_peak_to_peak_arcsec"], abs=1e-3)  # regression
    np.testing.assert_allclose(np.array(coast.transfer_rolls) / DEG,
                               COAST["transfer_rolls_deg"], atol=1e-3)
    assert coast.ratio_at_mean == pytest.approx(43 / 10, abs=1e-9)
    assert coast.transfer_te == pytest.approx(coast.te_peak_to_peak, abs=1e-15)
    assert coast.te.min() == pytest.approx(0.0, abs=1e-15)  # the apex, e_0(0) = 0
    assert coast.te.max() == pytest.approx(coast.transfer_te, abs=1e-12 * ARCSEC)
    r, e = coast.path_roll, coast.path_te
    c = np.polyfit(r, e, 2)
    assert c[0] > 0.0
    # parabolic: a quadratic fit within 5 % of the amplitude (measured 1.4 %)
    assert np.max(np.abs(np.polyval(c, r) - e)) < 0.05 * coast.te_peak_to_peak


def test_coast_mean_contact(design, coast):
    """The mean contact is the generated point of the modification (the pitch point
    moved onto the conjugate contact line: 0.1 mm); the normal points out of the pinion
    convex flank (n_z > 0), 2.2° from the pitch-cone coast normal (blade angle 22.5°
    against the pitch-cone pressure angle 21.1°)."""
    from hypoid_exu.geometry import pitch_cone_from_design

    pc = pitch_cone_from_design(design)
    assert np.linalg.norm(coast.mean.point - pc.point) / MM < 0.5
    assert coast.mean.normal[2] > 0.5
    assert _angle(coast.mean.normal, pc.normal("coast")) < 3.0
    assert coast.mean.blank.inside and coast.mean.on_tooth
    np.testing.assert_allclose(coast.pitch_cone_normal, pc.normal("coast"), atol=1e-15)


def test_coast_lever_arms_are_negative(result, coast):
    """About the drive axes a1 = −y_f and a2 = −x_f the coast normal's lever arms
    n·(a1 × r) and n·(a2 × (r − (0, 0, E))) are negative (positive for drive), and
    λ1/λ2 = dΦ2/dφ1 on every contact (the meshing equation; 1e-12: round-off of
    the 0.03 m / 0.11 m lever arms)."""
    offset = np.array([0.0, 0.0, 31.75 * MM])
    for res, sign in ((result, 1.0), (coast, -1.0)):
        for cp in res.marched:
            l1 = cp.normal @ np.cross([0.0, -1.0, 0.0], cp.point)
            l2 = cp.normal @ np.cross([-1.0, 0.0, 0.0], cp.point - offset)
            assert np.sign(l1) == sign and np.sign(l2) == sign
            assert l1 / l2 == pytest.approx(1.0 / cp.ratio, rel=1e-12)


def test_coast_meshing_equation_and_kinematics(coast):
    for cp in coast.path + coast.marched:
        assert abs(cp.normal_relative_velocity) < 1e-12  # m/rad, as for drive
        assert cp.normals_dot == pytest.approx(1.0, abs=1e-12)
        assert np.linalg.norm(cp.normal) == pytest.approx(1.0, abs=1e-12)
        assert cp.residual < 1e-9
    g = np.array([c.gear_roll for c in coast.marched])
    p = np.array([c.pinion_roll for c in coast.marched])
    rate = np.array([1.0 / c.ratio for c in coast.marched])
    fd = (g[2:] - g[:-2]) / (p[2:] - p[:-2])
    np.testing.assert_allclose(fd, rate[1:-1], rtol=0, atol=1e-7)  # O(h²), as for drive


def test_coast_on_tooth(coast):
    """The coast path runs from the pinion tip line to beyond the gear tip, which it
    reaches before the +17.7° transfer: 7 working-cycle points off (flagged), and the
    strict TE (the next pair carries on) is larger."""
    assert len(coast.off_tooth) == COAST["off_tooth_points"]
    assert all(o.reason is OffToothReason.GEAR_TIP and o.roll > 0 for o in coast.off_tooth)
    assert int(np.count_nonzero(~coast.path_on_tooth)) == len(coast.off_tooth)
    np.testing.assert_array_equal(coast.marched_on_tooth,
                                  [c.off_tooth is None for c in coast.marched])
    (lo, hi), = coast.on_tooth_intervals
    np.testing.assert_allclose(np.array([lo, hi]) / DEG, COAST["on_tooth_interval_deg"],
                               atol=1e-3)
    assert coast.te_peak_to_peak_strict / ARCSEC == pytest.approx(
        COAST["te_peak_to_peak_strict_arcsec"], abs=1e-3)
    assert coast.te_peak_to_peak_strict > coast.te_peak_to_peak
    assert np.nanmin(coast.te_strict) == pytest.approx(0.0, abs=1e-15)
    json.dumps(coast.to_dict(), allow_nan=False)


def _gaps_around_the_mean(surfaces, res, radius=2.0 * MM, n=16):
    """Normal gap [m] between the flanks at points of the pinion flank a distance
    ``radius`` around the mean contact (blade and lengthwise directions), the gear held
    at the mean position: > 0 where the flanks separate."""
    from scipy.optimize import brentq, root

    pin, gear = surfaces.pinion, surfaces.gear
    cp = res.mean
    u1, th1, phic, u2, th2 = cp.parameters
    out = []
    for ang in np.linspace(0.0, 2.0 * np.pi, n, endpoint=False):
        du, dth = radius * np.cos(ang), radius / (120.0 * MM) * np.sin(ang)
        pc = brentq(lambda p, du=du, dth=dth: pin.meshing(u1 + du, th1 + dth, p),
                    phic - 0.3, phic + 0.3, xtol=1e-15)
        r1, _ = pin.point_fixed(u1 + du, th1 + dth, pc, cp.pinion_roll)

        def foot(y, r1=r1):
            r2, n2 = gear.point_fixed(y[0], y[1], cp.gear_roll)
            return np.cross(r1 - r2, n2)[1:]

        sol = root(foot, [u2, th2], method="hybr", options={"xtol": 1e-14})
        r2, n2 = gear.point_fixed(sol.x[0], sol.x[1], cp.gear_roll)
        out.append(float((r1 - r2) @ n2))
    return np.array(out)


@pytest.mark.parametrize("side", ["drive", "coast"])
def test_flanks_separate_around_the_mean_contact(design, result, coast, coast_settings, side):
    """Localized contact: 2 mm around the mean contact the pinion flank lies off the gear
    flank on the pinion side, in every direction (ease-off > 0; measured min 0.5 µm for
    drive, 0.3 µm for coast, up to 0.12 mm lengthwise).  This is what makes the drive TE
    peak and the coast TE dip at the mean position."""
    from hypoid_exu.geometry.surfaces import tooth_surfaces

    res = result if side == "drive" else coast
    surf = tooth_surfaces(design, side=side,
                          pinion_settings=None if side == "drive" else coast_settings)
    gaps = _gaps_around_the_mean(surf, res)
    assert gaps.min() > 0.1e-6 and gaps.max() > 50e-6


def test_te_of_the_wrong_sense_is_a_warning(result, coast):
    """A coast-shaped TE (minimum at the mean) read as drive, or the reverse, means
    flanks that are not eased off for that side: the result says so."""
    assert not any("not eased off" in w for w in result.warnings + coast.warnings)
    for res, other in ((coast, "drive"), (result, "coast")):
        w = replace(res, side=other).warnings
        assert any(f"this {other} pair" in x and "not eased off" in x for x in w)
