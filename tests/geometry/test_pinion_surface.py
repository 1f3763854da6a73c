"""The generated pinion flank: golden values of the chain, the ideal complementary settings."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry.frames import gear_to_fixed
from hypoid_exu.geometry.gear_surface import formate_gear
from hypoid_exu.geometry.pinion_surface import (
    complementary_pinion_settings,
    generated_pinion,
    mating_pinion_flank,
)
from hypoid_exu.units import DEG, MM

#: golden values of an independent prototype of the same chains (see its "source")
REF = json.loads((Path(__file__).parents[1] / "data" / "tca_reference.json").read_text())
GOLD = REF["golden_chains"]


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


@pytest.mark.parametrize("case", GOLD["pinion"])
def test_pinion_golden(design, case):
    pin = generated_pinion(replace(design.pinion_machine,
                                   cutter_tilt=GOLD["cutter_tilt_deg"] * DEG),
                           GOLD["pinion_apex_y_mm"] * MM)
    a = (case["u1_mm"] * MM, case["theta1_deg"] * DEG, case["phic_deg"] * DEG)
    r, n = pin.point(*a)
    # 1e-5 mm / 1e-6: printed to 6 decimals
    np.testing.assert_allclose(r / MM, case["r1_mm"], atol=1e-5)
    np.testing.assert_allclose(n, case["n1"], atol=1e-6)
    assert pin.meshing(*a) / MM == pytest.approx(case["f_mm"], abs=1e-5)
    rf, nf = pin.point_fixed(*a, case["phi1_deg"] * DEG)
    # 1e-4 mm in S_f: the prototype's H1 is printed as 9.5003 mm
    np.testing.assert_allclose(rf / MM, case["rf_mm"], atol=1e-4)
    np.testing.assert_allclose(nf, case["nf"], atol=1e-6)


def test_complementary_settings(design):
    gear = formate_gear(design.gear_machine, design.gearset.offset)
    s = complementary_pinion_settings(gear, design.gearset.ratio)
    ref = REF["conjugate_settings"]
    # 1e-4 deg / 1e-3 mm: printed to 4 / 3 decimals
    assert s.cutter_tilt / DEG == pytest.approx(ref["cutter_tilt_deg"], abs=1e-4)
    assert s.basic_swivel_angle / DEG == pytest.approx(ref["swivel_deg"], abs=1e-4)
    assert s.basic_cradle_angle / DEG == pytest.approx(ref["cradle_deg"], abs=1e-4)
    assert s.radial_setting / MM == pytest.approx(ref["radial_mm"], abs=1e-3)
    assert s.sliding_base / MM == pytest.approx(ref["sliding_base_mm"], abs=1e-3)


def test_chain_is_read_only(design):
    pin = generated_pinion(design.pinion_machine, 0.0)
    with pytest.raises(ValueError, match="read-only"):
        pin.machine_translation[0] = 0.0


# -- the convex flank (inside blade) -------------------------------------------------------
def test_unknown_pinion_flank_is_rejected(design):
    with pytest.raises(DesignError, match="flank='both'"):
        generated_pinion(design.pinion_machine, 0.0, flank="both")
    pin = generated_pinion(design.pinion_machine, 0.0)
    with pytest.raises(DesignError, match="GeneratedPinion: flank='both'"):
        replace(pin, flank="both")
    with pytest.raises(DesignError, match="gear_flank='both'"):
        mating_pinion_flank("both")


def test_mating_flanks_are_those_of_one_slot():
    assert mating_pinion_flank("convex") == "concave"  # drive
    assert mating_pinion_flank("concave") == "convex"  # coast


@pytest.mark.parametrize("flank, sign", [("concave", 1.0), ("convex", -1.0)])
def test_blade_cones_mirror_each_other(design, flank, sign):
    """Outside blade (concave flank): radius r_P + u sin α, normal into the pinion away
    from the cutter axis; inside blade (convex flank): r_P − u sin α, normal toward the
    axis.  Both unit, normal to the blade cone (central differences, 1e-9: O(h²) with
    h = 1e-6 m on a 0.1 m cone), with the axial part + sin α."""
    pin = generated_pinion(design.pinion_machine, 0.0, flank=flank)
    assert pin.blade_sign == sign
    sa, ca = math.sin(pin.blade_angle), math.cos(pin.blade_angle)
    for u, th in ((2e-3, 0.9), (9e-3, 1.1)):
        r, n = pin.cutter_point(u, th)
        assert math.hypot(r[0], r[1]) == pytest.approx(pin.point_radius + sign * u * sa,
                                                       rel=1e-15)
        assert r[2] == pytest.approx(-u * ca, rel=1e-15)
        assert np.linalg.norm(n) == pytest.approx(1.0, abs=1e-15)
        radial = np.array([math.cos(th), math.sin(th), 0.0])
        assert np.sign(n @ radial) == sign and n[2] == pytest.approx(sa, abs=1e-15)
        h = 1e-6
        ru = (pin.cutter_point(u + h, th)[0] - pin.cutter_point(u - h, th)[0]) / (2 * h)
        rt = (pin.cutter_point(u, th + h)[0] - pin.cutter_point(u, th - h)[0]) / (2 * h)
        assert abs(n @ ru) < 1e-9 and abs(n @ rt) / np.linalg.norm(rt) < 1e-9


def test_complementary_settings_of_the_concave_flank(design):
    """Both flanks of a slot come from one cutter placement: the ideal settings differ
    only in the point radius, R_n + W/2 (outside blade) against R_n − W/2."""
    gs, gm = design.gearset, design.gear_machine
    convex = complementary_pinion_settings(formate_gear(gm, gs.offset, "convex"), gs.ratio)
    concave = complementary_pinion_settings(formate_gear(gm, gs.offset, "concave"), gs.ratio)
    assert replace(concave, point_radius=convex.point_radius) == convex
    assert concave.point_radius == pytest.approx(gm.nominal_radius + 0.5 * gm.point_width,
                                                 rel=1e-15)


@pytest.mark.parametrize("gear_flank", ["convex", "concave"])
def test_blade_shift_moves_the_tip_not_the_surface(design, gear_flank):
    """Moving the pinion cutter tip along the generating cone changes u1 by the shift
    and nothing else: the cutter point at u1 + shift of the shifted settings is the point
    at u1 of the unshifted ones, in the pinion frame (1e-15 m: round-off of a 0.15 m
    chain)."""
    gs = design.gearset
    gear = formate_gear(design.gear_machine, gs.offset, gear_flank)
    flank = mating_pinion_flank(gear_flank)
    shift = 15.0 * MM
    base = generated_pinion(complementary_pinion_settings(gear, gs.ratio), 0.0, flank=flank)
    moved = generated_pinion(complementary_pinion_settings(gear, gs.ratio, blade_shift=shift),
                             0.0, flank=flank)
    for u1, th1, phic in ((-10e-3, 1.0, 0.1), (-4e-3, 0.8, -0.2)):
        r0, n0 = base.point(u1, th1, phic)
        r1, n1 = moved.point(u1 + shift, th1, phic)
        np.testing.assert_allclose(r1, r0, rtol=0, atol=1e-15)
        np.testing.assert_allclose(n1, n0, rtol=0, atol=1e-15)
    with pytest.raises(DesignError, match="blade_shift=nan"):
        complementary_pinion_settings(gear, gs.ratio, blade_shift=math.nan)
    # 1 m up the inside blade (convex gear flank) or down the outside blade: radius < 0
    too_far = 1.0 if gear_flank == "convex" else -1.0
    with pytest.raises(DesignError, match="point radius"):
        complementary_pinion_settings(gear, gs.ratio, blade_shift=too_far)


@pytest.mark.parametrize("gear_flank", ["convex", "concave"])
def test_complementary_pinion_is_generated_by_the_gear_flank(design, gear_flank):
    """The conjugate self-test along the generation (either side): at cradle angle φc the
    pinion cutter, mapped into S_f with the pinion at φ1′ = R_a φc, is the gear flank at
    φ2′ = φc: every cutter point lies on the gear cone with the same normal and u2 =
    blade_shift − u1.  This checks the chains, both blades and the rotation senses.
    Measured max |Δr| 6e-17 m, |Δn| 2e-16; 1e-15 m and 1e-14: round-off of 0.15 m."""
    gs = design.gearset
    gear = formate_gear(design.gear_machine, gs.offset, gear_flank)
    shift = 15.0 * MM
    pin = generated_pinion(complementary_pinion_settings(gear, gs.ratio, blade_shift=shift),
                           0.0, flank=mating_pinion_flank(gear_flank))
    for u1 in np.linspace(0.0, 14e-3, 4):
        for th1 in np.linspace(0.7, 1.1, 3):
            for phic in np.linspace(-20.0, 15.0, 5) * DEG:
                r, n = pin.point_fixed(u1, th1, phic, pin.ratio_of_roll * phic)
                p2 = gear_to_fixed(phic).T @ (r - np.array([0.0, 0.0, gs.offset]))
                local = gear.rotation.T @ (p2 - gear.translation)
                u2 = -local[2] / math.cos(gear.blade_angle)
                rg, ng = gear.point_fixed(u2, math.atan2(local[1], local[0]), phic)
                np.testing.assert_allclose(rg, r, rtol=0, atol=1e-15)
                np.testing.assert_allclose(ng, n, rtol=0, atol=1e-14)
                assert u2 == pytest.approx(shift - u1, abs=1e-15)
