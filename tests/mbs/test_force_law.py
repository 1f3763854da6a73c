"""The pure mesh force law and the TE excitations (no exudyn needed)."""

import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.excitation import HarmonicTE, SampledTE, UserTE, multisine_te
from hypoid_exu.mesh.force_law import LinearMeshForceLaw


def test_invalid_inputs():
    with pytest.raises(DesignError, match="stiffness"):
        LinearMeshForceLaw(stiffness=0.0)
    with pytest.raises(DesignError, match="damping"):
        LinearMeshForceLaw(stiffness=1.0, damping=-1.0)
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


def test_force_law_split():
    """force = tangent part + residual (what the connector relies on)."""
    law = LinearMeshForceLaw(stiffness=6e8, damping=2.7e3)
    d, dd, e, ed = 1e-6, 1e-3, 2e-6, -3e-3
    f = law.force(d, dd, e, ed)
    assert f == pytest.approx(6e8 * 3e-6 + 2.7e3 * (-2e-3), rel=1e-14)
    assert law.tangent_stiffness * d + law.tangent_damping * dd + law.residual_force(
        d, dd, e, ed) == pytest.approx(f, rel=1e-14)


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


def test_sampled_and_user():
    s = SampledTE(time_step=0.1, values=[0.0, 1.0, 3.0])
    assert s.value(0.05) == pytest.approx(0.5)
    assert s.rate(0.15) == pytest.approx(20.0)
    assert s.value(1.0) == 3.0 and s.rate(1.0) == 0.0
    assert not s.symbolic
    u = UserTE(function=lambda t, xp: 1e-6 * xp.sin(10.0 * t), max_frequency_hz=2.0)
    assert u.rate(0.0) == pytest.approx(1e-5, rel=1e-6)  # central difference, step 1e-7 s
