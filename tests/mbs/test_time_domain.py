"""Exudyn time response -> coherent FFT = linear FRF (SDyPy-style round trip).

Reference: the linear module's FRF with the same stiffness-proportional damping.
Tolerance: |F_δ| within 1 %, phase within 2° (the planned step keeps the integrator's
frequency warp at ≈ 0.2 % / 0.1°, docs/exudyn.md).
"""

import json
import re
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn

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
    # the module tolerance (measured 2.0e-3 and 0.0004°)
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
    (["--te-harmonic", "800", "--duration", "nan"], "expected a finite number > 0"),
    (["--te-harmonic", "800", "--duration", "inf"], "expected a finite number > 0"),
    (["--te-harmonic", "800", "--max-steps", "0"], "whole number >= 1"),
    (["--te-harmonic", "1e6"], "more than max_steps = 5e+06"),
    (["--te-harmonic", "800", "--step", "1e-9"], "more than max_steps"),
    (["--te-broadband", "50:4000", "--resolution-hz", "0.001"], "more than max_steps"),
    (["--te-broadband", "50:4000", "--resolution-hz", "nan"], "expected a finite number > 0"),
    (["--te-harmonic", "800", "--max-steps", "1e3"], "more than max_steps = 1e+03"),
    # the library's parameter names come out as the command's flags
    (["--te-harmonic", "800", "--step", "1e-9"], "use a larger --step or omit it, or raise"
     " --max-steps"),
    (["--te-harmonic", "800", "--duration", "1e3"], "use a shorter --duration or omit it"),
    (["--te-harmonic", "800", "--max-steps", "1e3"], "raise --max-steps"),
    (["--te-broadband", "50:4000", "--resolution-hz", "0.001"], "use a coarser"
     " --resolution-hz (the period is 1/resolution)"),
])
def test_bad_input_clear_message(argv, message, capsys, monkeypatch):
    _forbid_integration(monkeypatch)  # refused before anything is computed
    assert main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1  # one line, no traceback
    # no library parameter name is left untranslated
    assert not re.search(r"(?<![\w-])(step|duration|max_steps|resolution_hz|kind)=", err)


def test_connector_message_names_the_flag(capsys):
    """A sampled (broadband) TE has no symbolic form: the message names --connector."""
    assert main(["simulate", "--te-broadband", "50:4000", "--connector", "symbolic"]) == 2
    err = capsys.readouterr().err
    assert "use --form 'python' (or 'auto')" in err and "kind=" not in err


def _forbid_integration(monkeypatch):
    import hypoid_exu.studies.broadband as bb
    import hypoid_exu.studies.harmonic as hm

    def refuse(*args, **kwargs):
        raise AssertionError("the run was started (model built / signal generated)")

    for mod, name in ((hm, "build_model"), (hm, "simulate"), (bb, "build_model"),
                      (bb, "simulate"), (bb, "multisine_te")):
        monkeypatch.setattr(mod, name, refuse)


def test_bad_out_fails_before_any_run(tmp_path, capsys, monkeypatch):
    """The output folder is prepared before the (minutes-long) runs."""
    _forbid_integration(monkeypatch)
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert main(["simulate", "--te-harmonic", "800", "--out", str(blocker)]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_outputs_all_or_nothing(tmp_path, monkeypatch):
    """A failure while writing (here: the second figure) leaves no partial file set."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.linear import build_linear_system
    from hypoid_exu.plotting import time_domain
    from hypoid_exu.report.time_domain_outputs import write_harmonic_outputs
    from hypoid_exu.studies.harmonic import run_harmonic_study

    design = load_preset("cheng-lim-2001")
    study = run_harmonic_study(design, [50.0, 100.0], amplitude=1e-6)
    calls = []

    def plot_then_fail(**kwargs):
        calls.append(kwargs["path"])
        if len(calls) == 2:
            raise OSError("disk full")
        kwargs["path"].write_bytes(b"png")

    monkeypatch.setattr(time_domain, "plot_harmonic_run", plot_then_fail)
    (tmp_path / "keep.txt").write_text("old")
    with pytest.raises(OSError, match="disk full"):
        write_harmonic_outputs(study, build_linear_system(design), tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]


@pytest.mark.parametrize("freq", REF["low_frequencies_hz"]["values"])
def test_low_frequency_matches_frf(freq):
    """Low frequencies, where an adaptive step was silently shrunk by Exudyn and modes
    unresolved by the step never settled (docs/exudyn.md): |F_δ| within 1 % / 2° of the
    linear FRF (measured ≤ 0.2 % / 0.002°), on the planned fixed step."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.harmonic import run_harmonic

    run = run_harmonic(load_preset("cheng-lim-2001"), freq, amplitude=1e-6)
    c = run.comparison.mesh_force
    assert abs(c.relative_error) < 0.01 and abs(c.phase_error_deg) < 2.0
    # the reported step and step count are the integrated ones: fixed step, no cuts
    assert run.response.step == run.plan.step and run.response.steps == run.plan.steps
    dt = np.diff(run.response.time)
    np.testing.assert_allclose(dt, run.plan.step, rtol=1e-6)


@pytest.mark.slow
def test_quasi_static_frequency():
    """0.01 Hz: the TE is taken up by the rigid driveline rotation, |F_δ| = 5.9e-8 N per
    µm.  A 100 µm TE (the model is linear) lifts the force to 5.9e-6 N, 300 times the
    solver's force resolution (1.9e-8 N): within 1 % of the FRF (measured -7e-6)."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.harmonic import run_harmonic

    c = run_harmonic(load_preset("cheng-lim-2001"), 0.01, amplitude=1e-4).comparison
    assert abs(c.mesh_force.relative_error) < 0.01 and abs(c.mesh_force.phase_error_deg) < 2


def test_fixed_step_solver_settings():
    from hypoid_exu.mbs.simulation import solver_settings

    ti = solver_settings(step=1e-4, start=0.0, end=1.0, write_period=1e-4).timeIntegration
    assert ti.adaptiveStep is False and ti.numberOfSteps == 10000
    assert ti.newton.useModifiedNewton and ti.newton.relativeTolerance == 1e-8


def test_newton_failure_is_reported_with_time(monkeypatch):
    """With Exudyn's default 1e-10 N absolute tolerance Newton stalls at 50 Hz
    (relative error 1.46e-8 at the round-off floor); the fixed-step solver must then stop
    with a SimulationError naming the excitation and the time, not shrink the step."""
    import importlib

    from hypoid_exu.design import load_preset
    from hypoid_exu.errors import SimulationError
    from hypoid_exu.mbs import build_model
    from hypoid_exu.mesh.excitation import HarmonicTE

    sim = importlib.import_module("hypoid_exu.mbs.simulation")  # the module, not the function
    model = build_model(load_preset("cheng-lim-2001"),
                        excitation=HarmonicTE(frequencies_hz=(50.0,), amplitudes_m=(1e-6,)))
    assert sim.newton_absolute_tolerance(model) > 1e-8  # above the floor (≈1e-9 N)
    monkeypatch.setattr(sim, "newton_absolute_tolerance", lambda model: 1e-10)
    with pytest.raises(SimulationError, match=r"TE at 50 Hz: Exudyn time integration failed"
                       r" at t = \d"):
        sim.simulate(model, step=1.0 / (50 * 59), end_time=3.0, record_from=2.9)


def test_unknown_connector_kind_refused():
    """Only the mesh law's own user functions are connector kinds of the package (the
    benchmark's spring-damper speed reference lives in benchmarks/)."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.errors import DesignError
    from hypoid_exu.mbs import FORMS, build_model
    from hypoid_exu.mesh.excitation import HarmonicTE

    assert set(FORMS) == {"symbolic", "python", "auto"}
    with pytest.raises(DesignError, match="expected one of symbolic, python, auto"):
        build_model(load_preset("cheng-lim-2001"), form="builtin",
                    excitation=HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,)))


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
    """1 % / 2° at the five critical modes and five frequencies between them."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.harmonic import run_harmonic_study

    freqs = REF["critical_frequencies_hz"]["values"] + REF["between_peak_frequencies_hz"]["values"]
    study = run_harmonic_study(load_preset("cheng-lim-2001"), freqs, amplitude=1e-6)
    for run in study.runs:
        c = run.comparison.mesh_force
        assert abs(c.relative_error) < 0.01, run.comparison.freq_hz  # 1 %
        assert abs(c.phase_error_deg) < 2.0, run.comparison.freq_hz  # 2°
    rel, ph = study.max_errors()
    # regression on this implementation's accuracy (measured 2.0e-3 / 0.14°)
    assert rel < 5e-3 and ph < 0.5
    between = REF["between_peak_frequencies_hz"]["values"]
    assert len(between) == 5 and min(between) > REF["critical_frequencies_hz"]["values"][0]


@pytest.mark.slow
def test_broadband_estimate_at_peaks():
    """H1 within 3 % of the modal FRF at the five resonance peaks (leakage-free periodic
    estimate; measured ≤ 0.3 %); each peak also names the resonance's own top, which the
    1 Hz lines miss: mode 2's top is 2034.8 N/um at 206.51 Hz (the FRF command's refined
    peak), 22 % above the line at 207 Hz."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.broadband import run_broadband

    res = run_broadband(load_preset("cheng-lim-2001"), (50.0, 4000.0))
    assert len(res.peaks) == 5
    assert res.max_peak_error() < 0.03
    mode2 = res.peaks[0]
    assert mode2["resonance_hz"] == pytest.approx(206.513, abs=0.01)
    assert mode2["resonance_abs"] * 1e-6 == pytest.approx(2034.8, rel=1e-3)
    assert mode2["line_below_resonance"] == pytest.approx(-0.22, abs=0.02)
