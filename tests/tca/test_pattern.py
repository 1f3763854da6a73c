"""The unloaded contact pattern of a paint layer (hypoid_exu.tca.pattern)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.tca.pattern import PAINT_THICKNESS, _separation_offset, contact_pattern
from hypoid_exu.units import DEG, MM, UM


@pytest.fixture(scope="module")
def pattern(design):
    return contact_pattern(design)


@pytest.mark.parametrize("paint", [0.0, -1e-6, math.inf, math.nan])
def test_paint_must_be_a_positive_layer(design, paint):
    with pytest.raises(DesignError, match="paint"):
        contact_pattern(design, paint=paint)


def test_minor_axis_of_the_gap_grid_matches_the_curvature(pattern):
    """The brief's check: the semi-minor axis of {g <= t_p} from the exact gap and
    √(2 t_p/κb) agree within 2 % (measured 0.02 %)."""
    e = pattern.mean_ellipse
    assert e.minor_exact == pytest.approx(e.minor_quadratic, rel=0.02)
    assert e.minor_quadratic == pytest.approx(math.sqrt(2 * PAINT_THICKNESS
                                                        / pattern.curvature.kappa_b))


def test_major_axis_both_ways(pattern):
    """Along the long axis the gap grows faster than ½κa ξ²: the exact region is
    shorter than √(2 t_p/κa) (measured 11.06 against 11.98 mm, −7.7 %)."""
    e = pattern.mean_ellipse
    assert e.major_quadratic == pytest.approx(11.98 * MM, rel=5e-3)
    assert 0.85 < e.major_exact / e.major_quadratic < 0.97
    assert e.major_exact == pytest.approx(0.5 * (e.major_toe + e.major_heel))
    assert e.major_heel > e.major_toe  # asymmetric: the cubic term of the gap


def test_pattern_lies_on_the_tooth_around_the_path(pattern):
    cells = np.argwhere(pattern.marked)
    face, height = pattern.face[cells[:, 0]], pattern.height[cells[:, 1]]
    # the gap is NaN off the tooth; a raster cell of 0.5 % may straddle an edge
    assert face.min() >= -0.5 and face.max() <= 100.5
    assert height.min() >= -0.5 and height.max() <= 100.5
    assert 20.0 < pattern.centroid[0] < 80.0 and 20.0 < pattern.centroid[1] < 80.0
    assert 0.05 < pattern.area_fraction < 0.8
    # the path crosses the profile (drive: from the gear top toward its root as the
    # pinion rolls on) near mid-face
    assert np.all(np.diff(pattern.path_height) < 0.0)
    assert pattern.path_height[0] > 95.0 and pattern.path_height[-1] < 20.0
    assert np.all(np.abs(pattern.path_face - 50.0) < 10.0)
    assert abs(pattern.bias) < 20.0 * DEG
    # the extents: the long axis of the instantaneous region spans about 2 x 11 mm
    assert 15 * MM < pattern.length < 30 * MM
    assert pattern.width > 0.0


def test_pattern_rolls_cover_the_on_tooth_path(pattern, result):
    lo, hi = result.on_tooth_intervals[0]
    assert pattern.rolls[0] == pytest.approx(lo, abs=1e-12)  # enters below the gear tip
    # beyond the transfer point the pair marks while its lag stays under the paint
    assert result.transfer_rolls[1] < pattern.rolls[-1] < hi
    step = result.pitch / 36
    nxt = pattern.rolls[-1] + step
    assert _separation_offset(result, 31.75 * MM, np.array([nxt]))[0] >= PAINT_THICKNESS


def test_separation_offset_is_zero_inside_the_working_cycle(result):
    rolls = np.linspace(result.transfer_rolls[0] + 1e-3, result.transfer_rolls[1] - 1e-3, 7)
    # the envelope is the pair's own TE there; the two TE tables are interpolated
    # linearly on 0.5 deg grids, which near the transfer kink leaves < 1 nm (vs 6.35 µm)
    assert np.allclose(_separation_offset(result, 31.75 * MM, rolls), 0.0, atol=1e-9)
    out = _separation_offset(result, 31.75 * MM, np.array([25.0 * DEG]))[0]
    # lever ~0.1 m times ~20 arcsec of lag: tens of µm
    assert 5 * UM < out < 100 * UM


def test_to_dict_and_plot(pattern, tmp_path):
    d = pattern.to_dict()
    assert d["paint_um"] == pytest.approx(6.35)
    assert d["centroid_toe_heel_percent"] == pattern.centroid[0]
    assert d["length_mm"] == pytest.approx(pattern.length / MM)
    assert d["mean_ellipse"]["minor_difference_percent"] == pytest.approx(
        100 * (pattern.mean_ellipse.minor_exact / pattern.mean_ellipse.minor_quadratic - 1))
    from hypoid_exu.plotting.pattern import save_pattern_figure

    path = save_pattern_figure(pattern, tmp_path / "pattern.png")
    assert path.stat().st_size > 0


def test_the_pattern_saves_loads_and_plots_itself(pattern, round_trip):
    """Field for field through its JSON file (tests/test_result_round_trips.py)."""
    import matplotlib.pyplot as plt

    back = round_trip(pattern)
    assert back.summary() == pattern.to_dict()
    assert back.plot().has_data()
    plt.close("all")
