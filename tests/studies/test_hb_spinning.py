"""Harmonic balance of the spinning driveline at a held speed, against the time-domain
spinning runs (``simulate --speed-rpm``) and the linear FRF at speed.

Time-domain references, TCA preset as shipped (linear law on the TCA's unloaded TE, design
load 1355.8 N m, speed governor), measured with ``hypoid-exu simulate --preset
cheng-lim-2001-tca --speed-rpm RPM --json`` (default step 1e-5 s, 100 mesh periods after
the modal settling), mesh orders 1-3 [N]:

    1000 rpm   87.667 / 69.086 / 5.154
    2000 rpm  274.408 / 81.967 / 35.048
    3000 rpm   47.038 / 79.217 / 589.519   (with --step 2.5e-6: 46.963 / 78.883 / 595.108)
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import load_preset
from hypoid_exu.errors import ConvergenceError, DesignError
from hypoid_exu.linear.frf import frequency_response
from hypoid_exu.linear.system import build_linear_system
from hypoid_exu.studies import hb_spinning_sweep
from hypoid_exu.studies.hb_spinning import solve_spinning_hb, spinning_hb_system
from hypoid_exu.studies.hb_spinning_sweep import hb_speed_sweep

TL = 1355.8  # [N m] design load of the presets
TIME_DOMAIN_2000 = (274.408, 81.967, 35.048)  # [N] simulate --speed-rpm 2000 (above)


@pytest.fixture(scope="module")
def tca_system():
    return spinning_hb_system(load_preset("cheng-lim-2001-tca"))


def test_bad_input_is_refused(tca_system):
    for kwargs in ({"harmonics": 0}, {"harmonics": -3}, {"subharmonic": 0},
                   {"harmonics": 2.5}):
        with pytest.raises(DesignError, match="expected a whole number >= 1"):
            solve_spinning_hb(tca_system, 2000.0, **kwargs)
    for rpm in (0.0, -100.0, math.nan):
        with pytest.raises(DesignError, match="speed_rpm"):
            solve_spinning_hb(tca_system, rpm)


def test_tca_preset_at_2000_rpm_is_the_time_domain_run(tca_system):
    """Mesh orders 1-3 within 2 % of the time-domain run (measured: −0.12 %, −0.14 %,
    −0.43 %; the AFT's sampling of the TE table's kinks and the time integration's own
    step error at 1e-5 s are of that size, see the 3000 rpm case), the mean force is
    T_L/λ₂ within 1e-4, and Newton converges in a few iterations (the mesh is nearly
    linear: the linear law on the TCA's TE)."""
    p = solve_spinning_hb(tca_system, 2000.0)
    for hb, td in zip(p.mesh_force_order_amplitudes, TIME_DOMAIN_2000, strict=True):
        assert hb == pytest.approx(td, rel=0.02)
    assert p.mesh_force_order_amplitudes[0] == pytest.approx(TIME_DOMAIN_2000[0], rel=2e-3)
    assert p.tooth_force_mean == pytest.approx(TL / abs(tca_system.kernel.reference_lever_arm2),
                                              rel=1e-4)
    assert p.n_iter <= 5
    assert p.contact_loss_fraction == 0.0


def test_doubling_the_harmonics_changes_nothing(tca_system):
    """H = 15 (the default at 2000 rpm) against 30: the orders change by < 0.5 % (the
    convergence rule of the standing HB; measured 2e-6 with 512 samples for both)."""
    a = solve_spinning_hb(tca_system, 2000.0)
    b = solve_spinning_hb(tca_system, 2000.0, harmonics=2 * a.harmonics_used,
                          samples=a.samples)
    for x, y in zip(a.mesh_force_order_amplitudes, b.mesh_force_order_amplitudes, strict=True):
        assert x == pytest.approx(y, rel=5e-3)
    assert a.mesh_force_rms_ac == pytest.approx(b.mesh_force_rms_ac, rel=5e-3)


def test_subharmonic_two_finds_the_same_periodic_state(tca_system):
    """With ν = 2 the unknowns repeat every two mesh periods; the state that repeats every
    period is among them and Newton from the static state finds it: the same mesh orders
    (to Newton's tolerance, 1e-6) and no half orders (< 1e-6 of order 1)."""
    one = solve_spinning_hb(tca_system, 2000.0, harmonics=15)
    two = solve_spinning_hb(tca_system, 2000.0, harmonics=30, subharmonic=2)
    assert two.subharmonic == 2
    for x, y in zip(one.mesh_force_order_amplitudes, two.mesh_force_order_amplitudes,
                    strict=True):
        assert y == pytest.approx(x, rel=1e-6)
    odd = np.abs(two.coefficients[1::4]).max()  # cos of the half orders 1/2, 3/2, ...
    assert odd < 1e-6 * np.abs(two.coefficients[2:4]).max()


def test_linear_limit_is_the_gyroscopic_frf():
    """Explicit baseline, linear law, 0.1 µm TE at mesh order 1, 1000 rpm, 10 % of the
    design load: order 1 equals the linear FRF at speed (spin-consistent coupling,
    gyroscopic matrix) within 1e-4 (measured 2.4e-5, the exact kinematics' torque ripple
    at this load; the time-domain run: 6e-5), and no second order (< 1e-3)."""
    base = load_preset("cheng-lim-2001")
    design = dataclasses.replace(base, mesh=dataclasses.replace(base.mesh, te_orders=(1,),
                                                                te_amplitudes=(1e-7,)))
    p = solve_spinning_hb(spinning_hb_system(design, load_torque=0.1 * TL), 1000.0)
    frf = frequency_response(build_linear_system(base, spin_consistent=True),
                             [p.mesh_frequency_hz], pinion_speed=1000.0 * math.pi / 30.0)
    expected = abs(frf.mesh_force_per_te[0]) * 1e-7
    assert p.mesh_force_order_amplitudes[0] == pytest.approx(expected, rel=1e-4)
    assert p.mesh_force_order_amplitudes[1] < 1e-3 * p.mesh_force_order_amplitudes[0]


def test_floquet_multipliers_of_the_linear_mesh_are_its_modes():
    """Explicit baseline without TE, linear law: the mesh is time-invariant, so the
    multipliers are exp(λ_r T) of the driveline's modes at speed.  The largest |μ|
    equals exp(max Re λ_r · T) of the linear module's modes at speed (spin-consistent
    coupling, gyroscopic matrix; its own eigen-solver) within 1e-5 (the two differ by
    Exudyn's against the linear module's gyroscopic terms, 6e-5 of G); the state is
    stable."""
    from hypoid_exu.linear.speed import modal_analysis_at_speed
    from hypoid_exu.studies.hb_spinning_stability import spinning_floquet

    base = load_preset("cheng-lim-2001")
    system = spinning_hb_system(base, load_torque=0.1 * TL)
    p = solve_spinning_hb(system, 1000.0)
    fl = spinning_floquet(system, p)
    omega = 1000.0 * math.pi / 30.0
    modes = modal_analysis_at_speed(build_linear_system(base, spin_consistent=True), omega,
                                    include_damping=True)
    lam = modes.eigenvalues[np.abs(modes.eigenvalues) > 1.0]  # the elastic modes
    period = 2.0 * math.pi / (system.pinion_teeth * omega)
    assert abs(fl.leading) == pytest.approx(math.exp(float(np.max(lam.real)) * period),
                                            abs=1e-5)
    assert fl.stable and fl.multipliers.size == 26


def test_sweep_reports_a_failed_speed_and_keeps_the_others(monkeypatch):
    """A speed whose Newton solve fails is listed with its speed and message; the other
    speeds are solved and kept in their branch."""
    real = hb_spinning_sweep.solve_spinning_hb

    def failing(system, speed_rpm, **kw):
        if speed_rpm == 1500.0:
            raise ConvergenceError(f"spinning harmonic balance at {speed_rpm:g} rpm: test")
        return real(system, speed_rpm, **kw)

    monkeypatch.setattr(hb_spinning_sweep, "solve_spinning_hb", failing)
    res = hb_speed_sweep(load_preset("cheng-lim-2001-tca"), [1000.0, 1500.0, 2000.0],
                         direction="up", check_harmonics=False)
    assert [v for v, _ in res.failures] == [1500.0]
    assert "1500 rpm" in res.failures[0][1]
    assert [p.value for p in res.sweep.branches[0].points] == [1000.0, 2000.0]
    d = res.to_dict()
    assert d["failures"][0]["value"] == 1500.0
    assert d["harmonics_used"] == res.harmonics_used == 30
    assert all(p.stable for p in res.sweep.branches[0].points)


def test_cli_rpm_sweep_by_harmonic_balance(tmp_path, capsys):
    """``sweep --rpm --method hb``: the time-domain sweep's JSON keys plus
    "harmonics_used", the spectrum per point, and the CSV, figure and JSON files."""
    out = tmp_path / "sw"
    rc = main(["sweep", "--preset", "cheng-lim-2001-tca", "--rpm", "1900:2000:100",
               "--method", "hb", "--direction", "up", "--json", "--quiet", "--out", str(out)])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("design", "variable", "unit", "branches", "jumps", "hysteresis",
                "harmonics_used", "spectrum", "failures"):
        assert key in d
    assert d["variable"] == "rpm" and d["method"] == "hb"
    pts = d["branches"][0]["points"]
    assert [p["value"] for p in pts] == [1900.0, 2000.0]
    assert pts[1]["mesh_force_harmonics_N"][0] == pytest.approx(TIME_DOMAIN_2000[0], rel=0.02)
    assert len(d["spectrum"][1]["mesh_force_orders_N"]) == 12
    assert sorted(p.name for p in out.iterdir()) == ["sweep.csv", "sweep.json", "sweep.png"]


@pytest.mark.parametrize("argv, words", [
    (["--harmonics", "0"], "--harmonics '0': expected a whole number >= 1"),
    (["--subharmonic", "0"], "--subharmonic '0': expected a whole number >= 1"),
    (["--subharmonic", "x"], "--subharmonic 'x': expected a whole number >= 1"),
])
def test_cli_refuses_bad_harmonics(argv, words, capsys):
    rc = main(["sweep", "--preset", "cheng-lim-2001-tca", "--rpm", "1900:2000:100",
               "--method", "hb", *argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and words in err


def test_cli_refuses_an_empty_speed_range_and_subharmonic_of_time_runs(capsys):
    assert main(["sweep", "--preset", "cheng-lim-2001-tca", "--rpm", "2000:1000:100",
                 "--method", "hb"]) == 2
    assert "expected 0 < A < B" in capsys.readouterr().err
    assert main(["sweep", "--preset", "cheng-lim-2001-tca", "--rpm", "1000:2000:100",
                 "--subharmonic", "2"]) == 2
    assert "--subharmonic applies to --method hb only" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("rpm", [1000.0, 2000.0, 3000.0])
def test_agrees_with_the_time_domain_run(tca_system, rpm):
    """Mesh orders 1-3 within 2 % of ``run_spinning`` with its defaults (what ``simulate
    --speed-rpm`` runs).  Measured: 1000 rpm −0.01 / −0.10 / −0.18 %, 2000 rpm −0.12 /
    −0.14 / −0.43 %, 3000 rpm −0.15 / −0.43 / +1.03 % (order 3 at 1500 Hz, next to the
    1.42 kHz mode, where the step of 1e-5 s is coarsest: against a run at 2.5e-6 s the
    differences are +0.01 / −0.01 / +0.08 %)."""
    from hypoid_exu.studies.spinning import run_spinning

    td = run_spinning(load_preset("cheng-lim-2001-tca"), speed_rpm=rpm)
    hb = solve_spinning_hb(tca_system, rpm)
    for a, b in zip(hb.mesh_force_order_amplitudes, td.mesh_force_order_amplitudes,
                    strict=True):
        assert a == pytest.approx(b, rel=0.02)
    assert hb.tooth_force_mean == pytest.approx(td.tooth_force_mean, rel=1e-4)
