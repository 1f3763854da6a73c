"""Benchmark of the mesh connector variants on the same model, step and duration.

(a) symbolic mesh connector (ObjectGenericODE2 + symbolic forceUserFunction, C++),
(b) the same connector with a plain Python forceUserFunction,
(c) Exudyn's built-in ObjectConnectorRigidBodySpringDamper emulating the linear mesh at
    zero speed (joint x = n, offset = −ε set in a preStep function;
    benchmarks/reference_connector.py), the speed reference.

Implicit generalized-α (ρ∞ = 1, modified Newton), h = 1e-5 s, 20000 steps, harmonic TE
1 µm at 800 Hz, no sensors, no files; best of 3 repeats (fresh model each).  Last line:
JSON {"ratio": steps/s (a) / steps/s (c), "python_ratio": steps/s (b) / steps/s (c)}.

Run: python benchmarks/bench_mesh_connector.py [--steps N] [--repeats R]
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import exudyn as exu
from reference_connector import build_reference_model

from hypoid_exu.design import load_preset
from hypoid_exu.mbs import build_model
from hypoid_exu.mbs.simulate import solver_settings
from hypoid_exu.mesh.excitation import HarmonicTE


def steps_per_second(design, connector: str, *, step: float, steps: int, repeats: int) -> float:
    exc = HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,))
    best = float("inf")
    for _ in range(repeats):
        if connector == "builtin":
            model = build_reference_model(design, excitation=exc, sensors=False)
        else:
            model = build_model(design, excitation=exc, connector=connector, sensors=False)
        s = solver_settings(step=step, start=0.0, end=step * steps, write_period=1e3)
        previous = exu.config.printToConsole
        exu.config.printToConsole = False
        try:
            t0 = time.perf_counter()
            model.mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.GeneralizedAlpha)
            best = min(best, time.perf_counter() - t0)
        finally:
            exu.config.printToConsole = previous
    return steps / best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    design = load_preset("cheng-lim-2001")
    rates = {}
    for label, kind in (("symbolic", "symbolic"), ("python", "python"), ("builtin", "builtin")):
        rates[label] = steps_per_second(design, kind, step=1e-5, steps=args.steps,
                                        repeats=args.repeats)
        print(f"{label:9s} {rates[label]:10.0f} steps/s  ({1e6 / rates[label]:.2f} us/step)")
    print(json.dumps({"ratio": rates["symbolic"] / rates["builtin"],
                      "python_ratio": rates["python"] / rates["builtin"],
                      "steps_per_s": rates, "steps": args.steps, "step_s": 1e-5}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
