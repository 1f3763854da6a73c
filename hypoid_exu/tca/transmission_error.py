"""Kinematic transmission error (eq. 11) and its unloaded envelope (docs/tca.md, step 7).

    e(φ1′) = (φ2′ − φ2*) − (N1/N2)(φ1′ − φ1*)          [rad]

One tooth pair gives e_0; pair k is the same curve shifted by one pinion pitch,
e_k(φ) = e_0(φ − 2πk/N1).  On the drive side the pinion concave flanks push the gear:
each pair keeps the gear from lagging behind its own contact position, so the gear sits
at the largest demand and the unloaded TE is max_k e_k (k = −3..3).  On the coast side
the pinion convex flanks hold the gear back (the contact normal is reversed), so the TE
is min_k e_k; eased-off coast flanks give a TE with its minimum at the mean position.

The single-pair curve is represented by a cubic Hermite spline through the solved
points with their exact slopes de/dφ1′ = dφ2′/dφ1′ − N1/N2 (from the contact tangent),
which is accurate to O(h⁴) between the nodes.

:func:`te_envelope` lets every pair touch on its whole solved range (the flanks continue
past the blank).  :func:`strict_envelope` applies the blank rule: a pair touches only
where its contact is on the tooth.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import brentq

from ..errors import ContactError
from ..units import DEG

__all__ = ["SIDE_SENSE", "SinglePairTE", "StrictEnvelope", "strict_envelope", "te_envelope",
           "transfer_point"]

#: envelope sense of each side: +1 the gear at the largest e_k (drive), −1 the smallest
SIDE_SENSE = {"drive": 1.0, "coast": -1.0}
#: two roll angles [rad] closer than this are the same point (an interval end)
_ROLL_TOL = 1e-12


def _sense(side: str) -> float:
    try:
        return SIDE_SENSE[side]
    except KeyError:
        raise ValueError(f"TE envelope: side={side!r}, expected 'drive' or 'coast'") from None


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
                pairs: int = 3, *, side: str = "drive"
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unloaded TE max_k e_0(roll − k·pitch) (drive) or min_k (coast), k = −pairs..pairs.

    Every pair touches on its whole solved range (extended flanks).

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
    side : {"drive", "coast"}
        Envelope sense: max over the pairs (drive) or min (coast).

    Returns
    -------
    envelope : ndarray, shape (n,)
        The unloaded TE [rad].
    curves : ndarray, shape (2·pairs+1, n)
        Each pair's TE [rad]; where a pair has no solved contact, −inf (drive) or +inf
        (coast), the value the envelope ignores.

    Raises
    ------
    ContactError
        If no pair covers some roll angle (a gap: the solved single-pair range is
        shorter than one pitch).
    """
    sense = _sense(side)
    spline = e0.spline
    ks = np.arange(-pairs, pairs + 1)
    curves = np.full((ks.size, roll.size), -sense * np.inf)
    lo, hi = e0.roll[0], e0.roll[-1]
    for i, k in enumerate(ks):
        shifted = roll - k * pitch
        ok = (shifted >= lo - 1e-12) & (shifted <= hi + 1e-12)
        curves[i, ok] = spline(np.clip(shifted[ok], lo, hi))
    env = curves.max(axis=0) if sense > 0 else curves.min(axis=0)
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


@dataclass(frozen=True, kw_only=True)
class StrictEnvelope:
    """The unloaded TE under the blank rule: a pair touches only where it is on the tooth.

    Attributes
    ----------
    roll : ndarray, shape (m,)
        Pinion roll from φ1* [rad], non-decreasing.  Where a pair enters or leaves the
        tooth the TE jumps: that roll appears twice, with the TE just before and just
        after it.
    te : ndarray, shape (m,)
        The strict unloaded TE [rad]; NaN where no pair is on the tooth.
    peak_to_peak : float or None
        max − min of the strict TE [rad] (the one-sided values at the jumps included);
        None if at some roll no pair is on the tooth (see ``gaps``).
    gaps : tuple of (float, float)
        Roll intervals [rad from φ1*] of the mesh cycle −pitch/2..+pitch/2 where no pair
        is on the tooth; empty when contact is continuous.
    """

    roll: NDArray[np.float64]
    te: NDArray[np.float64]
    peak_to_peak: float | None
    gaps: tuple[tuple[float, float], ...]


def _check_intervals(e0: SinglePairTE, on_tooth: Sequence[tuple[float, float]]
                     ) -> list[tuple[float, float]]:
    lo, hi = float(e0.roll[0]), float(e0.roll[-1])
    out = sorted((float(a), float(b)) for a, b in on_tooth)
    for a, b in out:
        if not (lo - _ROLL_TOL <= a <= b <= hi + _ROLL_TOL):
            raise ValueError(
                f"strict TE: on-tooth interval {a / DEG:+.4f}..{b / DEG:+.4f} deg is not an"
                f" interval inside the solved range {lo / DEG:+.4f}..{hi / DEG:+.4f} deg"
            )
    return out


def _crossings(e0: SinglePairTE, pitch: float, intervals: list[tuple[float, float]],
               max_shift: int) -> list[float]:
    """Rolls [rad] where pair 0 and pair m (m = 1..max_shift) have equal TE while both
    are on the tooth: the transfer points of the strict envelope."""
    spline = e0.spline
    nodes = np.asarray(e0.roll)
    out: list[float] = []
    for m in range(1, max_shift + 1):
        shift = m * pitch

        def diff(phi: float, shift: float = shift) -> float:
            return float(spline(phi) - spline(phi - shift))

        for a0, b0 in intervals:
            for a1, b1 in intervals:
                lo, hi = max(a0, a1 + shift), min(b0, b1 + shift)
                if not hi > lo:
                    continue
                inner = np.concatenate([nodes, nodes + shift])
                pts = np.unique(np.concatenate([[lo, hi], inner[(inner > lo) & (inner < hi)]]))
                vals = [diff(p) for p in pts]
                for p, q, fp, fq in zip(pts[:-1], pts[1:], vals[:-1], vals[1:], strict=True):
                    if fp == 0.0:
                        out.append(float(p))
                    elif fp * fq < 0.0:
                        out.append(float(brentq(diff, p, q, xtol=1e-14, rtol=1e-14)))
                if vals[-1] == 0.0:
                    out.append(float(pts[-1]))
    return out


def _cycle_gaps(intervals: list[tuple[float, float]], pitch: float, pairs: int
                ) -> tuple[tuple[float, float], ...]:
    """Parts of −pitch/2..+pitch/2 [rad] that no shifted on-tooth interval covers."""
    cover = sorted((a + k * pitch, b + k * pitch) for a, b in intervals
                   for k in range(-pairs - 1, pairs + 2))
    gaps: list[tuple[float, float]] = []
    at, end = -0.5 * pitch, 0.5 * pitch
    for a, b in cover:
        if a > at + _ROLL_TOL:
            gaps.append((at, min(a, end)))
        at = max(at, b)
        if at >= end:
            break
    if at < end - _ROLL_TOL:
        gaps.append((at, end))
    return tuple((a, b) for a, b in gaps if b > a + _ROLL_TOL)


def strict_envelope(e0: SinglePairTE, pitch: float, on_tooth: Sequence[tuple[float, float]],
                    roll: NDArray[np.float64], *, side: str = "drive", pairs: int = 3
                    ) -> StrictEnvelope:
    """Unloaded TE under the blank rule: the envelope over the pairs on the tooth.

    Pair k (the single-pair TE shifted by k pitches) takes part at a roll only where
    its contact is on the tooth, i.e. where roll − k·pitch lies in one of the closed
    ``on_tooth`` intervals; elsewhere it is absent.  The envelope is evaluated on
    ``roll`` and at every roll where it can have an extreme: where a pair enters or
    leaves (both one-sided values), where two pairs on the tooth cross, and at every
    stationary point of e_0, so ``peak_to_peak`` is the exact max − min.

    Parameters
    ----------
    e0 : SinglePairTE
        The single-pair TE.
    pitch : float
        Pinion angular pitch 2π/N1 [rad].
    on_tooth : sequence of (float, float)
        Closed roll intervals [rad from φ1*] where pair 0 is on the tooth, inside the
        solved range of ``e0``.
    roll : ndarray, shape (n,)
        Increasing pinion roll [rad from φ1*] spanning the range wanted (e.g. three mesh
        cycles).
    side : {"drive", "coast"}
        Envelope sense: max over the pairs (drive) or min (coast).
    pairs : int
        Neighbouring pairs on each side.

    Returns
    -------
    StrictEnvelope
        The strict TE [rad] over ``roll`` with the jumps, its peak-to-peak [rad] (None
        if there is a gap in contact) and the gaps [rad].
    """
    sense = _sense(side)
    intervals = _check_intervals(e0, on_tooth)
    spline = e0.spline
    first, last = float(roll[0]), float(roll[-1])
    ks = np.arange(-pairs, pairs + 1)
    special = [p for a, b in intervals for p in (a, b)]
    special += _crossings(e0, pitch, intervals, 2 * pairs)
    stationary = spline.derivative().roots(extrapolate=False)
    special += [float(v) for v in np.asarray(stationary, float) if np.isfinite(v)]
    extra = np.array([p + k * pitch for p in special for k in ks]) if special else np.empty(0)
    extra = extra[(extra > first) & (extra < last)]
    cand = np.unique(np.concatenate([np.asarray(roll, float), extra]))
    cand = cand[np.concatenate([[True], np.diff(cand) > _ROLL_TOL])]
    shifted = cand[None, :] - ks[:, None] * pitch
    left = np.zeros(shifted.shape, bool)
    right = np.zeros(shifted.shape, bool)
    for a, b in intervals:
        left |= (shifted > a + _ROLL_TOL) & (shifted <= b + _ROLL_TOL)
        right |= (shifted >= a - _ROLL_TOL) & (shifted < b - _ROLL_TOL)
    values = sense * spline(np.clip(shifted, e0.roll[0], e0.roll[-1]))

    def side_value(mask: NDArray[np.bool_]) -> NDArray[np.float64]:
        best = np.where(mask, values, -np.inf).max(axis=0)
        return np.where(np.isfinite(best), sense * best, np.nan)

    te_left, te_right = side_value(left), side_value(right)
    rolls: list[float] = []
    tes: list[float] = []
    for i, t in enumerate(cand):
        # one point where the same pairs touch on both sides, two at a jump
        if i > 0:
            rolls.append(float(t))
            tes.append(float(te_left[i]))
        if i == 0 or (i < cand.size - 1 and not np.array_equal(left[:, i], right[:, i])):
            rolls.append(float(t))
            tes.append(float(te_right[i]))
    te_arr = np.array(tes)
    gaps = _cycle_gaps(intervals, pitch, pairs)
    pp = None if gaps or np.any(np.isnan(te_arr)) else float(te_arr.max() - te_arr.min())
    return StrictEnvelope(roll=np.array(rolls), te=te_arr, peak_to_peak=pp, gaps=gaps)
