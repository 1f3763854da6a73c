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


def test_ratio_over_a_mesh_cycle(result):
    # solver precision: the transfer points and both contacts are solved to ~1e-12
    assert result.ratio == pytest.approx(43 / 10, abs=1e-8)
    assert result.ratio_at_mean == pytest.approx(43 / 10, abs=1e-9)  # apex by definition
    a, b = result.transfer_rolls
    assert b - a == pytest.approx(36.0 * DEG, abs=1e-12)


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
    # parabola per cycle: a quadratic fit of the single-pair TE on the cycle is near exact
    r, e = result.path_roll, result.path_te
    c = np.polyfit(r, e, 2)
    assert c[0] < 0.0
    fit = np.polyval(c, r) - e
    assert np.max(np.abs(fit)) / ARCSEC < 0.05 * pp  # < 5 % of the amplitude: parabolic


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
    assert result.off_tooth and all("gear tip" in why for _, why in result.off_tooth)
    assert all(r < -15.5 * DEG for r, _ in result.off_tooth)
    assert result.mean.blank.inside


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


def test_cached(design, result):
    assert run_tca(design) is result
