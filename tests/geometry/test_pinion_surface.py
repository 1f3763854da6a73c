"""The generated pinion flank: golden values of the chain, the ideal complementary settings."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.geometry.gear_surface import formate_gear
from hypoid_exu.geometry.pinion_surface import complementary_pinion_settings, generated_pinion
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
