"""Gear blank limits: the tooth in the gear axial section, and the off-tooth reasons."""

from __future__ import annotations

import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.geometry.blank import OffToothReason
from hypoid_exu.geometry.surfaces import tooth_surfaces
from hypoid_exu.units import MM


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


def test_blank_limits(design):
    surf = tooth_surfaces(design)
    blank = surf.blank
    # mean addendum/dedendum ≈ 3.0 / 9.5 mm and pinion tip line ≈ -8.1 mm at mid-face:
    # the outer values of [gearset] carried along the face and root cones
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


def test_off_tooth_reason_codes(design):
    """Each boundary gives its code; the message is code + detail, "" when inside."""
    surf = tooth_surfaces(design)
    blank, pc = surf.blank, surf.pitch_cone
    inside = blank.check(pc.point)
    assert inside.off_tooth is None and inside.reason == ""
    cases = {
        OffToothReason.TOE: pc.point - 30 * MM * pc.gear_generatrix,
        OffToothReason.HEEL: pc.point + 30 * MM * pc.gear_generatrix,
    }
    for code, point in cases.items():
        chk = blank.check(point)
        assert chk.off_tooth is not None and chk.off_tooth.reason is code
        assert chk.reason == f"{code.value} ({chk.off_tooth.detail})"
        assert chk.to_dict()["reason"] == chk.reason
