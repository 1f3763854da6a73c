"""Design files: presets, round trip, and one clear error line for each kind of bad input."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import (
    GearSetDesign,
    design_from_dict,
    design_to_dict,
    dumps_toml,
    load_design,
    load_preset,
    preset_names,
    preset_text,
)
from hypoid_exu.design.spec import BodySpec, MeshSpec
from hypoid_exu.errors import DesignError


def _edit(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


BASE = preset_text("cheng-lim-2001")

# (edit of the baseline TOML, pattern the one-line message must contain)
BAD_CASES = {
    "negative": (("mass_kg = 11.48", "mass_kg = -11.48"), r"\[pinion\] mass_kg = -11\.48.*> 0"),
    "nan": (("inertia_kg_m2 = 0.0055", "inertia_kg_m2 = nan"),
            r"\[engine\] inertia_kg_m2 = nan.*finite"),
    "inf": (("stiffness_N_per_m = 6.0e8", "stiffness_N_per_m = inf"),
            r"\[mesh\] stiffness_N_per_m = inf.*finite"),
    "zero_stiffness": (("bending_stiffness_Nm_per_rad = 8.0e6", "bending_stiffness_Nm_per_rad = 0"),
                       r"\[gear\] bending_stiffness_Nm_per_rad = 0.*> 0"),
    "non_unit_normal": (("normal = [-0.1797, -0.7448, -0.6426]",
                         "normal = [-0.2, -0.7448, -0.6426]"),
                        r"\[mesh\] normal = .*unit vector"),
    "missing_key": (("mass_kg = 49.53\n", ""), r"\[gear\] mass_kg: missing"),
    "unknown_key": (("mass_kg = 11.48", "mass_kg = 11.48\nmas_kg = 1.0"),
                    r"\[pinion\] mas_kg = 1\.0: unknown key"),
    "wrong_type": (("mass_kg = 11.48", 'mass_kg = "heavy"'),
                   r"\[pinion\] mass_kg = 'heavy'.*number"),
    "bad_choice": (('model = "stiffness_proportional"', 'model = "rayleigh"'),
                   r"\[damping\] model = 'rayleigh'.*one of"),
    "unknown_table": (("[engine]", "[engines]\ninertia_kg_m2 = 1\n[engine]"),
                      r"engines = .*unknown key or table"),
    "short_vector": (("point_mm = [-40.32, 140.51, 2.702]", "point_mm = [-40.32, 140.51]"),
                     r"\[mesh\] point_mm = .*3 numbers"),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_design_file_exit_2_one_line(case, tmp_path, capsys):
    (old, new), pattern = BAD_CASES[case]
    path = tmp_path / "bad.toml"
    path.write_text(_edit(BASE, old, new))
    with pytest.raises(DesignError, match=pattern):
        load_design(path)
    code = main(["modal", str(path)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1, err
    assert re.search(pattern, err), err


def test_unreadable_and_invalid_toml(tmp_path, capsys):
    assert main(["modal", str(tmp_path / "absent.toml")]) == 2
    err = capsys.readouterr().err
    assert "cannot be read" in err and "absent.toml" in err and len(err.strip().splitlines()) == 1
    bad = tmp_path / "broken.toml"
    bad.write_text("name = \n[mesh")
    assert main(["modal", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "not valid TOML" in err and len(err.strip().splitlines()) == 1


def test_unknown_preset_exit_2(capsys):
    assert main(["modal", "--preset", "nope"]) == 2
    assert "preset = 'nope'" in capsys.readouterr().err


def test_presets_load_and_differ_as_documented():
    assert {"cheng-lim-2001", "cheng-lim-2001-table3"} <= set(preset_names())
    base, t3 = load_preset("cheng-lim-2001"), load_preset("cheng-lim-2001-table3")
    # dynamics.md 8.1: the only differences are I_py, its transverse half and the offset
    assert base.pinion.polar_inertia == 0.0094 and t3.pinion.polar_inertia == 0.0083
    assert t3.pinion.transverse_inertia == pytest.approx(0.0083 / 2, rel=1e-12)
    assert base.pinion.centroid_axial_offset == pytest.approx(1.1e-3, rel=1e-12)
    assert t3.pinion.centroid_axial_offset == 0.0
    assert design_to_dict(base)["gear"] == design_to_dict(t3)["gear"]
    assert base.offset == pytest.approx(31.75e-3, rel=1e-12)


def test_si_units_inside(baseline):
    # the file is in mm / deg; the dataclasses in m / rad
    assert np.allclose(baseline.mesh.point, [-0.04032, 0.14051, 0.002702], rtol=0, atol=1e-15)
    assert baseline.gearset.face_width == pytest.approx(0.048, rel=1e-12)
    assert baseline.gearset.pinion_mean_spiral_angle == pytest.approx(math.radians(46.0))
    assert np.linalg.norm(baseline.mesh.normal) == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("name", ["cheng-lim-2001", "cheng-lim-2001-table3"])
def test_round_trip_through_toml(name):
    import tomllib

    d = load_preset(name)
    again = design_from_dict(tomllib.loads(dumps_toml(design_to_dict(d))))
    assert again == d and hash(again) == hash(d)  # frozen designs compare by value
    a, b = design_to_dict(d), design_to_dict(again)
    assert a.keys() == b.keys()
    for sec in a:
        if isinstance(a[sec], dict):
            for key, value in a[sec].items():
                assert np.allclose(b[sec][key], value, rtol=1e-12) if not isinstance(
                    value, str) else b[sec][key] == value, (sec, key)


def test_dynamics_needs_only_offset_of_gearset():
    import tomllib

    data = tomllib.loads(BASE)
    data["gearset"] = {"offset_mm": 31.75}
    del data["gear_machine"], data["pinion_machine"]
    d = design_from_dict(data)
    assert d.gearset is None and d.offset == pytest.approx(0.03175)


def test_tca_source_needs_machine_settings():
    import tomllib

    data = tomllib.loads(BASE)
    data["mesh"]["source"] = "tca"
    del data["pinion_machine"]
    with pytest.raises(DesignError, match=r'source = "tca".*\[pinion_machine\]'):
        design_from_dict(data)


def test_direct_construction_validates_in_si():
    with pytest.raises(DesignError, match=r"\[pinion\] mass_kg = -1"):
        BodySpec(role="pinion", mass=-1.0, polar_inertia=1, transverse_inertia=1,
                 axial_stiffness=1, lateral_stiffness=1, bending_stiffness=1,
                 shaft_torsional_stiffness=1)
    with pytest.raises(DesignError, match="unit vector"):
        MeshSpec(point=np.zeros(3), normal=np.array([1.0, 1.0, 0.0]), stiffness=1.0)
    assert isinstance(load_preset("cheng-lim-2001"), GearSetDesign)


def test_design_show_prints_loadable_toml(tmp_path, capsys):
    assert main(["design", "show", "cheng-lim-2001-table3"]) == 0
    text = capsys.readouterr().out
    path = tmp_path / "copy.toml"
    path.write_text(text)
    assert load_design(path).pinion.polar_inertia == 0.0083


def test_designs_lists_presets(capsys):
    assert main(["designs"]) == 0
    out = capsys.readouterr().out
    assert "cheng-lim-2001 (default)" in out and "cheng-lim-2001-table3" in out


@pytest.mark.parametrize("source", ["tca", "pitch_cone"])
def test_computed_mesh_sources_need_no_point(source):
    import tomllib

    data = tomllib.loads(BASE)
    data["mesh"]["source"] = source
    del data["mesh"]["point_mm"], data["mesh"]["normal"]
    d = design_from_dict(data)
    assert d.mesh.source == source and d.mesh.point is None and d.mesh.normal is None
    explicit = dict(data, mesh=dict(data["mesh"], source="explicit"))
    with pytest.raises(DesignError, match=r'\[mesh\] point_mm: missing, required when source'):
        design_from_dict(explicit)
