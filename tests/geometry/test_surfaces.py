"""Surface chains (spec tca.md §4-§8): golden values, conjugate settings, blank limits."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry.gear_surface import formate_gear
from hypoid_exu.geometry.pinion_surface import complementary_pinion_settings, generated_pinion
from hypoid_exu.geometry.surfaces import tooth_surfaces
from hypoid_exu.units import DEG, MM

REF = json.loads((Path(__file__).parents[1] / "data" / "tca_reference.json").read_text())
GOLD = REF["golden_chains"]


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


def test_unknown_flank_is_rejected(design):
    with pytest.raises(DesignError, match="flank"):
        formate_gear(design.gear_machine, design.gearset.offset, "both")


def test_coast_tca_surfaces_are_refused(design):
    with pytest.raises(DesignError, match="convex"):
        tooth_surfaces(design, side="coast")


def test_missing_pinion_settings(design):
    with pytest.raises(DesignError, match=r"\[pinion_machine\]"):
        tooth_surfaces(replace(design, pinion_machine=None))


@pytest.mark.parametrize("case", GOLD["pinion"])
def test_pinion_golden(design, case):
    pin = generated_pinion(replace(design.pinion_machine,
                                   cutter_tilt=GOLD["cutter_tilt_deg"] * DEG),
                           GOLD["pinion_apex_y_mm"] * MM)
    a = (case["u1_mm"] * MM, case["theta1_deg"] * DEG, case["phic_deg"] * DEG)
    r, n = pin.point(*a)
    # 1e-5 mm / 1e-6: printed to 6 decimals (spec §19.1)
    np.testing.assert_allclose(r / MM, case["r1_mm"], atol=1e-5)
    np.testing.assert_allclose(n, case["n1"], atol=1e-6)
    assert pin.meshing(*a) / MM == pytest.approx(case["f_mm"], abs=1e-5)
    rf, nf = pin.point_fixed(*a, case["phi1_deg"] * DEG)
    # 1e-4 mm in S_f: H1 printed as 9.5003 (spec §19.1)
    np.testing.assert_allclose(rf / MM, case["rf_mm"], atol=1e-4)
    np.testing.assert_allclose(nf, case["nf"], atol=1e-6)


@pytest.mark.parametrize("case", GOLD["gear"])
def test_gear_golden(design, case):
    gear = formate_gear(design.gear_machine, design.gearset.offset)
    r, n = gear.point(case["u2_mm"] * MM, case["theta2_deg"] * DEG)
    np.testing.assert_allclose(r / MM, case["r2_mm"], atol=1e-5)  # printed to 6 decimals
    np.testing.assert_allclose(n, case["n2"], atol=1e-6)
    rf, nf = gear.point_fixed(case["u2_mm"] * MM, case["theta2_deg"] * DEG,
                              case["phi2_deg"] * DEG)
    np.testing.assert_allclose(rf / MM, case["rf_mm"], atol=1e-5)
    np.testing.assert_allclose(nf, case["nf"], atol=1e-6)


def test_unit_normals_both_flanks(design):
    for flank in ("convex", "concave"):
        gear = formate_gear(design.gear_machine, design.gearset.offset, flank)
        for u, th in ((2e-3, -0.9), (12e-3, -0.95)):
            _, n = gear.point(u, th)
            assert np.linalg.norm(n) == pytest.approx(1.0, abs=1e-14)
            # normal points out of the gear material: along ∂r/∂u × ∂r/∂θ up to sign,
            # and perpendicular to both tangents
            h = 1e-7
            ru = (gear.point(u + h, th)[0] - gear.point(u - h, th)[0]) / (2 * h)
            rt = (gear.point(u, th + h)[0] - gear.point(u, th - h)[0]) / (2 * h)
            assert abs(n @ ru) < 1e-7 and abs(n @ rt) / np.linalg.norm(rt) < 1e-7


def test_complementary_settings(design):
    gear = formate_gear(design.gear_machine, design.gearset.offset)
    s = complementary_pinion_settings(gear, design.gearset.ratio)
    ref = REF["conjugate_settings"]
    # 1e-4 deg / 1e-3 mm: printed to 4 / 3 decimals (spec §7)
    assert s.cutter_tilt / DEG == pytest.approx(ref["cutter_tilt_deg"], abs=1e-4)
    assert s.basic_swivel_angle / DEG == pytest.approx(ref["swivel_deg"], abs=1e-4)
    assert s.basic_cradle_angle / DEG == pytest.approx(ref["cradle_deg"], abs=1e-4)
    assert s.radial_setting / MM == pytest.approx(ref["radial_mm"], abs=1e-3)
    assert s.sliding_base / MM == pytest.approx(ref["sliding_base_mm"], abs=1e-3)


def test_blank_limits(design):
    surf = tooth_surfaces(design)
    blank = surf.blank
    # mean addendum/dedendum ≈ 3.0 / 9.5 mm and pinion tip line ≈ -8.1 mm (spec §12)
    assert blank.mean_addendum / MM == pytest.approx(3.07, abs=0.01)
    assert blank.mean_dedendum / MM == pytest.approx(9.53, abs=0.01)
    lo, hi = blank.limits(blank.mean_cone_distance)
    assert lo / MM == pytest.approx(-8.1, abs=0.05)
    pc = surf.pitch_cone
    ok = blank.check(pc.point)
    assert ok.inside and ok.height == pytest.approx(0.0, abs=1e-9)
    assert ok.cone_distance == pytest.approx(design.gearset.mean_cone_distance, rel=1e-9)
    toe = blank.check(pc.point - 30 * MM * pc.gear_generatrix)
    assert not toe.inside and "toe" in toe.reason
    tip = blank.check(pc.point + 4 * MM * pc.pitch_plane_normal * -1)
    assert not tip.inside
