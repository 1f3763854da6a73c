"""Scenario: free vibration — Exudyn eigenfrequencies vs the linear module.

What: build the Exudyn model of a design (default preset cheng-lim-2001), let Exudyn
linearize it (``ComputeLinearizedSystem``, ``ComputeODE2Eigenvalues``) and compare its
14 eigenfrequencies, M and K (after the coordinate mapping of docs/exudyn.md) with the
numpy linear module.
Expected outcome: the 13 elastic frequencies agree to < 1e-6 relative (measured 3e-14);
the rigid driveline mode is ~1e-4 Hz.
Reference: hypoid_exu.linear (the independent numpy model of docs/linear.md).

Run: python scenarios/free_vibration.py [--form symbolic|python]
Exit code 0 if the self-check passes, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

TOLERANCE = 1e-6  # relative, 13 elastic modes: far above round-off, below any model error


def run(params: dict) -> dict:
    """Pure: params {"preset": str, "form": str} -> frequencies and errors."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.linear import build_linear_system, modal_analysis
    from hypoid_exu.mbs import build_model, linearize
    from hypoid_exu.mesh.excitation import HarmonicTE

    design = load_preset(params.get("preset", "cheng-lim-2001"))
    system = build_linear_system(design)
    f_lin = modal_analysis(system).frequencies_hz
    te = HarmonicTE(frequencies_hz=(100.0,), amplitudes_m=(1e-6,))
    model = build_model(design, excitation=te,
                        form=params.get("form", "symbolic"), sensors=False)
    lin = linearize(model)
    rel = np.abs(lin.frequencies_hz[1:] / f_lin[1:] - 1.0)
    return {
        "design": design.name,
        "form": model.form,
        "frequencies_exudyn_hz": lin.frequencies_hz.tolist(),
        "frequencies_linear_hz": f_lin.tolist(),
        "max_relative_error": float(rel.max()),
        "mass_relative_error": float(np.abs(lin.mass - system.mass).max() / system.mass.max()),
        "stiffness_relative_error": float(np.abs(lin.stiffness - system.stiffness).max()
                                          / np.abs(system.stiffness).max()),
        "rigid_mode_hz": float(lin.frequencies_hz[0]),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Exudyn eigenfrequencies vs linear module")
    ap.add_argument("--preset", default="cheng-lim-2001")
    ap.add_argument("--form", "--connector", dest="form",
                    default="symbolic", choices=("symbolic", "python"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    res = run({"preset": args.preset, "form": args.form})
    ok = res["max_relative_error"] < TOLERANCE
    if args.json:
        print(json.dumps({**res, "passed": ok}))
    else:
        print(f"{res['design']} ({res['form']}): mode  linear [Hz]  Exudyn [Hz]")
        for i, (a, b) in enumerate(zip(res["frequencies_linear_hz"],
                                       res["frequencies_exudyn_hz"], strict=True)):
            print(f"  {i + 1:2d}  {a:11.4f}  {b:11.4f}")
        print(f"max relative error (elastic modes) {res['max_relative_error']:.2e}"
              f" (tolerance {TOLERANCE:g}): {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
