"""The unloaded contact pattern of a paint layer, on the gear tooth's projection.

A marking compound of thickness t_p (Gleason's 0.00025 in = 6.35 µm) is wiped off
wherever the flanks come closer than t_p during the mesh.  Tooth pair 0 at pinion roll
φ (from φ1*) is separated by its exact gap g(ξ, η; φ) (:mod:`.gap`) plus the distance
its gear flank stands off because another pair leads the gear:

    separation = g(ξ, η; φ) + λ2(φ) · s (E(φ) − e_0(φ))

with e_0 the pair's single-pair TE, E the unloaded TE envelope, s = +1 drive / −1 coast
and λ2 = |n · (x_f × (r − E e_z))| the gear lever along the normal [m/rad].  Inside the
working cycle the second term is 0; beyond the transfer points it grows, so the pattern
also covers the few degrees where the pair is close enough to mark.  The **pattern** is
the union over the pair's on-tooth rolls (steps of pitch/36) of {separation <= t_p}.

It is drawn as Gleason's TCA prints it: on the gear tooth's axial-section projection,
toe -> heel in % of the face width and root -> top in % of the working depth (0 % on the
pinion tip line, 100 % on the gear face cone).  Each roll's region is bounded column by
column of the gap grid (the η interval where the separation <= t_p, by linear
interpolation), drawn as quadrilaterals between neighbouring columns on a 0.5 % raster.

Centroid, length (toe-heel extent) and width (root-top extent) come from the raster;
the bias is the direction of the path of contact on the projection (degrees from the
root -> top direction, positive toward the heel).  The instantaneous ellipse at the mean
position is measured both ways: from the exact gap along the principal directions, and
from the curvatures (√(2 t_p/κ)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GeometryDesign
from ..errors import DesignError
from ..geometry.arrays import read_only
from ..geometry.blank import GearBlank
from ..geometry.surfaces import tooth_surfaces
from ..progress import Progress, report
from ..results import Axes, Result
from ..units import DEG, MM, UM
from .api import run_tca
from .gap import GapField, RelativeCurvature, gap_field, relative_curvature
from .result import TCAResult
from .transmission_error import SIDE_SENSE

__all__ = ["PAINT_THICKNESS", "ContactPattern", "MeanEllipse", "contact_pattern"]

#: Gleason's marking-compound layer, 0.00025 in [m]
PAINT_THICKNESS = 6.35 * UM
#: roll steps per pinion pitch (1 deg for N1 = 10)
_ROLLS_PER_PITCH = 36
#: raster cell of the projection [%]
_CELL = 0.5
#: gap grid along the long axis: spacing [m]; across: nodes and half width in minor axes
_SPACING_A = 1.0 * MM
_N_B = 15
_HALF_B_MINORS = 3.0
#: half length of the gap grid along the long axis, in quadratic semi-major axes
_HALF_A_MAJORS = 2.5
#: fine lines through the mean contact for the ellipse axes
_N_LINE = 401


@dataclass(frozen=True, kw_only=True)
class MeanEllipse:
    """The instantaneous contact region at the mean position, both ways [m].

    ``minor_exact``: half the width of {g <= t_p} from the exact gap along
    ``direction_b`` through the contact; ``major_exact``: half its extent along
    ``direction_a`` (the region is not an ellipse: the extent of all its points, the
    mean of the toe and heel halves ``major_toe``/``major_heel``; a half cut by the
    tooth edge is flagged in ``truncated``); ``minor_quadratic``/``major_quadratic`` =
    √(2 t_p/κ).
    """

    minor_exact: float
    minor_quadratic: float
    major_exact: float
    major_quadratic: float
    major_toe: float
    major_heel: float
    truncated: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, %)."""
        return {
            "minor_semi_axis_exact_mm": self.minor_exact / MM,
            "minor_semi_axis_quadratic_mm": self.minor_quadratic / MM,
            "minor_difference_percent": 100.0 * (self.minor_exact / self.minor_quadratic - 1.0),
            "major_semi_axis_exact_mm": self.major_exact / MM,
            "major_semi_axis_quadratic_mm": self.major_quadratic / MM,
            "major_difference_percent": 100.0 * (self.major_exact / self.major_quadratic - 1.0),
            "major_toe_mm": self.major_toe / MM,
            "major_heel_mm": self.major_heel / MM,
            "major_cut_by_the_tooth_edge": self.truncated,
        }


@dataclass(frozen=True, kw_only=True)
class ContactPattern(Result):
    """Unloaded contact pattern of a paint layer on the gear tooth projection.

    Attributes
    ----------
    side : str
        Flank pair.
    paint : float
        Paint layer t_p [m].
    face, height : ndarray
        Raster cell centres [%]: toe -> heel of the face width, root -> top of the
        working depth.
    marked : ndarray of bool, shape (len(face), len(height))
        Cells inside the pattern.
    rolls : ndarray
        Pinion rolls from φ1* that mark [rad].
    path_face, path_height : ndarray
        The contact point at each of ``rolls`` on the projection [%].
    centroid : tuple of float
        (toe -> heel, root -> top) [%] of the marked area.
    length, width : float
        Toe-heel and root-top extents of the pattern [m] (width measured at the
        centroid's working depth).
    bias : float
        Direction of the path of contact on the projection [rad]: from root -> top,
        positive toward the heel.
    area_fraction : float
        Marked share of the tooth projection [-].
    mean_ellipse : MeanEllipse
        The instantaneous region at the mean position, exact and quadratic.
    curvature : RelativeCurvature
        Relative curvatures at the mean position.
    root_line : ndarray, shape (2, k)
        The gear root cone on the projection (face %, height %), below 0 %.
    """

    side: str
    paint: float
    face: NDArray[np.float64]
    height: NDArray[np.float64]
    marked: NDArray[np.bool_]
    rolls: NDArray[np.float64]
    path_face: NDArray[np.float64]
    path_height: NDArray[np.float64]
    centroid: tuple[float, float]
    length: float
    width: float
    bias: float
    area_fraction: float
    mean_ellipse: MeanEllipse
    curvature: RelativeCurvature
    root_line: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (mm, deg, %, µm); the raster is left out."""
        return {
            "paint_um": self.paint / UM,
            "centroid_toe_heel_percent": self.centroid[0],
            "centroid_root_top_percent": self.centroid[1],
            "length_mm": self.length / MM,
            "width_mm": self.width / MM,
            "bias_deg": self.bias / DEG,
            "area_percent": 100.0 * self.area_fraction,
            "rolls_deg": [float(self.rolls[0]) / DEG, float(self.rolls[-1]) / DEG],
            "n_rolls": int(self.rolls.size),
            "path_toe_heel_percent": [float(v) for v in self.path_face],
            "path_root_top_percent": [float(v) for v in self.path_height],
            "mean_ellipse": self.mean_ellipse.to_dict(),
        }


# -- projection on the gear tooth --------------------------------------------------------

    def plot(self, ax: Axes | None = None) -> Axes:
        """The paint-marked pattern on the gear tooth."""
        from ..plotting.results import plot_pattern

        return plot_pattern(self, ax=ax)

def _project(blank: GearBlank, points: NDArray[np.float64]) -> NDArray[np.float64]:
    """(m, 2) [%]: toe -> heel and root -> top of points (m, 3) in S_f [m]."""
    out = np.empty((points.shape[0], 2))
    toe = blank.mean_cone_distance - 0.5 * blank.face_width
    for i, p in enumerate(points):
        a, h = blank.section(p)
        lo, hi = blank.limits(a)
        out[i] = 100.0 * (a - toe) / blank.face_width, 100.0 * (h - lo) / (hi - lo)
    return out


def _crossing(values: NDArray[np.float64], level: float, inside: int, step: int
              ) -> tuple[float, bool]:
    """Fractional index where ``values`` leaves {<= level} going from ``inside`` by
    ``step``, and True if it ends at a NaN (off the tooth) or the end of the line (then
    at the last inside node)."""
    j = inside
    while 0 <= j + step < values.size and values[j + step] <= level:
        j += step
    nxt = j + step
    if not (0 <= nxt < values.size) or not math.isfinite(values[nxt]):
        return float(j), True
    return j + step * (level - values[j]) / (values[nxt] - values[j]), False


def _column_bounds(field: GapField, level: float
                   ) -> tuple[NDArray[np.float64], NDArray[np.bool_], bool]:
    """Per ξ column the pinion points (n_a, 2, 3) at both ends of {g <= level}, the
    columns that have such an interval, and whether an interval reached the grid edge."""
    n_a, n_b = field.gap.shape
    ends = np.full((n_a, 2, 3), np.nan)
    has = np.zeros(n_a, dtype=bool)
    edge = False
    for i in range(n_a):
        g = field.gap[i]
        inside = np.flatnonzero(g <= level)
        if inside.size == 0:
            continue
        has[i] = True
        centre = int(inside[np.argmin(g[inside])])
        for k, step in enumerate((-1, 1)):
            f, cut = _crossing(g, level, centre, step)
            lo = int(math.floor(f))
            hi = min(lo + 1, n_b - 1)
            w = f - lo
            ends[i, k] = (1.0 - w) * field.pinion_points[i, lo] + w * field.pinion_points[i, hi]
            edge |= cut and (f <= 0.0 or f >= n_b - 1)  # the grid's side, not the tooth's
    return ends, has, edge


def _inside_quad(x: NDArray[np.float64], y: NDArray[np.float64], quad: NDArray[np.float64]
                 ) -> NDArray[np.bool_]:
    """Even-odd point-in-polygon test of points (x, y) against a polygon (k, 2)."""
    inside = np.zeros(x.shape, dtype=bool)
    k = quad.shape[0]
    for e in range(k):
        (x1, y1), (x2, y2) = quad[e], quad[(e + 1) % k]
        if y1 == y2:
            continue
        crosses = (y1 > y) != (y2 > y)
        xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        inside ^= crosses & (x < xc)
    return inside


def _paint_region(marked: NDArray[np.bool_], face: NDArray[np.float64],
                  height: NDArray[np.float64], ends: NDArray[np.float64],
                  has: NDArray[np.bool_]) -> None:
    """Mark the raster cells covered by the quadrilaterals between columns."""
    for i in np.flatnonzero(has[:-1] & has[1:]):
        quad = ends[[i, i, i + 1, i + 1], [0, 1, 1, 0]]
        if not np.all(np.isfinite(quad)):
            continue
        f0, f1 = np.searchsorted(face, [quad[:, 0].min(), quad[:, 0].max()])
        h0, h1 = np.searchsorted(height, [quad[:, 1].min(), quad[:, 1].max()])
        if f1 <= f0 or h1 <= h0:
            continue
        fx, hy = np.meshgrid(face[f0:f1], height[h0:h1], indexing="ij")
        marked[f0:f1, h0:h1] |= _inside_quad(fx, hy, quad)


# -- the pattern -----------------------------------------------------------------------

def _separation_offset(res: TCAResult, offset: float, rolls: NDArray[np.float64]
                       ) -> NDArray[np.float64]:
    """λ2 · s (E − e_0) [m] of pair 0 at rolls from φ1* (0 inside the working cycle).

    ``offset`` is the z_f of the gear axis [m]; λ2 from the marched contacts."""
    sense = SIDE_SENSE[res.side]
    e0 = np.interp(rolls, res.marched_roll, res.marched_te)
    env = np.interp(rolls, res.te_roll, res.te)
    lever = [abs(float(c.normal @ np.array([0.0, offset - c.point[2], c.point[1]])))
             for c in res.marched]  # n · (x_f × (r − E e_z))
    lam = np.interp(rolls, res.marched_roll, np.array(lever))
    return np.asarray(np.maximum(lam * sense * (env - e0), 0.0))


def _pattern_rolls(res: TCAResult, offset: float, paint: float
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rolls of the on-tooth interval through the mean position that mark, and their
    separation offsets [m]."""
    span = next(((lo, hi) for lo, hi in res.on_tooth_intervals if lo <= 0.0 <= hi), None)
    if span is None:
        raise DesignError("contact pattern: the mean contact is not on the tooth")
    step = res.pitch / _ROLLS_PER_PITCH
    lo, hi = span
    rolls = np.concatenate([-np.arange(0.0, -lo, step)[::-1][:-1], np.arange(0.0, hi, step),
                            [lo, hi]])
    rolls = np.unique(rolls)
    off = _separation_offset(res, offset, rolls)
    keep = off < paint
    return rolls[keep], off[keep]


def _axis_crossings(values: NDArray[np.float64], coords: NDArray[np.float64], level: float
                    ) -> tuple[float, float, bool]:
    """(lower, upper) coordinates where {values <= level} ends on a line through its
    minimum, and whether an end is the tooth edge or the line's end, not a crossing."""
    centre = int(np.nanargmin(values))
    out, truncated = [], False
    for step in (-1, 1):
        f, cut = _crossing(values, level, centre, step)
        truncated |= cut
        lo = int(math.floor(f))
        hi = min(lo + 1, values.size - 1)
        out.append(float(coords[lo] + (f - lo) * (coords[hi] - coords[lo])))
    return out[0], out[1], truncated


def _mean_ellipse(design: GeometryDesign, side: str, paint: float, face_width: float,
                  curvature: RelativeCurvature) -> MeanEllipse:
    major_q, minor_q = curvature.ellipse_semi_axes(paint)
    across = gap_field(design, 0.0, half_width_a=face_width, half_width_b=2.0 * minor_q,
                       n_a=1, n_b=_N_LINE, side=side)
    b_lo, b_hi, _ = _axis_crossings(across.gap[0], across.eta, paint)
    along = gap_field(design, 0.0, half_width_a=face_width,
                      half_width_b=_HALF_B_MINORS * minor_q, n_a=_N_LINE, n_b=_N_B, side=side)
    with np.errstate(all="ignore"):  # all-NaN columns are off the tooth
        lowest = np.where(np.all(np.isnan(along.gap), axis=1), np.nan,
                          np.nanmin(np.where(np.isnan(along.gap), np.inf, along.gap), axis=1))
    a_lo, a_hi, cut = _axis_crossings(lowest, along.xi, paint)
    return MeanEllipse(minor_exact=0.5 * (b_hi - b_lo), minor_quadratic=minor_q,
                       major_exact=0.5 * (a_hi - a_lo), major_quadratic=major_q,
                       major_toe=-a_lo, major_heel=a_hi, truncated=cut)


def _roll_region(design: GeometryDesign, side: str, roll: float, level: float,
                 face_width: float) -> tuple[GapField, NDArray[np.float64], NDArray[np.bool_]]:
    """The gap grid at one roll, wide enough both ways, and its column bounds."""
    major, minor = relative_curvature(design, roll, side=side).ellipse_semi_axes(level)
    half_a = min(face_width, _HALF_A_MAJORS * major)
    for _ in range(4):
        n_a = 2 * int(round(half_a / _SPACING_A)) + 1
        field = gap_field(design, roll, half_width_a=half_a,
                          half_width_b=_HALF_B_MINORS * minor, n_a=n_a, n_b=_N_B, side=side)
        ends, has, edge = _column_bounds(field, level)
        long_edge = (has[0] or has[-1]) and half_a < face_width
        if not (edge or long_edge):
            break
        minor *= 2.0 if edge else 1.0  # an interval reached the grid's side: widen it
        half_a = min(face_width, 2.0 * half_a) if long_edge else half_a
    return field, ends, has


def contact_pattern(design: GeometryDesign, *, paint: float = PAINT_THICKNESS,
                    side: str | None = None, progress: Progress | None = None
                    ) -> ContactPattern:
    """Unloaded contact pattern of a paint layer over pair 0's on-tooth path.

    Parameters
    ----------
    design : GeometryDesign
        As for :func:`~.api.run_tca`.
    paint : float
        Paint layer t_p [m], > 0 (default 6.35 µm).
    side : {"drive", "coast"}, optional
        Flank pair, default ``[mesh] side``.
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    ContactPattern
        Raster, centroid, extents, bias, the path and the mean ellipse both ways.

    Raises
    ------
    DesignError
        If ``paint`` is not a positive length or the mean contact is off the tooth.
    """
    if not (isinstance(paint, (int, float)) and math.isfinite(paint) and paint > 0.0):
        raise DesignError(f"contact pattern: paint={paint!r}, expected a layer > 0 [m]")
    side = design.side if side is None else side
    res = run_tca(design, side=side)
    surfaces = tooth_surfaces(design, side=side)
    blank = surfaces.blank
    if blank is None:  # pragma: no cover - designs always carry their blank
        raise DesignError("contact pattern: the design has no gear blank")
    rolls, offsets = _pattern_rolls(res, surfaces.offset, paint)
    face = np.arange(-5.0, 105.0 + 0.5 * _CELL, _CELL)
    height = np.arange(-25.0, 110.0 + 0.5 * _CELL, _CELL)
    marked = np.zeros((face.size, height.size), dtype=bool)
    path = np.empty((rolls.size, 3))
    for k, (roll, off) in enumerate(zip(rolls, offsets, strict=True)):
        field, ends, has = _roll_region(design, side, float(roll), paint - float(off),
                                        blank.face_width)
        path[k] = field.origin
        proj = _project(blank, ends.reshape(-1, 3)).reshape(ends.shape[0], 2, 2)
        _paint_region(marked, face, height, proj, has & np.all(np.isfinite(proj), axis=(1, 2)))
        report(progress, (k + 1) / (rolls.size + 1))
    curvature = relative_curvature(design, 0.0, side=side)
    ellipse = _mean_ellipse(design, side, paint, blank.face_width, curvature)
    report(progress, 1.0)
    return _assemble(side, paint, face, height, marked, rolls, path, blank, ellipse, curvature)


def _assemble(side: str, paint: float, face: NDArray[np.float64],
              height: NDArray[np.float64], marked: NDArray[np.bool_],
              rolls: NDArray[np.float64], path: NDArray[np.float64], blank: GearBlank,
              ellipse: MeanEllipse, curvature: RelativeCurvature) -> ContactPattern:
    cells = np.argwhere(marked)
    if cells.size == 0:
        raise DesignError("contact pattern: no flank point comes within the paint layer")
    fc, hc = face[cells[:, 0]], height[cells[:, 1]]
    centroid = (float(fc.mean()), float(hc.mean()))
    toe = blank.mean_cone_distance - 0.5 * blank.face_width
    a_c = toe + centroid[0] / 100.0 * blank.face_width
    lo, hi = blank.limits(a_c)
    length = (float(fc.max() - fc.min()) + _CELL) / 100.0 * blank.face_width
    width = (float(hc.max() - hc.min()) + _CELL) / 100.0 * (hi - lo)
    inside = (face[:, None] >= 0.0) & (face[:, None] <= 100.0) & (height[None, :] >= 0.0) \
        & (height[None, :] <= 100.0)
    area = float(np.count_nonzero(marked & inside)) / float(np.count_nonzero(inside))
    proj = _project(blank, path)
    sections = np.array([blank.section(p) for p in path])  # (A, h) [m]
    d = sections - sections.mean(axis=0)
    direction = np.linalg.svd(d, full_matrices=False)[2][0] if len(d) > 1 else np.array([0, 1.0])
    if direction[1] < 0.0:
        direction = -direction
    a_line = np.linspace(toe, toe + blank.face_width, 25)
    root = []
    for a in a_line:
        lo_a, hi_a = blank.limits(a)
        h_root = lo_a - blank.clearance
        root.append((100.0 * (a - toe) / blank.face_width, 100.0 * (h_root - lo_a) / (hi_a - lo_a)))
    return ContactPattern(
        side=side, paint=paint, face=read_only(face), height=read_only(height),
        marked=read_only(marked), rolls=read_only(rolls),
        path_face=read_only(proj[:, 0].copy()), path_height=read_only(proj[:, 1].copy()),
        centroid=centroid, length=length, width=width,
        bias=float(math.atan2(direction[0], direction[1])), area_fraction=area,
        mean_ellipse=ellipse, curvature=curvature, root_line=read_only(np.array(root).T))
