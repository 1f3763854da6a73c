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

from ..errors import SimulationError

__all__ = ["OrderSpectrum", "order_spectrum"]


@dataclass(frozen=True, kw_only=True)
class OrderSpectrum:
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


def order_spectrum(roll: NDArray[np.float64], signal: NDArray[np.float64], *,
                   period: float, samples_per_period: int | None = None) -> OrderSpectrum:
    """Spectrum of ``signal`` in orders of ``period`` of the monotonic angle ``roll``.

    The last whole number of periods of the record is resampled (linear interpolation)
    on ``samples_per_period`` points per period — by default about as many as the record
    has — and transformed with a rectangular window (exact for whole orders).

    Parameters
    ----------
    roll : ndarray, shape (n,)
        Unwrapped, strictly monotonic roll angle of the samples [rad].
    signal : ndarray, shape (n,)
        The samples [any unit].
    period : float
        Roll of one cycle (e.g. a pinion pitch) [rad].
    samples_per_period : int, optional
        Resampling density.

    Returns
    -------
    OrderSpectrum
    """
    r = np.asarray(roll, float)
    x = np.asarray(signal, float)
    if r.shape != x.shape or r.ndim != 1 or r.size < 8:
        raise SimulationError("order spectrum: roll and signal must be 1-D of equal length >= 8")
    if r[-1] < r[0]:
        r, x = -r[::-1], x[::-1]
    if np.any(np.diff(r) <= 0.0):
        raise SimulationError("order spectrum: the roll angle is not monotonic over the record"
                              " (the shaft reverses)")
    span = float(r[-1] - r[0])
    cycles = int(math.floor(span / period + 1e-9))
    if cycles < 1:
        raise SimulationError(f"order spectrum: the record covers {span / period:.3f} periods,"
                              " expected at least one")
    m = samples_per_period or max(8, int(round(r.size * period / span)))
    n = cycles * m
    grid = r[-1] - cycles * period + np.arange(n) * (period / m)
    y = np.interp(grid, r, x)
    spec = np.fft.rfft(y) * (2.0 / n)
    spec[0] *= 0.5
    return OrderSpectrum(orders=np.arange(spec.size) / cycles, amplitude=np.abs(spec),
                         cycles=cycles)
