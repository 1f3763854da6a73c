"""The study registry: every entry complete, its defaults the runner's, its report
functions in the report layer, and a new entry reaching the command line unchanged."""

from __future__ import annotations

import inspect
import json
from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.cli.study import study_flags
from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError, HypoidExuError
from hypoid_exu.report.study_outputs import resolve, study_sections
from hypoid_exu.studies import registry
from hypoid_exu.studies.parametric import DEFAULT_GRID
from hypoid_exu.studies.registry import RUN_OPTIONS, STUDIES, run_study, study_entry


def test_the_studies():
    assert list(STUDIES) == ["spiral-angle", "drive-coast", "load-backlash",
                             "bearing-stiffness"]
    assert study_entry("spiral_angle") is study_entry("spiral-angle")
    with pytest.raises(DesignError, match="study='fig9': expected one of spiral-angle"):
        study_entry("fig9")


@pytest.mark.parametrize("name", list(STUDIES))
def test_report_functions_resolve_in_the_report_layer(name):
    """The writer, text and section of every entry are functions of hypoid_exu.report
    (a study names them, it does not import them: the report comes after the studies)."""
    entry = STUDIES[name]
    refs = [entry.writer, entry.text] + ([entry.section] if entry.section else [])
    for ref in refs:
        assert ref.startswith("hypoid_exu.report."), ref
        func = resolve(ref)
        assert func.__module__ == ref.partition(":")[0]
    writer = inspect.signature(resolve(entry.writer)).parameters
    assert list(writer)[:2] == ["result", "out"] or list(writer)[:2] == ["study", "out"]


def test_a_reference_outside_the_report_is_refused():
    with pytest.raises(HypoidExuError, match="expected 'hypoid_exu.report.<module>"):
        resolve("hypoid_exu.studies.parametric:spiral_angle_study")
    with pytest.raises(HypoidExuError, match="has no function nothing"):
        resolve("hypoid_exu.report.parametric_outputs:nothing")


@pytest.mark.parametrize("name", list(STUDIES))
def test_parameter_defaults_are_the_runners(name):
    """The command line's default of every parameter is the runner's own default (the
    frequency grid, which the registry turns into ``freq_hz``, is the frf command's)."""
    entry = STUDIES[name]
    takes = inspect.signature(entry.runner).parameters
    for p in entry.params:
        if p.name in ("fmin", "fmax", "points"):
            assert p.default == DEFAULT_GRID[("fmin", "fmax", "points").index(p.name)]
        else:
            assert p.name in takes, (name, p.name)
            assert p.default == takes[p.name].default, (name, p.name)
    # every keyword the runner takes beyond the design is a parameter or a run option
    keywords = set(entry.runner_inputs({})) | set(RUN_OPTIONS) | {"design", "workers"}
    assert set(takes) <= keywords, set(takes) - keywords


def test_shared_flags_agree_and_sections_are_unique():
    flags = study_flags()  # raises if two studies declare one flag differently
    assert flags["--fmin"][1] == ["spiral-angle", "drive-coast"]
    assert [f.__name__ for f in study_sections()] == ["studies_section",
                                                      "bearing_stiffness_section"]


def test_run_study_loops_over_the_registry():
    design = load_preset("cheng-lim-2001")
    r = run_study(design, "bearing_stiffness", scales=(1.0,))
    assert r.cases[0].frequencies_hz[0] == pytest.approx(206.52, abs=0.01)  # Table 4 golden
    with pytest.raises(DesignError, match="angles_deg not a keyword of bearing_stiffness"):
        run_study(design, "bearing-stiffness", angles_deg=(41.0,))
    entry = STUDIES["drive-coast"]
    inputs = entry.runner_inputs({"points": 5})
    np.testing.assert_array_equal(inputs["freq_hz"], np.linspace(20.0, 4000.0, 5))
    with pytest.raises(DesignError, match="angles_deg not a parameter"):
        entry.runner_inputs({"angles_deg": (41.0,)})


def test_a_new_entry_reaches_the_command_line(tmp_path, capsys, monkeypatch):
    """One entry added to the registry is a study of ``hypoid-exu study``: its flags, its
    refusals, its files and its lines, with no change to the command module."""
    copy = replace(STUDIES["bearing-stiffness"], name="stiffness-copy", help="a copy")
    monkeypatch.setitem(registry.STUDIES, copy.name, copy)
    assert main(["study", "--help"]) == 0
    assert "stiffness-copy: a copy" in " ".join(capsys.readouterr().out.split())
    out = tmp_path / "copy"
    assert main(["study", "stiffness-copy", "--scales", "1", "--out", str(out), "--json",
                 "--quiet"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["files"] == ["bearing_stiffness_pinion.csv", "bearing_stiffness_pinion.json"]
    assert main(["study", "stiffness-copy", "--points", "5", "--out", str(out)]) == 2
    assert "--points does not apply to study stiffness-copy" in capsys.readouterr().err
