"""``hypoid-exu simulate --speed-rpm`` and ``--load-torque-Nm``: bad input, the JSON
contract, the output files, the harmonic contact table.

Short runs only (a few mesh periods, a few seconds of wall time); the long operating
runs are the scenario tests (tests/scenarios).
"""

from __future__ import annotations

import csv
import json
import re

import pytest

pytestmark = pytest.mark.exudyn

from hypoid_exu.cli.main import main  # noqa: E402

#: a short spinning run: 4 mesh periods after 2 ms at 2000 rpm (about 0.5 s wall)
SHORT = ["--preset", "cheng-lim-2001-tca", "--speed-rpm", "2000", "--cycles", "4",
         "--settle-s", "0.002"]
#: the keys of docs/design-file.md for a spinning run
SPINNING_KEYS = ("mode", "pinion_speed_rpm", "load_torque_Nm", "mesh_frequency_hz",
                 "mean_speed_ratio", "tooth_drift_pitches", "mesh_force_mean_N",
                 "mesh_force_rms_ac_N", "mesh_force_order_amplitudes_N",
                 "loaded_te_pp_arcsec", "contact_loss_fraction", "coast_contact_fraction",
                 "pairs_in_contact_mean", "pair_stiffness_N_per_m")


def _forbid_runs(monkeypatch):
    """Any model build or integration fails the test: bad input is refused before."""
    import hypoid_exu.studies.broadband as bb
    import hypoid_exu.studies.harmonic as hm
    import hypoid_exu.studies.spinning as sp

    def refuse(*args, **kwargs):
        raise AssertionError("the run was started (model built / integrated)")

    for mod in (hm, bb, sp):
        monkeypatch.setattr(mod, "build_model", refuse)
        monkeypatch.setattr(mod, "simulate", refuse)


def _contact_design(tmp_path, capsys, preset="cheng-lim-2001", backlash_um=50.0):
    """A copy of a preset with ``[mesh] law = "contact"`` and a backlash, as a user makes it."""
    assert main(["design", "show", preset]) == 0
    text = capsys.readouterr().out
    text, n = re.subn(r"^\[mesh\][^\n]*\n",
                      f'[mesh]\nlaw = "contact"\nbacklash_um = {backlash_um}\n', text,
                      count=1, flags=re.M)
    assert n == 1
    path = tmp_path / f"{preset}-contact.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("argv, message", [
    (["--speed-rpm", "0"], "--speed-rpm '0': expected a finite number > 0 [rpm]"),
    (["--speed-rpm", "-100"], "--speed-rpm '-100': expected a finite number > 0 [rpm]"),
    (["--speed-rpm", "nan"], "--speed-rpm 'nan': expected a finite number > 0 [rpm]"),
    (["--speed-rpm", "inf"], "--speed-rpm 'inf': expected a finite number > 0 [rpm]"),
    (["--speed-rpm", "fast"], "--speed-rpm 'fast': expected a finite number > 0 [rpm]"),
    (["--speed-rpm", "2000", "--load-torque-Nm", "nan"],
     "--load-torque-Nm 'nan': expected a finite number [N m]"),
    (["--speed-rpm", "2000", "--load-torque-Nm", "heavy"],
     "--load-torque-Nm 'heavy': expected a finite number [N m]"),
    (["--te-harmonic", "800", "--load-torque-Nm", "nan"],
     "--load-torque-Nm 'nan': expected a finite number [N m]"),
    (["--speed-rpm", "2000", "--cycles", "1"], "--cycles '1': expected a whole number >= 2"),
    (["--speed-rpm", "2000", "--cycles", "2.5"], "--cycles '2.5': expected a whole number"),
    (["--speed-rpm", "2000", "--cycles", "many"], "--cycles 'many': expected a whole number"),
    (["--speed-rpm", "2000", "--settle-s", "-1"], "--settle-s '-1': expected a finite number"
     " >= 0 [s]"),
    (["--speed-rpm", "2000", "--settle-s", "nan"], "--settle-s 'nan': expected a finite"),
    (["--te-broadband", "50:4000", "--load-torque-Nm", "100"],
     "--load-torque-Nm with --te-broadband: not supported"),
    (["--speed-rpm", "2000", "--amplitude-um", "1"], "--amplitude-um does not apply to"
     " --speed-rpm"),
    (["--speed-rpm", "2000", "--duration", "1"], "--duration does not apply to --speed-rpm"),
    (["--speed-rpm", "2000", "--connector", "symbolic"], "--form does not apply to"
     " --speed-rpm"),
    (["--speed-rpm", "2000", "--resolution-hz", "3"], "--resolution-hz does not apply to"
     " --speed-rpm (spinning) runs"),
    (["--te-harmonic", "800", "--resolution-hz", "3"], "--resolution-hz does not apply to"
     " --te-harmonic runs (it is the line spacing of --te-broadband)"),
    (["--te-broadband", "50:4000", "--duration", "1"], "--duration does not apply to"
     " --te-broadband runs"),
    (["--te-broadband", "50:4000", "--cycles", "10"], "--cycles does not apply to"
     " --te-broadband runs"),
    (["--te-broadband", "50:4000", "--settle-s", "1"], "--settle-s does not apply to"
     " --te-broadband runs"),
    (["--te-harmonic", "800", "--cycles", "10"], "--cycles does not apply to --te-harmonic"),
    (["--te-harmonic", "800", "--constant-torques"], "--constant-torques does not apply to"
     " --te-harmonic"),
    (["--speed-rpm", "2000", "--step", "1e-3"], "--step 0.001 s: a mesh period at 2000 rpm"
     " lasts 0.003 s and needs at least 8 steps"),
    (["--te-harmonic", "800", "--settle-s", "1"], "--settle-s does not apply to"),
    (["--speed-rpm", "2000", "--step=-1e-5"], "--step -1e-05: expected a finite number > 0"),
    (["--speed-rpm", "2000", "--max-steps", "1e3"], "more than max_steps = 1e+03"),
    (["--speed-rpm", "2000", "--step", "1e-9"], "more than max_steps = 5e+06"),
])
def test_bad_input_one_line_exit_2(argv, message, capsys, monkeypatch):
    _forbid_runs(monkeypatch)
    assert main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and err.startswith("hypoid-exu simulate: error: ")
    # no library parameter name with a value is left untranslated
    assert not re.search(r"(?<![\w-])(speed_rpm|load_torque|cycles|settle_s|step|"
                         r"max_steps)=", err)


def test_library_messages_name_the_flags():
    """The library's parameter names in a message become this command's flags."""
    from hypoid_exu.cli.flags import to_flags
    from hypoid_exu.cli.simulate import FLAGS

    msg = "cycles=1: expected >= 2; settle_s=-1; load_torque=nan; speed_rpm=0"
    assert to_flags(msg, FLAGS) == ("--cycles 1: expected >= 2; --settle-s -1;"
                                    " --load-torque-Nm nan; --speed-rpm 0")


def test_run_length_hint_names_the_flags(capsys, monkeypatch):
    _forbid_runs(monkeypatch)
    assert main(["simulate", *SHORT[:4], "--max-steps", "1e3"]) == 2
    err = capsys.readouterr().err
    assert "--settle-s or --cycles, or raise --max-steps" in err


def test_speed_with_another_mode_is_a_usage_error(capsys):
    assert main(["simulate", "--speed-rpm", "2000", "--te-harmonic", "800"]) == 2
    assert "not allowed with argument" in capsys.readouterr().err


def test_short_spinning_run_json_and_files(tmp_path, capsys):
    """JSON keys of the contract, the files (CSV columns, PNG, JSON), nothing half-written."""
    out = tmp_path / "spin"
    assert main(["simulate", *SHORT, "--json", "--out", str(out)]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in SPINNING_KEYS:
        assert key in d, key
    assert d["mode"] == "spinning" and d["pinion_speed_rpm"] == pytest.approx(2000.0)
    assert d["load_torque_Nm"] == 1355.8  # [load] mean_torque_Nm of the preset
    # N1·Ω1/2π at the mean speed, which the governor holds to 1e-4 in a short window
    assert d["mesh_frequency_hz"] == pytest.approx(10 * 2000 / 60, rel=1e-4)
    assert len(d["mesh_force_order_amplitudes_N"]) == 3
    # 4 periods after 2 ms are not settled; still the teeth stay in mesh: the ratio is
    # N2/N1 to a few 1e-4 (the vibration biases the short least-squares slope)
    assert d["mean_speed_ratio"] == pytest.approx(4.3, rel=1e-3)
    assert d["files"] == ["simulate_spinning.csv", "simulate_spinning.png",
                          "simulate_spinning.json"]
    assert sorted(p.name for p in out.iterdir()) == sorted(d["files"])
    with open(out / "simulate_spinning.csv") as fh:
        rows = list(csv.reader(fh))
    head = rows[0]
    assert head[:5] == ["time_s", "pinion_roll_rad", "gear_roll_rad", "gear_lead_rad",
                        "tooth_force_N"]
    assert "force_drive_pair0_N" in head
    assert {f"{b}_bearing_force_{c}_N" for b in ("pinion", "gear") for c in "xyz"} <= set(head)
    # the analysis window: whole steps per mesh period, 4 periods
    per_period = round(1 / (d["mesh_frequency_hz"] * d["step_s"]))
    assert len(rows) - 1 == 4 * per_period
    saved = json.loads((out / "simulate_spinning.json").read_text())
    assert saved["mode"] == "spinning" and saved["steps"] == d["steps"]


def test_short_spinning_run_text(capsys):
    """The table for people names every reported quantity and the notes."""
    assert main(["simulate", *SHORT, "--load-torque-Nm", "1000", "--no-plots"]) == 0
    out = capsys.readouterr().out
    for words in ("spinning at 2000 rpm", "load 1000 N m", "speed ratio", "N2/N1 = 4.3",
                  "tooth drift", "gear pitches over 4 tooth passes", "mesh force", "AC RMS",
                  "torque balance", "mesh orders", "1: ", "3: ", "loaded TE", "arcsec p-p",
                  "contact", "pairs in contact", "pair stiffness", "steps of", "s wall",
                  "note: TE"):
        assert words in out, words


def test_contact_spinning_reports_pair_stiffness_and_coast_note(tmp_path, capsys):
    path = _contact_design(tmp_path, capsys, preset="cheng-lim-2001-tca", backlash_um=20.0)
    assert main(["simulate", str(path), *SHORT[2:], "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["law"] == "contact" and d["pair_stiffness_N_per_m"] > 0
    assert any("coast flank: APPROXIMATION" in n for n in d["notes"])


def test_diverging_run_one_line_no_files(tmp_path, capsys, monkeypatch):
    """A failed integration: one line with its time, exit 2, no --out folder made."""
    import hypoid_exu.studies.spinning as sp
    from hypoid_exu.errors import SimulationError

    def diverge(model, **kwargs):
        raise SimulationError("spinning run at 2000 rpm, 1355.8 N m: Exudyn time integration"
                              " failed at t = 0.0655 s (fixed step 1e-05 s); rerun with"
                              " verbose=True")

    monkeypatch.setattr(sp, "simulate", diverge)
    out = tmp_path / "spin"
    assert main(["simulate", *SHORT, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "failed at t = 0.0655 s" in err
    assert "rerun with --verbose" in err  # the library's verbose= is the flag here
    assert not out.exists()


@pytest.fixture(scope="module")
def contact_study():
    """One harmonic contact-law run with a light preload (about 6 s wall)."""
    import dataclasses

    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.harmonic import run_harmonic_study

    d = load_preset("cheng-lim-2001")
    d = dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, law="contact",
                                                        backlash=50e-6))
    return run_harmonic_study(d, [1100.0], amplitude=1e-6, load_torque=50.0)


def test_harmonic_preload_is_passed_and_contact_columns_shown(contact_study, tmp_path,
                                                              capsys, monkeypatch):
    """--load-torque-Nm reaches run_harmonic_study; the contact law adds its columns to
    the table and its keys to the JSON results (the study is computed once, above)."""
    import hypoid_exu.studies.harmonic as hm

    seen = []

    def study(design, freqs, **kwargs):
        seen.append(kwargs["load_torque"])
        return contact_study

    monkeypatch.setattr(hm, "run_harmonic_study", study)
    path = _contact_design(tmp_path, capsys)
    assert main(["simulate", str(path), "--te-harmonic", "1100", "--load-torque-Nm",
                 "50"]) == 0
    out = capsys.readouterr().out
    assert "law contact, preload 50 N m" in out
    for col in ("mean F [N]", "AC RMS [N]", "loss", "coast", "H1, H2, H3 [N]"):
        assert col in out
    assert main(["simulate", str(path), "--te-harmonic", "1100", "--load-torque-Nm", "50",
                 "--json"]) == 0
    r = json.loads(capsys.readouterr().out)["results"][0]
    for key in ("mesh_force_mean_N", "mesh_force_rms_ac_N", "contact_loss_fraction",
                "coast_contact_fraction", "harmonics_N"):
        assert key in r, key
    assert len(r["harmonics_N"]) == 3 and r["load_torque_Nm"] == 50.0
    # the static mean force of 50 N m: T_L/|λ2| = 446.7 N (λ2 = 0.1119 m), to 0.1 %
    assert r["mesh_force_mean_N"] == pytest.approx(446.7, rel=1e-3)
    assert main(["simulate", "--te-harmonic", "1100", "--json"]) == 0
    assert seen == [50.0, 50.0, 0.0]  # without the flag: no preload (the linear check)


def test_constant_torques_instead_of_the_governor(capsys):
    """--constant-torques: the JSON says so and has no governor torque; by default the
    governor holds the speed (its torque and the dissipated power are reported)."""
    assert main(["simulate", *SHORT, "--json", "--constant-torques"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["speed_control"] == "constant torques" and d["governor_torque_Nm"] is None
    assert main(["simulate", *SHORT, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["speed_control"] == "governor" and d["dissipated_power_W"] is not None
    assert d["pinion_speed_rpm_mean"] == pytest.approx(2000.0, rel=1e-4)


def test_a_step_too_coarse_for_the_edge_engagements_is_refused(tmp_path, capsys, monkeypatch):
    """TCA preset with the contact law at 2000 rpm: a pair takes its load within the 0.5°
    edge relief (41.7 µs), which 4 steps must resolve: --step 2e-5 is refused up front
    with the admissible step (1.04e-05 s), before any model is built."""
    path = _contact_design(tmp_path, capsys, preset="cheng-lim-2001-tca", backlash_um=0.0)
    _forbid_runs(monkeypatch)
    assert main(["simulate", str(path), "--speed-rpm", "2000", "--step", "2e-5"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "--step 2e-05 s: with the contact law on a table with flank edges" in err
    assert "expected step <= 1.04e-05 s" in err
