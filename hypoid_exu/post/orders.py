"""Order analysis: spectra over a shaft's roll angle instead of time (order tracking).

A spinning driveline under constant torques slows down as its vibration dissipates power,
so a signal that repeats every mesh cycle is not periodic in time at the nominal mesh
frequency.  Resampled on a uniform grid of the pinion roll over a whole number of mesh
cycles, it is: the DFT then puts every mesh order on a line whatever the speed does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from ..errors import SimulationError
from ..results import Axes, Result

__all__ = ["OrderSpectrum", "order_spectrum"]

#: share of a period that may be missing from a record of whole periods
MAX_GAP = 0.05


@dataclass(frozen=True, kw_only=True)
class OrderSpectrum(Result):
    """Single-sided amplitude spectrum over a roll angle.

    Attributes
    ----------
    orders : ndarray
        Orders of the roll period (1 = once per period) [-].
    amplitude : ndarray
        Amplitudes [unit of the signal]; the mean is at order 0.
    cycles : int
        Whole periods analysed.
    """

    orders: NDArray[np.float64]
    amplitude: NDArray[np.float64]
    cycles: int

    def at(self, order: int) -> float:
        """Amplitude at a whole order [unit of the signal]."""
        return float(self.amplitude[order * self.cycles])

    def to_dict(self) -> dict[str, Any]:
        return {"orders": self.orders.tolist(), "amplitude": self.amplitude.tolist(),
                "cycles": self.cycles}

    def plot(self, ax: Axes | None = None) -> Axes:
        """The amplitude spectrum over mesh orders."""
        from ..plotting.results import plot_order_spectrum

        return plot_order_spectrum(self, ax=ax)


def order_spectrum(roll: NDArray[np.float64], signal: NDArray[np.float64], *,
                   period: float, samples_per_period: int | None = None) -> OrderSpectrum:
    """Spectrum of ``signal`` in orders of ``period`` of the monotonic angle ``roll``.

    The last whole number of periods of the record is resampled (cubic spline)
    on ``samples_per_period`` points per period — by default about as many as the record
    has — and transformed with a rectangular window (exact for whole orders).  Like a
    time record of whole periods, the resampled record ends one point before the period
    closes, so a record of N periods sampled without its closing point gives N periods
    (and so does one that falls short by up to :data:`MAX_GAP` of a period, when the
    speed varies: the gap is filled from the next period).

    Parameters
    ----------
    roll : ndarray, shape (n,)
        Unwrapped, strictly monotonic roll angle of the samples [rad].
    signal : ndarray, shape (n,)
        The samples [any unit].
    period : float, keyword
        Roll of one cycle (e.g. a pinion pitch 2π/N₁) [rad].
    samples_per_period : int, keyword, optional
        Resampling density.

    Returns
    -------
    OrderSpectrum
    """
    r = np.asarray(roll, float)
    x = np.asarray(signal, float)
    if r.shape != x.shape or r.ndim != 1 or r.size < 8:
        raise SimulationError("order spectrum: roll and signal must be 1-D of equal length >= 8")
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(x))):
        raise SimulationError("order spectrum: roll or signal holds NaN or infinite values")
    if not (isinstance(period, (int, float)) and math.isfinite(period) and period > 0.0):
        raise SimulationError(f"order spectrum: period={period!r}, expected a finite number"
                              " > 0 [rad]")
    if r[-1] < r[0]:
        r = -r  # a shaft turning the other way: the same cycles, rolled backwards
    if np.any(np.diff(r) <= 0.0):
        raise SimulationError("order spectrum: the roll angle is not monotonic over the record"
                              " (the shaft reverses)")
    span = float(r[-1] - r[0])
    m = samples_per_period or max(8, int(round((r.size - 1) * period / span)))
    step = period / m
    # n = cycles·m points step apart end at the last sample; a record of whole periods
    # sampled without its closing point (the next period's first) spans one step less.
    # A speed that varies may leave a little more uncovered: up to MAX_GAP of a period is
    # filled from one period later (the signal repeats every period)
    cycles = int(math.floor((span + step) / period + MAX_GAP))
    if cycles < 1:
        raise SimulationError(f"order spectrum: the record covers {span / period:.3f} periods,"
                              " expected at least one")
    n = cycles * m
    grid = r[-1] - (n - 1 - np.arange(n)) * step
    grid = np.where(grid < r[0], grid + period, grid)
    y = CubicSpline(r, x)(np.clip(grid, r[0], r[-1]))
    spec = np.fft.rfft(y) * (2.0 / n)
    spec[0] *= 0.5
    return OrderSpectrum(orders=np.arange(spec.size) / cycles, amplitude=np.abs(spec),
                         cycles=cycles)
