"""Loaded tooth contact analysis over one mesh cycle (docs/ltca.md).

At each pinion roll φ1 of one pitch, every tooth pair j whose unloaded contact lies on
the tooth (pair j at φ1 is pair 0 at x = φ1 − j·p1, identical teeth) is discretized
into the cells of a tangent-plane grid around its contact, with the exact unloaded gap
g of the flanks (:func:`hypoid_exu.tca.gap.gap_field`).  The gear lead d (gear angle
ahead of its kinematic position) is shared by all pairs; a cell s of pair j, with its
pinion flank point r_s, normal n_s and gear lever arm λ_s = n_s·(a2 × (r_s − C2)), is
compressed by the interference

    r_s = λ_s (e_0(x) − d) − g_s

(e_0 the single-pair TE: the gear angle at which pair 0 touches at x).  The cells carry
forces f >= 0 that close the interference elastically (compliance = half-space within
each pair + the bending and shear of both members' teeth, no coupling between pairs),
with Σ f_s λ_s = T, the gear torque (:func:`.contact.solve_contact`).  Per roll: the
loads per pair, the pressures, the loaded TE d, the mesh stiffness k = dF/dδ along the
mean normal (F = T/λ_ref, δ = −λ_ref·d) from the contact set, and the cells' eq. 30a
data.

Blank rule ``"strict"`` (the TCA's ``te_peak_to_peak_strict``): a pair is in mesh only
while its unloaded contact is on the tooth, and only grid nodes on the tooth (both
blanks) are cells; a pair past the blank that would be compressed is reported
(``cut_off``), and a loaded area that reaches the tooth boundary is flagged as edge
contact.  The gap field is not defined past the blank, so the extended-flank rule of
the unloaded TCA has no loaded counterpart here.

Grid: ``cells = (n_a, n_b)`` nodes along the long and the short axis of each pair's
contact, spanning ±√(2 δ_r/κ) with κ the pair's relative curvatures and δ_r the reach
of the interference (1.5 × the elastic approach of the mean roll from a first solve
there, at least that approach plus the paint layer: a pair's loaded area is bounded by
its own approach, its marked area by that plus the paint); a loaded area that reaches
the grid's outer ring widens the grid (of this and the following rolls) by a quarter and
the roll is solved again.  Cells whose gap exceeds the interference cannot touch (the
compliance coefficients are >= 0) and are left out of the solve; the check after it adds
any that should have been in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from ..design.spec import GeometryDesign
from ..errors import ContactError, ConvergenceError, DesignError
from ..geometry.assembly import member_placement
from ..geometry.blank import GearBlank
from ..geometry.frames import gear_to_fixed, pinion_to_fixed
from ..geometry.surfaces import tooth_surfaces
from ..progress import Progress, report
from ..tca import TCAResult, run_tca
from ..tca.gap import GapField, gap_field, relative_curvature
from ..tca.pattern import PAINT_THICKNESS
from ..units import DEG
from .contact import CONTACT_METHODS, solve_contact
from .halfspace import contact_modulus, grid_compliance
from .hertz import HertzCheck, hertz_check
from .result import LoadedPair, LoadedRoll, LTCAResult

__all__ = ["BLANK_RULE", "COMPLIANCE_MODELS", "DEFAULT_CELLS", "DEFAULT_ROLLS", "PAINT_THICKNESS",
           "mean_point_hertz", "run_ltca"]

#: compliance models: the teeth of both members + the half-space, or the half-space only
COMPLIANCE_MODELS = ("fe", "plate", "halfspace")
#: the blank rule of the loaded contact (module docstring)
BLANK_RULE = "strict"
#: grid nodes along the long and the short axis of a pair's contact
DEFAULT_CELLS = (41, 21)
#: uniform roll positions over one pinion pitch
DEFAULT_ROLLS = 21
_GEAR_AXIS = np.array([-1.0, 0.0, 0.0])  # drive sense about −x_f (docs/tca.md), nominal
_STIFFNESS_GUESS = 3e8  # [N/m] a pair's stiffness for the first grid only
_ENTER_EPS = 1e-7  # [rad] a roll just before a pair enters / after it leaves
_MAX_WIDEN = 4
_WIDEN = 1.25  # grid growth when a loaded area reaches its outer ring
_REACH = 1.5  # grid reach / approach of the mean roll
_MAX_PASSES = 8


@dataclass(frozen=True, kw_only=True)
class _Context:
    design: GeometryDesign
    tca: TCAResult
    torque: float
    compliance: str
    method: str
    cells: tuple[int, int]
    modulus: float
    ratio: float  # N1/N2
    pitch: float
    span: tuple[float, float]  # on-tooth interval of pair 0 [rad]
    origin1: NDArray[np.float64]
    origin2: NDArray[np.float64]
    gear_turn: NDArray[np.float64] | None  # Rot_z(ΔΣ) of the assembly errors
    gear_axis: NDArray[np.float64]  # the gear's drive-sense axis in S_f
    blank: GearBlank | None
    lam_ref: float
    e0: CubicSpline
    tooth: tuple[Any, ...]
    paint: float
    dense: bool
    widen: list[float] = field(default_factory=lambda: [1.0, 1.0])
    reach: list[float] = field(default_factory=lambda: [0.0])


@dataclass
class _PairCells:
    """The on-tooth grid nodes of one pair at one roll: all candidates for cells."""

    pair: int
    x: float
    field: GapField
    step: tuple[float, float]
    e0: float
    ia: NDArray[np.int_]
    ib: NDArray[np.int_]
    gap: NDArray[np.float64]
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    lever: NDArray[np.float64]
    edge_node: NDArray[np.bool_]  # next to a node off the tooth
    outer_a: NDArray[np.bool_]  # on the grid's ends along the long axis
    outer_b: NDArray[np.bool_]
    capped_a: bool  # the long axis already spans the face width each way


def _lever(points: NDArray[np.float64], normals: NDArray[np.float64],
           centre2: NDArray[np.float64], axis: NDArray[np.float64] = _GEAR_AXIS
           ) -> NDArray[np.float64]:
    return np.asarray(np.sum(normals * np.cross(axis, points - centre2), axis=-1), float)


def _gear_turn(design: GeometryDesign) -> NDArray[np.float64] | None:
    """Rot_z(ΔΣ) by which the assembly errors turn the gear (None: not turned); ΔE, ΔP
    and ΔG only shift the members, which the TCA's mean contact already carries."""
    placement = member_placement(getattr(design, "assembly", None), 0.0)  # turn: any E
    return None if placement is None else placement.gear_turn


def _gear_rotation(turn: NDArray[np.float64] | None, roll: float) -> NDArray[np.float64]:
    """S_2 -> S_f of the gear at ``roll``, turned as the assembly errors place it."""
    return gear_to_fixed(roll) if turn is None else turn @ gear_to_fixed(roll)


def _pair_cells(ctx: _Context, pair: int, x: float) -> _PairCells:
    n_a, n_b = ctx.cells
    curv = relative_curvature(ctx.design, x)
    reach = ctx.reach[0]
    face = ctx.blank.face_width if ctx.blank is not None else 0.05
    half_a = min(ctx.widen[0] * math.sqrt(2.0 * reach / max(curv.kappa_a, 1e-9)), face)
    half_b = ctx.widen[1] * math.sqrt(2.0 * reach / curv.kappa_b)
    gf = gap_field(ctx.design, x, half_width_a=half_a, half_width_b=half_b, n_a=n_a, n_b=n_b)
    on = np.asarray(gf.on_tooth, bool) & np.isfinite(gf.gap)
    ia, ib = np.nonzero(on)
    off = ~on
    pad = np.pad(off, 1, constant_values=False)  # outside the grid is not "off the tooth"
    near_off = (pad[:-2, 1:-1] | pad[2:, 1:-1] | pad[1:-1, :-2] | pad[1:-1, 2:])[ia, ib]
    pts = np.asarray(gf.pinion_points)[ia, ib]
    nrm = np.asarray(gf.pinion_normals)[ia, ib]
    return _PairCells(
        pair=pair, x=x, field=gf, step=(2.0 * half_a / (n_a - 1), 2.0 * half_b / (n_b - 1)),
        e0=float(gf.gear_roll - x * ctx.ratio), ia=ia - n_a // 2, ib=ib - n_b // 2,
        gap=np.asarray(gf.gap)[ia, ib], points=pts, normals=nrm,
        lever=_lever(pts, nrm, ctx.origin2, ctx.gear_axis), edge_node=near_off,
        outer_a=(ia == 0) | (ia == n_a - 1), outer_b=(ib == 0) | (ib == n_b - 1),
        capped_a=half_a >= face)


def _block(ctx: _Context, pc: _PairCells, sel: NDArray[np.intp]) -> NDArray[np.float64]:
    """Compliance of the selected cells of one pair [m/N]: half-space + both teeth."""
    c = grid_compliance(pc.ia[sel], pc.ib[sel], pc.step[0], pc.step[1], ctx.modulus)
    if ctx.tooth:
        pinion, gear = ctx.tooth
        r1 = pinion_to_fixed(ctx.tca.mean_pinion_roll + pc.x)
        r2 = _gear_rotation(ctx.gear_turn, ctx.tca.mean_gear_roll + pc.field.gear_roll)
        pts, nrm = pc.points[sel], pc.normals[sel]
        gear_pts = pts + pc.gap[sel, None] * np.asarray(pc.field.normal)
        c = c + pinion.matrix((pts - ctx.origin1) @ r1, nrm @ r1)
        c = c + gear.matrix((gear_pts - ctx.origin2) @ r2, nrm @ r2)
    return c


def _projection(blank: GearBlank | None, points: NDArray[np.float64]
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Points in S_f on the gear tooth's projection: (% face width toe → heel, % working
    depth pinion tip line → face cone)."""
    if blank is None or points.shape[0] == 0:
        return np.zeros(points.shape[0]), np.zeros(points.shape[0])
    face, depth = np.empty(points.shape[0]), np.empty(points.shape[0])
    toe = blank.mean_cone_distance - 0.5 * blank.face_width
    for i, p in enumerate(points):
        a, h = blank.section(p)
        lo, hi = blank.limits(a)
        face[i] = 100.0 * (a - toe) / blank.face_width
        depth[i] = 100.0 * (h - lo) / (hi - lo)
    return face, depth


def _pairs_at(ctx: _Context, phi: float) -> list[tuple[int, float]]:
    lo, hi = ctx.span
    p = ctx.pitch
    j_lo, j_hi = math.ceil((phi - hi) / p - 1e-12), math.floor((phi - lo) / p + 1e-12)
    return [(j, phi - j * p) for j in range(j_lo, j_hi + 1) if lo <= phi - j * p <= hi]


def _cut_off(ctx: _Context, phi: float, d: float) -> bool:
    """A pair past the blank (on its marched path) whose rigid approach is positive."""
    lo, hi = ctx.span
    x0, x1 = float(ctx.tca.marched_roll[0]), float(ctx.tca.marched_roll[-1])
    for j in range(-3, 4):
        x = phi - j * ctx.pitch
        if x0 <= x <= x1 and not (lo <= x <= hi) and float(ctx.e0(x)) - d > 0.0:
            return True
    return False


def _solve_roll(ctx: _Context, phi: float, approach_guess: float,
                warm: dict[int, set[tuple[int, int]]]) -> tuple[LoadedRoll, bool]:
    """Equilibrium at one roll, starting from a guess of the elastic approach [m] of the
    leading pair; returns the roll and whether the grid must widen."""
    pcs = [_pair_cells(ctx, j, x) for j, x in _pairs_at(ctx, phi)]
    if not pcs:
        raise ContactError(f"LTCA: no tooth pair is on the tooth at pinion roll"
                           f" {phi / DEG:.3f} deg from the mean position (blank rule"
                           f" {BLANK_RULE!r})")
    d = max(pc.e0 for pc in pcs) - approach_guess / ctx.lam_ref  # the leading pair touches
    # every cell that the loaded flanks bring within the paint layer is in the solve
    margin = math.inf if ctx.dense else max(0.25 * approach_guess, ctx.paint) + 0.05e-6
    iterations = 0
    for _ in range(_MAX_PASSES):
        sels = [np.flatnonzero(pc.gap < pc.lever * (pc.e0 - d) + margin) for pc in pcs]
        used = [(pc, s) for pc, s in zip(pcs, sels, strict=True) if s.size]
        blocks = [_block(ctx, pc, s) for pc, s in used]
        lever = np.concatenate([pc.lever[s] for pc, s in used])
        interference = np.concatenate([pc.lever[s] * pc.e0 - pc.gap[s] for pc, s in used])
        start = np.concatenate([
            np.array([(int(a), int(b)) in warm.get(pc.pair, set())
                      for a, b in zip(pc.ia[s], pc.ib[s], strict=True)], bool)
            for pc, s in used])
        sol = solve_contact(blocks, lever, interference, ctx.torque, method=ctx.method,
                            active0=start if start.any() and not ctx.dense else None)
        iterations += sol.n_iter
        d_new = sol.rigid
        # cells that can touch, or come within the paint layer, must have been solved
        missing = any(np.any(np.setdiff1d(
            np.flatnonzero(pc.gap < pc.lever * (pc.e0 - d_new) + ctx.paint), s).size)
            for pc, s in zip(pcs, sels, strict=True))
        d = d_new
        if not missing:
            break
        margin *= 2.0
    else:
        raise ConvergenceError(f"LTCA at pinion roll {phi / DEG:.3f} deg: the cells in"
                               f" reach of the interference kept growing ({_MAX_PASSES}"
                               " passes)")
    return _assemble(ctx, phi, d, used, sol, warm, iterations)


def _marked(ctx: _Context, pc: _PairCells, s: NDArray[np.intp], separation: NDArray[np.float64]
            ) -> NDArray[np.float64]:
    """Gear flank points [m] of the cells the loaded flanks bring within the paint layer
    (the loaded contact pattern a marking compound shows), contact cells included."""
    idx = s[separation <= ctx.paint]
    return np.asarray(pc.points[idx] + pc.gap[idx, None] * np.asarray(pc.field.normal), float)


def _assemble(ctx: _Context, phi: float, d: float, used: list[tuple[_PairCells, Any]],
              sol: Any, warm: dict[int, set[tuple[int, int]]], iterations: int
              ) -> tuple[LoadedRoll, bool]:
    pairs, rows = [], []
    widen = False
    k0 = 0
    marked = []
    for pc, s in used:
        f = sol.force[k0:k0 + s.size]
        ks = sol.cell_stiffness[k0:k0 + s.size]
        marked.append(_marked(ctx, pc, s, sol.separation[k0:k0 + s.size]))
        k0 += s.size
        on = f > 0.0
        idx = s[on]
        area = pc.step[0] * pc.step[1]
        outer_a, outer_b = bool(np.any(pc.outer_a[idx])), bool(np.any(pc.outer_b[idx]))
        if outer_a and not pc.capped_a:
            ctx.widen[0] *= _WIDEN
            widen = True
        if outer_b:
            ctx.widen[1] *= _WIDEN
            widen = True
        warm[pc.pair] = {(int(a), int(b)) for a, b in zip(pc.ia[idx], pc.ib[idx], strict=True)}
        pairs.append(LoadedPair(
            pair=pc.pair, roll=pc.x, load=float(f.sum()), torque=float(f @ pc.lever[s]),
            max_pressure=float(f.max(initial=0.0)) / area,
            approach=ctx.lam_ref * (pc.e0 - d), edge=bool(np.any(pc.edge_node[idx]))))
        rows.append((pc, idx, f[on], ks[on], area))
    pts = np.concatenate([pc.points[i] for pc, i, *_ in rows]) if rows else np.zeros((0, 3))
    gear_pts = np.concatenate([pc.points[i] + pc.gap[i, None] * np.asarray(pc.field.normal)
                               for pc, i, *_ in rows])
    face, depth = _projection(ctx.blank, gear_pts)
    marked_face, marked_depth = _projection(ctx.blank, np.concatenate(marked))
    roll = LoadedRoll(
        roll=phi, gear_lead=d, pairs=tuple(pairs),
        stiffness=sol.stiffness / ctx.lam_ref ** 2, torque_residual=sol.load_residual,
        cell_points=pts, cell_normals=np.concatenate([pc.normals[i] for pc, i, *_ in rows]),
        cell_forces=np.concatenate([f for _, _, f, _, _ in rows]),
        cell_pressures=np.concatenate([f / a for _, _, f, _, a in rows]),
        cell_stiffness=np.concatenate([k for _, _, _, k, _ in rows]),
        cell_lever_arms=np.concatenate([pc.lever[i] for pc, i, *_ in rows]),
        cell_pair=np.concatenate([np.full(i.size, pc.pair) for pc, i, *_ in rows]),
        cell_face_pct=face, cell_depth_pct=depth, marked_face_pct=marked_face,
        marked_depth_pct=marked_depth, cut_off=_cut_off(ctx, phi, d),
        iterations=iterations)
    return roll, widen


def _roll_grid(tca: TCAResult, rolls: int, span: tuple[float, float]
               ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Uniform rolls over one pitch (centred, so 0 is one for odd counts), plus the rolls
    where a pair enters or leaves the tooth (on both sides) and the transfer points."""
    p = tca.pitch
    uniform = (np.arange(rolls) - 0.5 * (rolls - 1)) * p / rolls
    extra: list[float] = []
    for b, side in ((span[0], -1.0), (span[1], 1.0)):
        for j in range(-3, 4):
            phi = b + j * p
            if -0.5 * p <= phi < 0.5 * p:
                extra += [phi, phi + side * _ENTER_EPS]
    for t in tca.transfer_rolls:
        for j in range(-1, 2):
            if -0.5 * p <= t + j * p < 0.5 * p:
                extra.append(t + j * p)
    allr = np.concatenate([uniform, extra])
    flag = np.concatenate([np.ones(uniform.size, bool), np.zeros(len(extra), bool)])
    order = np.argsort(allr, kind="stable")
    return allr[order], flag[order]


def _tooth_models(design: GeometryDesign, compliance: str) -> tuple[Any, ...]:
    if compliance == "halfspace":
        return ()
    try:
        from .tooth_models import tooth_compliance
    except ImportError:  # pragma: no cover - a build without the tooth models
        raise DesignError(f"LTCA: compliance={compliance!r} needs the tooth models, which"
                          " this build does not have; use 'halfspace'") from None
    return (tooth_compliance(design, "pinion", model=compliance),
            tooth_compliance(design, "gear", model=compliance))


#: [m] the thickest paint layer taken as such (a marking compound is some micrometres)
_MAX_PAINT = 1e-3
#: [m] a loaded approach beyond this is no elastic tooth contact (a torque unit mistake)
_MAX_APPROACH = 0.5e-3


def run_ltca(design: GeometryDesign, torque: float, *, compliance: str = "plate",
             rolls: int = DEFAULT_ROLLS, cells: tuple[int, int] = DEFAULT_CELLS,
             method: str = "active-set", paint: float = PAINT_THICKNESS,
             dense: bool = False, progress: Progress | None = None) -> LTCAResult:
    """Loaded tooth contact analysis of the drive flanks over one mesh cycle.

    Parameters
    ----------
    design : GeometryDesign
        Needs ``[gearset]``, ``[gear_machine]`` and ``[pinion_machine]`` (the TCA).
    torque : float
        Gear torque T > 0 [N m] carried by the drive flanks.
    compliance : {"fe", "plate", "halfspace"}
        Tooth bending and shear of both members by the finite-element or the plate
        model, plus the half-space; or the half-space alone.
    rolls : int
        Uniform roll positions over one pinion pitch (>= 21); the rolls where a pair
        enters or leaves the tooth and the transfer points are added.
    cells : tuple of int
        Odd numbers of grid nodes along the long and the short axis of each pair's
        contact (>= 11 and >= 7).
    method : {"active-set", "nnls"}
        Contact solver (:func:`.contact.solve_contact`).
    paint : float
        Marking-compound layer [m] of the loaded pattern: the cells whose loaded
        separation is at most this (Gleason's 0.00025 in by default).
    dense : bool
        Solve every on-tooth cell of every pair, each roll from a cold start, instead of
        the cells within reach of the interference started from the last roll's
        contact set: the same solution, the reference of the benchmark.
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    LTCAResult
    """
    if not (isinstance(torque, (int, float)) and math.isfinite(torque) and torque > 0.0):
        raise DesignError(f"LTCA: torque={torque!r}, expected > 0 [N m]")
    if compliance not in COMPLIANCE_MODELS:
        raise DesignError(f"LTCA: compliance={compliance!r}, expected one of"
                          f" {', '.join(COMPLIANCE_MODELS)}")
    if not (isinstance(paint, (int, float)) and math.isfinite(paint) and paint > 0.0):
        raise DesignError(f"LTCA: paint={paint!r}, expected a layer thickness > 0 [m]")
    if paint > _MAX_PAINT:
        raise DesignError(f"LTCA: paint={paint!r} [m] is a layer of {paint * 1e3:g} mm;"
                          " expected micrometres given in metres (e.g. 6.35e-6)")
    if method not in CONTACT_METHODS:
        raise DesignError(f"LTCA: method={method!r}, expected one of"
                          f" {', '.join(CONTACT_METHODS)}")
    if isinstance(rolls, bool) or not isinstance(rolls, int) or rolls < 21:
        raise DesignError(f"LTCA: rolls={rolls!r}, expected a whole number >= 21")
    n_a, n_b = (int(c) for c in cells)
    if n_a < 11 or n_b < 7 or n_a % 2 == 0 or n_b % 2 == 0:
        raise DesignError(f"LTCA: cells={cells!r}, expected odd numbers >= 11 and >= 7")
    tca = run_tca(design, side="drive")
    if len(tca.on_tooth_intervals) != 1 or tca.te_peak_to_peak_strict is None:
        raise ContactError("LTCA: the pair's path must be on the tooth in one interval and"
                           " the pairs must overlap on the tooth (the TCA's"
                           " te_peak_to_peak_strict)")
    span = tca.on_tooth_intervals[0]
    mean = tca.mean
    origin1 = np.asarray(mean.point) - pinion_to_fixed(mean.pinion_roll) @ mean.point_pinion
    turn = _gear_turn(design)
    axis = _GEAR_AXIS if turn is None else -turn[:, 0]
    origin2 = np.asarray(mean.point) - _gear_rotation(turn, mean.gear_roll) @ mean.point_gear
    lam_ref = float(_lever(np.asarray(mean.point), np.asarray(mean.normal), origin2, axis))
    ctx = _Context(design=design, tca=tca, torque=float(torque), compliance=compliance,
                   method=method, cells=(n_a, n_b), modulus=contact_modulus(),
                   ratio=tca.pinion_teeth / tca.gear_teeth, pitch=tca.pitch, span=span,
                   origin1=origin1, origin2=origin2, gear_turn=turn, gear_axis=axis,
                   blank=tooth_surfaces(design, side="drive").blank, lam_ref=lam_ref,
                   e0=CubicSpline(tca.marched_roll, tca.marched_te),
                   tooth=_tooth_models(design, compliance), paint=float(paint),
                   dense=bool(dense))
    # first grid from a guessed pair stiffness, then the reach from the mean roll's solve
    guess = (torque / lam_ref) / _STIFFNESS_GUESS
    ctx.reach[0] = guess
    first, _ = _solve_roll(ctx, 0.0, guess, {})
    approach = max(p.approach for p in first.pairs)
    if approach > _MAX_APPROACH:
        raise DesignError(f"LTCA: torque={torque:g} N m presses the teeth"
                          f" {approach * 1e3:.3g} mm into each other at the mean position;"
                          f" expected an elastic contact (approach below"
                          f" {_MAX_APPROACH * 1e3:g} mm): check the torque and its unit"
                          " [N m]")
    ctx.reach[0] = max(_REACH * approach, approach + ctx.paint)
    grid, uniform = _roll_grid(tca, rolls, span)
    out: list[LoadedRoll] = []
    warm: dict[int, set[tuple[int, int]]] = {}
    for k, phi in enumerate(grid):
        for _ in range(_MAX_WIDEN + 1):  # a loaded area at the grid's edge: wider grid
            roll, widen = _solve_roll(ctx, float(phi), approach, warm)
            if not widen:
                break
        else:
            raise ConvergenceError(f"LTCA at pinion roll {phi / DEG:.3f} deg: the loaded area"
                                   f" still reaches the edge of a grid widened {_MAX_WIDEN}"
                                   " times")
        out.append(roll)
        approach = max(p.approach for p in roll.pairs)
        report(progress, (k + 1) / grid.size)
    return LTCAResult(torque=float(torque), compliance=compliance, blank_rule=BLANK_RULE,
                      rolls=tuple(out), uniform=uniform, reference_lever_arm=lam_ref,
                      pitch=tca.pitch, unloaded_te_peak_to_peak=tca.te_peak_to_peak_strict,
                      cells=(n_a, n_b), paint=float(paint))


def mean_point_hertz(design: GeometryDesign, torque: float, *,
                     cells: tuple[int, int] = (41, 25)) -> HertzCheck:
    """The contact solver on Hertz's problem at the TCA mean contact: the relative
    curvatures there (:func:`hypoid_exu.tca.gap.relative_curvature`), the normal load
    T/λ2 of one pair carrying the gear torque T, half-space compliance only, the
    quadratic gap on an unbounded plane.

    Parameters
    ----------
    design : GeometryDesign
        As for :func:`run_ltca`.
    torque : float
        Gear torque T > 0 [N m].
    cells : tuple of int
        Odd grid sizes (:func:`.hertz.hertz_check`).

    Returns
    -------
    HertzCheck
    """
    if not (isinstance(torque, (int, float)) and math.isfinite(torque) and torque > 0.0):
        raise DesignError(f"Hertz check: torque={torque!r}, expected > 0 [N m]")
    tca = run_tca(design, side="drive")
    mean = tca.mean
    turn = _gear_turn(design)
    origin2 = np.asarray(mean.point) - _gear_rotation(turn, mean.gear_roll) @ mean.point_gear
    lam = float(_lever(np.asarray(mean.point), np.asarray(mean.normal), origin2,
                       _GEAR_AXIS if turn is None else -turn[:, 0]))
    curv = relative_curvature(design, 0.0)
    return hertz_check(torque / lam, curv.kappa_a, curv.kappa_b, contact_modulus(),
                       cells=cells)
