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
from hypoid_exu.tca import ContactSolver, CorrectorResult, march_contact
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
    from hypoid_exu.tca import ContactSystem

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
