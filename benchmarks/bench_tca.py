"""Benchmark: TCA contact points per second, our solver vs the paper's method.

All variants run the package's own march (``hypoid_exu.tca.march_contact``) over the
same pinion roll angles (the baseline path: one mesh cycle of 72 steps of 0.5° from the
mean position, half a cycle each way), in the same process, on the same contact system
(docs/tca.md, step 3: the same residual code), including the post-processing of every
solution into a ContactPoint.  Only the corrector and its start value differ:

* reference (the paper's method): ``scipy.optimize.root(method='hybr')`` with MINPACK's
  forward-difference Jacobian, started from the previous solution, stopped on the same
  test as ours: max |F| <= 1e-12 (mm, rad), or hybr's xtol = 1e-12 if that comes first;
* ours (``ContactSolver``, the default of ``march_contact``): a cubic Hermite predictor
  from the last two solutions and their tangents, then chord-Newton steps with the
  analytic Jacobian at the predicted point (falling back to hybr with the analytic
  Jacobian if a step does not halve max |F|).

The headline ``"ratio"`` (JSON, last line) is ours vs that same-tolerance reference, for
the whole march.  ``"ratio_corrector"`` compares only the time spent in the correctors
of the same runs (the post-processing, the same on both sides, left out).
``"ratio_vs_reference_xtol_only"`` is against the package's plain finite-difference
solver (``ContactSolver(analytic=False)``), which stops only on xtol (it iterates on at
the round-off floor, so it flatters us).  All solutions agree to < 1e-9 (mm, rad).

    python benchmarks/bench_tca.py [--repeat N]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from collections.abc import Callable
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import root

from hypoid_exu.design import load_preset
from hypoid_exu.geometry.surfaces import tooth_surfaces
from hypoid_exu.tca import (
    FTOL,
    XTOL,
    ContactSolver,
    ContactSystem,
    CorrectorResult,
    SolvedContact,
    march_contact,
    run_tca,
)

#: steps each way from the mean position: half a mesh cycle of 0.5° steps
_STEPS = 36


class _ResidualReached(Exception):
    """Ends MINPACK's hybr at the first iterate with max |F| <= ftol.

    MINPACK tests only the step size and scipy's hybr takes no callback; raising from
    the residual function is the one way to add the residual stop to the reference.
    """

    def __init__(self, x: NDArray[np.float64]) -> None:
        super().__init__("max |F| <= ftol")
        self.x = x


class _PaperMethodWithResidualStop(ContactSolver):
    """hybr with the forward-difference Jacobian, plus the residual stop of ours."""

    def correct(self, phi1: float, x0: NDArray[np.float64]) -> CorrectorResult:
        count = 0

        def fun(y: NDArray[np.float64]) -> NDArray[np.float64]:
            nonlocal count
            count += 1
            f = self.system.residual(y, phi1)
            if float(np.max(np.abs(f))) <= self.ftol:
                raise _ResidualReached(y.copy())
            return f

        try:
            sol = root(fun, x0, method="hybr", options={"xtol": self.xtol})
            x, message = sol.x, str(sol.message).strip()
        except _ResidualReached as stop:
            x, message = stop.x, str(stop)
        res = float(np.max(np.abs(self.system.residual(x, phi1))))
        return CorrectorResult(x=x, nfev=count, residual=res, message=message,
                               start_tangent=None)


class _CorrectorClock(ContactSolver):
    """Adds up the wall time spent in ``correct`` (the rest of the march is the same
    for every variant)."""

    seconds = 0.0

    def correct(self, phi1: float, x0: NDArray[np.float64]) -> CorrectorResult:
        t = time.perf_counter()
        result = super().correct(phi1, x0)
        self.seconds += time.perf_counter() - t
        return result


class _TimedOurs(_CorrectorClock):
    pass


class _TimedPlain(_CorrectorClock):
    pass


class _TimedReference(_CorrectorClock, _PaperMethodWithResidualStop):
    pass


def _march_cycle(solver: ContactSolver, start: SolvedContact, step: float,
                 predictor: Literal["hermite", "previous"]
                 ) -> tuple[NDArray[np.float64], int]:
    """Both half cycles from the mean: (solutions (2·_STEPS, 6), residual evaluations)."""
    marches = [march_contact(solver, start, sign * step, min_steps=_STEPS, max_steps=_STEPS,
                             predictor=predictor) for sign in (-1.0, 1.0)]
    x = np.array([s.x for m in marches for s in m.steps])
    return x, sum(m.n_evaluations for m in marches)


def _best_interleaved(runs: dict[str, tuple[_CorrectorClock, Callable[[], Any]]], repeat: int
                      ) -> dict[str, tuple[float, float, Any]]:
    """Best-of-``repeat`` wall time and corrector time per run, the runs taking turns in
    each round (so a load change on shared cores hits all of them alike)."""
    best = {k: math.inf for k in runs}
    best_corrector = {k: math.inf for k in runs}
    value = {}
    for _ in range(repeat):
        for k, (solver, fn) in runs.items():
            solver.seconds = 0.0
            t = time.perf_counter()
            value[k] = fn()
            best[k] = min(best[k], time.perf_counter() - t)
            best_corrector[k] = min(best_corrector[k], solver.seconds)
    return {k: (best[k], best_corrector[k], value[k]) for k in runs}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args(argv)
    design = load_preset("cheng-lim-2001-tca")
    res = run_tca(design)
    cs = ContactSystem(tooth_surfaces(design))
    ours = _TimedOurs(cs)
    phi_s = res.mean_pinion_roll
    # the mean solution in solver units, and the contact there (the march's start)
    x_s = ours.correct(phi_s, ours.cold_start()[1]).x
    start = ours.finish(phi_s, ours.correct(phi_s, x_s), check_blank=False)
    step = res.pitch / (2 * _STEPS)

    reference = _TimedReference(cs, analytic=False, ftol=FTOL)
    plain = _TimedPlain(cs, analytic=False)
    timed = _best_interleaved({
        "ref": (plain, lambda: _march_cycle(plain, start, step, "previous")),
        "ref2": (reference, lambda: _march_cycle(reference, start, step, "previous")),
        "ours": (ours, lambda: _march_cycle(ours, start, step, "hermite")),
    }, args.repeat)
    t_ref, _, (x_ref, nf_ref) = timed["ref"]
    t_ref2, c_ref2, (x_ref2, nf_ref2) = timed["ref2"]
    t_ours, c_ours, (x_ours, nf_ours) = timed["ours"]
    n = x_ours.shape[0]
    agree = float(max(np.max(np.abs(x_ref - x_ours)), np.max(np.abs(x_ref2 - x_ours))))
    rate = {k: n / t for k, t in (("ref", t_ref), ("ref2", t_ref2), ("ours", t_ours))}
    print(f"path: {n} contact points over one mesh cycle, xtol = {XTOL:g}, best of"
          f" {args.repeat} (each: corrector + ContactPoint)")
    print(f"reference  root(hybr), FD Jacobian, max|F| <= 1e-12 : {rate['ref2']:8.0f} points/s,"
          f" {nf_ref2 / n:5.2f} residual evaluations/solve")
    print(f"reference, xtol stop only (secondary)              : {rate['ref']:8.0f} points/s,"
          f" {nf_ref / n:5.2f} evaluations/solve")
    print(f"ours       Hermite start, chord Newton, analytic J  : {rate['ours']:8.0f} points/s,"
          f" {nf_ours / n:5.2f} evaluations/solve (1 with Jacobian)")
    print(f"corrector time per solve: reference {c_ref2 / n * 1e6:6.1f} us, ours"
          f" {c_ours / n * 1e6:6.1f} us (the rest of the march: ContactPoint post-processing)")
    print(f"max |x_ours - x_ref| = {agree:.2e} (mm, rad)")
    ratio = rate["ours"] / rate["ref2"]  # same path, same tolerance
    ratio_xtol = rate["ours"] / rate["ref"]
    print(json.dumps({"ratio": round(ratio, 3), "ratio_corrector": round(c_ref2 / c_ours, 3),
                      "ratio_vs_reference_xtol_only": round(ratio_xtol, 3), "solves": n,
                      "max_solution_difference": agree}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
