"""The paper's claims on its parametric studies (Figs 9-13), checked on a study's numbers.

Each claim of the paper's discussion becomes a :class:`Trend`: the numbers of our study
that the claim is about, whether each follows it, and a verdict.

Spiral angle (Figs 9-12), changes per 5° of β₁ as the compound rate between the first
and the last angle, ``(y_last / y_first) ** (5° / (β_last − β_first)) − 1``; a value
*follows* a rise or fall only if it moves that way at every step between the angles:

* Fig. 9, natural frequencies: "a uniform softening of the system modes ... the critical
  modes were lowered by approximately 10 %/5° increase in β₁" — each critical mode
  lowered, by 10 % ± :data:`ABOUT` of it per 5°.
* Fig. 9, F_δ peaks: "for mode 12 ... the amplitude response reduces with increasing β₁;
  the higher mode 14 ... becomes more sensitive to higher β₁" — the peak of the lower of
  the two critical modes with the largest T_r falls, that of the higher one rises.
* Fig. 10, pinion axial bearing force: "a systematic increase ... over a broad frequency
  range" — the peak at every critical mode rises, and the force rises at a share
  :data:`BROAD` or more of the frequencies.
* Fig. 11, G(1) x-wy: "a frequency-wide uniform reduction in amplitude" — the peak at
  every critical mode falls, and the curve falls at a share :data:`BROAD` or more of
  the frequencies.
* Fig. 12, G(1) y-wy: "a trend similar to F_δ" — its peak at each critical mode moves
  the way our F_δ peak moves.

Drive vs coast (Fig. 13): "the drive operating condition actually produces a higher
amplitude of peak response for the highest resonance frequency shown, but lower levels
for other resonance frequencies when compared with the response of the coast condition"
— at the critical modes that both cases have, drive's F_δ peak above coast's at the
highest, below at the others; the change is drive / coast − 1.

Peaks: the largest magnitude on the study's frequency grid within ± :data:`PEAK_BAND` of
the case's natural frequency of the mode, refined between the grid's samples
(:func:`peak_near`).

Verdicts: "reproduced" when every value follows the claim (and the share, where the
claim has one, is at least :data:`BROAD`); "not reproduced" when no value follows it
(and the share is below :data:`NARROW`); "partly" otherwise.  For the natural
frequencies a value lowered by another amount than about 10 % counts towards "partly"
(the direction holds), not towards "reproduced".
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..units import DEG

if TYPE_CHECKING:  # the study's result offers its trends (SweepResult.trends), so its
    # module imports this one when asked; this one needs the result's types only
    from .parametric import SweepCase, SweepResult

__all__ = ["TrendValue", "Trend", "parametric_trends", "peak_near", "rate_per_step",
           "PEAK_BAND", "ABOUT", "BROAD", "NARROW", "STEP", "CLAIMED_FREQUENCY_CHANGE",
           "REPRODUCED", "PARTLY", "NOT_REPRODUCED"]

REPRODUCED, PARTLY, NOT_REPRODUCED = "reproduced", "partly", "not reproduced"
#: the spiral-angle step the paper's rates refer to [rad]
STEP = 5.0 * DEG
#: the paper's change of the critical natural frequencies per 5° of β₁ [-]
CLAIMED_FREQUENCY_CHANGE = -0.10
#: "approximately": a rate within this fraction of the claimed one [-]
ABOUT = 0.25
#: a peak is the largest magnitude within this fraction of the natural frequency [-];
#: the nearest other modes of the baseline are 9.5 % away or more
PEAK_BAND = 0.03
#: "broad frequency range", "frequency-wide": at least this share of the grid [-]
BROAD = 0.75
#: below this share of the grid a broad-band claim counts as not met [-]
NARROW = 0.25


@dataclass(frozen=True, kw_only=True)
class TrendValue:
    """One number a claim is about: a critical mode's frequency or peak.

    Parameters
    ----------
    label : str
        What it is, e.g. "mode 12".
    values : tuple of float
        The quantity in each compared case, in the cases' order (spiral angles ascending;
        drive, coast) [Hz, N/m or -].
    change : float
        The change the claim is about [-]: per 5° of β₁ (spiral angle) or drive / coast
        − 1 (drive vs coast).
    expected : int
        Direction the claim gives it: −1 falls (or drive below coast), +1 rises (or
        drive above coast); 0 where the claim gives none (Fig. 12 at a mode whose F_δ
        peak does not move one way).
    direction : bool
        It moves in the expected direction (at every step of the angles).
    follows : bool
        It meets the whole claim: the direction and, where the claim gives one, the size.
    """

    label: str
    values: tuple[float, ...]
    change: float
    expected: int
    direction: bool
    follows: bool


@dataclass(frozen=True, kw_only=True)
class Trend:
    """A claim of the paper on a study and how our numbers compare.

    Parameters
    ----------
    figure : str
        The paper's figure the claim is about, e.g. "9".
    kind : str
        The kind of claim: "frequencies" (a rate per 5°), "opposing_peaks" (one peak
        falls, another rises), "broad" (peaks and a share of the grid), "similar"
        (peaks move as our F_δ peaks) or "drive_coast".
    quantity : str
        What is compared, e.g. "critical natural frequencies".
    unit : str
        Unit of the values: "Hz", "N/m" (force per unit TE) or "-".
    claim : str
        The paper's words.
    values : tuple of TrendValue
        The compared numbers.
    share : float or None
        For a claim over a frequency range: the share of the study's frequencies at
        which the curve moves in the claimed direction at every step [-]; else None.
    verdict : str
        :data:`REPRODUCED`, :data:`PARTLY` or :data:`NOT_REPRODUCED`.
    """

    figure: str
    kind: str
    quantity: str
    unit: str
    claim: str
    values: tuple[TrendValue, ...]
    share: float | None
    verdict: str


def peak_near(freq_hz: NDArray[np.float64], curve: NDArray, f0_hz: float, *,
              band: float = PEAK_BAND) -> float:
    """Resonance peak of |curve| within ``band`` (relative) of ``f0_hz``.

    The largest magnitude on the grid in the band, refined by the vertex of the parabola
    in f² through 1/|curve|² at it and its two neighbours: exact for a single resonance
    (1/|H|² = (1 − r²)² + (2ζr)² is quadratic in r²), where a grid of 1 Hz alone misses
    a peak of 0.3 % damping at 200 Hz by up to 20 %; on the baseline's curves, with the
    other modes near, within 1 % of a dense grid at mode 2 and 0.15 % from mode 4 up.
    A maximum at the edge of the band or of the grid is not a peak and is returned as
    it is.

    Parameters
    ----------
    freq_hz : numpy.ndarray
        Frequencies [Hz], uniformly spaced.
    curve : numpy.ndarray
        Complex or real curve over ``freq_hz``.
    f0_hz : float
        Centre of the band, a natural frequency [Hz].
    band : float
        Half-width of the band relative to ``f0_hz`` [-].

    Returns
    -------
    float
        The peak magnitude (unit of ``curve``).
    """
    inside = np.flatnonzero(np.abs(freq_hz - f0_hz) <= band * f0_hz)
    if inside.size == 0:
        raise DesignError(f"peak near {f0_hz:.1f} Hz: no frequency of the grid"
                          f" {freq_hz[0]:g}-{freq_hz[-1]:g} Hz within ±{100 * band:g} %")
    mag = np.abs(curve)
    i = int(inside[np.argmax(mag[inside])])
    if i in (inside[0], inside[-1]) or not 0 < i < len(mag) - 1:
        return float(mag[i])
    x = freq_hz[i - 1: i + 2] ** 2 - freq_hz[i] ** 2
    a, b, c = np.polyfit(x, 1.0 / mag[i - 1: i + 2] ** 2, 2)
    if not a > 0.0:
        return float(mag[i])
    y_min = c - b * b / (4.0 * a)
    return float(1.0 / np.sqrt(y_min)) if y_min > 0.0 else float(mag[i])


def rate_per_step(values: Sequence[float], angles: Sequence[float], *,
                  step: float = STEP) -> float:
    """Compound relative change per ``step`` from the first to the last angle [-].

    Parameters
    ----------
    values : sequence of float
        The quantity at each angle (> 0).
    angles : sequence of float
        The angles [rad], ascending.
    step : float
        The angle step the rate refers to [rad].

    Returns
    -------
    float
        ``(values[-1] / values[0]) ** (step / (angles[-1] − angles[0])) − 1``.
    """
    span = angles[-1] - angles[0]
    return float((values[-1] / values[0]) ** (step / span) - 1.0)


def _monotonic(values: Sequence[float], expected: int) -> bool:
    """Every step of ``values`` in the direction ``expected`` (±1)."""
    return bool(np.all(expected * np.diff(np.asarray(values, float)) > 0))


def _verdict(values: Sequence[TrendValue], share: float | None = None) -> str:
    """Verdict from the values (and the share of the grid, for a broad-band claim)."""
    every = all(v.follows for v in values) and (share is None or share >= BROAD)
    if values and every:
        return REPRODUCED
    none = not any(v.direction for v in values) and (share is None or share < NARROW)
    return NOT_REPRODUCED if none else PARTLY


def _common_modes(cases: Sequence[SweepCase]) -> list[int]:
    """Critical mode numbers that every case has, ascending."""
    common = set(cases[0].critical_modes)
    for c in cases[1:]:
        common &= set(c.critical_modes)
    return sorted(common)


def _freq(case: SweepCase, mode: int) -> float:
    return float(case.critical_freq_hz[case.critical_modes.index(mode)])


def _peaks(result: SweepResult, field: str, mode: int) -> tuple[float, ...]:
    return tuple(peak_near(result.freq_hz, getattr(c, field), _freq(c, mode))
                 for c in result.cases)


def _share(result: SweepResult, field: str, expected: int) -> float:
    """Share of the grid at which |field| moves in ``expected`` direction at every step."""
    mag = np.abs(np.array([getattr(c, field) for c in result.cases]))
    return float(np.mean(np.all(expected * np.diff(mag, axis=0) > 0, axis=0)))


def _angle_value(label: str, values: tuple[float, ...], angles: Sequence[float],
                 expected: int, *, size: float | None = None) -> TrendValue:
    change = rate_per_step(values, angles)
    direction = _monotonic(values, expected)
    follows = direction and (size is None or abs(change - size) <= ABOUT * abs(size))
    return TrendValue(label=label, values=values, change=change, expected=expected,
                      direction=direction, follows=follows)


def _spiral_trends(result: SweepResult) -> tuple[Trend, ...]:
    angles = [c.pinion_spiral_angle for c in result.cases]
    if any(a is None for a in angles):
        raise DesignError("spiral-angle study: every case needs its pinion spiral angle")
    order = np.argsort(np.asarray(angles, float))
    cases = tuple(result.cases[i] for i in order)
    beta = [float(cases[i].pinion_spiral_angle or 0.0) for i in range(len(cases))]
    if len(cases) < 2 or beta[-1] <= beta[0]:
        return ()
    ordered = replace(result, cases=cases)
    modes = _common_modes(cases)
    trends = []
    freq_values = tuple(_angle_value(f"mode {r}", tuple(_freq(c, r) for c in cases), beta,
                                     -1, size=CLAIMED_FREQUENCY_CHANGE) for r in modes)
    trends.append(Trend(
        figure="9", kind="frequencies", quantity="critical natural frequencies", unit="Hz",
        claim="a uniform softening of the system modes with increasing β₁ ... the critical"
              " modes were lowered by approximately 10 %/5° increase in β₁",
        values=freq_values, share=None, verdict=_verdict(freq_values)))
    # the two most critical modes: the largest T_r of the first case, ascending
    t_r = {r: float(cases[0].critical_modal_index[cases[0].critical_modes.index(r)])
           for r in modes}
    pair = sorted(sorted(modes, key=lambda r: t_r[r])[-2:])
    fd = tuple(_angle_value(f"mode {r}", _peaks(ordered, "mesh_force_per_te", r), beta, e)
               for r, e in zip(pair, (-1, +1), strict=False))
    trends.append(Trend(
        figure="9", kind="opposing_peaks", quantity="F_δ at the two most critical modes",
        unit="N/m",
        claim="for mode 12 in the vicinity of 1400 Hz, the amplitude response reduces with"
              " increasing β₁ ... the higher mode 14 near 3100 Hz actually becomes more"
              " sensitive to higher β₁",
        values=fd, share=None, verdict=_verdict(fd)))
    for figure, field, expected, quantity, unit, claim in (
            ("10", "pinion_axial_bearing_force_per_te", +1, "pinion axial bearing force",
             "N/m", "a systematic increase in this component of bearing force over a broad"
             " frequency range"),
            ("11", "g1_x_wy", -1, "lateral mesh force per torsional TE, G(1) x-wy", "-",
             "a frequency-wide uniform reduction in amplitude ... as the spiral angle is"
             " increased")):
        peaks = tuple(_angle_value(f"mode {r}", _peaks(ordered, field, r), beta, expected)
                      for r in modes)
        share = _share(ordered, field, expected)
        trends.append(Trend(figure=figure, kind="broad", quantity=quantity, unit=unit,
                            claim=claim,
                            values=peaks,
                            share=share, verdict=_verdict(peaks, share)))
    similar = []
    for r in modes:
        ours = _peaks(ordered, "mesh_force_per_te", r)
        # the way our F_δ peak moves; a peak that does not move one way has no trend
        expected = next((e for e in (+1, -1) if _monotonic(ours, e)), 0)
        g_peaks = _peaks(ordered, "g1_y_wy", r)
        direction = expected != 0 and _monotonic(g_peaks, expected)
        similar.append(TrendValue(label=f"mode {r}", values=g_peaks,
                                  change=rate_per_step(g_peaks, beta), expected=expected,
                                  direction=direction, follows=direction))
    trends.append(Trend(
        figure="12", kind="similar",
        quantity="axial mesh force per torsional TE, G(1) y-wy, against our F_δ", unit="-",
        claim="the other transfer function G(1) y-wy ... depicts a trend similar to F_δ",
        values=tuple(similar),
        share=None, verdict=_verdict(similar)))
    return tuple(trends)


def _drive_coast_trends(result: SweepResult) -> tuple[Trend, ...]:
    by_label = {c.label: c for c in result.cases}
    if set(by_label) != {"drive", "coast"}:
        raise DesignError(f"drive-coast study: cases {sorted(by_label)}, expected drive"
                          " and coast")
    drive, coast = by_label["drive"], by_label["coast"]
    modes = _common_modes((drive, coast))
    values: list[TrendValue] = []
    for r in modes:
        pd = peak_near(result.freq_hz, drive.mesh_force_per_te, _freq(drive, r))
        pc = peak_near(result.freq_hz, coast.mesh_force_per_te, _freq(coast, r))
        expected = +1 if r == modes[-1] else -1
        ok = bool(expected * (pd - pc) > 0)
        values.append(TrendValue(label=f"mode {r}", values=(pd, pc), change=pd / pc - 1.0,
                                 expected=expected, direction=ok, follows=ok))
    return (Trend(
        figure="13", kind="drive_coast", quantity="F_δ peaks, drive against coast",
        unit="N/m",
        claim="the drive operating condition actually produces a higher amplitude of peak"
              " response for the highest resonance frequency shown, but lower levels for"
              " other resonance frequencies when compared with the response of the coast"
              " condition",
        values=tuple(values), share=None, verdict=_verdict(values)),)


def parametric_trends(result: SweepResult) -> tuple[Trend, ...]:
    """The paper's claims on a study, checked on its numbers (module docstring).

    Parameters
    ----------
    result : SweepResult
        A spiral-angle study (:func:`~hypoid_exu.studies.parametric.spiral_angle_study`)
        or a drive-vs-coast study.

    Returns
    -------
    tuple of Trend
        Spiral angle: Fig. 9 frequencies, Fig. 9 F_δ peaks, Figs 10, 11 and 12, in this
        order; empty for fewer than two angles.  Drive vs coast: Fig. 13.
    """
    if result.name == "spiral_angle":
        return _spiral_trends(result)
    if result.name == "drive_coast":
        return _drive_coast_trends(result)
    raise DesignError(f"study {result.name!r}: the paper makes no claim on it (expected"
                      " spiral_angle or drive_coast)")
