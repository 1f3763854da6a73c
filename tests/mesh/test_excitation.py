"""TE excitations: harmonic, multi-sine, sampled and user signals (no exudyn needed)."""

import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.excitation import (
    HarmonicTE,
    SampledTE,
    UserTE,
    multisine_lines,
    multisine_te,
    sampled_on_grid,
)


def test_invalid_inputs():
    with pytest.raises(DesignError, match="amplitudes"):
        HarmonicTE(frequencies_hz=(100.0,), amplitudes_m=(0.0,))
    with pytest.raises(DesignError, match="frequencies"):
        HarmonicTE(frequencies_hz=(-1.0,), amplitudes_m=(1e-6,))
    with pytest.raises(DesignError, match="lengths"):
        HarmonicTE(frequencies_hz=(1.0, 2.0, 3.0), amplitudes_m=(1e-6, 2e-6))
    with pytest.raises(DesignError):
        SampledTE(time_step=0.0, values=[0.0, 1.0])
    with pytest.raises(DesignError):
        multisine_te(100.0, 50.0, resolution_hz=1.0, rms_m=1e-6)


def test_harmonic_value_rate_phasor():
    exc = HarmonicTE(frequencies_hz=(50.0, 120.0), amplitudes_m=(1e-6, 2e-6),
                     phases_rad=(0.3, 0.0))
    t = np.linspace(0, 0.1, 2001)
    x = exc.value(t)
    ref = 1e-6 * np.sin(2 * np.pi * 50 * t + 0.3) + 2e-6 * np.sin(2 * np.pi * 120 * t)
    np.testing.assert_allclose(x, ref, rtol=0, atol=1e-18)
    # rate = derivative: central difference, error O(dt²) ~ 1e-6 relative
    num = np.gradient(x, t)
    np.testing.assert_allclose(exc.rate(t)[5:-5], num[5:-5], rtol=0, atol=2e-3 * np.abs(num).max())
    p = exc.phasor(50.0)
    assert np.real(p * np.exp(1j * 2 * np.pi * 50 * 0.013)) == pytest.approx(
        1e-6 * math.sin(2 * np.pi * 50 * 0.013 + 0.3), abs=1e-18)


def test_multisine_rms_and_grid():
    exc = multisine_te(50.0, 4000.0, resolution_hz=2.0, rms_m=1e-6)
    assert exc.frequencies_hz[0] == 50.0 and exc.frequencies_hz[-1] == 4000.0
    t = np.arange(0, 0.5, 1e-5)  # one period of the 2 Hz grid
    rms = np.sqrt(np.mean(exc.value(t) ** 2))
    assert rms == pytest.approx(1e-6, rel=1e-3)  # discretisation of the RMS integral


def test_multisine_lines_grid():
    """Lines k·resolution inside the closed band, as the broadband plan counts them."""
    np.testing.assert_allclose(multisine_lines(49.5, 53.0, 1.5), [49.5, 51.0, 52.5])
    assert multisine_lines(50.0, 4000.0, 1.0).size == 3951  # the shipped broadband run
    assert multisine_lines(1.1, 1.9, 1.0).size == 0


def test_sampled_and_user():
    s = SampledTE(time_step=0.1, values=[0.0, 1.0, 3.0])
    assert s.value(0.05) == pytest.approx(0.5)
    assert s.rate(0.15) == pytest.approx(20.0)
    assert s.value(1.0) == 3.0 and s.rate(1.0) == 0.0
    assert not s.symbolic
    u = UserTE(function=lambda t, xp: 1e-6 * xp.sin(10.0 * t), max_frequency_hz=2.0)
    assert u.rate(0.0) == pytest.approx(1e-5, rel=1e-6)  # central difference, step 1e-7 s


def test_sampled_on_grid_reproduces_the_multisine():
    """The FFT tabulation of a multi-sine equals its value and rate at the grid times.

    Reference: HarmonicTE.value/rate summed line by line; the inverse FFT is exact up to
    round-off (1e-12 of the peak value).
    """
    exc = multisine_te(10.0, 200.0, resolution_hz=10.0, rms_m=1e-6)
    h = 1e-4
    table = sampled_on_grid(exc, time_step=h, period=0.1)
    t = h * np.arange(1000)
    v, r = exc.value(t), exc.rate(t)
    np.testing.assert_allclose(table.value(t), v, rtol=0, atol=1e-12 * np.abs(v).max())
    np.testing.assert_allclose(table.rate(t), r, rtol=0, atol=1e-12 * np.abs(r).max())
    # periodic: one period later, the same samples
    np.testing.assert_allclose(table.value(t + 0.1), table.value(t), rtol=0, atol=1e-18)
    assert table.max_frequency_hz == exc.max_frequency_hz == 200.0


def test_units_in_field_names():
    exc = HarmonicTE(frequencies_hz=(50.0, 120.0), amplitudes_m=(1e-6,))
    assert exc.amplitudes_m == (1e-6, 1e-6) and exc.phases_rad == (0.0, 0.0)
    assert exc.max_frequency_hz == 120.0
    assert SampledTE(time_step=0.1, values=[0.0, 1.0]).max_frequency_hz == pytest.approx(5.0)
    assert UserTE(function=lambda t, xp: 0.0 * t, max_frequency_hz=3.0).frequencies_hz == ()
    with pytest.raises(DesignError, match="max_frequency_hz"):
        UserTE(function=lambda t, xp: 0.0 * t, max_frequency_hz=-1.0)
    assert not hasattr(exc, "frequencies") and math.isclose(exc.phasor(120.0).imag, -1e-6)
