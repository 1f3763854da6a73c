"""Shipped presets: names, contents as documented, and the CLI commands that show them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import (
    DEFAULT_PRESET,
    GearSetDesign,
    design_to_dict,
    load_design,
    load_preset,
    preset_names,
    preset_text,
)
from hypoid_exu.errors import DesignError


def test_unknown_preset_exit_2(capsys):
    assert main(["modal", "--preset", "nope"]) == 2
    assert "preset = 'nope'" in capsys.readouterr().err
    with pytest.raises(DesignError, match=r"preset = 'nope': unknown \(expected one of: "):
        preset_text("nope")


def test_presets_load_and_differ_as_documented():
    assert {"cheng-lim-2001", "cheng-lim-2001-table3"} <= set(preset_names())
    assert DEFAULT_PRESET in preset_names()
    base, t3 = load_preset("cheng-lim-2001"), load_preset("cheng-lim-2001-table3")
    # docs/design-file.md (Shipped presets) and docs/assumptions.md A5, A6: the two differ
    # only in I_py, its transverse half and the pinion centroid offset
    assert base.pinion.polar_inertia == 0.0094 and t3.pinion.polar_inertia == 0.0083
    assert t3.pinion.transverse_inertia == pytest.approx(0.0083 / 2, rel=1e-12)
    assert base.pinion.centroid_axial_offset == pytest.approx(1.1e-3, rel=1e-12)
    assert t3.pinion.centroid_axial_offset == 0.0
    assert design_to_dict(base)["gear"] == design_to_dict(t3)["gear"]
    assert base.offset == pytest.approx(31.75e-3, rel=1e-12)
    assert isinstance(base, GearSetDesign)


def test_si_units_inside(baseline):
    # the file is in mm / deg; the dataclasses in m / rad
    assert np.allclose(baseline.mesh.point, [-0.04032, 0.14051, 0.002702], rtol=0, atol=1e-15)
    assert baseline.gearset.face_width == pytest.approx(0.048, rel=1e-12)
    assert baseline.gearset.pinion_mean_spiral_angle == pytest.approx(math.radians(46.0))
    assert np.linalg.norm(baseline.mesh.normal) == pytest.approx(1.0, abs=1e-15)


def test_design_show_prints_loadable_toml(tmp_path, capsys):
    assert main(["design", "show", "cheng-lim-2001-table3"]) == 0
    text = capsys.readouterr().out
    assert text == preset_text("cheng-lim-2001-table3")  # the shipped file, comments kept
    path = tmp_path / "copy.toml"
    path.write_text(text)
    assert load_design(path).pinion.polar_inertia == 0.0083


def test_designs_lists_presets(capsys):
    assert main(["designs"]) == 0
    out = capsys.readouterr().out
    assert "cheng-lim-2001 (default)" in out and "cheng-lim-2001-table3" in out
    assert len(out.splitlines()) == len(preset_names())
