"""Bearing stiffness against the critical modes: Table 4 at scale 1, frequencies that do
not fall with a stiffer support, and the first-order sensitivity of each mode."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.linear import build_linear_system, modal_analysis
from hypoid_exu.report.bearing_stiffness_outputs import bearing_stiffness_section
from hypoid_exu.studies.bearing_stiffness import bearing_stiffness_study


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


@pytest.fixture(scope="module")
def pinion(design):
    return bearing_stiffness_study(design, bearing="pinion",
                                   scales=(0.25, 0.5, 0.9, 1.0, 1.1, 2.0, 4.0))


@pytest.mark.parametrize("kw, match", [
    ({"bearing": "shaft"}, "bearing='shaft': expected one of pinion, gear"),
    ({"scales": ()}, "scales=.*expected finite factors > 0"),
    ({"scales": (1.0, -2.0)}, "scales=.*expected finite factors > 0"),
    ({"scales": (1.0, float("nan"))}, "scales=.*expected finite factors > 0"),
    ({"scales": (1.0, 1.0)}, "a factor is given twice"),
])
def test_invalid_input_is_one_clear_error(design, kw, match):
    with pytest.raises(DesignError, match=match):
        bearing_stiffness_study(design, **kw)


def test_scale_one_is_table4(pinion, linear_ref):
    """At scale 1 the followed modes are Table 4's, at the baseline's own frequencies."""
    paper = linear_ref["paper_table4"]
    assert list(pinion.modes) == paper["modes"]
    one = next(c for c in pinion.cases if c.scale == 1.0)
    assert one.critical_modes == pinion.modes
    assert one.radial_stiffness == pinion.reference_stiffness == 3.8e8  # Table 3
    # the golden values of the independent prototype, given to 0.01 Hz
    np.testing.assert_allclose(one.frequencies_hz, linear_ref["cheng-lim-2001"]["freq_hz"],
                               atol=0.011)
    # the paper's Table 4 within the half percent its reproduction test allows
    np.testing.assert_allclose(one.frequencies_hz, paper["freq_hz"], rtol=5e-3)
    # T_r to the paper's three printed decimals (± 1.5 digits, as the report's test)
    np.testing.assert_allclose(one.modal_index, paper["modal_index"], atol=1.5e-3)


@pytest.mark.parametrize("bearing", ["pinion", "gear"])
def test_stiffer_bearing_raises_no_frequency(design, bearing):
    """Adding PSD stiffness at fixed mass: every sorted eigenvalue is non-decreasing
    (Courant-Fischer); tolerance 1e-9 relative, the eigen solver's round-off."""
    scales = np.geomspace(0.1, 10.0, 9)
    r = bearing_stiffness_study(design, bearing=bearing, scales=scales)
    table = r.frequency_table()
    assert table.shape == (9, 5)
    assert np.all(np.diff(table, axis=0) >= -1e-9 * table[1:])
    # and it matters: the mode with most energy in the scaled supports moves by > 5 %
    assert np.max(table[-1] / table[0] - 1.0) > 0.05


def test_sensitivity_is_half_the_energy_share_of_the_scaled_springs(design, pinion):
    """d ln f_r / d ln k = ½ φ_rᵀ K_lat φ_r / ω_r² (first-order perturbation of a
    mass-normalised mode): central difference over ±10 % against the share of the radial
    springs alone, computed here from the modes.  Tolerance 0.02 absolute on the
    log-slope: the curvature over ±10 % (the slopes themselves are up to 0.4)."""
    modal = modal_analysis(build_linear_system(design))
    order = np.array(pinion.modes) - 1
    k = design.pinion.lateral_stiffness
    phi = modal.modes[:, order]
    labels = list(modal.dof_labels)
    radial = [labels.index(n) for n in ("x1", "z1")]
    share = k * (phi[radial] ** 2).sum(axis=0) / modal.omega[order] ** 2
    lo, hi = (next(c for c in pinion.cases if c.scale == s) for s in (0.9, 1.1))
    slope = np.log(hi.frequencies_hz / lo.frequencies_hz) / np.log(1.1 / 0.9)
    np.testing.assert_allclose(slope, 0.5 * share, atol=0.02)
    # the radial springs are part of the pinion translation group (with the axial one)
    one = next(c for c in pinion.cases if c.scale == 1.0)
    assert np.all(one.bearing_energy >= share - 1e-9)


def test_stiffness_reaches_the_model(design):
    """The study's scaled design is the one a user would write by hand."""
    r = bearing_stiffness_study(design, bearing="gear", scales=(2.0,))
    by_hand = replace(design, gear=replace(design.gear,
                                           lateral_stiffness=2.0 * design.gear.lateral_stiffness))
    f = modal_analysis(build_linear_system(by_hand)).frequencies_hz[np.array(r.modes) - 1]
    np.testing.assert_array_equal(r.cases[0].frequencies_hz, f)


def test_command_line_files_and_json(tmp_path, capsys, design):
    out = tmp_path / "bs"
    assert main(["study", "bearing-stiffness", "--bearing", "gear", "--scales", "0.5,1,2",
                 "--out", str(out), "--json", "--quiet"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["files"] == ["bearing_stiffness_gear.csv", "bearing_stiffness_gear.json"]
    assert sorted(p.name for p in out.iterdir()) == sorted(obj["files"])
    assert [c["scale"] for c in obj["cases"]] == [0.5, 1.0, 2.0]
    direct = bearing_stiffness_study(design, bearing="gear", scales=(0.5, 1.0, 2.0))
    assert obj["cases"] == direct.to_dict()["cases"]
    header, *rows = (out / "bearing_stiffness_gear.csv").read_text().splitlines()
    assert header.split(",")[:3] == ["stiffness_ratio", "radial_stiffness_N_per_m",
                                   "mode2_freq_Hz"]
    assert len(rows) == 3 and float(rows[1].split(",")[2]) == pytest.approx(206.52, abs=0.01)


def test_command_line_refuses_other_studies_flags(tmp_path, capsys):
    assert main(["study", "bearing-stiffness", "--angles", "41", "--out",
                 str(tmp_path / "x")]) == 2
    assert capsys.readouterr().err == ("hypoid-exu study: error: --angles does not apply to"
                                       " study bearing-stiffness\n")
    assert main(["study", "bearing-stiffness", "--scales", "0,1", "--out",
                 str(tmp_path / "x")]) == 2
    assert capsys.readouterr().err == ("hypoid-exu study: error: --scales 0,1: expected"
                                       " values > 0 [-]\n")
    assert not (tmp_path / "x").exists()


def test_report_section(tmp_path):
    text = bearing_stiffness_section(tmp_path)
    assert text.startswith("## Bearing stiffness against the critical modes")
    assert "### Pinion bearing" in text and "### Gear bearing" in text
    # the scale-1 row carries Table 4's frequencies as the linear section prints them
    row = next(line for line in text.splitlines() if line.startswith("| 1 |"))
    assert "| 206.5 | 352.3 | 800.2 | 1419.3 | 3121.1 |" in row
    assert {p.name for p in tmp_path.iterdir()} == {
        f"bearing_stiffness_{b}.{ext}" for b in ("pinion", "gear") for ext in ("csv", "json")}
