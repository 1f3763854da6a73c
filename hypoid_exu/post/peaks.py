"""Resonance peaks of a frequency response, to the solver's precision, not the grid's.

A grid of 1 Hz steps misses the top of a lightly damped resonance: the baseline's F_δ
peak near 206.5 Hz has a half-power width of about 8 Hz, and the grid's sample beside it
under-reports it by 22 %.  :func:`refine_peaks` starts from the grid's local maxima and
from the natural frequencies in the band (a peak may fall between two samples that both
look lower than a neighbour), and maximizes |H(f)| on each bracket with scipy's bounded
scalar minimizer; a bracket whose maximum is at its end holds no peak.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar
from scipy.signal import find_peaks

__all__ = ["refine_peaks"]

#: relative frequency tolerance of a refined peak
PEAK_TOL = 1e-7


def refine_peaks(magnitude: Callable[[float], float], freq_hz: NDArray[np.float64],
                 values: NDArray[np.float64], *, candidates_hz: Sequence[float] = (),
                 tol: float = PEAK_TOL) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Local maxima of ``magnitude`` over the band of ``freq_hz``.

    Parameters
    ----------
    magnitude : callable
        |H(f)| at one frequency [Hz] -> [unit of H].
    freq_hz : numpy.ndarray
        The increasing grid the response was sampled on [Hz].
    values : numpy.ndarray
        |H| on that grid.
    candidates_hz : sequence of float
        More places a peak may be, e.g. the natural frequencies [Hz].
    tol : float
        Relative tolerance of the peak frequency [-].

    Returns
    -------
    (peaks_hz, peak_values) : tuple of numpy.ndarray
        Increasing peak frequencies [Hz] and |H| there.
    """
    f = np.asarray(freq_hz, float)
    y = np.asarray(values, float)
    starts = [int(i) for i in find_peaks(y)[0]]
    for fc in candidates_hz:
        if f[0] < fc < f[-1]:
            starts.append(int(np.clip(np.searchsorted(f, fc), 1, f.size - 2)))
    found: list[tuple[float, float]] = []
    for i in sorted(set(starts)):
        lo, hi = f[max(i - 2, 0)], f[min(i + 2, f.size - 1)]
        res = minimize_scalar(lambda x: -magnitude(float(x)), bounds=(lo, hi), method="bounded",
                              options={"xatol": tol * hi})
        x = float(res.x)
        at_end = min(x - lo, hi - x) <= 4.0 * tol * hi and not (x <= f[0] or x >= f[-1])
        if at_end:
            continue  # rising toward a neighbour: no peak in this bracket
        if any(abs(x - g) <= 1e3 * tol * x for g, _ in found):
            continue  # the same peak from another start
        found.append((x, -float(res.fun)))
    found.sort()
    return (np.array([g for g, _ in found], float), np.array([v for _, v in found], float))
