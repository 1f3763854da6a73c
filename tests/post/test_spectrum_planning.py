"""Spectra, run planning and FRF estimation (numpy/scipy only, no exudyn).

References are closed forms: synthetic sinusoids, a synthesized periodic response with
a known transfer function, and the trapezoidal-rule frequency warp.
"""

import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError, SimulationError
from hypoid_exu.linear import build_linear_system, modal_analysis
from hypoid_exu.post import amplitude_spectrum, harmonic_phasor, plan_harmonic, steady_residual
from hypoid_exu.post.frf_estimate import estimate_frf, peak_comparison
from hypoid_exu.post.planning import decay_settling_time, output_log_slope, settling_time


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
