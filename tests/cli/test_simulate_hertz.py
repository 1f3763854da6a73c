"""``[mesh] law = "hertz"`` through ``hypoid-exu simulate``: the spinning mesh (the compiled
pair loop of the Hertz law) and the fixed harmonic mesh, each a short run."""

from __future__ import annotations

import json
import re

import pytest

pytestmark = pytest.mark.exudyn

from hypoid_exu.cli.main import main  # noqa: E402


def _hertz_design(tmp_path, capsys, preset):
    """A copy of a preset with ``[mesh] law = "hertz"``, as a user makes it."""
    assert main(["design", "show", preset]) == 0
    text, n = re.subn(r"^\[mesh\][^\n]*\n", '[mesh]\nlaw = "hertz"\n',
                      capsys.readouterr().out, count=1, flags=re.M)
    assert n == 1
    path = tmp_path / f"{preset}-hertz.toml"
    path.write_text(text)
    return path


def test_hertz_spinning_run(tmp_path, capsys):
    """4 mesh periods at 2000 rpm under the design load: the mean tooth force carries the
    load torque (F·λ₂ = T_L to 1 %: 4 periods after 2 ms hold a small transient) and the
    calibrated k_h is reported in N/m^1.5."""
    path = _hertz_design(tmp_path, capsys, "cheng-lim-2001-tca")
    assert main(["simulate", str(path), "--speed-rpm", "2000", "--cycles", "4",
                 "--settle-s", "0.002", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["law"] == "hertz" and d["pair_stiffness_N_per_m"] > 0
    assert any("N/m^1.5: calibrated" in n for n in d["notes"])
    assert d["load_torque_Nm"] == pytest.approx(1355.8)
    # 1355.8 N m on λ₂ ≈ 0.112 m is about 12.1 kN; the TCA run above printed 12068 N
    assert d["mesh_force_mean_N"] == pytest.approx(12068.0, rel=0.01)


def test_hertz_fixed_harmonic_run(tmp_path, capsys):
    """One harmonic run of the fixed mesh at 1100 Hz with 50 N m: the one-sided law's
    columns, and the static mean force T_L/|λ₂| = 446.7 N (λ₂ = 0.1119 m) to 0.1 %."""
    path = _hertz_design(tmp_path, capsys, "cheng-lim-2001")
    assert main(["simulate", str(path), "--te-harmonic", "1100", "--load-torque-Nm", "50",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    r = d["results"][0]
    assert d["law"] == "hertz"
    assert r["mesh_force_mean_N"] == pytest.approx(446.7, rel=1e-3)
    assert 0.0 <= r["contact_loss_fraction"] <= 1.0 and len(r["harmonics_N"]) == 3
