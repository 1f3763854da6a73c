"""Benchmark: TCA contact solves per second, our solver vs the paper's method.

Both solve the same contact system (spec tca.md §9, the same residual code) at the same
pinion roll angles (the baseline path: one mesh cycle of 72 steps of 0.5° from the mean
position) to the same tolerance (hybr xtol = 1e-12, spec §9), in the same process:

* reference (the paper's method): ``scipy.optimize.root(method='hybr')`` with MINPACK's
  forward-difference Jacobian, started from the previous solution (spec §10 step 5);
* ours: the same MINPACK hybrid method with the analytic Jacobian, a cubic Hermite
  predictor from the last two solutions and their tangents, and a residual stop
  max |F| <= 1e-12 (mm, rad).

A second reference ("reference + same stop") adds our residual stop to the
forward-difference solver, so the ratio against it isolates Jacobian + predictor.
All solutions agree to < 1e-9 (mm, rad).  The last line is JSON with "ratio".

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


def _best(fn, repeat: int):
    best, value = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t)
    return best, value


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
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
    t_ref, (x_ref, nf_ref) = _best(lambda: run_ref(False), args.repeat)
    t_ref2, (x_ref2, nf_ref2) = _best(lambda: run_ref(True), args.repeat)
    t_ours, (x_ours, nf_ours) = _best(run_ours, args.repeat)
    agree = float(max(np.max(np.abs(x_ref - x_ours)), np.max(np.abs(x_ref2 - x_ours))))
    rate = {k: n / t for k, t in (("ref", t_ref), ("ref2", t_ref2), ("ours", t_ours))}
    print(f"path: {n} contact solves over one mesh cycle, xtol = {XTOL:g}, best of"
          f" {args.repeat}")
    print(f"reference  root(hybr), FD Jacobian, previous start : {rate['ref']:8.0f} solves/s,"
          f" {nf_ref / n:5.2f} residual evaluations/solve")
    print(f"reference + same residual stop (1e-12)             : {rate['ref2']:8.0f} solves/s,"
          f" {nf_ref2 / n:5.2f} evaluations/solve")
    print(f"ours       hybr, analytic Jacobian, Hermite start  : {rate['ours']:8.0f} solves/s,"
          f" {nf_ours / n:5.2f} evaluations/solve")
    print(f"max |x_ours - x_ref| = {agree:.2e} (mm, rad)")
    ratio = rate["ours"] / rate["ref"]
    ratio_same_stop = rate["ours"] / rate["ref2"]
    print(json.dumps({"ratio": round(ratio, 3), "ratio_vs_reference_with_same_stop":
                      round(ratio_same_stop, 3), "solves": n, "max_solution_difference": agree}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
