"""Benchmark: TCA contact solves per second, our solver vs the paper's method.

Both solve the same contact system (spec tca.md §9, the same residual code) at the same
pinion roll angles (the baseline path: one mesh cycle of 72 steps of 0.5° from the mean
position), in the same process, and both stop on the same test: max |F| <= 1e-12 (mm,
rad), or hybr's xtol = 1e-12 (spec §9) if that comes first:

* reference (the paper's method): ``scipy.optimize.root(method='hybr')`` with MINPACK's
  forward-difference Jacobian, started from the previous solution (spec §10 step 5),
  with the residual stop added;
* ours (``ContactSolver.correct``): a cubic Hermite predictor from the last two
  solutions and their tangents, then chord-Newton steps with the analytic Jacobian at
  the predicted point (falling back to hybr with the analytic Jacobian if a step does
  not halve max |F|).

The headline ``"ratio"`` (JSON, last line) is ours vs that same-tolerance reference.
``"ratio_vs_reference_xtol_only"`` is against the plain reference that stops only on
xtol (it iterates on at the round-off floor, so it flatters us).  All solutions agree
to < 1e-9 (mm, rad).

    /work/venv/bin/python benchmarks/bench_tca.py [--repeat N]
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np
from scipy.optimize import root

from hypoid_exu.design import load_preset
from hypoid_exu.geometry.surfaces import tooth_surfaces
from hypoid_exu.tca import run_tca
from hypoid_exu.tca.solve import FTOL, XTOL, ContactSolver, hermite_predict
from hypoid_exu.tca.system import ContactSystem


class _Stop(Exception):
    def __init__(self, x):
        super().__init__("stop")
        self.x = x


def _reference(cs: ContactSystem, rolls, x0, *, stop: bool):
    x = x0.copy()
    out, nfev = [], 0
    for phi in rolls:
        count = [0]

        def fun(y, p, count=count):
            count[0] += 1
            f = cs.residual(y, p)
            if stop and float(np.max(np.abs(f))) <= FTOL:
                raise _Stop(y.copy())
            return f

        try:
            sol = root(fun, x, args=(phi,), method="hybr", options={"xtol": XTOL})
            x = sol.x
        except _Stop as s:
            x = s.x
        nfev += count[0]
        out.append(x)
    return np.array(out), nfev


def _ours(solver: ContactSolver, rolls, phi_s, x_s):
    cs = solver.system
    dx_s, _ = cs.tangent(x_s, phi_s)
    hist = [(phi_s, x_s, dx_s)]
    out, nfev = [], 0
    for phi in rolls:
        if len(hist) < 2:
            xp = x_s + dx_s * (phi - phi_s)
        else:
            (pa, xa, dxa), (pb, xb, dxb) = hist[-2:]
            xp = hermite_predict(pa, xa, dxa, pb, xb, dxb, phi)
        c = solver.correct(phi, xp)
        nfev += c.nfev
        out.append(c.x)
        hist.append((phi, c.x, c.start_tangent))
    return np.array(out), nfev


def _best_interleaved(fns: dict, repeat: int) -> dict:
    """Best-of-``repeat`` wall time per function, the functions taking turns in each
    round (so a load change on shared cores hits all of them alike)."""
    best = {k: math.inf for k in fns}
    value = {}
    for _ in range(repeat):
        for k, fn in fns.items():
            t = time.perf_counter()
            value[k] = fn()
            best[k] = min(best[k], time.perf_counter() - t)
    return {k: (best[k], value[k]) for k in fns}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args(argv)
    design = load_preset("cheng-lim-2001-tca")
    res = run_tca(design)
    cs = ContactSystem(tooth_surfaces(design))
    solver = ContactSolver(cs)
    phi_s = res.mean_pinion_roll
    # the mean solution in solver units
    x_s = solver.correct(phi_s, solver.cold_start()[1]).x
    x_s = solver.correct(phi_s, x_s).x
    pitch = 2.0 * math.pi / design.gearset.pinion_teeth
    rolls = phi_s + np.linspace(-0.5 * pitch, 0.5 * pitch, 73)
    # march outward from the mean in both directions (a path is marched, not jumped)
    neg, pos = rolls[rolls < phi_s][::-1], rolls[rolls > phi_s]

    def run_ref(stop):
        a, na = _reference(cs, neg, x_s, stop=stop)
        b, nb = _reference(cs, pos, x_s, stop=stop)
        return np.vstack([a, b]), na + nb

    def run_ours():
        a, na = _ours(solver, neg, phi_s, x_s)
        b, nb = _ours(solver, pos, phi_s, x_s)
        return np.vstack([a, b]), na + nb

    n = neg.size + pos.size
    timed = _best_interleaved({"ref": lambda: run_ref(False), "ref2": lambda: run_ref(True),
                               "ours": run_ours}, args.repeat)
    t_ref, (x_ref, nf_ref) = timed["ref"]
    t_ref2, (x_ref2, nf_ref2) = timed["ref2"]
    t_ours, (x_ours, nf_ours) = timed["ours"]
    agree = float(max(np.max(np.abs(x_ref - x_ours)), np.max(np.abs(x_ref2 - x_ours))))
    rate = {k: n / t for k, t in (("ref", t_ref), ("ref2", t_ref2), ("ours", t_ours))}
    print(f"path: {n} contact solves over one mesh cycle, xtol = {XTOL:g}, best of"
          f" {args.repeat}")
    print(f"reference  root(hybr), FD Jacobian, max|F| <= 1e-12 : {rate['ref2']:8.0f} solves/s,"
          f" {nf_ref2 / n:5.2f} residual evaluations/solve")
    print(f"reference, xtol stop only (secondary)              : {rate['ref']:8.0f} solves/s,"
          f" {nf_ref / n:5.2f} evaluations/solve")
    print(f"ours       Hermite start, chord Newton, analytic J  : {rate['ours']:8.0f} solves/s,"
          f" {nf_ours / n:5.2f} evaluations/solve (1 with Jacobian)")
    print(f"max |x_ours - x_ref| = {agree:.2e} (mm, rad)")
    ratio = rate["ours"] / rate["ref2"]  # same path, same tolerance
    ratio_xtol = rate["ours"] / rate["ref"]
    print(json.dumps({"ratio": round(ratio, 3), "ratio_vs_reference_xtol_only":
                      round(ratio_xtol, 3), "solves": n, "max_solution_difference": agree}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
