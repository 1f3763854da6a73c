"""The paper's claims on its parametric studies against ours, as Markdown for the report.

The numbers and verdicts come from :func:`hypoid_exu.studies.trends.parametric_trends`; this
module only words them.  Forces per unit TE are shown per µm of TE, as the paper plots
them.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import pairwise

from ..studies.parametric import SweepResult
from ..studies.trends import ABOUT, BROAD, CLAIMED_FREQUENCY_CHANGE, PEAK_BAND, Trend, TrendValue
from ..units import DEG, UM

__all__ = ["trend_lines"]

_VERB = {+1: "rise", -1: "fall"}


def _pct(x: float) -> str:
    return f"{100 * x:+.1f} %"


def _modes(values: Sequence[TrendValue]) -> str:
    return ", ".join(v.label.removeprefix("mode ") for v in values)


def _shown(trend: Trend, x: float) -> str:
    """A value in the unit the report shows."""
    if trend.unit == "N/m":
        return f"{x * UM:.0f} N"
    if trend.unit == "Hz":
        return f"{x:.1f} Hz"
    return f"{x:.3f}"


def _changes(values: Sequence[TrendValue]) -> str:
    return ", ".join(f"{_pct(v.change)} ({v.label})" for v in values)


def _series(trend: Trend, v: TrendValue) -> str:
    return " / ".join(_shown(trend, x) for x in v.values)


def _plural(values: Sequence[TrendValue]) -> str:
    return f"mode{'s' if len(values) != 1 else ''} {_modes(values) or 'none'}"


def _frequencies(trend: Trend) -> list[str]:
    lowered = [v for v in trend.values if v.direction]
    raised = [v for v in trend.values if all(b > a for a, b in pairwise(v.values))]
    mixed = [v for v in trend.values if v not in lowered and v not in raised]
    lo, hi = (abs(CLAIMED_FREQUENCY_CHANGE) * (1 - ABOUT), abs(CLAIMED_FREQUENCY_CHANGE)
              * (1 + ABOUT))
    band = f"{100 * lo:.1f}–{100 * hi:.1f} % per 5°"
    words = [f"Ours, change per 5°: {_changes(trend.values)}."]
    if lowered:
        near = [v for v in lowered if v.follows]
        words.append(f"Lowered at every step: {_plural(lowered)}"
                     + (f"; by about 10 % ({band}): {_plural(near)}." if near
                        else f", but none by about 10 % ({band})."))
    if raised:
        words.append(f"Raised: {_plural(raised)}.")
    if mixed:
        words.append(f"Not monotonic: {_plural(mixed)}.")
    return words


def _peaks_moving(trend: Trend) -> list[str]:
    words = []
    for v in trend.values:
        claim = _VERB.get(v.expected, "no direction")
        result = "as claimed" if v.follows else "not as claimed"
        words.append(f"{v.label}: {_series(trend, v)} ({_pct(v.change)} per 5°; paper:"
                     f" {claim}s — {result})")
    return ["Ours, peak per µm TE over β₁: " + "; ".join(words) + "."
            if trend.unit == "N/m" else "Ours, peak over β₁: " + "; ".join(words) + "."]


def _broad(trend: Trend) -> list[str]:
    verb = _VERB[trend.values[0].expected] if trend.values else "move"
    ok = [v for v in trend.values if v.follows]
    bad = [v for v in trend.values if not v.follows]
    words = [f"Ours, peak change per 5° at the critical modes: {_changes(trend.values)}"
             + (f"; all {verb}." if not bad else
                f"; {verb} at every step: {_modes(ok) or 'none'}; not: {_modes(bad)}.")]
    if trend.share is not None:
        words.append(f"Over the whole grid the curve {verb}s with β₁ at every step at"
                     f" {100 * trend.share:.0f} % of the frequencies (a broad range:"
                     f" {100 * BROAD:.0f} % or more).")
    return words


def _similar(trend: Trend) -> list[str]:
    same = [v for v in trend.values if v.follows]
    differ = [v for v in trend.values if not v.follows]
    words = [f"Ours, peak change per 5°: {_changes(trend.values)}.",
             f"It moves as our F_δ peak at {_plural(same)}"
             + ("; not at " + "; ".join(
                 f"{v.label} (our F_δ peak {_VERB[v.expected]}s"
                 f" at every step, this one is {_series(trend, v)})" if v.expected
                 else f"{v.label} (our F_δ peak does not move one way)" for v in differ)
                if differ else "") + "."]
    return words


def _drive_coast(trend: Trend, result: SweepResult) -> list[str]:
    parts = []
    for v in trend.values:
        claim = "higher" if v.expected > 0 else "lower"
        parts.append(f"{v.label} {_pct(v.change)} ({_series(trend, v)}; paper: drive"
                     f" {claim} — {'as claimed' if v.follows else 'not as claimed'})")
    words = ["Ours, drive against coast peak |F_δ| per µm TE at the critical modes both"
             f" cases have (drive / coast − 1): {'; '.join(parts)}."]
    compared = {int(v.label.removeprefix("mode ")) for v in trend.values}
    alone = [f"mode {r} ({c.label} only)" for c in result.cases for r in c.critical_modes
             if r not in compared]
    if alone:
        words.append(f"Not compared: {', '.join(alone)}.")
    return words


_WORDS = {"frequencies": _frequencies, "opposing_peaks": _peaks_moving, "broad": _broad,
          "similar": _similar}


def trend_lines(result: SweepResult, trends: Sequence[Trend]) -> list[str]:
    """Markdown bullets: per claim of the paper, its words, our numbers and the verdict.

    Parameters
    ----------
    result : SweepResult
        The study the trends were computed on.
    trends : sequence of Trend
        :func:`hypoid_exu.studies.trends.parametric_trends` of ``result``.

    Returns
    -------
    list of str
        Lines of Markdown (a heading sentence, then one bullet per claim).
    """
    if not trends:
        return ["The paper's claims need at least two spiral angles; none checked.", ""]
    angles = [c.pinion_spiral_angle for c in result.cases if c.pinion_spiral_angle is not None]
    if angles:
        span = (f"β₁ from {min(angles) / DEG:g}° to {max(angles) / DEG:g}°; a change per 5° is"
                " the compound rate between the first and the last angle, and a rise or"
                " fall counts only if it holds at every step")
    else:
        span = "drive and coast on the same mesh point"
    lines = [f"**The paper's claims against ours** ({span}; peaks: the largest value within"
             f" ±{100 * PEAK_BAND:g} % of the case's natural frequency, refined between the"
             " grid's samples):", ""]
    for t in trends:
        words = _drive_coast(t, result) if t.kind == "drive_coast" else _WORDS[t.kind](t)
        lines.append(f"* **Fig. {t.figure}, {t.quantity}: {t.verdict}.** Paper: “{t.claim}”. "
                     + " ".join(words))
    return lines + [""]
