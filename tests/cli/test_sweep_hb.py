"""``hypoid-exu sweep --method hb``: the JSON keys, the file set, the messages.

References: the library (tests/studies/test_hb_sweep.py); here the wiring.
"""

from __future__ import annotations

import json

import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design.presets import preset_text


@pytest.fixture()
def contact_file(tmp_path):
    text = preset_text("cheng-lim-2001").replace(
        'stiffness_N_per_m = 6.0e8', 'stiffness_N_per_m = 6.0e8\nlaw = "contact"\n'
        'backlash_um = 50.0', 1)
    path = tmp_path / "contact.toml"
    path.write_text(text)
    return path


def test_hb_sweep_writes_the_curve_and_the_branches(contact_file, tmp_path, capsys):
    """1200-1340 Hz in 20 Hz steps, 0.3 µm, 50 N m: the JSON has the branches with their
    stability, the curve, the bifurcations (two folds), the harmonics used and the jumps
    and hysteresis of the stepped sweep; the CSV has a stability column."""
    out = tmp_path / "out"
    rc = main(["sweep", str(contact_file), "--te-harmonic", "1200:1340:20",
               "--amplitude-um", "0.3", "--load-torque-Nm", "50", "--method", "hb",
               "--out", str(out), "--json", "--quiet"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["files"] == ["sweep.csv", "sweep.png", "sweep.json"]
    assert sorted(p.name for p in out.iterdir()) == sorted(d["files"])
    assert d["method"] == "hb" and d["harmonics_used"] >= 1
    assert [b["direction"] for b in d["branches"]] == ["up", "down"]
    assert all(isinstance(p["stable"], bool) for b in d["branches"] for p in b["points"])
    assert sum(b["kind"] == "fold" for b in d["bifurcations"]) == 2
    assert d["hysteresis"] == {"from": 1220.0, "to": 1320.0}
    assert {j["kind"] for j in d["jumps"]} == {"up", "down"}
    assert len(d["curve"]) > 10 and all("stable" in p for p in d["curve"])
    assert "stable" in (out / "sweep.csv").read_text().splitlines()[0]


@pytest.mark.parametrize("argv, message", [
    (["--te-harmonic", "1200:1300:10", "--method", "hb", "--harmonics", "0"],
     "--harmonics '0': expected a whole number >= 1"),
    (["--te-harmonic", "1200:1300:10", "--method", "hb", "--harmonics", "2.5"],
     "--harmonics '2.5': expected a whole number >= 1"),
    (["--te-harmonic", "1200:1300:10", "--harmonics", "8"], "--harmonics applies to"
     " --method hb only"),
    (["--rpm", "0:2000:100", "--method", "hb"], "expected 0 < A < B"),
    (["--rpm", "1000:2000:100", "--method", "hb", "--harmonics", "-1"],
     "--harmonics '-1': expected a whole number >= 1"),
    (["--te-harmonic", "0:1300:10", "--method", "hb"], "expected 0 < A < B"),
])
def test_bad_hb_flags_are_one_line(argv, message, capsys, tmp_path):
    out = tmp_path / "never"
    rc = main(["sweep", *argv, "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_subharmonic_reaches_the_standing_harmonic_balance(capsys):
    """``--subharmonic 2`` with ``--te-harmonic``: the curve's states have period 2/f
    (``subharmonic`` 2 on every curve point) with the harmonics asked for."""
    rc = main(["sweep", "--te-harmonic", "1250:1260:10", "--amplitude-um", "0.3",
               "--method", "hb", "--harmonics", "16", "--subharmonic", "2", "--direction",
               "up", "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["harmonics_used"] == 16
    assert d["curve"] and all(p["subharmonic"] == 2 for p in d["curve"])
