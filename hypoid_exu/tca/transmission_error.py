"""Kinematic transmission error (eq. 11) and its unloaded envelope (docs/tca.md, step 7).

    e(φ1′) = (φ2′ − φ2*) − (N1/N2)(φ1′ − φ1*)          [rad]

One tooth pair gives e_0; pair k is the same curve shifted by one pinion pitch,
e_k(φ) = e_0(φ − 2πk/N1).  The driven gear is pushed by whichever pair demands the
largest gear advance, so the unloaded TE is max_k e_k (k = −3..3).

The single-pair curve is represented by a cubic Hermite spline through the solved
points with their exact slopes de/dφ1′ = dφ2′/dφ1′ − N1/N2 (from the contact tangent),
which is accurate to O(h⁴) between the nodes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import brentq

from ..errors import ContactError
from ..units import DEG

__all__ = ["SinglePairTE", "te_envelope", "transfer_point"]


@dataclass(frozen=True, kw_only=True)
class SinglePairTE:
    """e_0 on its solved range: roll [rad] relative to φ1*, TE [rad], slope [-].

    ``roll`` must increase; ``slope`` is de_0/dφ1′ at each node.
    """

    roll: NDArray[np.float64]
    te: NDArray[np.float64]
    slope: NDArray[np.float64]

    def __post_init__(self) -> None:
        if self.roll.size < 2 or np.any(np.diff(self.roll) <= 0.0):
            raise ContactError("TE: the single-pair curve needs >= 2 increasing roll angles")
        if not (np.all(np.isfinite(self.te)) and np.all(np.isfinite(self.slope))):
            raise ContactError("TE: non-finite transmission error on the solved path")

    @property
    def spline(self) -> CubicHermiteSpline:
        """The cubic Hermite spline through the nodes (NaN outside the solved range)."""
        return CubicHermiteSpline(self.roll, self.te, self.slope, extrapolate=False)

    def covers(self, roll: float) -> bool:
        """True if ``roll`` [rad from φ1*] lies in the solved range (to 1e-12 rad)."""
        return bool(self.roll[0] - 1e-12 <= roll <= self.roll[-1] + 1e-12)


def te_envelope(e0: SinglePairTE, pitch: float, roll: NDArray[np.float64],
                pairs: int = 3) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unloaded TE max_k e_0(roll − k·pitch), k = −pairs..pairs.

    Parameters
    ----------
    e0 : SinglePairTE
        The single-pair TE.
    pitch : float
        Pinion angular pitch 2π/N1 [rad].
    roll : ndarray, shape (n,)
        Pinion roll from φ1* [rad].
    pairs : int
        Neighbouring pairs on each side.

    Returns
    -------
    envelope : ndarray, shape (n,)
        The unloaded TE [rad].
    curves : ndarray, shape (2·pairs+1, n)
        Each pair's TE [rad], −inf where the pair has no solved contact.

    Raises
    ------
    ContactError
        If no pair covers some roll angle (a gap: the solved single-pair range is
        shorter than one pitch).
    """
    spline = e0.spline
    ks = np.arange(-pairs, pairs + 1)
    curves = np.full((ks.size, roll.size), -np.inf)
    lo, hi = e0.roll[0], e0.roll[-1]
    for i, k in enumerate(ks):
        shifted = roll - k * pitch
        ok = (shifted >= lo - 1e-12) & (shifted <= hi + 1e-12)
        curves[i, ok] = spline(np.clip(shifted[ok], lo, hi))
    env = curves.max(axis=0)
    bad = ~np.isfinite(env)
    if np.any(bad):
        where = float(roll[np.argmax(bad)]) / DEG
        raise ContactError(
            f"TE: no tooth pair in contact at pinion roll {where:+.3f} deg from the mean"
            " position (the single-pair contact covers less than one pitch)"
        )
    return env, curves


def transfer_point(e0: SinglePairTE, pitch: float, side: int) -> float:
    """Roll angle where pair 0 hands over to pair ``side``.

    Solves e_0(φ) = e_0(φ − side·pitch) near φ = side·pitch/2.

    Parameters
    ----------
    e0 : SinglePairTE
        The single-pair TE.
    pitch : float
        Pinion angular pitch 2π/N1 [rad].
    side : {+1, −1}
        The next or the previous pair.

    Returns
    -------
    float
        The transfer point [rad] from φ1*.

    Raises
    ------
    ContactError
        If the solved range is shorter than one pitch or the curves do not cross.
    """
    spline = e0.spline
    lo, hi = e0.roll[0], e0.roll[-1]
    if side > 0:
        a, b = max(lo + pitch, 0.0), min(hi, 1.5 * pitch)
    else:
        a, b = max(lo, -1.5 * pitch), min(hi - pitch, 0.0)
    if not b > a:
        raise ContactError(
            f"TE: the single-pair contact (roll {lo / DEG:+.2f}..{hi / DEG:+.2f} deg) is"
            f" shorter than one pitch ({pitch / DEG:.2f} deg): no transfer point"
        )

    def diff(phi: float) -> float:
        return float(spline(phi) - spline(phi - side * pitch))

    fa, fb = diff(a), diff(b)
    if not (math.isfinite(fa) and math.isfinite(fb)) or fa * fb > 0.0:
        raise ContactError(
            f"TE: no transfer to the {'next' if side > 0 else 'previous'} pair between"
            f" {a / DEG:+.2f} and {b / DEG:+.2f} deg from the mean position"
        )
    return float(brentq(diff, a, b, xtol=1e-14, rtol=1e-14))
