"""Design-file reader and writer: one clear error line for each kind of bad input, and the
TOML round trip."""

from __future__ import annotations

import re

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import (
    design_from_dict,
    design_to_dict,
    dumps_toml,
    load_design,
    load_preset,
    preset_names,
    preset_text,
    save_design,
)
from hypoid_exu.design.spec import file_keys
from hypoid_exu.errors import DesignError, MissingTablesError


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
                   r"\[pinion\] mass_kg: expected a number \[kg\], got the text \"heavy\"$"),
    "bad_choice": (('model = "stiffness_proportional"', 'model = "rayleigh"'),
                   r"\[damping\] model = 'rayleigh'.*one of"),
    "unknown_table": (("[engine]", "[engines]\ninertia_kg_m2 = 1\n[engine]"),
                      r"engines = .*unknown key or table"),
    "short_vector": (("point_mm = [-40.32, 140.51, 2.702]", "point_mm = [-40.32, 140.51]"),
                     r"\[mesh\] point_mm = .*3 numbers"),
    # one case per validator, each message: key as in the file, the value, the expectation
    "nan_in_vector": (("point_mm = [-40.32, 140.51, 2.702]", "point_mm = [nan, 140.51, 2.702]"),
                      r"\[mesh\] point_mm = \[nan, 140\.51, 2\.702\]: expected 3 finite numbers$"),
    "angle": (("gear_face_angle_rad = 1.2834", "gear_face_angle_rad = 7.0"),
              r"\[gearset\] gear_face_angle_rad = 7\.0: expected an angle in radians "
              r"between -2π and 2π$"),
    # 114.62 deg -> rad -> deg is not exact in floating point: the message shows the value
    # as typed, and -62.8 mm -> m -> mm likewise
    "spiral_angle": (("spiral_angle_deg = 46.0", "spiral_angle_deg = 114.62"),
                     r"\[gearset\] pinion_mean_spiral_angle_deg = 114\.62: expected a spiral angle"
                     r" in degrees, > 0 and < 80$"),
    "length_as_typed": (("face_width_mm = 48.0", "face_width_mm = -62.8"),
                        r"\[gearset\] face_width_mm = -62\.8: expected a finite number > 0$"),
    "whole_number": (("pinion_teeth = 10", "pinion_teeth = 10.5"),
                     r"\[gearset\] pinion_teeth = 10\.5: expected a positive whole number$"),
    "nonnegative": (("mean_torque_Nm = 1355.8", "mean_torque_Nm = -1.5"),
                    r"\[load\] mean_torque_Nm = -1\.5: expected a finite number >= 0$"),
    "fraction": (('model = "stiffness_proportional"', 'model = "modal"\nratio = 1.0'),
                 r"\[damping\] ratio = 1\.0: expected a number >= 0 and < 1$"),
    "finite_offset": (("offset_mm = 31.75", "offset_mm = nan"),
                      r"\[gearset\] offset_mm = nan: expected a finite number$"),
    "hand": (('pinion_hand = "left"', 'pinion_hand = "middle"'),
             r"""\[gearset\] pinion_hand = 'middle': expected one of "left", "right"$"""),
    "side": (('side = "drive"', 'side = "both"'),
             r"""\[mesh\] side = 'both': expected one of "drive", "coast"$"""),
    "mesh_source": (('source = "explicit"', 'source = "measured"'),
                    r"""\[mesh\] source = 'measured': expected one of "explicit", "tca", """
                    r""""pitch_cone"$"""),
    "empty_name": (('name = "cheng-lim-2001"', 'name = ""'),
                   r"name = '': expected a non-empty string$"),
    "source_not_text": (('source = "Cheng & Lim, J. Sound Vib. (2001), Tables 1-3; assumptions'
                         ' in docs"', "source = 5"),
                        r"(^|: )source: expected a string, got the number 5$"),
    "missing_in_words": (("face_width_mm = 48.0\n", ""),
                         r"\[gearset\] face_width_mm: missing \(expected a finite number > 0 "
                         r"\[mm\]\)$"),
    "missing_whole_number": (("gear_teeth = 43\n", ""),
                             r"\[gearset\] gear_teeth: missing \(expected a positive whole "
                             r"number\)$"),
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


#: internal names that must never reach a message (kinds of the old check mini-language)
_INTERNAL_WORDS = re.compile(r"int_positive|unit_vec3|vec3|spiral_deg|choice:|nonnegative|"
                             r"fraction|Validator|Number\(|None \[|\[-\]|\|n\||\*pi|\bTrue\b|"
                             r"\bFalse\b")


@pytest.mark.parametrize("name", ["cheng-lim-2001", "cheng-lim-2001-tca"])
def test_messages_use_plain_words(name):
    """Every key, made bad four ways (text, out of range, a boolean, missing), gives a message
    that names the key as in the file and uses no internal wording."""
    import copy
    import tomllib

    base = tomllib.loads(preset_text(name))
    for sec, table in base.items():
        if not isinstance(table, dict):
            continue
        for key in table:
            for bad in ("x", -1.0e9, True, None):
                data = copy.deepcopy(base)
                if bad is None:
                    del data[sec][key]
                else:
                    data[sec][key] = bad
                try:
                    design_from_dict(data)
                except DesignError as exc:
                    msg = str(exc)
                else:
                    continue  # e.g. a negative offset or machine setting is admissible
                # without [mesh] source the mesh is explicit: the point is then missing
                named = "point_mm" if (sec, key, bad) == ("mesh", "source", None) else key
                assert msg.startswith(f"[{sec}] {named}"), msg
                assert not _INTERNAL_WORDS.search(msg), msg
                assert len(msg.splitlines()) == 1, msg


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_round_trips_bit_for_bit(name, tmp_path):
    import tomllib

    d = load_preset(name)
    text = dumps_toml(design_to_dict(d))
    again = design_from_dict(tomllib.loads(text))
    assert again == d and dumps_toml(design_to_dict(again)) == text
    path = tmp_path / "d.toml"
    save_design(d, path)
    assert path.read_text(encoding="utf-8") == text and load_design(path) == d
    assert not (tmp_path / "d.toml.tmp").exists()


def test_dynamics_only_design_round_trips():
    import tomllib

    data = tomllib.loads(BASE)
    data["gearset"] = {"offset_mm": 31.75}
    del data["gear_machine"], data["pinion_machine"]
    d = design_from_dict(data)
    out = design_to_dict(d)
    assert out["gearset"] == {"offset_mm": 31.75}
    assert design_from_dict(tomllib.loads(dumps_toml(out))) == d


def test_missing_offset_and_damping_tables():
    import tomllib

    data = tomllib.loads(BASE)
    del data["gearset"], data["gear_machine"], data["pinion_machine"]
    with pytest.raises(MissingTablesError) as info:
        design_from_dict(data)
    assert str(info.value) == ("design: the dynamic model needs the table [gearset] (missing;"
                               " [gearset] may hold only offset_mm)")
    data = tomllib.loads(BASE)
    data["gearset"] = {}
    with pytest.raises(DesignError, match=r"^\[gearset\] offset_mm: missing, the dynamic model"):
        design_from_dict(data)
    data = tomllib.loads(BASE)
    del data["damping"]
    with pytest.raises(MissingTablesError, match=r"^design: the dynamic model needs the table"
                       r" \[damping\] \(missing\); the TCA needs only \[gearset\] and"
                       r" \[gear_machine\] \(load_geometry\)$"):
        design_from_dict(data)
    data = tomllib.loads(BASE)
    del data["damping"]["beta_s"]
    with pytest.raises(DesignError, match=r'^\[damping\] beta_s: missing, required for model'):
        design_from_dict(data)


def test_reader_converts_file_units_to_si_with_the_key_factors():
    """The factor of every key: mm -> m and deg -> rad; every other key as given."""
    from hypoid_exu.design.spec import GearSetBlank
    from hypoid_exu.units import DEG, MM

    factors = {key: fk.factor for key, (_, fk) in file_keys(GearSetBlank).items()}
    assert all(f == MM for k, f in factors.items() if k.endswith("_mm"))
    assert factors["pinion_mean_spiral_angle_deg"] == DEG
    assert all(f == 1.0 for k, f in factors.items() if not k.endswith(("_mm", "_deg")))
