"""Pitch-cone method: Table 2 row 1, the spiral-angle study, the cache."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry import pitch_cone, pitch_cone_from_design, pitch_cone_mesh_point
from hypoid_exu.mesh import mesh_vectors
from hypoid_exu.report.paper import TABLE2
from hypoid_exu.units import DEG, MM

#: values of an independent prototype of the pitch-cone method (see its "source")
REF = json.loads((Path(__file__).parents[1] / "data" / "tca_reference.json").read_text())


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


# -- invalid input ------------------------------------------------------------------------
def test_right_hand_pinion_is_rejected(design):
    gs = replace(design.gearset, pinion_hand="right")
    with pytest.raises(DesignError, match="left-hand"):
        pitch_cone_from_design(replace(design, gearset=gs))


def test_missing_gear_machine_names_the_table(design):
    with pytest.raises(DesignError, match=r"\[gear_machine\]"):
        pitch_cone_from_design(replace(design, gear_machine=None))


@pytest.mark.parametrize("beta", [0.0, 80.0, 85.0])
def test_spiral_angle_out_of_range(beta):
    """The open range of the design file (validators.SPIRAL_ANGLE_RANGE_DEG), 0 and 80
    excluded."""
    with pytest.raises(DesignError, match=rf"^pitch cone: pinion spiral angle = {beta:g} deg:"
                       r" expected a spiral angle in degrees, > 0 and < 80 \("):
        pitch_cone(pinion_teeth=10, gear_teeth=43, offset=31.75 * MM,
                   mean_cone_distance=152.14 * MM, cutter_radius=114.3 * MM,
                   pinion_spiral_angle=beta * DEG)


# -- reference values ---------------------------------------------------------------------
def test_table2_pitch_cone_row(design):
    pc = pitch_cone_from_design(design)
    point_mm, normal = TABLE2["pitch_cone"]
    # point within 0.05 mm of the printed row (printed to 2-3 decimals)
    assert np.linalg.norm(pc.point / MM - point_mm) < 0.05
    # n_x, n_y within 0.002 of the print; the printed n_z is misprinted (|n| = 1.0064),
    # so it is not compared: our normal is a unit vector by construction
    assert abs(pc.normal_drive[0] - normal[0]) < 0.002
    assert abs(pc.normal_drive[1] - normal[1]) < 0.002
    # tighter: 5e-4, the print's last digit (n_x, n_y match to 2e-4 with alpha = 21.1 deg,
    # the pressure angle fitted to these two components)
    assert abs(pc.normal_drive[0] - normal[0]) < 5e-4
    assert abs(pc.normal_drive[1] - normal[1]) < 5e-4
    assert np.linalg.norm(pc.normal_drive) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize("beta", ["41", "46", "51"])
def test_against_prototype(design, beta):
    ref = REF["pitch_cone_prototype"][beta]
    pc = pitch_cone_from_design(design, pinion_spiral_angle=float(beta) * DEG)
    # the prototype prints 3-4 decimals: 1e-3 mm / 1e-4 / 0.005 deg
    np.testing.assert_allclose(pc.point / MM, ref["point_mm"], atol=1.5e-3)
    np.testing.assert_allclose(pc.normal_drive, ref["normal"], atol=1e-4)
    assert pc.gear_spiral_angle / DEG == pytest.approx(ref["gear_spiral_deg"], abs=5e-3)
    assert pc.pinion_pitch_angle / DEG == pytest.approx(ref["pinion_pitch_deg"], abs=5e-3)
    assert pc.gear_pitch_angle / DEG == pytest.approx(ref["gear_pitch_deg"], abs=5e-3)
    assert pc.pinion_apex_y / MM == pytest.approx(ref["pinion_apex_y_mm"], abs=1.5e-3)
    assert pc.pinion_spiral_angle / DEG == pytest.approx(float(beta), abs=1e-9)


def test_cone_data_46(design):
    ref = REF["pitch_cone_prototype"]["46"]
    pc = pitch_cone_from_design(design)
    # 0.005 mm / deg: the prototype prints 3 decimals
    assert pc.pinion_pitch_radius / MM == pytest.approx(ref["r1_mm"], abs=5e-3)
    assert pc.gear_pitch_radius / MM == pytest.approx(ref["r2_mm"], abs=5e-3)
    assert pc.pinion_cone_distance / MM == pytest.approx(ref["A1_mm"], abs=5e-3)
    assert pc.gear_cone_distance / MM == pytest.approx(ref["A2_mm"], abs=1e-9)
    assert pc.offset_angle / DEG == pytest.approx(ref["offset_angle_deg"], abs=5e-3)
    assert pc.limit_pressure_angle / DEG == pytest.approx(ref["limit_pressure_deg"], abs=5e-3)
    assert pc.gear_apex_x / MM == pytest.approx(ref["gear_apex_x_mm"], abs=1e-3)
    assert pc.limit_curvature_radius / MM == pytest.approx(114.3, abs=1e-9)


# -- properties ---------------------------------------------------------------------------
@pytest.mark.parametrize("beta", [41.0, 46.0, 51.0])
@pytest.mark.parametrize("side", ["drive", "coast"])
def test_mesh_point_is_kinematically_consistent(design, beta, side):
    """Equal normal velocities: λ1/λ2 = N1/N2 for any spiral angle and both flanks."""
    gs = replace(design.gearset, pinion_mean_spiral_angle=beta * DEG)
    mesh = replace(design.mesh, source="pitch_cone", point=None, normal=None, side=side)
    d = replace(design, gearset=gs, mesh=mesh)
    mp = pitch_cone_mesh_point(d)
    # 1e-12: the ratio condition is solved to machine precision
    assert mesh_vectors(d, mp).meshing_ratio() == pytest.approx(10 / 43, abs=1e-12)
    assert np.linalg.norm(mp.normal) == pytest.approx(1.0, abs=1e-12)


def test_coast_normal_mirrors_the_drive_normal(design):
    pc = pitch_cone_from_design(design)
    m = pc.pitch_plane_normal
    # same tilt toward the pinion tip, opposite circumferential sense (simple model: ∓z)
    assert pc.normal_coast @ m == pytest.approx(pc.normal_drive @ m, abs=1e-14)
    assert math.asin(pc.normal_drive @ m) == pytest.approx(21.1 * DEG, abs=1e-12)
    assert pc.normal_drive[2] < 0.0 < pc.normal_coast[2]


# -- the cache ----------------------------------------------------------------------------
def test_cached_pitch_cone_cannot_be_changed_by_a_caller(design):
    """pitch_cone_from_design is cached: its arrays are read-only, the next call unchanged."""
    pc = pitch_cone_from_design(design)
    point = pc.point.copy()
    with pytest.raises(ValueError, match="read-only"):
        pitch_cone_from_design(design).point[0] = 99.0
    assert pitch_cone_from_design(design) is pc
    np.testing.assert_array_equal(pitch_cone_from_design(design).point, point)
    for name in ("normal_drive", "normal_coast", "pitch_plane_normal", "pinion_generatrix",
                 "gear_generatrix"):
        assert not getattr(pc, name).flags.writeable, name
    assert pc.normal("drive").flags.writeable  # normal() hands out a copy


def test_mesh_point_from_the_pitch_cone(design):
    mp = pitch_cone_mesh_point(design)
    pc = pitch_cone_from_design(design)
    np.testing.assert_array_equal(mp.position, pc.point)
    assert mp.position is not pc.point  # a copy: the caller may change it
    np.testing.assert_allclose(mp.normal, pc.normal_drive, rtol=0, atol=1e-15)
