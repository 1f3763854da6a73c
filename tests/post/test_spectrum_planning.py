"""Spectra, run planning and FRF estimation (numpy/scipy only, no exudyn).

References are closed forms: synthetic sinusoids, a synthesized periodic response with
a known transfer function, and the trapezoidal-rule frequency warp.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from hypoid_exu.errors import DesignError, SimulationError
from hypoid_exu.linear import build_linear_system, frequency_response, modal_analysis
from hypoid_exu.planning import (
    DEFAULT_MAX_STEPS,
    STEPS_PER_SECOND_PYTHON,
    check_run_length,
    decay_settling_time,
    discrete_decay_rate,
    output_log_slope,
    plan_broadband,
    plan_harmonic,
    run_time_estimate,
    settling_time,
)
from hypoid_exu.post import amplitude_spectrum, harmonic_phasor, steady_residual
from hypoid_exu.post.frf_estimate import estimate_frf, peak_comparison

REF = json.loads((Path(__file__).parents[1] / "data" / "exudyn_reference.json").read_text())


@pytest.fixture(scope="module")
def system(baseline):
    return build_linear_system(baseline)


def test_phasor_exact_for_coherent_window():
    f, h = 123.0, 1.0 / (123.0 * 50)
    t = 0.37 + h * np.arange(50 * 7)  # 7 whole periods, arbitrary start
    x = 2.5 * np.cos(2 * np.pi * f * t + 0.4) + 0.3 * np.sin(2 * np.pi * 3 * f * t) + 1.0
    ph = harmonic_phasor(t, x, f)
    # rectangular DFT of a coherent record: exact to round-off
    assert abs(ph - 2.5 * np.exp(0.4j)) < 1e-12
    assert steady_residual(t, x, f) == pytest.approx(0.3 / math.sqrt(2) / 2.5, rel=1e-9)


def test_phasor_refuses_incoherent_window():
    t = np.arange(1000) * 1e-4
    with pytest.raises(SimulationError, match="coherent"):
        harmonic_phasor(t, np.sin(2 * np.pi * 123.0 * t), 123.0)
    with pytest.raises(SimulationError, match="uniformly"):
        harmonic_phasor(np.r_[0.0, 0.1, 0.3, 0.4, 0.5], np.zeros(5), 10.0)


def test_hann_spectrum_amplitude():
    t = np.arange(4096) / 4096.0
    x = 1.7 * np.sin(2 * np.pi * 256.0 * t)  # on a bin
    s = amplitude_spectrum(t, x, window="hann")
    assert s.amplitude.max() == pytest.approx(1.7, rel=1e-9)  # amplitude-corrected Hann


def test_plan_validation(system):
    with pytest.raises(DesignError):
        plan_harmonic(system, -5.0)
    # nan and inf are refused as DesignError too (not a ValueError/OverflowError later)
    for bad in (math.nan, math.inf, -1.0, 0.0):
        with pytest.raises(DesignError, match="duration"):
            plan_harmonic(system, 800.0, duration=bad)
    for bad in (0, -3, 2.5, True):
        with pytest.raises(DesignError, match="max_steps"):
            plan_harmonic(system, 800.0, max_steps=bad)
    with pytest.raises(SimulationError, match="cannot resolve"):
        plan_harmonic(system, 1419.7, step=1e-4)
    with pytest.raises(SimulationError, match="too short"):
        plan_harmonic(system, 206.3, duration=0.05)


def test_plan_properties(system):
    modal = modal_analysis(system)
    p_res = plan_harmonic(system, 206.3, modal=modal)
    p_off = plan_harmonic(system, 120.0, modal=modal)
    # coherent: whole steps per period
    assert p_res.step * p_res.steps_per_period * 206.3 == pytest.approx(1.0, rel=1e-12)
    assert p_res.settle_s * 206.3 == pytest.approx(round(p_res.settle_s * 206.3), abs=1e-6)
    # the step follows the FRF slope: a sharp resonance needs more steps per period
    assert p_res.steps_per_period > 5 * p_off.steps_per_period
    # predicted warp error (ωh)²/12·slope stays within the tolerance
    w = 2 * math.pi * 206.3
    assert (w * p_res.step) ** 2 / 12 * p_res.log_slope <= p_res.step_tol * 1.0001
    # the settling criterion never exceeds the all-modes decay bound
    assert 0 < settling_time(system, 206.3, modal=modal) <= decay_settling_time(modal) + 1e-9
    assert output_log_slope(system, 206.3, modal=modal) > 100  # ξ₂ ≈ 0.003: slope ≈ 1/ξ


def test_plan_reports_coarse_user_step(system):
    p = plan_harmonic(system, 1419.7, step=1e-5)
    assert any("above the accuracy step" in n for n in p.notes)


def test_h1_recovers_known_transfer():
    """Synthesize a periodic multisine and its response through a known H; identify H."""
    fs, period = 2048.0, 1.0
    n = int(fs * period)
    t = np.arange(3 * n) / fs
    lines = np.arange(20, 400)
    rng = np.random.default_rng(1)
    ph = rng.uniform(0, 2 * np.pi, lines.size)
    wn, z = 2 * np.pi * 150.0, 0.01
    h = wn**2 / (wn**2 - (2 * np.pi * lines) ** 2 + 2j * z * wn * 2 * np.pi * lines)
    x = np.sum(np.cos(2 * np.pi * lines[:, None] * t + ph[:, None]), axis=0)
    y = np.sum(np.abs(h)[:, None] * np.cos(2 * np.pi * lines[:, None] * t + ph[:, None]
                                           + np.angle(h)[:, None]), axis=0)
    est = estimate_frf(t, x, y, segment_s=period, lines_hz=lines.astype(float))
    # periodic, leakage-free: exact to round-off
    np.testing.assert_allclose(est.h1, h, rtol=1e-9)
    assert est.n_segments == 3 and np.all(est.coherence > 1 - 1e-9)
    pk = peak_comparison(est, h, np.array([150.0]))
    assert abs(pk[0]["relative_error"]) < 1e-9


def test_discrete_decay_rate_closed_form_and_limits(system):
    """Trapezoidal rule (GA, rho_inf = 1): |z| = |(1 + sh/2)/(1 - sh/2)| per mode."""
    modal = modal_analysis(system)
    cont = discrete_decay_rate(modal, None)
    np.testing.assert_allclose(cont, modal.damping_ratio[1:] * modal.omega[1:], rtol=0)
    # ω h -> 0: the continuous rate (relative deviation O((ωh)²))
    np.testing.assert_allclose(discrete_decay_rate(modal, 1e-9), cont, rtol=1e-9)
    # closed form at 5 Hz, h = 1/(5·58) s (the accuracy step there): top mode (3121 Hz)
    # |z| = 0.9974 per step
    h = 1.0 / (5.0 * 58)
    w, z = modal.omega[-1], modal.damping_ratio[-1]
    s_pole = w * (-z + 1j * math.sqrt(1 - z * z))
    z_abs = abs((1 + s_pole * h / 2) / (1 - s_pole * h / 2))
    assert z_abs == pytest.approx(0.99741, abs=1e-5)
    assert math.exp(-discrete_decay_rate(modal, h)[-1] * h) == pytest.approx(z_abs, rel=1e-12)
    # the integrator never damps faster than the continuous system (ρ∞ = 1)
    for h in np.geomspace(1e-7, 1.0, 15):
        assert np.all(discrete_decay_rate(modal, h) <= cont * (1 + 1e-9))


def test_low_frequency_plan_uses_discrete_decay(system):
    """At 5 Hz the accuracy step leaves the 3121 Hz mode unresolved (ω h ≈ 68); the plan
    must wait for the integrator's (slow) decay, not the continuous one."""
    modal = modal_analysis(system)
    for f in (0.01, 5.0, 20.0):
        p = plan_harmonic(system, f, modal=modal)
        bound_t = settling_time(system, f, step=p.step, modal=modal)
        assert p.settle_s >= bound_t - 1e-12  # waits for the discrete decay at its step
        assert p.steps <= DEFAULT_MAX_STEPS
    h_acc = 1.0 / (5.0 * 58)  # the accuracy step at 5 Hz (3.45 ms)
    # continuous settling (3.8 s) would be far too short at that step (9.2 s, below)
    assert settling_time(system, 5.0, step=h_acc, modal=modal) > 2 * settling_time(
        system, 5.0, modal=modal)
    # ln(1e3)/σ̃: the 3121 Hz mode alone needs 9.2 s to decay by 1e-3 at that step
    assert math.log(1e3) / discrete_decay_rate(modal, h_acc)[-1] == pytest.approx(9.2, rel=0.01)


@pytest.mark.parametrize("kwargs, message", [
    ({"freq_hz": 1e6}, "320 x the highest natural frequency"),
    ({"freq_hz": 800.0, "step": 1e-9}, "larger step="),
    ({"freq_hz": 800.0, "duration": 1e3}, "shorter duration="),
    ({"freq_hz": 800.0, "max_steps": 1000}, "raise max_steps="),
])
def test_plan_refuses_long_harmonic_runs(system, kwargs, message):
    """A run above max_steps is refused at planning time (no integration), with a hint
    that names the parameter to change."""
    with pytest.raises(SimulationError, match="more than max_steps") as info:
        plan_harmonic(system, **kwargs)
    assert message in str(info.value) and "\n" not in str(info.value)
    assert "--" not in str(info.value)  # the library names parameters, never CLI flags


def test_plan_refuses_long_broadband_runs(system):
    modal = modal_analysis(system)
    with pytest.raises(SimulationError, match="coarser resolution_hz=") as info:
        plan_broadband(modal, (50.0, 4000.0), resolution_hz=0.001)
    assert "3.8e+08 steps" in str(info.value).replace("3.82e+08", "3.8e+08")
    for bad in (math.nan, math.inf, 0.0, -1.0):
        with pytest.raises(DesignError, match="resolution_hz"):
            plan_broadband(modal, (50.0, 4000.0), resolution_hz=bad)
    p = plan_broadband(modal, (50.0, 4000.0))
    # the shipped default run (docs/exudyn.md: 763972 steps of 5.2e-6 s)
    assert p.steps < DEFAULT_MAX_STEPS and p.step == pytest.approx(5.2e-6, rel=0.05)
    assert p.steps_per_period % p.write_every == 0 and p.n_lines == 3951


def test_check_run_length_message():
    """The wall time of a refused run: 1.2e7 steps are 2 min at the symbolic linear mesh's
    1e5 steps/s and 20 min at the Python connector's 1e4 (the range when the caller does
    not say), or the time at the rate the caller gives."""
    check_run_length(10, what="x", max_steps=10)
    with pytest.raises(SimulationError) as info:
        check_run_length(1.2e7, what="x", max_steps=5_000_000, hint="do y")
    assert str(info.value) == (
        "x: the run needs 1.2e+07 steps (≈ 2 min to 20 min: ~1e+05 steps/s for the symbolic"
        " linear mesh, ~1e+04 for the Python mesh connector), more than max_steps = 5e+06;"
        " do y")
    # a spinning contact run of the default length at the Python connector's rate
    with pytest.raises(SimulationError, match=r"1.34e\+05 steps \(≈ 13 s at ~1e\+04"
                                              r" steps/s\), more than max_steps = 1e\+03$"):
        check_run_length(1.338e5, what="x", max_steps=1000,
                         steps_per_second=STEPS_PER_SECOND_PYTHON)
    assert run_time_estimate(3.6e8, 1e4) == "≈ 10 h at ~1e+04 steps/s"
    with pytest.raises(DesignError, match="steps_per_second=0"):
        run_time_estimate(10, 0)


def test_between_peak_frequencies_lie_between_peaks(system):
    """Every 'between the peaks' frequency lies strictly between two adjacent
    local maxima of the linear |F_δ/ε| (none below the first peak)."""
    f = np.linspace(100.0, 4000.0, 20_000)  # 0.2 Hz, peaks ≥ 20 Hz apart
    a = np.abs(frequency_response(system, f).mesh_force_per_te)
    peaks = f[1:-1][(a[1:-1] > a[:-2]) & (a[1:-1] > a[2:])]
    between = REF["between_peak_frequencies_hz"]["values"]
    assert len(between) == 5
    for fb in between:
        i = np.searchsorted(peaks, fb)
        assert 0 < i < len(peaks), fb  # above the first peak, below the last
        assert peaks[i - 1] * 1.02 < fb < peaks[i] / 1.02, fb  # clear of both peaks
    assert all(fl < peaks[0] for fl in REF["low_frequencies_hz"]["values"])
