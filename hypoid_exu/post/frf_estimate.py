"""FRF estimation from time data with scipy's spectral estimators (H1 = P_xy / P_xx).

For a periodic multi-sine excitation recorded in steady state, Welch segments of
exactly one period with a rectangular window put every excitation line on a DFT bin,
so the H1 estimate is free of leakage; the coherence tells whether the record is
steady and noise-free (≈ 1 at the lines).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from ..results import Axes, Result

__all__ = ["FRFEstimate", "estimate_frf", "peak_comparison"]


@dataclass(frozen=True, kw_only=True)
class FRFEstimate(Result):
    """H1 estimate of y/x at the excitation lines.

    Parameters
    ----------
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    h1 : numpy.ndarray
        H1 = P_yx/P_xx [unit of y / unit of x].
    coherence : numpy.ndarray
        Ordinary coherence [-].
    n_segments : int
        Number of averaged segments.
    segment_s : float
        Segment length [s].
    """

    freq_hz: NDArray[np.float64]
    h1: NDArray[np.complex128]
    coherence: NDArray[np.float64]
    n_segments: int
    segment_s: float

    def to_dict(self) -> dict[str, Any]:
        """JSON form: frequencies, |H1|, coherence, segments."""
        return {"freq_hz": self.freq_hz.tolist(), "h1_abs": np.abs(self.h1).tolist(),
                "coherence": self.coherence.tolist(), "n_segments": self.n_segments}

    def plot(self, ax: Axes | None = None) -> Axes:
        """|H1| over frequency."""
        from ..plotting.results import plot_frf_estimate_result

        return plot_frf_estimate_result(self, ax=ax)


def estimate_frf(time: NDArray[np.float64], x: NDArray[np.float64], y: NDArray[np.float64],
                 *, segment_s: float, lines_hz: NDArray[np.float64] | None = None,
                 window: str = "boxcar") -> FRFEstimate:
    """H1 = P_yx/P_xx with ``scipy.signal.csd``/``welch`` on segments of ``segment_s`` [s].

    Parameters
    ----------
    time : numpy.ndarray
        Uniform sample times [s].
    x, y : numpy.ndarray
        Input and output samples [any units].
    segment_s : float
        Segment length [s], a whole number of samples.
    lines_hz : numpy.ndarray, optional
        Return the estimate only at these frequencies [Hz] (nearest bins).
    window : str
        scipy window of the segments.

    Returns
    -------
    FRFEstimate
    """
    from scipy import signal

    t = np.asarray(time, float)
    dt = float(np.mean(np.diff(t)))
    if np.max(np.abs(np.diff(t) - dt)) > 1e-6 * dt:
        raise SimulationError("FRF estimate: samples are not uniformly spaced")
    nper = int(round(segment_s / dt))
    if abs(nper * dt - segment_s) > 1e-6 * segment_s:
        raise SimulationError(f"FRF estimate: segment {segment_s} s is not a whole number of"
                              f" samples of {dt:.6g} s")
    nseg = len(t) // nper
    if nseg < 1:
        raise SimulationError(f"FRF estimate: record {len(t) * dt:.3g} s shorter than one"
                              f" segment ({segment_s} s)")
    n = nseg * nper
    xs, ys = np.asarray(x, float)[-n:], np.asarray(y, float)[-n:]
    fs = 1.0 / dt
    kw = dict(fs=fs, window=window, nperseg=nper, noverlap=0, detrend="constant")
    f, pxx = signal.welch(xs, **kw)
    _, pyy = signal.welch(ys, **kw)
    _, pxy = signal.csd(xs, ys, **kw)  # conj(X)·Y
    h1 = pxy / pxx
    coh = np.abs(pxy) ** 2 / (pxx * pyy)
    if lines_hz is not None:
        idx = np.round(np.asarray(lines_hz, float) * segment_s).astype(int)
        f, h1, coh = f[idx], h1[idx], coh[idx]
    return FRFEstimate(freq_hz=f, h1=h1, coherence=coh, n_segments=nseg, segment_s=segment_s)


def peak_comparison(estimate: FRFEstimate, reference: NDArray[np.complex128],
                    peaks_hz: NDArray[np.float64]) -> list[dict[str, float]]:
    """|H1| vs |reference| (same frequencies as ``estimate``) at the lines nearest the peaks.

    Parameters
    ----------
    estimate : FRFEstimate
        The estimate.
    reference : numpy.ndarray
        Reference FRF at ``estimate.freq_hz`` [same unit as H1].
    peaks_hz : numpy.ndarray
        Peak frequencies [Hz].

    Returns
    -------
    list of dict
        Per peak: ``peak_hz``, ``line_hz`` [Hz], ``estimate_abs``, ``reference_abs``,
        ``relative_error`` [-], ``phase_error_deg`` [deg], ``coherence`` [-].
    """
    out = []
    for fp in np.atleast_1d(peaks_hz):
        i = int(np.argmin(np.abs(estimate.freq_hz - fp)))
        a, r = abs(estimate.h1[i]), abs(reference[i])
        ph = float(np.degrees(np.angle(estimate.h1[i] / reference[i])))
        out.append({"peak_hz": float(fp), "line_hz": float(estimate.freq_hz[i]),
                    "estimate_abs": float(a), "reference_abs": float(r),
                    "relative_error": float(a / r - 1.0), "phase_error_deg": ph,
                    "coherence": float(estimate.coherence[i])})
    return out
