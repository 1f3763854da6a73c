"""TCA (spec tca.md §9-§14): mean point, ratio, meshing equation, TE, path, errors."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import ContactError, ConvergenceError, DesignError
from hypoid_exu.geometry.blank import OffToothReason
from hypoid_exu.geometry.surfaces import tooth_surfaces
from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point
from hypoid_exu.tca import (
    ContactSolver,
    ContactSystem,
    conjugate_self_test,
    run_tca,
    tca_mesh_point,
    tca_mesh_vectors,
)
from hypoid_exu.units import ARCSEC, DEG, MM

REF = json.loads((Path(__file__).parents[1] / "data" / "tca_reference.json").read_text())
M2 = REF["tca_m2"]
OURS = REF["tca_ours"]


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


@pytest.fixture(scope="module")
def result(design):
    return run_tca(design)


def _angle(a, b) -> float:
    b = np.asarray(b, float) / np.linalg.norm(b)
    return math.degrees(math.acos(min(1.0, float(np.dot(a, b)))))


# -- invalid input ------------------------------------------------------------------------
def test_coast_tca_raises_design_error(design):
    d = replace(design, mesh=replace(design.mesh, side="coast"))
    with pytest.raises(DesignError, match="coast"):
        tca_mesh_point(d)


def test_missing_machine_tables(design):
    with pytest.raises(DesignError, match=r"\[pinion_machine\]"):
        run_tca(replace(design, pinion_machine=None))


def test_settings_without_contact_on_the_tooth(design):
    """A wrong tilt moves the contact off the tooth at the mean position."""
    with pytest.raises(ContactError, match=r"mean position \(pinion roll -12\.\d+ deg\).*"
                       "pinion root"):
        run_tca(design, cutter_tilt=18.0 * DEG)


def test_settings_without_tangency(design):
    with pytest.raises(ConvergenceError, match="no tangency.*gear roll"):
        run_tca(design, cutter_tilt=20.0 * DEG)


def test_roll_angle_off_the_blank_names_the_angle(design, result):
    solver = ContactSolver(ContactSystem(tooth_surfaces(design)))
    phi0, x0 = solver.cold_start()
    phi = result.mean_pinion_roll - 30.0 * DEG  # the contact is beyond the gear tip here
    x = x0
    for p in np.linspace(phi0, phi, 40):
        _, x = solver.solve(float(p), x, check_blank=False)
    with pytest.raises(ContactError, match=r"pinion roll -38\.77.* (gear tip|pinion root)"):
        solver.solve(phi, x)


def test_solver_failure_names_the_angle(design):
    solver = ContactSolver(ContactSystem(tooth_surfaces(design)))
    with pytest.raises(ConvergenceError, match="pinion roll 5.0000 deg"):
        solver.solve(5.0 * DEG, np.array([1e4, 0.0, 3.0, -1e4, 0.0, 0.0]))


def test_strict_blank_raises(design):
    with pytest.raises(ContactError, match="working cycle"):
        run_tca(design, strict_blank=True)


# -- reference values ---------------------------------------------------------------------
def test_mean_point_vs_paper(result):
    paper = REF["paper_table2"]["tca"]
    # issue acceptance: 1.0 mm / 0.5 deg (the printed row is not exactly reachable, §19.5)
    assert np.linalg.norm(result.mean.point / MM - paper["point_mm"]) < 1.0
    assert _angle(result.mean.normal, paper["normal"]) < 0.5


def test_mean_point_vs_prototype(result):
    # 0.1 mm / 0.05 deg / 0.02 deg: the contact moves ~0.1 mm per 0.001 deg of tilt and
    # the preset stores the tilt to 4 decimals of a radian (spec §19.4)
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


def test_conjugate_pair_advances_one_gear_pitch_per_pinion_pitch(design):
    """Two contact solves one pinion pitch apart (roll ±18° of the conjugate pair, no TE
    and no transfer construction involved) differ by exactly one gear pitch 2π/N2."""
    chk = conjugate_self_test(design, span=36.0 * DEG, samples=3)
    assert chk.roll[-1] - chk.roll[0] == pytest.approx(2 * math.pi / 10, abs=1e-15)
    gear_advance = 2 * math.pi / 43 + (chk.te[-1] - chk.te[0])
    assert gear_advance == pytest.approx(2 * math.pi / 43, abs=1e-12)  # solver precision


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
    # issue acceptance: within 30 % of the spec reference 12.02 arcsec for the same tilt;
    # tighter 0.5 arcsec = the spec's suggested band for this calibration (§19.6)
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
        # 0.1 arcsec: the spec's suggested per-sample tolerance (§19.6)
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
        # 0.1 mm / 2e-3 / 0.2 arcsec / 0.05 mm: apex-search sensitivity (spec §19.7)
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
    assert replace(result, off_tooth=()).to_dict()["warnings"] == []


def test_mean_mesh_vectors_leave_out_off_tooth_points(design, result):
    hv = tca_mesh_vectors(design, result)
    on = result.path_on_tooth
    assert np.array_equal(hv.on_tooth, on) and not on.all()
    r = result.path_roll[on]
    assert np.all(np.diff(np.flatnonzero(on)) == 1)  # one contiguous on-tooth stretch
    ref = np.trapezoid(hv.h1[on], r, axis=0) / (r[-1] - r[0])
    np.testing.assert_allclose(hv.h1_mean, ref, rtol=0, atol=1e-15)
    # with every point counted the mean differs (by the off-tooth stretch)
    full = tca_mesh_vectors(design, replace(result, path_on_tooth=np.ones_like(on)))
    allp = np.trapezoid(hv.h1, result.path_roll, axis=0) / np.ptp(result.path_roll)
    np.testing.assert_allclose(full.h1_mean, allp, rtol=0, atol=1e-15)
    assert np.linalg.norm(full.h1_mean[:3] - hv.h1_mean[:3]) > 1e-4
    # the dynamics' mean mesh point is the apex contact, unaffected by the average
    mp = tca_mesh_point(design)
    np.testing.assert_array_equal(mp.position, result.mean.point)


# -- properties and limits ----------------------------------------------------------------
def test_conjugate_pinion_gives_zero_te(design):
    chk = conjugate_self_test(design)
    # solver precision: 1e-12 rad = 2e-7 arcsec (LM to 1e-15 on a rank-5 system)
    assert chk.max_abs_te < 1e-12
    assert chk.max_residual < 1e-10
    other = conjugate_self_test(design, u2_offset=-2.0 * MM)  # another point of the line
    assert other.max_abs_te < 1e-12


def test_mesh_source_tca_feeds_the_dynamics(design, result):
    mp = resolve_mesh_point(design)
    np.testing.assert_allclose(mp.position, result.mean.point, atol=1e-15)
    mv = mesh_vectors(design, mp)
    # the TE apex contact is kinematically consistent: λ1/λ2 = N1/N2 (1e-9: apex search)
    assert mv.meshing_ratio() == pytest.approx(10 / 43, abs=1e-9)
    hv = tca_mesh_vectors(design, result)
    assert hv.h1.shape == (len(result.path), 6)
    assert np.all(np.isfinite(hv.h1)) and np.all(np.isfinite(hv.h2))
    # the mean over the cycle stays close to the value at the mean contact
    assert np.linalg.norm(hv.h1_mean[:3] - hv.h1_at_mean[:3]) < 0.01


def test_chord_newton_corrector_and_hybr_fallback(design, result):
    """The path corrector (chord Newton, analytic J) gives hybr's solution; a poor start
    falls back to hybr and still converges."""
    solver = ContactSolver(ContactSystem(tooth_surfaces(design)))
    ref = ContactSolver(solver.system, analytic=False)
    cp = result.marched[len(result.marched) // 2 + 3]
    phi = cp.pinion_roll
    x = np.array([*(cp.parameters / [MM, 1, 1, MM, 1]), cp.gear_roll])
    near = solver.correct(phi, x + 1e-6)
    assert near.message.startswith("chord Newton") and near.residual <= 1e-12
    x_ref = ref.correct(phi, x + 1e-6).x
    np.testing.assert_allclose(near.x, x_ref, rtol=0, atol=1e-9)  # RESIDUAL_TOL
    far = result.marched[len(result.marched) // 2 - 6]  # 4.5 deg away: Newton overshoots
    xf = np.array([*(far.parameters / [MM, 1, 1, MM, 1]), far.gear_roll])
    poor = solver.correct(phi, xf)
    assert not poor.message.startswith("chord")  # the hybr fallback ran
    np.testing.assert_allclose(poor.x, x_ref, rtol=0, atol=1e-9)


def test_cached(design, result):
    assert run_tca(design) is result
