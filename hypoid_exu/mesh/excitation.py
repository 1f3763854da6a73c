"""The transmission-error excitation of the mesh, pure numpy: in time, ε(t), or in the
pinion roll angle, ε(φ₁) (:class:`MeshOrderTE`).

An excitation is evaluated three ways: with numpy arrays (post-processing, tests), inside
a Python user function of the Exudyn connector, and recorded as a symbolic expression
that Exudyn evaluates in C++ (``xp = exudyn.symbolic``).  ``value``/``rate`` therefore
take the math namespace ``xp`` that provides ``sin``/``cos`` (numpy and
``exudyn.symbolic`` both do) and use only arithmetic otherwise — no Python ``if`` on
values (it would be frozen when a symbolic function is recorded).

ε is a length along the line of action n [m]; it enters the paper's mesh force as
F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇) (the fixed mesh of :mod:`hypoid_exu.mesh.kernel`).  A TE
in the pinion roll is a kinematic error of the flanks that turns with the teeth: it is
part of the mesh table of a spinning driveline (:func:`hypoid_exu.mesh.table.
mean_point_table`), so it follows the pinion at any speed.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError

__all__ = [
    "MeshOrderTE",
    "TEExcitation",
    "HarmonicTE",
    "SampledTE",
    "UserTE",
    "multisine_lines",
    "multisine_te",
    "sampled_on_grid",
]


class TEExcitation(ABC):
    """Transmission error ε(t) [m] and its rate ε̇(t) [m/s].

    ``value(t, xp)``/``rate(t, xp)`` accept a float or array ``t`` [s] with ``xp=numpy``,
    or a symbolic ``t`` with ``xp=exudyn.symbolic`` when :attr:`symbolic` is True.

    Attributes
    ----------
    symbolic : bool
        True when ``value``/``rate`` can be recorded with ``exudyn.symbolic``.
    frequencies_hz : tuple of float
        Discrete excitation frequencies [Hz] (empty for non-harmonic signals).
    max_frequency_hz : float
        Highest frequency the excitation contains [Hz] (drives the step choice).
    """

    symbolic: bool = True
    frequencies_hz: tuple[float, ...]
    max_frequency_hz: float

    @abstractmethod
    def value(self, t: Any, xp: Any = np) -> Any:
        """ε(t) [m] at time ``t`` [s]."""

    @abstractmethod
    def rate(self, t: Any, xp: Any = np) -> Any:
        """ε̇(t) [m/s] at time ``t`` [s]."""

    def linear_combination(self, t: Any, xp: Any, c_value: float, c_rate: float) -> Any:
        """c_value·ε(t) + c_rate·ε̇(t), e.g. [N] for c_value [N/m] and c_rate [N s/m]."""
        return c_value * self.value(t, xp) + c_rate * self.rate(t, xp)


def _as_tuple(name: str, values: Any) -> tuple[float, ...]:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise DesignError(f"TE excitation: {name}={values!r}, expected finite numbers")
    return tuple(float(a) for a in arr)


@dataclass(frozen=True, kw_only=True)
class HarmonicTE(TEExcitation):
    """ε(t) = Σ_k A_k sin(2π f_k t + φ_k): one or several harmonics.

    Parameters
    ----------
    frequencies_hz : tuple of float
        Line frequencies f_k [Hz], > 0.
    amplitudes_m : tuple of float
        Amplitudes A_k [m], > 0; a single value is used for every line.
    phases_rad : tuple of float, optional
        Phases φ_k [rad]; default 0 for every line.
    """

    frequencies_hz: tuple[float, ...]
    amplitudes_m: tuple[float, ...]
    phases_rad: tuple[float, ...] = field(default=())
    symbolic: bool = field(default=True, init=False)
    #: highest line frequency [Hz]
    max_frequency_hz: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        f = _as_tuple("frequencies_hz", self.frequencies_hz)
        a = _as_tuple("amplitudes_m", self.amplitudes_m)
        p = _as_tuple("phases_rad", self.phases_rad) if len(self.phases_rad) else (0.0,) * len(f)
        if len(a) == 1:
            a = a * len(f)
        if any(x <= 0.0 for x in f):
            raise DesignError(f"TE excitation: frequencies_hz={f}, expected > 0 [Hz]")
        if any(x <= 0.0 for x in a):
            raise DesignError(f"TE excitation: amplitudes_m={a}, expected > 0 [m]")
        if not (len(a) == len(f) == len(p)):
            raise DesignError(f"TE excitation: {len(f)} frequencies, {len(a)} amplitudes and"
                              f" {len(p)} phases: expected equal lengths")
        # normalised copies of the declared fields (tuples of float, broadcast amplitude)
        object.__setattr__(self, "frequencies_hz", f)
        object.__setattr__(self, "amplitudes_m", a)
        object.__setattr__(self, "phases_rad", p)
        object.__setattr__(self, "max_frequency_hz", max(f))

    def _lines(self) -> zip[tuple[float, float, float]]:
        return zip(self.frequencies_hz, self.amplitudes_m, self.phases_rad, strict=True)

    def value(self, t: Any, xp: Any = np) -> Any:
        """ε(t) [m] at time ``t`` [s]."""
        out = 0.0
        for f, a, p in self._lines():
            out = out + a * xp.sin(2.0 * math.pi * f * t + p)
        return out

    def rate(self, t: Any, xp: Any = np) -> Any:
        """ε̇(t) [m/s] at time ``t`` [s]."""
        out = 0.0
        for f, a, p in self._lines():
            w = 2.0 * math.pi * f
            out = out + a * w * xp.cos(w * t + p)
        return out

    def linear_combination(self, t: Any, xp: Any, c_value: float, c_rate: float) -> Any:
        """c_value·ε + c_rate·ε̇ = Σ_k A_k ρ_k sin(ω_k t + φ_k + ψ_k): one sine per line."""
        out = 0.0
        for f, a, p in self._lines():
            w = 2.0 * math.pi * f
            rho = math.hypot(c_value, c_rate * w)
            psi = math.atan2(c_rate * w, c_value)
            out = out + (a * rho) * xp.sin(w * t + (p + psi))
        return out

    def phasor(self, freq_hz: float) -> complex:
        """Complex amplitude of ε at ``freq_hz`` [Hz] in the e^{iωt} convention [m]."""
        for f, a, p in self._lines():
            if f == freq_hz:
                return complex(a * np.exp(1j * (p - math.pi / 2.0)))
        raise DesignError(f"TE excitation: {freq_hz=} is not one of {self.frequencies_hz}")


def multisine_lines(f_min_hz: float, f_max_hz: float, resolution_hz: float
                    ) -> NDArray[np.float64]:
    """The line grid k·resolution inside [f_min, f_max] of a periodic multi-sine.

    Parameters
    ----------
    f_min_hz, f_max_hz : float
        Band limits [Hz].
    resolution_hz : float
        Line spacing [Hz] (the signal's period is 1/resolution [s]).

    Returns
    -------
    numpy.ndarray
        Line frequencies [Hz], ascending (empty if the band holds no line).
    """
    k = np.arange(math.ceil(f_min_hz / resolution_hz), math.floor(f_max_hz / resolution_hz) + 1)
    return (k * resolution_hz).astype(np.float64, copy=False)


def multisine_te(f_min_hz: float, f_max_hz: float, *, resolution_hz: float,
                 rms_m: float) -> HarmonicTE:
    """Schroeder-phased multi-sine on the grid k·resolution in [f_min, f_max].

    All lines have equal amplitude, scaled so that the signal has the given RMS.  The
    signal is periodic with period 1/resolution [s].

    Parameters
    ----------
    f_min_hz, f_max_hz : float
        Band limits [Hz], 0 < f_min < f_max.
    resolution_hz : float
        Line spacing [Hz], > 0.
    rms_m : float
        RMS of ε [m], > 0.

    Returns
    -------
    HarmonicTE
        The lines of :func:`multisine_lines` with Schroeder phases (low crest factor).
    """
    if not (0.0 < f_min_hz < f_max_hz):
        raise DesignError(f"multisine: band {f_min_hz}:{f_max_hz} Hz, expected 0 < min < max")
    if not resolution_hz > 0.0:
        raise DesignError(f"multisine: {resolution_hz=}, expected > 0 [Hz]")
    if not rms_m > 0.0:
        raise DesignError(f"multisine: {rms_m=}, expected > 0 [m]")
    lines = multisine_lines(f_min_hz, f_max_hz, resolution_hz)
    n = lines.size
    if n < 2:
        raise DesignError(f"multisine: band {f_min_hz}:{f_max_hz} Hz holds < 2 lines at"
                          f" {resolution_hz} Hz")
    amp = rms_m * math.sqrt(2.0 / n)
    phases = -np.pi * np.arange(n) * (np.arange(n) + 1) / n  # Schroeder: low crest factor
    return HarmonicTE(frequencies_hz=tuple(lines), amplitudes_m=(amp,),
                      phases_rad=tuple(np.mod(phases, 2 * np.pi)))


@dataclass(frozen=True, kw_only=True)
class SampledTE(TEExcitation):
    """ε(t) sampled on a uniform grid t_i = start + i·time_step, linearly interpolated.

    Numpy only (no symbolic form): use it with the Python connector.

    Parameters
    ----------
    time_step : float
        Sample spacing [s], > 0.
    values : array_like
        Samples of ε [m], at least 2.
    rates : array_like, optional
        Samples of ε̇ [m/s], one per value, interpolated the same way; without them ε̇ is
        the slope of the interpolation.
    start : float
        Time of the first sample [s].
    periodic : bool
        True: the samples are one period (length·time_step) repeated forever; False: ε
        holds its end values outside the grid.
    max_frequency_hz : float, optional
        Highest frequency the signal contains [Hz]; default (0) the Nyquist frequency of
        the grid, 0.5/time_step.
    """

    time_step: float
    values: NDArray[np.float64]
    rates: NDArray[np.float64] | None = None
    start: float = 0.0
    periodic: bool = False
    max_frequency_hz: float = 0.0
    symbolic: bool = field(default=False, init=False)
    frequencies_hz: tuple[float, ...] = field(default=(), init=False, repr=False)
    # interpolation tables: the samples (closed over one period when periodic) [m], [m/s]
    # and their times [s]
    _table_values: NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _table_rates: NDArray[np.float64] | None = field(init=False, repr=False, compare=False)
    _table_times: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        v = np.asarray(self.values, dtype=float).ravel()
        if v.size < 2 or not np.all(np.isfinite(v)):
            raise DesignError("SampledTE: values must hold >= 2 finite samples [m]")
        if not (math.isfinite(self.time_step) and self.time_step > 0.0):
            raise DesignError(f"SampledTE: time_step={self.time_step!r}, expected > 0 [s]")
        if not (math.isfinite(self.max_frequency_hz) and self.max_frequency_hz >= 0.0):
            raise DesignError(f"SampledTE: max_frequency_hz={self.max_frequency_hz!r},"
                              " expected >= 0 [Hz] (0: the Nyquist frequency of the grid)")
        r = self._checked_rates(v)
        if self.periodic:  # close the period for interpolation
            table_v = np.append(v, v[0])
            table_r = None if r is None else np.append(r, r[0])
        else:
            table_v, table_r = v, r
        # normalised declared fields and the interpolation tables derived from them
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "rates", r)
        object.__setattr__(self, "max_frequency_hz",
                           self.max_frequency_hz or 0.5 / self.time_step)
        object.__setattr__(self, "_table_values", table_v)
        object.__setattr__(self, "_table_rates", table_r)
        object.__setattr__(self, "_table_times",
                           self.start + self.time_step * np.arange(table_v.size))

    def _checked_rates(self, values: NDArray[np.float64]) -> NDArray[np.float64] | None:
        if self.rates is None:
            return None
        r = np.asarray(self.rates, dtype=float).ravel()
        if r.shape != values.shape or not np.all(np.isfinite(r)):
            raise DesignError("SampledTE: rates must be finite, one per value [m/s]")
        return r

    def _local(self, t: Any) -> Any:
        if not self.periodic:
            return t
        period = self.time_step * self.values.size
        return self.start + np.mod(np.asarray(t, float) - self.start, period)

    def value(self, t: Any, xp: Any = np) -> Any:
        """ε(t) [m] at time ``t`` [s] (float or array; numpy only)."""
        out = np.interp(self._local(t), self._table_times, self._table_values)
        return float(out) if np.ndim(out) == 0 else out

    def rate(self, t: Any, xp: Any = np) -> Any:
        """ε̇(t) [m/s] at time ``t`` [s] (float or array; numpy only)."""
        tl = np.asarray(self._local(t), float)
        if self._table_rates is not None:
            out = np.interp(tl, self._table_times, self._table_rates)
            return float(out) if np.ndim(out) == 0 else out
        slope = np.diff(self._table_values) / self.time_step
        i = np.clip(np.floor((tl - self.start) / self.time_step), 0,
                    slope.size - 1).astype(int)
        inside = (tl >= self.start) & (tl <= self._table_times[-1])
        out = np.where(inside, slope[i], 0.0)
        return float(out) if np.ndim(out) == 0 else out


def sampled_on_grid(excitation: TEExcitation, *, time_step: float, period: float
                    ) -> SampledTE:
    """A periodic excitation tabulated on a step grid (one period, exact ε and ε̇ samples).

    Used to run a many-line multi-sine at the cost of one table look-up per call.

    Parameters
    ----------
    excitation : TEExcitation
        A signal periodic with ``period``.
    time_step : float
        Grid spacing [s]; ``period`` must be a whole number (>= 2) of steps.
    period : float
        Period of the excitation [s].

    Returns
    -------
    SampledTE
        ``periodic=True`` table of ε [m] and ε̇ [m/s] at the grid times.
    """
    n = int(round(period / time_step))
    if n < 2 or abs(n * time_step - period) > 1e-9 * period:
        raise DesignError(f"sampled_on_grid: period {period} s is not a whole number of steps"
                          f" of {time_step} s")
    values = rates = None
    if isinstance(excitation, HarmonicTE):
        k = np.asarray(excitation.frequencies_hz) * period
        if np.allclose(k, np.round(k), rtol=0, atol=1e-9) and k.max() < n / 2:
            # lines on the period's DFT grid: one inverse FFT instead of n·lines sines
            spec = np.zeros(n // 2 + 1, complex)
            ph = np.asarray(excitation.amplitudes_m) * np.exp(
                1j * (np.asarray(excitation.phases_rad) - math.pi / 2))
            ki = np.round(k).astype(int)
            np.add.at(spec, ki, ph * n / 2)
            values = np.fft.irfft(spec, n)
            rates = np.fft.irfft(spec * 2j * math.pi * np.arange(spec.size) / period, n)
    if values is None:
        t = time_step * np.arange(n)
        values, rates = excitation.value(t), excitation.rate(t)
    return SampledTE(time_step=time_step, values=values, rates=rates,
                     periodic=True, max_frequency_hz=excitation.max_frequency_hz)


@dataclass(frozen=True, kw_only=True)
class UserTE(TEExcitation):
    """ε(t) from a user function ``function(t, xp) -> ε [m]``.

    Parameters
    ----------
    function : callable
        ``function(t, xp)`` -> ε [m] at time ``t`` [s].
    max_frequency_hz : float
        Highest frequency the signal contains [Hz], > 0.
    rate_function : callable, optional
        ``rate_function(t, xp)`` -> ε̇ [m/s]; default a central difference of
        ``function`` with ``rate_step``.
    rate_step : float
        Step of the central difference [s].
    symbolic : bool
        Set True only if ``function`` uses nothing but arithmetic and ``xp`` functions
        (then it can be recorded for the symbolic connector).
    """

    function: Callable[[Any, Any], Any]
    max_frequency_hz: float
    rate_function: Callable[[Any, Any], Any] | None = None
    rate_step: float = 1e-7
    symbolic: bool = False
    frequencies_hz: tuple[float, ...] = field(default=(), init=False, repr=False)

    def __post_init__(self) -> None:
        if not callable(self.function):
            raise DesignError("UserTE: function must be callable as function(t, xp)")
        if not (math.isfinite(self.max_frequency_hz) and self.max_frequency_hz > 0.0):
            raise DesignError(f"UserTE: max_frequency_hz={self.max_frequency_hz!r},"
                              " expected > 0 [Hz]")

    def value(self, t: Any, xp: Any = np) -> Any:
        """ε(t) [m] at time ``t`` [s]."""
        return self.function(t, xp)

    def rate(self, t: Any, xp: Any = np) -> Any:
        """ε̇(t) [m/s] at time ``t`` [s]."""
        if self.rate_function is not None:
            return self.rate_function(t, xp)
        d = self.rate_step
        return (self.function(t + d, xp) - self.function(t - d, xp)) * (0.5 / d)


@dataclass(frozen=True, kw_only=True)
class MeshOrderTE:
    """A TE in mesh orders of the pinion roll: ε(φ₁) = Σ_k A_k sin(k·N₁·φ₁ + φ_k).

    Positive ε is the gear ahead of its nominal position (more compression on the drive
    flank), as a displacement along the drive normal [m].

    Parameters
    ----------
    orders : tuple of int
        Mesh orders k >= 1.
    amplitudes_m : tuple of float
        A_k [m] (one per order).
    phases_rad : tuple of float
        φ_k [rad] (default zeros).
    """

    orders: tuple[int, ...]
    amplitudes_m: tuple[float, ...]
    phases_rad: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if any(isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1
               for k in self.orders):
            raise DesignError(f"mesh-order TE: orders={list(self.orders)}, expected whole"
                              " numbers >= 1")
        amps = _as_tuple("amplitudes_m", self.amplitudes_m) if self.orders else ()
        phases = (_as_tuple("phases_rad", self.phases_rad) if self.phases_rad
                  else (0.0,) * len(self.orders))
        if not (len(amps) == len(self.orders) == len(phases)):
            raise DesignError(f"mesh-order TE: {len(self.orders)} orders, {len(amps)}"
                              f" amplitudes, {len(phases)} phases: expected equal lengths")

    def value(self, roll: Any, pinion_teeth: int) -> Any:
        """ε [m] at pinion roll(s) φ₁ [rad] for N₁ = ``pinion_teeth``."""
        phases = self.phases_rad if self.phases_rad else (0.0,) * len(self.orders)
        out = np.zeros_like(np.asarray(roll, float))
        for k, a, p in zip(self.orders, self.amplitudes_m, phases, strict=True):
            out = out + a * np.sin(k * pinion_teeth * np.asarray(roll, float) + p)
        return out
