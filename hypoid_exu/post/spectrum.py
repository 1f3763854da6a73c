"""Spectra of steady-state time histories (numpy only).

With coherent sampling — the window holds a whole number of excitation periods and a
whole number of samples per period — the rectangular-window DFT is exact for the
excitation line and for all its harmonics, with no leakage.  :func:`harmonic_phasor`
checks coherence and refuses otherwise; :func:`amplitude_spectrum` offers a Hann window
(amplitude-corrected) for non-coherent records.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from ..results import Axes, Result

__all__ = ["Spectrum", "amplitude_spectrum", "harmonic_phasor", "steady_residual"]


@dataclass(frozen=True, kw_only=True)
class Spectrum(Result):
    """Single-sided amplitude spectrum: x(t) ≈ Σ |X_k| cos(2π f_k t + arg X_k).

    Parameters
    ----------
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    phasor : numpy.ndarray
        Complex amplitudes X_k, (n_freq,) or (n_sig, n_freq) [unit of x].
    window : str
        "rect" or "hann".
    """

    freq_hz: NDArray[np.float64]
    phasor: NDArray[np.complex128]
    window: str

    @property
    def amplitude(self) -> NDArray[np.float64]:
        """|X_k| [unit of x]."""
        return np.abs(self.phasor)

    def to_dict(self) -> dict[str, Any]:
        """JSON form: frequencies, amplitudes, window."""
        return {"freq_hz": self.freq_hz.tolist(), "amplitude": self.amplitude.tolist(),
                "window": self.window}

    def plot(self, ax: Axes | None = None) -> Axes:
        """The amplitude spectrum."""
        from ..plotting.results import plot_spectrum

        return plot_spectrum(self, ax=ax)


def _uniform(t: NDArray[np.float64]) -> float:
    t = np.asarray(t, float)
    if t.ndim != 1 or t.size < 4:
        raise SimulationError("spectrum: need a 1-D time vector with >= 4 samples")
    dt = np.diff(t)
    h = float(np.mean(dt))
    if np.max(np.abs(dt - h)) > 1e-6 * h:
        raise SimulationError("spectrum: samples are not uniformly spaced")
    return h


def harmonic_phasor(t: NDArray[np.float64], x: NDArray[np.float64], freq_hz: float, *,
                    coherence_tol: float = 1e-6) -> NDArray[np.complex128]:
    """Complex amplitude X of x(t) at ``freq_hz`` (x ≈ Re(X e^{iωt}), t absolute).

    Parameters
    ----------
    t : numpy.ndarray
        Uniform sample times [s] spanning a whole number of periods (N samples, N·h·f
        integer within ``coherence_tol``).
    x : numpy.ndarray
        Samples, (n,) or (n_sig, n) [any unit].
    freq_hz : float
        Line frequency [Hz].
    coherence_tol : float
        Relative tolerance on the whole number of periods [-].

    Returns
    -------
    complex or numpy.ndarray
        X [unit of x], one per signal.
    """
    h = _uniform(t)
    n = len(t)
    cycles = n * h * freq_hz
    if abs(cycles - round(cycles)) > coherence_tol * max(1.0, cycles) or round(cycles) < 1:
        raise SimulationError(
            f"spectrum: the window of {n} samples × {h:.6g} s holds {cycles:.6f} periods of"
            f" {freq_hz:g} Hz; coherent sampling needs a whole number")
    e: NDArray[np.complex128] = np.exp(-2j * math.pi * freq_hz * np.asarray(t, float))
    phasor: NDArray[np.complex128] = (2.0 / n) * (np.asarray(x, float) @ e)
    return phasor


def steady_residual(t: NDArray[np.float64], x: NDArray[np.float64],
                    freq_hz: float) -> float:
    """RMS of x minus its mean and its ``freq_hz`` line, over the line amplitude [-].

    0 for a pure steady sinusoid; transients, drift and harmonics raise it.

    Parameters
    ----------
    t : numpy.ndarray
        Uniform sample times [s], a whole number of periods.
    x : numpy.ndarray
        Samples (n,) [any unit].
    freq_hz : float
        Line frequency [Hz].

    Returns
    -------
    float
        The residual [-] (inf for a zero line).
    """
    ph = harmonic_phasor(t, x, freq_hz)
    fit = np.real(ph * np.exp(2j * math.pi * freq_hz * np.asarray(t)))
    res = np.asarray(x, float) - np.mean(x) - fit
    amp = abs(ph)
    return float(np.sqrt(np.mean(res**2)) / amp) if amp > 0 else math.inf


def amplitude_spectrum(t: NDArray[np.float64], x: NDArray[np.float64], *,
                       window: str = "rect") -> Spectrum:
    """Single-sided spectrum of x over the record ("rect" or amplitude-corrected "hann").

    Parameters
    ----------
    t : numpy.ndarray
        Uniform sample times [s].
    x : numpy.ndarray
        Samples, (n,) or (n_sig, n) [any unit].
    window : str
        "rect" or "hann".

    Returns
    -------
    Spectrum
        Phases relative to absolute time.
    """
    h = _uniform(t)
    x = np.asarray(x, float)
    n = x.shape[-1]
    if window == "rect":
        w = np.ones(n)
    elif window == "hann":
        w = np.hanning(n)
    else:
        raise SimulationError(f"spectrum: {window=}, expected 'rect' or 'hann'")
    xf = np.fft.rfft((x - x.mean(axis=-1, keepdims=True)) * w, axis=-1) * (2.0 / w.sum())
    f = np.fft.rfftfreq(n, h).astype(np.float64, copy=False)
    # rfft is relative to t[0]; shift the phase to absolute time
    xf = xf * np.exp(-2j * math.pi * f * t[0])
    return Spectrum(freq_hz=f, phasor=xf, window=window)
