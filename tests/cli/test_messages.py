"""Command line in the user's words: geometry-only files for tca, flag values with a
leading minus, help for every flag, --version, output folders made only with their files
(mode 0644 like any file), and a line whenever a result is less than it seems."""

from __future__ import annotations

import argparse
import json
import os
import stat
import tomllib
from contextlib import contextmanager
from types import SimpleNamespace

import pytest

from hypoid_exu.cli.main import SUBCOMMANDS, build_parser, main
from hypoid_exu.design import dumps_toml, preset_text

TCA_PRESET = tomllib.loads(preset_text("cheng-lim-2001-tca"))


def _geometry_file(tmp_path, *tables: str) -> str:
    path = tmp_path / "geo.toml"
    path.write_text(dumps_toml({"name": "geo", **{t: TCA_PRESET[t] for t in tables}}))
    return str(path)


def _one_line_error(argv, capsys) -> str:
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1, captured
    return captured.err.rstrip("\n")


def _json(capsys):
    return json.loads(capsys.readouterr().out)


# -- tca on a geometry-only file ------------------------------------------------------------
def test_pitch_cone_of_a_geometry_only_file(tmp_path, capsys):
    path = _geometry_file(tmp_path, "gearset", "gear_machine")
    assert main(["tca", path, "--method", "pitch-cone", "--json"]) == 0
    geo = _json(capsys)
    assert main(["tca", "--preset", "cheng-lim-2001-tca", "--method", "pitch-cone",
                 "--json"]) == 0
    full = _json(capsys)
    assert geo["design"] == "geo"
    # the same tables give the same pitch cone (one cached solve, equal to the last bit)
    assert geo["pitch_cone_point_mm"] == full["pitch_cone_point_mm"]
    # Table 2 row 1: P = (-40.31, 142.31, 2.532) mm; ours within 0.02 mm (docs/tca.md)
    assert geo["pitch_cone_point_mm"] == pytest.approx([-40.31, 142.31, 2.532], abs=0.02)


def test_full_tca_of_a_geometry_only_file(tmp_path, capsys):
    path = _geometry_file(tmp_path, "gearset", "gear_machine", "pinion_machine")
    assert main(["tca", path, "--json"]) == 0
    geo = _json(capsys)
    assert main(["tca", "--preset", "cheng-lim-2001-tca", "--json"]) == 0
    full = _json(capsys)
    assert geo["mean_point_mm"] == full["mean_point_mm"]
    assert geo["te_peak_to_peak_arcsec"] == full["te_peak_to_peak_arcsec"]
    # the mesh vectors need the bodies (centroids): none in a geometry-only file
    assert geo["mesh_h1_mean"] is None and geo["mesh_h2_mean"] is None
    assert geo["mesh_mean_points"] == full["mesh_mean_points"] > 0


def test_full_tca_names_the_pinion_table(tmp_path, capsys):
    path = _geometry_file(tmp_path, "gearset", "gear_machine")
    assert _one_line_error(["tca", path], capsys) == (
        f"hypoid-exu tca: error: design file {path!r}: hypoid-exu tca needs the table"
        " [pinion_machine] (missing); hypoid-exu tca --method pitch-cone needs only [gearset]"
        " and [gear_machine]")


# -- study: flag values, the positional --------------------------------------------------------
def test_angles_with_a_leading_minus_are_refused_by_range(tmp_path, capsys):
    out = tmp_path / "study"
    err = _one_line_error(["study", "spiral-angle", "--angles", "-10,95", "--out", str(out)],
                          capsys)
    assert err == ("hypoid-exu study: error: --angles -10,95: -10 and 95 are outside the"
                   " range, expected each a spiral angle in degrees, > 0 and < 80")
    assert not out.exists()
    err = _one_line_error(["study", "spiral-angle", "--angles", "80", "--out", str(out)], capsys)
    assert err.endswith("--angles 80: 80 is outside the range, expected each a spiral angle in"
                        " degrees, > 0 and < 80")


def test_study_positional_is_named_study(capsys):
    assert main(["study", "--help"]) == 0
    text = capsys.readouterr().out
    assert "usage: hypoid-exu study" in text and "STUDY" in text and "which" not in text
    assert "spiral-angle: the pitch-cone mesh at each of --angles" in " ".join(text.split())
    err = _one_line_error(["study", "spiral", "--out", "x"], capsys)
    assert err == ("hypoid-exu study: error: argument STUDY: invalid choice: 'spiral' (choose"
                   " from 'spiral-angle', 'drive-coast', 'load-backlash', 'bearing-stiffness')"
                   " (see hypoid-exu study --help)")


def test_design_file_may_follow_the_flags():
    """``study spiral-angle --out st my.toml``: the file after the flags is the design."""
    args = build_parser().parse_args(["study", "spiral-angle", "--out", "st", "my.toml",
                                      "--points", "50"])
    assert (args.which, args.design, args.out, args.points) == ("spiral-angle", "my.toml",
                                                                "st", 50)


def test_negative_value_of_a_flag_is_a_value(capsys):
    """A value such as -1e3 is the flag's, not an unknown option."""
    args = build_parser().parse_args(["simulate", "--speed-rpm", "2000", "--load-torque-Nm",
                                      "-1e3"])
    assert args.load_torque_Nm == "-1e3"


# -- help, version ------------------------------------------------------------------------------
def _subcommand_parsers():
    top = build_parser()
    yield "hypoid-exu", top

    def walk(name, parser):
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub, child in action.choices.items():
                    yield f"{name} {sub}", child
                    yield from walk(f"{name} {sub}", child)

    yield from walk("hypoid-exu", top)


def test_every_flag_of_every_subcommand_has_help():
    names = set()
    for name, parser in _subcommand_parsers():
        names.add(name)
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            if isinstance(action, argparse._SubParsersAction):
                assert all(c.help for c in action._choices_actions), name
                continue
            label = "/".join(action.option_strings) or action.dest
            assert action.help and action.help.strip(), f"{name} {label}: no help"
    assert {f"hypoid-exu {c}" for c in SUBCOMMANDS} <= names


def test_help_shows_the_defaults(capsys):
    assert main(["frf", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "highest frequency [Hz] (default: 4000.0)" in text
    assert "number of frequencies (default: 3981)" in text
    assert main(["study", "--help"]) == 0  # the linear studies' grid, not load-backlash's
    text = " ".join(capsys.readouterr().out.split())
    assert "highest frequency [Hz] of spiral-angle and drive-coast (default 4000)" in text
    assert "number of frequencies of spiral-angle and drive-coast (default 3981)" in text
    assert main(["simulate", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "(default: None)" not in text and "(default: False)" not in text


def test_version(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"hypoid-exu {version('hypoid-exu')}\n"


# -- output folders -----------------------------------------------------------------------------
@pytest.mark.parametrize("argv", [
    ["frf", "--out", ""], ["modes", "--out", ""], ["study", "drive-coast", "--out", ""],
    ["tca", "--method", "pitch-cone", "--out", ""], ["reproduce", "--out", ""],
    ["simulate", "--te-harmonic", "800", "--out", ""],
])
def test_empty_out_is_refused(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    err = _one_line_error(argv, capsys)
    assert err == f"hypoid-exu {argv[0]}: error: --out: expected a folder name, got an empty string"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv", [
    ["modes", "--modes", "two"], ["modes", "--modes", "1"],  # 1: the rigid mode, no shape
    ["study", "spiral-angle", "--angles", "95"], ["study", "drive-coast", "--points", "1"],
    ["frf", "--fmin", "-5"],
    ["simulate", "--te-harmonic", "800", "--step", "-1"],
    ["simulate", "--te-harmonic", "800", "--max-steps", "10"],  # refused by the planning
])
def test_refused_run_leaves_no_folder(argv, tmp_path, capsys):
    out = tmp_path / "new" / "out"
    assert main([*argv, "--out", str(out)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert not (tmp_path / "new").exists()


@contextmanager
def _umask(mask: int):
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def _modes(folder) -> dict[str, int]:
    return {p.name: stat.S_IMODE(p.stat().st_mode) for p in folder.iterdir()}


def test_written_files_have_the_mode_of_plain_files(tmp_path, capsys):
    """CSV, PNG, JSON and report text: 0666 less the umask, as open() gives, and the
    folders 0777 less the umask; not the 0600 of a temporary file."""
    with _umask(0o022):
        assert main(["frf", "--out", str(tmp_path / "frf"), "--points", "50", "--quiet"]) == 0
        assert main(["tca", "--preset", "cheng-lim-2001-tca", "--out", str(tmp_path / "tca"),
                     "--quiet"]) == 0
    capsys.readouterr()
    frf, tca = _modes(tmp_path / "frf"), _modes(tmp_path / "tca")
    assert {n[-4:] for n in frf} == {".csv", ".png"} and len(frf) == 18
    assert set(tca) == {"tca_te.png", "tca_contact_path.png", "tca_pattern.png", "tca_path.csv"}
    assert set(frf.values()) == set(tca.values()) == {0o644}
    assert stat.S_IMODE((tmp_path / "frf").stat().st_mode) == 0o755
    from hypoid_exu.report.tables import write_text_atomic
    from hypoid_exu.report.time_domain_outputs import write_json

    with _umask(0o027):  # a stricter umask is respected
        write_text_atomic(tmp_path / "t" / "report.md", "# x\n")
        write_json(tmp_path / "t" / "summary.json", {"a": 1})
    assert _modes(tmp_path / "t") == {"report.md": 0o640, "summary.json": 0o640}


# -- a line instead of silence ------------------------------------------------------------------
def test_frf_grid_coarser_than_the_resonances_says_so(tmp_path, capsys):
    assert main(["frf", "--preset", "cheng-lim-2001", "--fmax", "1e9", "--points", "100",
                 "--out", str(tmp_path), "--no-plots"]) == 0
    lines = capsys.readouterr().out.splitlines()
    # mode 2 at 206.5 Hz: zeta = beta*omega/2 = 4.48e-6 * 2 pi 206.5 / 2 = 0.00291, so its
    # half-power bandwidth 2 zeta f is 1.2 Hz against a step of (1e9 - 20) / 99 = 1.01e7 Hz
    assert lines[1] == ("  note: the grid step 1.01e+07 Hz is wider than the narrowest"
                        " half-power bandwidth of the modes in the band, 1.2 Hz (mode 2 at"
                        " 206.5 Hz): the curves pass below the resonance tops and peaks may"
                        " be missing; use more points or a narrower band")
    assert lines[2] == ("  note: no F_delta peak found between 20 and 1e+09 Hz, though 13"
                        " natural frequencies lie in the band")
    assert len(lines) == 3


def test_frf_default_grid_has_no_note(tmp_path, capsys):
    """The default 1 Hz grid resolves the narrowest resonance (1.2 Hz wide)."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.linear import build_linear_system, modal_analysis
    from hypoid_exu.studies import frequency_grid
    from hypoid_exu.studies.frf_figures import grid_notes

    modal = modal_analysis(build_linear_system(load_preset("cheng-lim-2001")))
    grid = frequency_grid(20.0, 4000.0, 3981)
    assert grid_notes(grid, modal.frequencies_hz, modal.damping_ratio, [800.0]) == ()
    assert len(grid_notes(grid[::4], modal.frequencies_hz, modal.damping_ratio, [800.0])) == 1


def test_simulate_says_when_auto_is_not_symbolic(monkeypatch, capsys):
    """--connector auto prefers the symbolic connector; a broadband run gets the Python one
    (its TE is a sampled table): one line says so and why."""
    import hypoid_exu.studies.broadband as bb

    response = SimpleNamespace(form="python", steps=10, step=1e-5, wall_s=0.1,
                               form_reason="the TE is a table sampled on the time-step"
                               " grid, which has no symbolic form")
    peak = {"peak_hz": 206.517, "line_hz": 207.0, "estimate_abs": 1.5778e9,
            "reference_abs": 1.5777e9, "relative_error": 6e-5, "resonance_hz": 206.513,
            "resonance_abs": 2.0348e9, "line_below_resonance": 1.5777 / 2.0348 - 1.0}
    run = SimpleNamespace(response=response, peaks=[peak], resolution_hz=1.0,
                          to_dict=lambda: {"connector": "python"})
    monkeypatch.setattr(bb, "run_broadband", lambda *a, **k: run)
    assert main(["simulate", "--te-broadband", "200:400", "--quiet"]) == 0
    lines = capsys.readouterr().out.splitlines()
    # the estimate's lines said for what they are: the line below the resonance's top
    assert lines[-1] == ("  mode at   206.52 Hz, line   207.00 Hz: |H1|  1577.800 vs modal"
                         "  1577.700 N/um (+0.006 %); the resonance tops 2034.800 N/um at"
                         " 206.51 Hz, the line is 22.5 % below it")
    assert lines[1] == ("  note: mesh connector python, not the faster symbolic one that"
                        " --form auto prefers: the TE is a table sampled on the time-step"
                        " grid, which has no symbolic form")
    assert main(["simulate", "--te-broadband", "200:400", "--quiet", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out) == {"design": "cheng-lim-2001", "connector": "python",
                                        "files": []}
    assert captured.err.startswith("hypoid-exu simulate: note: mesh connector python")
