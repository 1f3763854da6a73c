"""The loaded contact with assembly errors: the gear turned and shifted as the TCA places
it (hypoid_exu.geometry.assembly)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.design.spec import AssemblySpec
from hypoid_exu.geometry.assembly import member_placement
from hypoid_exu.ltca import run_ltca
from hypoid_exu.ltca.analysis import _gear_rotation, _gear_turn
from hypoid_exu.tca import run_tca
from hypoid_exu.tca.pattern import contact_pattern
from hypoid_exu.units import DEG, MM


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


def test_the_gear_frame_follows_the_tcas_placement(design):
    """With ΔΣ = 0.05°, ΔE and ΔG = 0.02 mm the loaded contact's gear rotation, applied to the TCA's
    mean contact on the gear (S_2), lands on the TCA's mean point from the moved gear
    crossing point (1e-12 m); without errors there is no turn (the nominal frame, bit for
    bit)."""
    errors = AssemblySpec(shaft_angle_error=0.05 * DEG, offset_error=0.02 * MM,
                          gear_axial_error=0.02 * MM)
    moved = dataclasses.replace(design, assembly=errors)
    mean = run_tca(moved).mean
    placement = member_placement(errors, design.offset)
    turn = _gear_turn(moved)
    assert turn is not None and _gear_turn(design) is None
    point = _gear_rotation(turn, mean.gear_roll) @ mean.point_gear + placement.gear_origin
    assert np.max(np.abs(point - np.asarray(mean.point))) < 1e-12


@pytest.mark.slow
def test_an_offset_error_moves_the_loaded_pattern_as_the_unloaded_one(design):
    """ΔE = ±0.05 mm at the design torque (coarse 21 × 11 cells): the loaded pattern's
    centroid moves toe-wards by 5.55 % of the face width for +0.05 mm and heel-wards by
    5.82 % for −0.05 mm (41 × 21 cells: 5.68 / 5.72 %), the same sense as the unloaded
    pattern (−5.9 / +5.2 %).  The loaded pattern covers the working depth, so its
    root-top centroid hardly moves (< 0.2 %) while the unloaded one moves 5 %."""
    def centroids(de):
        moved = dataclasses.replace(design, assembly=AssemblySpec(offset_error=de))
        loaded = run_ltca(moved, 1355.8, cells=(21, 11)).pattern()["centroid_pct"]
        return np.array(loaded), np.array(contact_pattern(moved).centroid)

    base, base_u = centroids(0.0)
    (up, up_u), (down, down_u) = centroids(0.05 * MM), centroids(-0.05 * MM)
    d_up, d_down = up - base, down - base
    assert d_up[0] < -5.0 and d_down[0] > 5.0  # toe/heel, % of the face width
    assert np.sign(d_up[0]) == np.sign(up_u[0] - base_u[0])
    assert np.sign(d_down[0]) == np.sign(down_u[0] - base_u[0])
    assert abs(d_up[1]) < 1.0 and abs(d_down[1]) < 1.0
