"""The Formate gear flank: golden values of the chain, unit normals, invalid flank."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry.gear_surface import FormateGear, formate_gear
from hypoid_exu.units import DEG, MM

#: golden values of an independent prototype of the same chains (see its "source")
REF = json.loads((Path(__file__).parents[1] / "data" / "tca_reference.json").read_text())
GOLD = REF["golden_chains"]


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


def test_unknown_flank_is_rejected(design):
    with pytest.raises(DesignError, match="flank"):
        formate_gear(design.gear_machine, design.gearset.offset, "both")


def test_frames_must_be_float_arrays(design):
    gear = formate_gear(design.gear_machine, design.gearset.offset)
    with pytest.raises(DesignError, match="rotation"):
        FormateGear(flank="convex", rotation=gear.rotation.tolist(),
                    translation=gear.translation, point_radius=gear.point_radius,
                    blade_angle=gear.blade_angle, offset=gear.offset)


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


def test_frames_are_read_only(design):
    gear = formate_gear(design.gear_machine, design.gearset.offset)
    with pytest.raises(ValueError, match="read-only"):
        gear.rotation[0, 0] = 0.0
