"""The V-H table of the assembly errors (hypoid_exu.studies.assembly_sensitivity)."""

from __future__ import annotations

import json
import math

import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry import pitch_cone_from_design
from hypoid_exu.studies.assembly_sensitivity import assembly_sensitivity
from hypoid_exu.units import MM, UM


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


def test_unknown_keys_are_refused(design):
    with pytest.raises(DesignError, match="keys"):
        assembly_sensitivity(design, keys=("offset_mm",))


def test_gear_axial_row(design, round_trip):
    """ΔG: out of mesh opens the backlash by about 2 tan α sin Γ2 per unit (the rule of
    thumb of the normal backlash, 7.4 µm per 0.01 mm here; measured 6.79 µm: the two
    flanks' normals are not the pitch-cone one)."""
    table = assembly_sensitivity(design, keys=("gear_axial_error_mm",))
    (row,) = table.rows
    pc = pitch_cone_from_design(design)
    rule = 2 * math.tan(pc.pressure_angle) * math.sin(pc.gear_pitch_angle) * 0.01 * MM
    assert row.backlash_normal == pytest.approx(rule, rel=0.15)
    assert row.backlash > 0.0
    assert table.critical_modes == (2, 4, 8, 12, 14)  # the paper's Table 4 class
    assert table.base_critical_hz is not None and row.critical_hz is not None
    # the mesh point moves a fraction of a mm per 0.01 mm; the modes by at most 1 %
    assert 0.05 * MM < float((row.mesh_point**2).sum()) ** 0.5 < 1.0 * MM
    assert max(abs(row.critical_hz / table.base_critical_hz)) < 0.01
    d = table.to_dict()
    assert d["rows"][0]["key"] == "gear_axial_error_mm" and d["rows"][0]["per"] == "0.01 mm"
    assert d["rows"][0]["backlash_normal_um"] == pytest.approx(row.backlash_normal / UM)
    # the table saves and loads itself field for field (tests/test_result_round_trips.py)
    assert round_trip(table).summary() == d


def test_pitch_cone_has_no_sensitivity(capsys):
    assert main(["tca", "--preset", "cheng-lim-2001-tca", "--method", "pitch-cone",
                 "--sensitivity"]) == 2
    assert "--sensitivity" in capsys.readouterr().err


@pytest.mark.slow
def test_full_table_from_the_command_line(capsys, tmp_path):
    """All four errors (about 20 s of CPU): signs of the V-H check."""
    assert main(["tca", "--preset", "cheng-lim-2001-tca", "--sensitivity", "--json",
                 "--quiet", "--out", str(tmp_path)]) == 0
    d = json.loads(capsys.readouterr().out)
    rows = {r["key"]: r for r in d["rows"]}
    assert list(rows) == ["offset_error_mm", "pinion_axial_error_mm", "gear_axial_error_mm",
                          "shaft_angle_error_deg"]
    # out of mesh: the backlash grows with ΔP and ΔG (measured 2.03 and 6.79 µm)
    assert rows["pinion_axial_error_mm"]["backlash_normal_um"] > 1.0
    assert rows["gear_axial_error_mm"]["backlash_normal_um"] > 5.0
    # ΔE and ΔP move the pattern toward the toe and the top, ΔG toward the heel
    assert rows["offset_error_mm"]["centroid_toe_heel_percent"] < 0.0
    assert rows["pinion_axial_error_mm"]["centroid_root_top_percent"] > 0.0
    assert rows["gear_axial_error_mm"]["centroid_toe_heel_percent"] > 0.0
    assert json.loads((tmp_path / "tca_sensitivity.json").read_text()) == d
    assert main(["tca", "--preset", "cheng-lim-2001-tca", "--sensitivity", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "V-H sensitivity" in text and "mode 14" in text and "dSigma" in text
