"""Frequency response of the separating mesh by harmonic balance: the whole curve, its
stability and bifurcations, and the branches an up/down stepped sweep would follow.

:func:`hb_frequency_curve` follows the periodic solutions of the standing, preloaded
driveline under ε = A sin 2πft (:mod:`hypoid_exu.studies.hb`) over a frequency range by
pseudo-arclength continuation (:mod:`hypoid_exu.studies.arclength`), through the folds of
the softening resonance, so the unstable middle branch comes out too.  Every point gets
its Floquet multipliers (:mod:`hypoid_exu.studies.hb_stability`).  A continuation that
stops inside the range (a non-smooth end of a branch) is restarted from the other end of
the range, so a curve can have two segments.

Events between neighbouring curve points are reported with their kind:

* "fold": the curve turns back in frequency (a multiplier through +1);
* "period doubling" / "Neimark-Sacker": stability lost or regained through −1 or by a
  complex pair, away from a fold;
* "grazing": the drive flank starts (or stops) separating, min c(t) = 0 (Wang & Lim's
  first contact loss); "coast grazing": the coast flank starts to be hit;
* "branch end": the corrector stalled below its smallest step.

:func:`hb_sweep` turns the curve into what a stepped up and down sweep on a grid would
see: each direction stays on the stable stretch of the curve it is on (stable, monotonic
in frequency) as long as that stretch covers the next grid value, and otherwise jumps to
the stable solution nearest in state at that value (none: the point has no stable
periodic solution and is reported unstable).  The branches then carry the jumps and the
hysteresis of :mod:`hypoid_exu.studies.continuation`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from ..design.spec import GearSetDesign
from ..errors import ConvergenceError, DesignError, HypoidExuError
from ..linear.frf import frequency_response
from ..progress import Progress
from ..results import Axes, Result
from .arclength import ArclengthResult, continue_curve
from .hb import HBProblem, HBSolution, build_hb_problem, solve_hb
from .hb_stability import Bifurcation, FloquetResult, floquet, multiplier_kind
from .sweep_branches import ContinuationSweep, Jump, SweepBranch, SweepPoint

__all__ = ["CurvePoint", "Bifurcation", "HBCurve", "HBSweep", "hb_frequency_curve",
           "hb_sweep", "HARMONICS_TOL", "MAX_HARMONICS"]

#: the harmonics are enough when doubling them changes the AC RMS by less than this
HARMONICS_TOL = 0.005
MAX_HARMONICS = 96
_FD_REL = 1e-7  # relative frequency step of ∂R/∂f


@dataclass(frozen=True, kw_only=True)
class CurvePoint:
    """A point of the continuation curve: the solution, its multipliers, its segment."""

    solution: HBSolution
    floquet: FloquetResult
    segment: int
    dfreq: float  # df/ds along the curve (sign: the curve's direction in frequency)

    @property
    def freq_hz(self) -> float:
        return self.solution.freq_hz

    @property
    def stable(self) -> bool:
        return self.floquet.stable

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {**self.solution.to_dict(), **self.floquet.to_dict(), "segment": self.segment}


@dataclass(frozen=True, kw_only=True)
class HBCurve:
    """The continuation curve over a frequency range.

    Parameters
    ----------
    points : tuple of CurvePoint
        In curve order, segment by segment.
    bifurcations : tuple of Bifurcation
        Events in curve order.
    harmonics_used : int
        H after the convergence rule.
    harmonics_check : dict
        {"harmonics", "doubled", "freq_hz", "rms_change"}: the AC RMS change from H to 2H
        at the curve's largest response.
    problem : HBProblem
        The problem at ``harmonics_used``.
    wall_s : float
        Wall time [s].
    """

    points: tuple[CurvePoint, ...]
    bifurcations: tuple[Bifurcation, ...]
    harmonics_used: int
    harmonics_check: dict[str, Any]
    problem: HBProblem = field(repr=False)
    wall_s: float = 0.0

    def segments(self) -> list[list[CurvePoint]]:
        """Points grouped by segment."""
        out: dict[int, list[CurvePoint]] = {}
        for p in self.points:
            out.setdefault(p.segment, []).append(p)
        return [out[k] for k in sorted(out)]

    def solutions_at(self, freq_hz: float) -> list[tuple[NDArray[np.float64], bool]]:
        """Interpolated states (coefficients) where the curve crosses ``freq_hz`` and
        whether both neighbouring points are stable."""
        out = []
        for seg in self.segments():
            for a, b in zip(seg[:-1], seg[1:], strict=True):
                fa, fb = a.freq_hz, b.freq_hz
                if (fa - freq_hz) * (fb - freq_hz) <= 0.0 and fa != fb:
                    w = (freq_hz - fa) / (fb - fa)
                    x = (1 - w) * a.solution.coefficients + w * b.solution.coefficients
                    out.append((x, a.stable and b.stable))
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"points": [p.to_dict() for p in self.points],
                "bifurcations": [b.to_dict() for b in self.bifurcations],
                "harmonics_used": self.harmonics_used,
                "harmonics_check": self.harmonics_check, "wall_s": self.wall_s}


def _scaled(problem: HBProblem, f_scale: float) -> Any:
    a = problem.amplitude

    def fun(y: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        x, f = y[:-1] * a, float(y[-1]) * f_scale
        r, j = problem.residual(x, f)
        df = _FD_REL * f
        r2, _ = problem.residual(x, f + df, jacobian=False)
        assert j is not None
        jac = np.hstack([j, ((r2 - r) / df * f_scale / a)[:, None]])
        return r / a, jac

    return fun


def _follow(problem: HBProblem, f_lo: float, f_hi: float, f_scale: float,
            progress: Progress | None) -> list[tuple[list[tuple[float, NDArray[np.float64],
                                                           float]], str]]:
    """Segments of (f, x, df/ds) by continuation from f_lo up, and from f_hi down if the
    first stops short."""
    fun = _scaled(problem, f_scale)
    a = problem.amplitude
    segs = []
    span_ = f_hi - f_lo

    def run(f0: float, direction: float) -> ArclengthResult:
        y0 = np.concatenate([_start(problem, f0) / a, [f0 / f_scale]])

        def tick(p: Any) -> bool:
            if progress is not None:
                done = (p.parameter * f_scale - f_lo) / span_
                progress(0.8 * (done if direction > 0 else 1.0 - done))
            return True

        return continue_curve(fun, y0, bounds=(f_lo / f_scale, f_hi / f_scale), step=0.3,
                              step_min=2e-4, step_max=1.0, direction=direction, tol=1e-9,
                              max_points=3000, on_point=tick)

    for f0, d in ((f_lo, 1.0), (f_hi, -1.0)):
        res = run(f0, d)
        pts = [(p.parameter * f_scale, p.y[:-1] * a, float(p.tangent[-1])) for p in res.points]
        segs.append((pts, res.stop))
        if res.stop == "bound" and abs(pts[-1][0] - (f_hi if d > 0 else f_lo)) < 1e-6 * f_hi:
            break  # the whole range in one segment
    return segs


def _start(problem: HBProblem, freq_hz: float) -> NDArray[np.float64]:
    """A periodic state at ``freq_hz``: Newton from the linear solution, or, where that
    fails (only a separating state exists there), continuation in the TE amplitude from a
    twentieth of it (linear) through its folds."""
    s = solve_hb(problem, freq_hz, raise_on_failure=False)
    if s is not None:
        return s.coefficients
    from .hb_parameter import follow_parameter

    small = replace(problem, amplitude=problem.amplitude / 20.0)
    res, scale_x, scale_p = follow_parameter(small, freq_hz, parameter="amplitude",
                                             stop=problem.amplitude)
    end = res.points[-1]
    if res.stop != "bound" or abs(end.parameter * scale_p / problem.amplitude - 1.0) > 1e-9:
        raise ConvergenceError(f"harmonic balance at {freq_hz:g} Hz: no periodic state found"
                               " (Newton from the linear state and the continuation in the"
                               " TE amplitude both failed)")
    s = solve_hb(problem, freq_hz, start=end.y[:-1] * scale_x)
    assert s is not None
    return s.coefficients


def _events(points: list[CurvePoint], stop: str) -> list[Bifurcation]:
    out: list[Bifurcation] = []
    seg = points[0].segment
    turns = [i for i in range(1, len(points)) if points[i - 1].dfreq * points[i].dfreq < 0.0]
    for i in range(1, len(points)):
        a, b = points[i - 1], points[i]
        if i in turns:
            fold = min((a, b), key=lambda p: abs(p.floquet.leading - 1.0))
            out.append(Bifurcation(kind="fold", value=0.5 * (a.freq_hz + b.freq_hz),
                                   multiplier=fold.floquet.leading, segment=seg))
        elif a.stable != b.stable:
            u = a if not a.stable else b
            kind = multiplier_kind(u.floquet.leading)
            # a real multiplier through +1 beside a turn is that fold, found by the turn
            if not (kind == "fold" and any(abs(i - k) <= 2 for k in turns)):
                ma, mb = abs(a.floquet.leading), abs(b.floquet.leading)
                w = (1.0 - ma) / (mb - ma) if mb != ma else 0.5
                out.append(Bifurcation(kind=kind, value=a.freq_hz + w * (b.freq_hz - a.freq_hz),
                                       multiplier=u.floquet.leading, segment=seg))
        for name, qa, qb in (("grazing", a.solution.min_approach, b.solution.min_approach),
                             ("coast grazing", a.solution.max_coast_approach,
                              b.solution.max_coast_approach)):
            if math.isfinite(qa) and math.isfinite(qb) and qa * qb < 0.0:
                w = qa / (qa - qb)
                out.append(Bifurcation(kind=name, value=a.freq_hz + w * (b.freq_hz - a.freq_hz),
                                       multiplier=None, segment=seg))
    if stop == "step":
        last = points[-1]
        out.append(Bifurcation(kind="branch end", value=last.freq_hz,
                               multiplier=last.floquet.leading, segment=seg))
    return out


def hb_frequency_curve(design: GearSetDesign, f_lo: float, f_hi: float, *, amplitude: float,
                       load_torque: float, f_scale: float = 10.0, harmonics: int | None = None,
                       start_harmonics: int = 16, subharmonic: int = 1,
                       problem: HBProblem | None = None,
                       progress: Progress | None = None) -> HBCurve:
    """The periodic solutions over [f_lo, f_hi] with stability and events.

    Parameters
    ----------
    design : GearSetDesign
        The design (``[mesh] law``, ``backlash_um``; stiffness-proportional damping).
    f_lo, f_hi : float
        Frequency range [Hz], 0 < f_lo < f_hi.
    amplitude : float
        TE amplitude [m].
    load_torque : float
        Preload on the load [N m] >= 0.
    f_scale : float
        Frequency unit of the arclength [Hz]: the largest step covers about this much of
        the range off resonance (a sweep's grid step).
    harmonics : int, optional
        H fixed; default: from ``start_harmonics`` doubled until doubling changes the AC
        RMS at the largest response by less than :data:`HARMONICS_TOL`.
    subharmonic : int
        ν: solutions of period ν/f.
    problem : HBProblem, optional
        A prepared problem (its H is used as given).
    progress : callable, optional
        Fraction done.

    Returns
    -------
    HBCurve
    """
    if not (math.isfinite(f_lo) and math.isfinite(f_hi) and 0.0 < f_lo < f_hi):
        raise DesignError(f"frequency range {f_lo!r} to {f_hi!r}: expected 0 < from < to [Hz]")
    if not (math.isfinite(f_scale) and f_scale > 0.0):
        raise DesignError(f"f_scale={f_scale!r}: expected a frequency > 0 [Hz]")
    t0 = time.perf_counter()
    fixed = problem is not None or harmonics is not None
    h = problem.harmonics if problem is not None else (harmonics or start_harmonics)
    prob = problem if problem is not None else build_hb_problem(
        design, amplitude=amplitude, load_torque=load_torque, harmonics=h,
        subharmonic=subharmonic)
    with threadpool_limits(limits=1, user_api="blas"):
        while True:
            segs = _follow(prob, f_lo, f_hi, f_scale, progress)
            check = _harmonics_check(prob, segs)
            if fixed or check["rms_change"] < HARMONICS_TOL or 2 * h > MAX_HARMONICS:
                break
            h *= 2
            prob = prob.with_harmonics(h)
        points: list[CurvePoint] = []
        events: list[Bifurcation] = []
        for k, (seg, stop) in enumerate(segs):
            cps = []
            for f, x, df in seg:
                sol = prob.solution(x, f)
                cps.append(CurvePoint(solution=sol, floquet=floquet(prob, sol), segment=k,
                                      dfreq=df))
            points.extend(cps)
            if cps:
                events.extend(_events(cps, stop))
    if progress is not None:
        progress(1.0)
    return HBCurve(points=tuple(points), bifurcations=tuple(events), harmonics_used=h,
                   harmonics_check=check, problem=prob, wall_s=time.perf_counter() - t0)


def _harmonics_check(prob: HBProblem, segs: list[Any]) -> dict[str, Any]:
    """AC RMS change from H to 2H at the curve's largest response."""
    best = None
    for seg, _ in segs:
        for f, x, _ in seg:
            r = prob.solution(x, f).rms_ac
            if best is None or r > best[0]:
                best = (r, f, x)
    assert best is not None
    r, f, x = best
    big = prob.with_harmonics(2 * prob.harmonics)
    s2 = solve_hb(big, f, start=prob.resample(x, big.harmonics), raise_on_failure=False)
    change = abs(s2.rms_ac / r - 1.0) if s2 is not None and r > 0.0 else math.inf
    return {"harmonics": prob.harmonics, "doubled": big.harmonics, "freq_hz": f,
            "rms_change": change}


@dataclass(frozen=True, kw_only=True)
class HBSweep(Result):
    """An up/down sweep by harmonic balance: the branches a stepped sweep on the grid
    would follow (``sweep``, points carrying "stable"), the whole curve and the points
    whose corrector failed."""

    sweep: ContinuationSweep
    curve: HBCurve
    failures: tuple[tuple[float, str], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``hypoid-exu sweep --method hb --json``."""
        c = self.curve
        return {**self.sweep.to_dict(), "method": "hb", "curve": c.to_dict()["points"],
                "bifurcations": [b.to_dict() for b in c.bifurcations],
                "harmonics_used": c.harmonics_used, "harmonics_check": c.harmonics_check,
                "failures": [{"value": f, "message": m} for f, m in self.failures]}

    def plot(self, ax: Axes | None = None) -> Axes:
        """The harmonic-balance curve over the stepped sweep."""
        from ..plotting.results import plot_hb_sweep

        return plot_hb_sweep(self, ax=ax)


def _runs(curve: HBCurve) -> list[list[CurvePoint]]:
    """Stretches of the curve a stepped sweep can follow: monotonic in frequency and free
    of saddles (the middle branch between folds).  A stretch may hold points that lost
    stability by period doubling or Neimark-Sacker: the sweep stays near them, on the
    period-2 orbit or torus that branches off, and they are reported unstable."""
    runs: list[list[CurvePoint]] = []
    for seg in curve.segments():
        cur: list[CurvePoint] = []
        for p in seg:
            if p.floquet.saddle:
                if len(cur) > 1:
                    runs.append(cur)
                cur = []
                continue
            if len(cur) >= 2 and (cur[-1].freq_hz - cur[-2].freq_hz) * (
                    p.freq_hz - cur[-1].freq_hz) <= 0.0:
                runs.append(cur)
                cur = [cur[-1]]
            cur.append(p)
        if len(cur) > 1:
            runs.append(cur)
    return runs


def _on_run(run: list[CurvePoint], f: float) -> tuple[NDArray[np.float64], bool] | None:
    """The state interpolated on a stretch at ``f`` and whether its neighbours are
    stable, or None outside the stretch."""
    fs = np.array([p.freq_hz for p in run])
    if not (fs.min() - 1e-9 <= f <= fs.max() + 1e-9):
        return None
    order = np.argsort(fs)
    xs = np.array([p.solution.coefficients for p in run])[order]
    fo = fs[order]
    k = int(np.clip(np.searchsorted(fo, f), 1, fo.size - 1))
    stable = run[int(order[k - 1])].stable and run[int(order[k])].stable
    return np.array([np.interp(f, fo, xs[:, i]) for i in range(xs.shape[1])]), stable


def hb_sweep(design: GearSetDesign, freqs_hz: Sequence[float] | Any, *, amplitude: float,
             load_torque: float, direction: str = "both", harmonics: int | None = None,
             subharmonic: int = 1, progress: Progress | None = None) -> HBSweep:
    """The up/down sweep of :func:`~hypoid_exu.studies.continuation.sweep_te_harmonic` on
    the same grid, by harmonic balance and continuation.

    Parameters are those of :func:`~hypoid_exu.studies.continuation.sweep_te_harmonic`;
    ``harmonics`` fixes H (default: the convergence rule of :func:`hb_frequency_curve`);
    ``subharmonic`` ν looks for responses of period ν/f.
    A grid point whose corrector fails is left out of its branch and listed in
    ``failures`` with its frequency and the solver's message.
    """
    from .continuation import _grid, _orders

    f = _grid(freqs_hz, "TE frequencies", "Hz")
    order = _orders(direction, f)
    if harmonics is not None and (isinstance(harmonics, bool) or not isinstance(harmonics, int)
                                  or harmonics < 1):
        raise DesignError(f"harmonics={harmonics!r}: expected a whole number >= 1")
    step = float(np.min(np.diff(f)))
    curve = hb_frequency_curve(design, float(f[0]), float(f[-1]), amplitude=amplitude,
                               load_torque=load_torque, f_scale=step, harmonics=harmonics,
                               subharmonic=subharmonic, progress=progress)
    prob = curve.problem
    runs = _runs(curve)
    lin = np.abs(frequency_response(prob.system, f, modal=prob.modal).mesh_force_per_te)
    linear = dict(zip(np.round(f, 9), lin * amplitude, strict=True))
    branches, failures = [], []
    #: the jumps are where a stepped sweep must leave the stretch of the curve it follows
    #: (a fold or a branch end); a steep but continuous stretch (grazing) is no jump
    jumps: list[Jump] = []
    with threadpool_limits(limits=1, user_api="blas"):
        for name, values in order:
            points: list[SweepPoint] = []
            current: int | None = None
            prev_x: NDArray[np.float64] | None = None
            for fr in values:
                fr = float(fr)
                here = _on_run(runs[current], fr) if current is not None else None
                switched = here is None and bool(points)
                if here is None:  # the stretch ended (a fold, or the start): jump
                    ref = prev_x if prev_x is not None else prob.linear_coefficients(
                        fr).ravel()  # the first point starts from the static state
                    cands = [(i, xi) for i, r in enumerate(runs)
                             if (xi := _on_run(r, fr)) is not None]
                    # onto a stable state if there is one, else the nearest periodic one
                    cands.sort(key=lambda c: (not c[1][1], float(np.linalg.norm(c[1][0]
                                                                             - ref))))
                    current = cands[0][0] if cands else None
                    here = cands[0][1] if cands else (ref, False)
                x = here[0]
                try:
                    sol = solve_hb(prob, fr, start=x)
                except HypoidExuError as exc:
                    failures.append((fr, str(exc)))
                    continue
                assert sol is not None
                stable = floquet(prob, sol).stable
                points.append(SweepPoint(
                    value=fr, excitation_hz=fr, mean_force=sol.mean_force, rms_ac=sol.rms_ac,
                    harmonics=sol.harmonics, contact_loss_fraction=sol.contact_loss_fraction,
                    coast_contact_fraction=sol.coast_contact_fraction,
                    linear_amplitude=float(linear[round(fr, 9)]), continued=bool(points),
                    stable=stable, tension_fraction=sol.tension_fraction))
                prev_x = sol.coefficients
                if switched:  # the stepped sweep leaves its stretch of the curve here
                    a, b = points[-2], points[-1]
                    ratio = (b.linear_amplitude / a.linear_amplitude
                             if a.linear_amplitude > 0.0 else 1.0)
                    jumps.append(Jump(direction=name, from_value=a.value, to_value=b.value,
                                      kind="up" if b.rms_ac > a.rms_ac else "down",
                                      rms_before=a.rms_ac, rms_after=b.rms_ac,
                                      linear_ratio=ratio))
            branches.append(SweepBranch(direction=name, points=tuple(points)))
    sweep = ContinuationSweep(design_name=design.name, variable="te_harmonic",
                              branches=tuple(branches),
                              jumps=tuple(jumps),
                              load_torque=float(load_torque), amplitude=float(amplitude),
                              law=design.mesh.law, wall_s=curve.wall_s)
    return HBSweep(sweep=sweep, curve=curve, failures=tuple(failures))

