"""The mesh force law and the transmission-error excitation ε(t), pure numpy.

The law is written once and evaluated three ways: with numpy arrays (post-processing,
tests), inside a Python user function of the Exudyn connector, and recorded as a symbolic
expression that Exudyn evaluates in C++ (``xp = exudyn.symbolic``).  Every function
therefore takes the math namespace ``xp`` that provides ``sin``/``cos`` (numpy and
``exudyn.symbolic`` both do) and uses only arithmetic otherwise — no Python ``if`` on
values (it would be frozen when a symbolic function is recorded).

Convention (dynamics.md §10, hypoid_exu.linear.frf): mesh energy ½K_m(δ + ε)², δ = vᵀq,

    F_δ = K_m (δ + ε) + C_m (δ̇ + ε̇)                      [N]

and the generalised mesh force on the coordinates is −F_δ v.  A connector splits the law
into its tangent part (constant matrices K_m v vᵀ, C_m v vᵀ, which the solver's Jacobian
and Exudyn's linearization see) and the remainder :meth:`LinearMeshForceLaw.residual_force`
(here K_m ε + C_m ε̇) that its user function applies.  A nonlinear law (backlash,
time-varying stiffness) keeps this interface: tangent matrices at the operating point
and a residual that depends on δ, δ̇, ε, ε̇ and t.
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
    "LinearMeshForceLaw",
    "TEExcitation",
    "HarmonicTE",
    "SampledTE",
    "UserTE",
    "multisine_te",
    "sampled_on_grid",
]


@dataclass(frozen=True, kw_only=True)
class LinearMeshForceLaw:
    """F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇): the linear, time-invariant mesh spring of eq. 30."""

    stiffness: float  # K_m [N/m]
    damping: float = 0.0  # C_m [N s/m]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.stiffness) and self.stiffness > 0.0):
            raise DesignError(f"mesh force law: stiffness={self.stiffness!r}, expected > 0 [N/m]")
        if not (math.isfinite(self.damping) and self.damping >= 0.0):
            raise DesignError(f"mesh force law: damping={self.damping!r}, expected >= 0 [N s/m]")

    @property
    def tangent_stiffness(self) -> float:
        """∂F/∂δ [N/m] (constant for this law)."""
        return self.stiffness

    @property
    def tangent_damping(self) -> float:
        """∂F/∂δ̇ [N s/m]."""
        return self.damping

    def force(self, delta: Any, delta_rate: Any, te: Any, te_rate: Any) -> Any:
        """Mesh force F_δ [N] from δ [m], δ̇ [m/s], ε [m], ε̇ [m/s] (arrays or symbols)."""
        return self.stiffness * (delta + te) + self.damping * (delta_rate + te_rate)

    def residual_force(self, delta: Any, delta_rate: Any, te: Any, te_rate: Any) -> Any:
        """F_δ − K_t δ − C_t δ̇ [N]: the part a connector with tangent matrices must add."""
        return self.stiffness * te + self.damping * te_rate

    def excitation_residual(self, excitation: TEExcitation, t: Any, xp: Any = np, *,
                            scale: float = 1.0) -> Any:
        """scale·residual_force at ε(t), ε̇(t), for a law whose residual is linear in ε.

        Evaluated through :meth:`TEExcitation.linear_combination`, i.e. one sine per
        harmonic (the form the connector's user functions use) [N].
        """
        return excitation.linear_combination(t, xp, scale * self.stiffness,
                                             scale * self.damping)


class TEExcitation(ABC):
    """Transmission error ε(t) [m] and its rate ε̇(t) [m/s].

    ``value(t, xp)``/``rate(t, xp)`` accept a float or array ``t`` [s] with ``xp=numpy``,
    or a symbolic ``t`` with ``xp=exudyn.symbolic`` when :attr:`symbolic` is True.
    """

    symbolic: bool = True

    @abstractmethod
    def value(self, t: Any, xp: Any = np) -> Any:
        """ε(t) [m]."""

    @abstractmethod
    def rate(self, t: Any, xp: Any = np) -> Any:
        """ε̇(t) [m/s]."""

    def linear_combination(self, t: Any, xp: Any, c_value: float, c_rate: float) -> Any:
        """c_value·ε(t) + c_rate·ε̇(t)."""
        return c_value * self.value(t, xp) + c_rate * self.rate(t, xp)

    @property
    @abstractmethod
    def max_frequency_hz(self) -> float:
        """Highest frequency the excitation contains [Hz] (drives the step choice)."""

    @property
    def frequencies_hz(self) -> tuple[float, ...]:
        """Discrete excitation frequencies [Hz] (empty for non-harmonic signals)."""
        return ()


def _as_tuple(name: str, values: Any) -> tuple[float, ...]:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise DesignError(f"TE excitation: {name}={values!r}, expected finite numbers")
    return tuple(float(a) for a in arr)


@dataclass(frozen=True, kw_only=True)
class HarmonicTE(TEExcitation):
    """ε(t) = Σ_k A_k sin(2π f_k t + φ_k): one or several harmonics."""

    frequencies: tuple[float, ...]  # f_k [Hz], > 0
    amplitudes: tuple[float, ...]  # A_k [m], > 0 (one value is broadcast)
    phases: tuple[float, ...] = field(default=())  # φ_k [rad], default 0
    symbolic: bool = field(default=True, init=False)

    def __post_init__(self) -> None:
        f = _as_tuple("frequencies", self.frequencies)
        a = _as_tuple("amplitudes", self.amplitudes)
        p = _as_tuple("phases", self.phases) if len(self.phases) else (0.0,) * len(f)
        if len(a) == 1:
            a = a * len(f)
        if any(x <= 0.0 for x in f):
            raise DesignError(f"TE excitation: frequencies={f}, expected > 0 [Hz]")
        if any(x <= 0.0 for x in a):
            raise DesignError(f"TE excitation: amplitudes={a}, expected > 0 [m]")
        if not (len(a) == len(f) == len(p)):
            raise DesignError(f"TE excitation: {len(f)} frequencies, {len(a)} amplitudes and"
                              f" {len(p)} phases: expected equal lengths")
        object.__setattr__(self, "frequencies", f)
        object.__setattr__(self, "amplitudes", a)
        object.__setattr__(self, "phases", p)

    def value(self, t: Any, xp: Any = np) -> Any:
        out = 0.0
        for f, a, p in zip(self.frequencies, self.amplitudes, self.phases, strict=True):
            out = out + a * xp.sin(2.0 * math.pi * f * t + p)
        return out

    def rate(self, t: Any, xp: Any = np) -> Any:
        out = 0.0
        for f, a, p in zip(self.frequencies, self.amplitudes, self.phases, strict=True):
            w = 2.0 * math.pi * f
            out = out + a * w * xp.cos(w * t + p)
        return out

    def linear_combination(self, t: Any, xp: Any, c_value: float, c_rate: float) -> Any:
        """c_value·ε + c_rate·ε̇ = Σ_k A_k ρ_k sin(ω_k t + φ_k + ψ_k): one sine per line."""
        out = 0.0
        for f, a, p in zip(self.frequencies, self.amplitudes, self.phases, strict=True):
            w = 2.0 * math.pi * f
            rho = math.hypot(c_value, c_rate * w)
            psi = math.atan2(c_rate * w, c_value)
            out = out + (a * rho) * xp.sin(w * t + (p + psi))
        return out

    @property
    def max_frequency_hz(self) -> float:
        return max(self.frequencies)

    @property
    def frequencies_hz(self) -> tuple[float, ...]:
        return self.frequencies

    def phasor(self, freq_hz: float) -> complex:
        """Complex amplitude of ε at ``freq_hz`` in the e^{iωt} convention [m]."""
        for f, a, p in zip(self.frequencies, self.amplitudes, self.phases, strict=True):
            if f == freq_hz:
                return complex(a * np.exp(1j * (p - math.pi / 2.0)))
        raise DesignError(f"TE excitation: {freq_hz=} is not one of {self.frequencies}")


def multisine_te(f_min_hz: float, f_max_hz: float, *, resolution_hz: float,
                 rms_m: float) -> HarmonicTE:
    """Schroeder-phased multi-sine on the grid k·resolution in [f_min, f_max].

    All lines have equal amplitude, scaled so that the signal has the given RMS [m].  The
    signal is periodic with period 1/resolution [s].
    """
    if not (0.0 < f_min_hz < f_max_hz):
        raise DesignError(f"multisine: band {f_min_hz}:{f_max_hz} Hz, expected 0 < min < max")
    if not resolution_hz > 0.0:
        raise DesignError(f"multisine: {resolution_hz=}, expected > 0 [Hz]")
    if not rms_m > 0.0:
        raise DesignError(f"multisine: {rms_m=}, expected > 0 [m]")
    k = np.arange(math.ceil(f_min_hz / resolution_hz), math.floor(f_max_hz / resolution_hz) + 1)
    n = k.size
    if n < 2:
        raise DesignError(f"multisine: band {f_min_hz}:{f_max_hz} Hz holds < 2 lines at"
                          f" {resolution_hz} Hz")
    amp = rms_m * math.sqrt(2.0 / n)
    phases = -np.pi * np.arange(n) * (np.arange(n) + 1) / n  # Schroeder: low crest factor
    return HarmonicTE(frequencies=tuple(k * resolution_hz), amplitudes=(amp,),
                      phases=tuple(np.mod(phases, 2 * np.pi)))


@dataclass(frozen=True, kw_only=True)
class SampledTE(TEExcitation):
    """ε(t) sampled on a uniform grid t_i = start + i·time_step, linearly interpolated.

    ``rates`` (optional, same length) are samples of ε̇, interpolated the same way; without
    them ε̇ is the slope of the interpolation.  With ``periodic=True`` the samples are one
    period (length·time_step) repeated forever; otherwise ε holds its end values outside
    the grid.  Numpy only (no symbolic form): use it with the Python connector.
    """

    time_step: float  # [s]
    values: NDArray[np.float64]  # [m]
    rates: NDArray[np.float64] | None = None  # [m/s]
    start: float = 0.0  # [s]
    periodic: bool = False
    max_frequency: float | None = None  # [Hz], default the Nyquist frequency of the grid
    symbolic: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        v = np.asarray(self.values, dtype=float).ravel()
        if v.size < 2 or not np.all(np.isfinite(v)):
            raise DesignError("SampledTE: values must hold >= 2 finite samples [m]")
        if not (math.isfinite(self.time_step) and self.time_step > 0.0):
            raise DesignError(f"SampledTE: time_step={self.time_step!r}, expected > 0 [s]")
        object.__setattr__(self, "values", v)
        if self.rates is not None:
            r = np.asarray(self.rates, dtype=float).ravel()
            if r.shape != v.shape or not np.all(np.isfinite(r)):
                raise DesignError("SampledTE: rates must be finite, one per value [m/s]")
            object.__setattr__(self, "rates", r)
        if self.periodic:  # close the period for interpolation
            object.__setattr__(self, "_v", np.append(v, v[0]))
            r = self.rates
            object.__setattr__(self, "_r", None if r is None else np.append(r, r[0]))
        else:
            object.__setattr__(self, "_v", v)
            object.__setattr__(self, "_r", self.rates)
        object.__setattr__(self, "_grid", self.start + self.time_step * np.arange(
            self._v.size))

    def _local(self, t: Any) -> Any:
        if not self.periodic:
            return t
        period = self.time_step * self.values.size
        return self.start + np.mod(np.asarray(t, float) - self.start, period)

    def value(self, t: Any, xp: Any = np) -> Any:
        out = np.interp(self._local(t), self._grid, self._v)
        return float(out) if np.ndim(out) == 0 else out

    def rate(self, t: Any, xp: Any = np) -> Any:
        tl = np.asarray(self._local(t), float)
        if self._r is not None:
            out = np.interp(tl, self._grid, self._r)
            return float(out) if np.ndim(out) == 0 else out
        slope = np.diff(self._v) / self.time_step
        i = np.clip(np.floor((tl - self.start) / self.time_step), 0,
                    slope.size - 1).astype(int)
        inside = (tl >= self.start) & (tl <= self._grid[-1])
        out = np.where(inside, slope[i], 0.0)
        return float(out) if np.ndim(out) == 0 else out

    @property
    def max_frequency_hz(self) -> float:
        return self.max_frequency or 0.5 / self.time_step  # Nyquist of the samples


def sampled_on_grid(excitation: TEExcitation, *, time_step: float, period: float
                    ) -> SampledTE:
    """A periodic excitation tabulated on a step grid (one period, exact ε and ε̇ samples).

    Used to run a many-line multi-sine at the cost of one table look-up per call.
    """
    n = int(round(period / time_step))
    if n < 2 or abs(n * time_step - period) > 1e-9 * period:
        raise DesignError(f"sampled_on_grid: period {period} s is not a whole number of steps"
                          f" of {time_step} s")
    values = rates = None
    if isinstance(excitation, HarmonicTE):
        k = np.asarray(excitation.frequencies) * period
        if np.allclose(k, np.round(k), rtol=0, atol=1e-9) and k.max() < n / 2:
            # lines on the period's DFT grid: one inverse FFT instead of n·lines sines
            spec = np.zeros(n // 2 + 1, complex)
            ph = np.asarray(excitation.amplitudes) * np.exp(
                1j * (np.asarray(excitation.phases) - math.pi / 2))
            ki = np.round(k).astype(int)
            np.add.at(spec, ki, ph * n / 2)
            values = np.fft.irfft(spec, n)
            rates = np.fft.irfft(spec * 2j * math.pi * np.arange(spec.size) / period, n)
    if values is None:
        t = time_step * np.arange(n)
        values, rates = excitation.value(t), excitation.rate(t)
    return SampledTE(time_step=time_step, values=values, rates=rates,
                     periodic=True, max_frequency=excitation.max_frequency_hz)


@dataclass(frozen=True, kw_only=True)
class UserTE(TEExcitation):
    """ε(t) from a user function ``function(t, xp) -> ε [m]``.

    ``rate(t, xp)`` defaults to a central difference with ``rate_step`` [s].  Set
    ``symbolic=True`` only if ``function`` uses nothing but arithmetic and ``xp``
    functions (then it can be recorded for the symbolic connector).
    """

    function: Callable[[Any, Any], Any]
    max_frequency: float  # [Hz], the highest frequency the signal contains
    rate_function: Callable[[Any, Any], Any] | None = None
    rate_step: float = 1e-7  # [s]
    symbolic: bool = False

    def __post_init__(self) -> None:
        if not callable(self.function):
            raise DesignError("UserTE: function must be callable as function(t, xp)")
        if not (math.isfinite(self.max_frequency) and self.max_frequency > 0.0):
            raise DesignError(f"UserTE: max_frequency={self.max_frequency!r}, expected > 0 [Hz]")

    def value(self, t: Any, xp: Any = np) -> Any:
        return self.function(t, xp)

    def rate(self, t: Any, xp: Any = np) -> Any:
        if self.rate_function is not None:
            return self.rate_function(t, xp)
        d = self.rate_step
        return (self.function(t + d, xp) - self.function(t - d, xp)) * (0.5 / d)

    @property
    def max_frequency_hz(self) -> float:
        return self.max_frequency
