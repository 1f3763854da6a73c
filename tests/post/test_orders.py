"""Order tracking: spectra over the pinion roll (no exudyn needed)."""

import math

import numpy as np
import pytest

from hypoid_exu.errors import SimulationError
from hypoid_exu.post.orders import order_spectrum

N1 = 10
PERIOD = 2 * math.pi / N1  # one pinion pitch [rad]


def _signal(roll):
    """Mean 3, orders 1 and 3 of amplitudes 2 and 0.5."""
    return 3.0 + 2.0 * np.cos(N1 * roll) + 0.5 * np.sin(3 * N1 * roll + 0.4)


def test_constant_speed_record_of_whole_periods():
    """20 periods sampled without the closing point (a time window of whole periods): the
    resampling grid is the sample grid, the lines exact to round-off."""
    roll = 0.3 + np.arange(20 * 48) * PERIOD / 48
    spec = order_spectrum(roll, _signal(roll), period=PERIOD)
    assert spec.cycles == 20
    assert spec.at(0) == pytest.approx(3.0, rel=1e-12)
    assert spec.at(1) == pytest.approx(2.0, rel=1e-12)
    assert spec.at(3) == pytest.approx(0.5, rel=1e-12)
    assert spec.at(2) < 1e-12
    assert spec.orders[spec.cycles] == 1.0


def test_varying_speed_keeps_the_lines():
    """The speed falls by 10 % over the record: in time the lines would smear; over the
    roll they stay, to the cubic spline's error (48 samples per period: < 1e-4)."""
    t = np.linspace(0.0, 1.0, 20 * 48, endpoint=False)
    roll = 20.5 * PERIOD * (t - 0.05 * t ** 2)
    spec = order_spectrum(roll, _signal(roll), period=PERIOD)
    assert spec.cycles == 19
    assert spec.at(1) == pytest.approx(2.0, rel=1e-4)
    assert spec.at(3) == pytest.approx(0.5, rel=1e-4)
    power = spec.amplitude[1:] ** 2
    assert power[spec.cycles - 1::spec.cycles].sum() / power.sum() > 1 - 1e-6


def test_record_a_little_short_of_whole_periods():
    """A record 1 % of a period short of 4 periods still gives 4 (the gap filled from the
    next period) with the amplitudes to 1e-4."""
    roll = np.linspace(0.0, 3.99 * PERIOD, 4 * 100)
    spec = order_spectrum(roll, _signal(roll), period=PERIOD)
    assert spec.cycles == 4
    assert spec.at(1) == pytest.approx(2.0, rel=1e-4)


def test_reversed_and_bad_records():
    roll = np.arange(200) * PERIOD / 40
    # a shaft turning the other way (roll decreasing) gives the same amplitudes
    spec = order_spectrum(roll[::-1], _signal(roll[::-1]), period=PERIOD)
    assert spec.cycles == 5 and spec.at(1) == pytest.approx(2.0, rel=1e-9)
    with pytest.raises(SimulationError, match="monotonic"):
        order_spectrum(np.r_[roll, roll[-1]], np.r_[_signal(roll), 0.0], period=PERIOD)
    with pytest.raises(SimulationError, match="at least one"):
        order_spectrum(roll[:20], _signal(roll[:20]), period=PERIOD)
    with pytest.raises(SimulationError, match="NaN"):
        order_spectrum(roll, np.where(roll > 1.0, np.nan, 1.0), period=PERIOD)
    with pytest.raises(SimulationError, match="period="):
        order_spectrum(roll, _signal(roll), period=0.0)
    with pytest.raises(SimulationError, match="equal length"):
        order_spectrum(roll, roll[:-1], period=PERIOD)
