"""Layered design files: each computation needs only the tables it reads; missing tables
are named all together; the messages about a whole file (empty, a byte-order mark, a key
where a table belongs) are one line in the user's words."""

from __future__ import annotations

import tomllib

import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import (
    GearSetDesign,
    GeometryDesign,
    dumps_toml,
    load_design,
    load_geometry,
    load_preset,
    preset_text,
)
from hypoid_exu.errors import DesignError, MissingTablesError

TCA_PRESET = tomllib.loads(preset_text("cheng-lim-2001-tca"))


def _geometry_file(tmp_path, *tables: str, name: str = "geo") -> str:
    """A design file of ``name`` and the given tables of the TCA preset."""
    path = tmp_path / f"{name}.toml"
    path.write_text(dumps_toml({"name": name, **{t: TCA_PRESET[t] for t in tables}}))
    return str(path)


def _one_line_error(argv, capsys) -> str:
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1, captured
    return captured.err.rstrip("\n")


def test_geometry_only_file_is_a_geometry_design(tmp_path):
    path = _geometry_file(tmp_path, "gearset", "gear_machine", "pinion_machine")
    geo = load_geometry(path)
    full = load_preset("cheng-lim-2001-tca")
    assert type(geo) is GeometryDesign and geo.name == "geo" and geo.side == "drive"
    # the same validated tables as the preset's, compared by value
    assert (geo.gearset, geo.gear_machine, geo.pinion_machine) == (
        full.gearset, full.gear_machine, full.pinion_machine)
    assert geo.pinion_machine_coast is None and geo.mesh is None


def test_complete_file_read_for_the_geometry_is_the_full_design(tmp_path):
    path = tmp_path / "full.toml"
    path.write_text(preset_text("cheng-lim-2001-tca"))
    geo = load_geometry(path)
    assert isinstance(geo, GearSetDesign) and geo == load_design(path)


def test_dynamic_model_names_all_missing_tables(tmp_path):
    path = _geometry_file(tmp_path, "gearset", "gear_machine", "pinion_machine")
    with pytest.raises(MissingTablesError) as info:
        load_design(path)
    assert info.value.missing == ("mesh", "pinion", "gear", "engine", "load", "damping")
    assert str(info.value) == (
        f"design file {path!r}: the dynamic model needs the tables [mesh], [pinion], [gear],"
        " [engine], [load], [damping] (missing); the TCA needs only [gearset] and"
        " [gear_machine] (load_geometry)")


@pytest.mark.parametrize("command", ["modal", "frf", "modes", "study", "simulate"])
def test_dynamics_commands_name_the_missing_tables(command, tmp_path, capsys):
    path = _geometry_file(tmp_path, "gearset", "gear_machine", "pinion_machine")
    extra = {"frf": ["--out", str(tmp_path / "o")], "modes": ["--out", str(tmp_path / "o")],
             "study": ["spiral-angle", "--out", str(tmp_path / "o")],
             "simulate": ["--te-harmonic", "800"]}.get(command, [])
    argv = ([command, "spiral-angle", path, *extra[1:]] if command == "study"
            else [command, path, *extra])
    err = _one_line_error(argv, capsys)
    assert err == (f"hypoid-exu {command}: error: design file {path!r}: hypoid-exu {command}"
                   " needs the tables [mesh], [pinion], [gear], [engine], [load], [damping]"
                   " (missing); hypoid-exu tca needs only [gearset] and [gear_machine]")
    assert not (tmp_path / "o").exists()


def test_some_tables_missing_without_the_geometry(tmp_path, capsys):
    data = tomllib.loads(preset_text("cheng-lim-2001"))
    for table in ("pinion", "gear", "damping", "gear_machine"):
        del data[table]
    path = tmp_path / "x.toml"
    path.write_text(dumps_toml(data))
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == (f"hypoid-exu modal: error: design file {str(path)!r}: hypoid-exu modal needs"
                   " the tables [pinion], [gear], [damping] (missing)")


def test_geometry_needs_gearset_and_gear_machine(tmp_path, capsys):
    path = _geometry_file(tmp_path, "pinion_machine")
    with pytest.raises(MissingTablesError, match=r"needs the tables \[gearset\], \[gear_machine\]"
                       r" \(missing\)$"):
        load_geometry(path)
    err = _one_line_error(["tca", path, "--method", "pitch-cone"], capsys)
    assert err == (f"hypoid-exu tca: error: design file {path!r}: hypoid-exu tca needs the"
                   " tables [gearset], [gear_machine] (missing)")


def test_geometry_file_checks_every_table_it_holds(tmp_path):
    """A table the TCA does not read is still checked: a typo is not silently kept."""
    path = tmp_path / "g.toml"
    path.write_text(dumps_toml({"name": "g", "gearset": TCA_PRESET["gearset"],
                                "gear_machine": TCA_PRESET["gear_machine"],
                                "pinion": dict(TCA_PRESET["pinion"], mass_kg=-1.0)}))
    with pytest.raises(DesignError, match=r"^\[pinion\] mass_kg = -1\.0: expected a finite"):
        load_geometry(path)
    path.write_text(dumps_toml({"name": "g", "gearset": {"offset_mm": 31.75},
                                "gear_machine": TCA_PRESET["gear_machine"]}))
    with pytest.raises(DesignError, match=r"^\[gearset\] pinion_teeth: missing \(expected a"
                       r" positive whole number\)$"):
        load_geometry(path)


@pytest.mark.parametrize("text", ["", "\n  \n", "# only a comment\n"])
def test_empty_file(text, tmp_path, capsys):
    path = tmp_path / "empty.toml"
    path.write_text(text)
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == (
        f"hypoid-exu modal: error: design file {str(path)!r}: the file is empty; it must hold"
        ' name = "..." and the tables of the computations to run: [gearset] and'
        " [gear_machine] for the TCA, and [mesh], [pinion], [gear], [engine], [load],"
        " [damping] for the dynamics (docs/design-file.md; hypoid-exu design show"
        " cheng-lim-2001 prints a complete file to copy)")
    assert _one_line_error(["tca", str(path)], capsys).endswith(err.split(": error: ", 1)[1])


def test_key_where_a_table_belongs(tmp_path, capsys):
    path = tmp_path / "e.toml"
    path.write_text("engine = 5\n" + preset_text("cheng-lim-2001").replace(
        "[engine]\ninertia_kg_m2 = 0.0055\n", ""))
    assert "[engine]" not in path.read_text()
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == ("hypoid-exu modal: error: [engine] must be a table (a line [engine]"
                   " followed by its keys), got the number 5")
    path.write_text('[name]\nx = 1\n')
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == ('hypoid-exu modal: error: name must be a string (a line name = "..." before'
                   " the first table), got a table")


def test_byte_order_mark_is_accepted(tmp_path, capsys):
    """A file saved by an editor that writes a UTF-8 byte-order mark reads the same."""
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + preset_text("cheng-lim-2001").encode("utf-8"))
    assert load_design(path) == load_preset("cheng-lim-2001")
    assert main(["modal", str(path), "--json"]) == 0
    assert '"design": "cheng-lim-2001"' in capsys.readouterr().out


def test_boolean_is_not_a_number(tmp_path, capsys):
    path = tmp_path / "b.toml"
    path.write_text(preset_text("cheng-lim-2001").replace("mass_kg = 11.48", "mass_kg = true", 1))
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == "hypoid-exu modal: error: [pinion] mass_kg: expected a number [kg], got true"
    path.write_text(preset_text("cheng-lim-2001").replace("pinion_teeth = 10", "pinion_teeth ="
                                                          " false", 1))
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == ("hypoid-exu modal: error: [gearset] pinion_teeth: expected a positive whole"
                   " number, got false")


def test_missing_name(tmp_path, capsys):
    path = tmp_path / "n.toml"
    path.write_text(preset_text("cheng-lim-2001").replace('name = "cheng-lim-2001"\n', ""))
    err = _one_line_error(["modal", str(path)], capsys)
    assert err == (f"hypoid-exu modal: error: design file {str(path)!r}: name: missing"
                   ' (expected a non-empty string, e.g. name = "my-gear-set", before the first'
                   " table)")
