"""Exudyn time response -> coherent FFT = linear FRF (SDyPy-style round trip).

Reference: the linear module's FRF with the same stiffness-proportional damping.
Acceptance of issue 3: |F_δ| within 1 %, phase within 2°.
"""

import json
from pathlib import Path

import pytest

pytestmark = pytest.mark.exudyn
pytest.importorskip("exudyn")

from hypoid_exu.cli.main import main  # noqa: E402

REF = json.loads((Path(__file__).parents[1] / "data" / "exudyn_reference.json").read_text())


def test_simulate_short_run_json_and_files(tmp_path, capsys):
    """One off-resonance line (about 2 s wall): JSON contract, CSV/PNG/JSON files."""
    rc = main(["simulate", "--preset", "cheng-lim-2001", "--te-harmonic", "1100",
               "--amplitude-um", "1", "--out", str(tmp_path), "--json"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    r = d["results"][0]
    for key in ("freq_hz", "mesh_force_amplitude_N", "mesh_force_amplitude_frf_N",
                "relative_error", "phase_error_deg", "steps", "step_s", "wall_s"):
        assert key in r
    # acceptance tolerances of the issue (measured 2.0e-3 and 0.0004°)
    assert abs(r["relative_error"]) < 0.01 and abs(r["phase_error_deg"]) < 2.0
    # the other compared outputs obey the same tolerance
    for o in r["outputs"].values():
        assert abs(o["relative_error"]) < 0.01 and abs(o["phase_error_deg"]) < 2.0
    names = {p.name for p in tmp_path.iterdir()}
    assert {"simulate_1100p0Hz.csv", "simulate_1100p0Hz.png", "simulate_summary.csv",
            "simulate.json"} <= names
    assert not any(n.endswith(".tmp") for n in names)  # written completely or not at all
    assert json.loads((tmp_path / "simulate.json").read_text())["results"][0]["freq_hz"] == 1100


def test_python_connector_same_result(capsys):
    """The Python user function gives the symbolic one's result (same law, same step)."""
    out = {}
    for kind in ("symbolic", "python"):
        assert main(["simulate", "--te-harmonic", "600", "--connector", kind, "--json"]) == 0
        out[kind] = json.loads(capsys.readouterr().out)["results"][0]
    a, b = out["symbolic"], out["python"]
    # identical law and step: only round-off of the two evaluations differs
    assert a["mesh_force_amplitude_N"] == pytest.approx(b["mesh_force_amplitude_N"], rel=1e-9)


@pytest.mark.parametrize("argv, message", [
    (["--te-harmonic", "800", "--amplitude-um", "-1"], "expected a finite number > 0"),
    (["--te-harmonic", "800", "--amplitude-um", "0"], "expected a finite number > 0"),
    (["--te-harmonic", "1419.7", "--step", "1e-4"], "cannot resolve"),
    (["--te-harmonic", "206.3", "--duration", "0.05"], "too short"),
    (["--te-harmonic", "abc"], "comma-separated"),
    (["--te-broadband", "400:100"], "FMIN < FMAX"),
])
def test_bad_input_clear_message(argv, message, capsys):
    assert main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1  # one line, no traceback


def test_modal_damping_design_refused(tmp_path, capsys):
    from hypoid_exu.design.presets import DEFAULT_PRESET, preset_text

    text = preset_text(DEFAULT_PRESET)
    text = text.replace('model = "stiffness_proportional"', 'model = "modal"\nratio = 0.02')
    text = "\n".join(line for line in text.splitlines() if not line.startswith("beta_s"))
    p = tmp_path / "modal.toml"
    p.write_text(text)
    assert main(["simulate", str(p), "--te-harmonic", "800"]) == 2
    assert "linear-module only" in capsys.readouterr().err


@pytest.mark.slow
def test_harmonic_critical_and_between_frequencies():
    """Issue 3 acceptance at the five critical modes and five frequencies between them."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.mbs.harmonic import run_harmonic_study

    freqs = REF["critical_frequencies_hz"]["values"] + REF["between_peak_frequencies_hz"]["values"]
    study = run_harmonic_study(load_preset("cheng-lim-2001"), freqs, amplitude=1e-6)
    for run in study.runs:
        c = run.comparison.mesh_force
        assert abs(c.relative_error) < 0.01, run.comparison.freq_hz  # issue: 1 %
        assert abs(c.phase_error_deg) < 2.0, run.comparison.freq_hz  # issue: 2°
    rel, ph = study.max_errors()
    # regression on this implementation's accuracy (measured 2.0e-3 / 0.14°)
    assert rel < 5e-3 and ph < 0.5


@pytest.mark.slow
def test_broadband_estimate_at_peaks():
    """Issue 3 acceptance: H1 within 3 % of the modal FRF at the five resonance peaks."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.mbs.broadband import run_broadband

    res = run_broadband(load_preset("cheng-lim-2001"), (50.0, 4000.0))
    assert len(res.peaks) == 5
    assert res.max_peak_error() < 0.03
