"""The result of a TCA: mean contact, path of contact, TE envelopes (docs/tca.md).

``TCAResult`` is the boundary object between the TCA and the next stages (mesh vectors,
the time-domain mesh table, plots, reports); :func:`~.analysis.run_tca_surfaces`
builds it.  SI throughout; rolls relative to the mean position φ1* unless named
otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.blank import OffTooth
from ..results import Axes, Result
from ..units import ARCSEC, DEG, MM
from .contact_point import ContactPoint
from .on_tooth import OnToothBoundary
from .transmission_error import SIDE_SENSE

__all__ = ["OffToothPoint", "TCAResult"]

#: [rad] the single-pair TE may exceed its apex value (0) by this (round-off) in the
#: envelope's sense before the result warns that the flanks are not eased off
_APEX_TE_TOL = 1e-12


@dataclass(frozen=True, kw_only=True)
class OffToothPoint(OffTooth):
    """A working-cycle contact off the tooth: ``roll`` [rad] from φ1*, reason, detail."""

    roll: float


@dataclass(frozen=True, kw_only=True)
class TCAResult(Result):
    """Result of a TCA (SI; rolls relative to the mean position unless named otherwise).

    The arrays are read-only: results are cached and shared (:func:`run_tca`).

    Attributes
    ----------
    side : str
        "drive" (pinion concave / gear convex flank) or "coast" (pinion convex / gear
        concave flank).
    pinion_teeth, gear_teeth : int
        N1, N2 [-].
    mean : ContactPoint
        Contact at the mean position (the TE apex).
    mean_pinion_roll, mean_gear_roll : float
        φ1*, φ2* [rad].
    ratio : float
        (φ1′(b) − φ1′(a)) / (φ2′(b) − φ2′(a)) over one mesh cycle [-].
    ratio_at_mean : float
        Instantaneous dφ1′/dφ2′ at φ1* [-].
    transfer_rolls : tuple of float
        Transfer points a, b [rad] from φ1*.
    path : tuple of ContactPoint
        The working cycle a..b of one pair.
    path_roll, path_te : ndarray
        Roll [rad] from φ1* and single-pair TE e_0 [rad] along the path.
    path_on_tooth : ndarray of bool
        Whether each path contact lies on the tooth.
    marched : tuple of ContactPoint
        Every solved contact of the pair, in roll order.
    marched_roll, marched_te : ndarray
        Their roll [rad] from φ1* and TE [rad].
    marched_on_tooth : ndarray of bool
        Whether each marched contact lies on the tooth (u1 >= 0, u2 >= 0 and the blank
        check: the rule of ``path_on_tooth``).
    on_tooth_intervals : tuple of (float, float)
        Closed roll intervals [rad from φ1*] where the pair's contact is on the tooth;
        their ends are solved (:mod:`.on_tooth`), or the end of the marched range.
    on_tooth_boundaries : tuple of OnToothBoundary
        The rolls [rad from φ1*] where the contact enters or leaves the tooth, with the
        limit crossed and the contact there.
    te_roll, te : ndarray
        Three mesh cycles of roll [rad] from φ1* and the unloaded TE envelope [rad]
        (extended flanks: every pair touches on its whole marched range).
    te_pairs : ndarray, shape (7, n)
        Per-pair TE curves [rad]; where a pair has no contact −inf (drive) or +inf
        (coast), the value the envelope ignores.
    te_peak_to_peak : float
        |apex TE − TE at the transfer points| = max − min of ``te`` [rad].
    transfer_te : float
        Single-pair TE e_0 at the transfer points (the envelope minimum for drive, its
        maximum for coast) [rad].
    te_strict_roll, te_strict : ndarray
        The unloaded TE under the blank rule over the same three cycles [rad]: pairs
        touch only on the tooth.  A roll where a pair enters or leaves appears twice
        (the TE just before and after the jump); NaN where no pair is on the tooth.
    te_peak_to_peak_strict : float or None
        max − min of ``te_strict`` [rad]; None if contact has a gap (``strict_gaps``).
    strict_gaps : tuple of (float, float)
        Roll intervals [rad from φ1*] of the mesh cycle −pitch/2..+pitch/2 where no pair
        is on the tooth (empty when the pairs overlap on the tooth).
    off_tooth : tuple of OffToothPoint
        Working-cycle contacts off the tooth: roll [rad] from φ1*, reason, detail.
    n_solves, n_evaluations : int
        Contact solves, and residual evaluations of the march and apex solves.
    max_residual : float
        Max |F| over the path [mm, rad].
    max_normal_relative_velocity : float
        Max |n·v12| over the path [m/rad].
    pitch_cone_point, pitch_cone_normal : ndarray
        The pitch-cone mesh point [m] and normal [-] of the side.
    """

    side: str
    pinion_teeth: int
    gear_teeth: int
    mean: ContactPoint
    mean_pinion_roll: float
    mean_gear_roll: float
    ratio: float
    ratio_at_mean: float
    transfer_rolls: tuple[float, float]
    path: tuple[ContactPoint, ...]
    path_roll: NDArray[np.float64]
    path_te: NDArray[np.float64]
    path_on_tooth: NDArray[np.bool_]
    marched: tuple[ContactPoint, ...]
    marched_roll: NDArray[np.float64]
    marched_te: NDArray[np.float64]
    marched_on_tooth: NDArray[np.bool_]
    on_tooth_intervals: tuple[tuple[float, float], ...]
    on_tooth_boundaries: tuple[OnToothBoundary, ...]
    te_roll: NDArray[np.float64]
    te: NDArray[np.float64]
    te_pairs: NDArray[np.float64]
    te_peak_to_peak: float
    transfer_te: float
    te_strict_roll: NDArray[np.float64]
    te_strict: NDArray[np.float64]
    te_peak_to_peak_strict: float | None
    strict_gaps: tuple[tuple[float, float], ...]
    off_tooth: tuple[OffToothPoint, ...]
    n_solves: int
    n_evaluations: int
    max_residual: float
    max_normal_relative_velocity: float
    pitch_cone_point: NDArray[np.float64]
    pitch_cone_normal: NDArray[np.float64]

    @property
    def pitch(self) -> float:
        """Pinion angular pitch 2π/N1 [rad]."""
        return 2.0 * math.pi / self.pinion_teeth

    @property
    def warnings(self) -> tuple[str, ...]:
        """Plain-text warnings about the result (empty if the whole cycle is on the tooth
        and the pairs overlap on the tooth).

        Working-cycle points off the tooth are kept in the path and the TE (computed on
        the extended flanks, as the paper's TCA, which has no blank limits) but left out
        of the mean mesh vectors of :func:`tca_mesh_vectors`; ``te_peak_to_peak_strict``
        is the TE with every pair touching on the tooth only.  A gap in contact under
        that rule (no pair on the tooth at some roll) is a warning, and so is a single-pair
        TE that bulges the wrong way for the side (drive: above its value at the mean
        position; coast: below it), i.e. flanks that are not eased off.
        """
        out: list[str] = []
        if self.off_tooth:
            rolls = [o.roll for o in self.off_tooth]
            reasons = sorted({o.reason.value for o in self.off_tooth})
            out.append(
                f"{len(self.off_tooth)} of {len(self.path)} working-cycle path points (pinion"
                f" roll {min(rolls) / DEG:+.2f} to {max(rolls) / DEG:+.2f} deg from the mean"
                f" position) are off the tooth ({'; '.join(reasons)}): they stay in the path"
                " and the TE (extended flanks, no edge contact) and are flagged in"
                " path_on_tooth; the mean mesh vectors (mesh_h1_mean, mesh_h2_mean) leave them"
                " out; te_peak_to_peak_strict lets pairs touch on the tooth only"
            )
        sense = SIDE_SENSE.get(self.side, 1.0)
        if self.path_te.size and float(np.max(sense * self.path_te)) > _APEX_TE_TOL:
            extreme, env = ("minimum", "upper") if sense > 0 else ("maximum", "lower")
            out.append(
                f"the single-pair TE of this {self.side} pair has its {extreme} at the mean"
                f" position: the flanks are not eased off for {self.side} (the TE has the"
                f" shape of the other side's), so the {env} envelope and the peak-to-peak"
                " values are not those of a localized bearing"
            )
        if self.strict_gaps:
            spans = ", ".join(f"{a / DEG:+.2f} to {b / DEG:+.2f}" for a, b in self.strict_gaps)
            out.append(
                f"gap in contact under the blank rule: no tooth pair is on the tooth for"
                f" pinion roll {spans} deg from the mean position (in every mesh cycle);"
                " te_peak_to_peak_strict is undefined (null)"
            )
        return tuple(out)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the keys of docs/design-file.md; mm, deg, arcsec)."""
        return {
            "side": self.side,
            "mean_point_mm": [float(v) / MM for v in self.mean.point],
            "mean_normal": [float(v) for v in self.mean.normal],
            "mean_pinion_roll_deg": self.mean_pinion_roll / DEG,
            "mean_gear_roll_deg": self.mean_gear_roll / DEG,
            "pitch_cone_point_mm": [float(v) / MM for v in self.pitch_cone_point],
            "pitch_cone_normal": [float(v) for v in self.pitch_cone_normal],
            "ratio": self.ratio,
            "ratio_at_mean": self.ratio_at_mean,
            "nominal_ratio": self.gear_teeth / self.pinion_teeth,
            "transfer_rolls_deg": [t / DEG for t in self.transfer_rolls],
            "te_peak_to_peak_arcsec": self.te_peak_to_peak / ARCSEC,
            "te_peak_to_peak_strict_arcsec": (
                None if self.te_peak_to_peak_strict is None
                else self.te_peak_to_peak_strict / ARCSEC),
            "strict_gaps_deg": [[a / DEG, b / DEG] for a, b in self.strict_gaps],
            "transfer_te_arcsec": self.transfer_te / ARCSEC,
            "te_pinion_roll_deg": [float(v) / DEG for v in self.te_roll],
            "te_arcsec": [float(v) / ARCSEC for v in self.te],
            "te_strict_pinion_roll_deg": [float(v) / DEG for v in self.te_strict_roll],
            "te_strict_arcsec": [None if math.isnan(v) else float(v) / ARCSEC
                                 for v in self.te_strict],
            "on_tooth_intervals_deg": [[a / DEG, b / DEG] for a, b in self.on_tooth_intervals],
            "on_tooth_boundaries": [
                {"pinion_roll_deg": b.roll / DEG, "entering": b.entering,
                 "reason": b.reason.value} for b in self.on_tooth_boundaries],
            "marched_pinion_roll_deg": [float(v) / DEG for v in self.marched_roll],
            "marched_te_arcsec": [float(v) / ARCSEC for v in self.marched_te],
            "marched_on_tooth": [bool(v) for v in self.marched_on_tooth],
            "path_pinion_roll_deg": [float(v) / DEG for v in self.path_roll],
            "path_point_mm": [[float(c) / MM for c in p.point] for p in self.path],
            "path_normal": [[float(c) for c in p.normal] for p in self.path],
            "path_te_arcsec": [float(v) / ARCSEC for v in self.path_te],
            "path_on_tooth": [bool(v) for v in self.path_on_tooth],
            "path_gear_cone_distance_mm": [
                None if p.blank is None else p.blank.cone_distance / MM for p in self.path],
            "path_gear_height_mm": [
                None if p.blank is None else p.blank.height / MM for p in self.path],
            "off_tooth": [{"pinion_roll_deg": o.roll / DEG, "reason": o.message}
                          for o in self.off_tooth],
            "warnings": list(self.warnings),
            "mean_contact": self.mean.to_dict(),
            "n_solves": self.n_solves,
            "n_evaluations": self.n_evaluations,
            "max_residual": self.max_residual,
            "max_normal_relative_velocity_m_per_rad": self.max_normal_relative_velocity,
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """The TE envelope and each pair's curve (Fig. 2)."""
        from ..plotting.results import plot_tca

        return plot_tca(self, ax=ax)
