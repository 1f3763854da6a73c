"""ToothSurfaces of a design: the tables it needs, the sides it supports."""

from __future__ import annotations

from dataclasses import replace

import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry.surfaces import (
    conjugate_tooth_surfaces,
    tooth_surfaces,
    tooth_surfaces_from_tables,
)


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


def test_coast_tca_surfaces_are_refused(design):
    with pytest.raises(DesignError, match="convex"):
        tooth_surfaces(design, side="coast")


def test_missing_pinion_settings(design):
    with pytest.raises(DesignError, match=r"\[pinion_machine\]"):
        tooth_surfaces(replace(design, pinion_machine=None))


def test_missing_tables_are_all_named(design):
    with pytest.raises(DesignError, match=r"no \[gear_machine\], \[pinion_machine\] table"
                       r" \(the TCA needs \[gearset\], \[gear_machine\] and \[pinion_machine\]\)"):
        tooth_surfaces(replace(design, gear_machine=None, pinion_machine=None))
    with pytest.raises(DesignError, match=r"conjugate surfaces: .*\[gear_machine\]"):
        conjugate_tooth_surfaces(replace(design, gear_machine=None))


def test_from_tables_is_the_design_path(design):
    """tooth_surfaces(design) is tooth_surfaces_from_tables on its three tables."""
    a = tooth_surfaces(design)
    b = tooth_surfaces_from_tables(design.gearset, design.gear_machine, design.pinion_machine)
    assert a.to_dict() == b.to_dict()
    assert a.pitch_cone is b.pitch_cone  # one cached pitch cone


def test_unknown_side_is_refused(design):
    with pytest.raises(DesignError, match="side = 'both'"):
        tooth_surfaces(design, side="both")
    with pytest.raises(DesignError, match="side = 'both'"):
        conjugate_tooth_surfaces(design, side="both")


def test_coast_surfaces_from_pinion_settings(design):
    """Coast = the pinion convex flank (inside blade, the given settings) against the
    gear concave flank (outside blade of the same slot, R_n + W/2); the blank and the
    pitch cone are those of drive.  No [pinion_machine] is needed."""
    settings = design.pinion_machine  # any settings: the chain takes them as given
    coast = tooth_surfaces(replace(design, pinion_machine=None), side="coast",
                           pinion_settings=settings)
    drive = tooth_surfaces(design)
    assert (coast.side, coast.pinion.flank, coast.gear.flank) == ("coast", "convex", "concave")
    gm = design.gear_machine
    assert coast.gear.point_radius == pytest.approx(gm.nominal_radius + 0.5 * gm.point_width,
                                                    rel=1e-15)
    assert coast.blank == drive.blank and coast.pitch_cone is drive.pitch_cone
    assert coast.to_dict()["pinion"]["flank"] == "convex"


def test_side_and_flanks_must_agree(design):
    drive = tooth_surfaces(design)
    with pytest.raises(DesignError, match=r"side='coast' meshes the flanks"):
        replace(drive, side="coast")


def test_conjugate_coast_surfaces(design):
    surf = conjugate_tooth_surfaces(design, side="coast")
    assert (surf.pinion.flank, surf.gear.flank) == ("convex", "concave")
    assert surf.blank is None and surf.pinion.apex_y == 0.0
