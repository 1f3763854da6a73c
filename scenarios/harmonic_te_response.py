"""Scenario: harmonic TE response at the five critical modes and between them.

What: for each frequency, integrate the Exudyn model (generalized-α, ρ∞ = 1) under a
harmonic TE of 1 µm from rest, with the step chosen from the FRF slope and the settling
time from the modal damping; take the coherent FFT of the steady state and compare
|F_δ| and its phase (and δ_d, pinion bearing forces) with the linear FRF.
Expected outcome: |F_δ| within 1 % and phase within 2° at 206.3, 351.8, 799.8, 1419.7,
3120.8 Hz, between the peaks at 269.4, 373.1, 530.4, 1065.6, 2104.9 Hz and below the
first peak at 20, 100 and 150 Hz (measured ≤ 0.2 % / 0.14°).
Reference: hypoid_exu.linear.frequency_response with the same damping (C = βK).

``run(params)`` is a pure parameter function for ``exudyn.processing.ParameterVariation``
(params: freq_hz, amplitude_um, preset, connector).
Run: python scenarios/harmonic_te_response.py [--parallel] [--json]
Exit code 0 if the self-check passes, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys

CRITICAL_HZ = [206.3, 351.8, 799.8, 1419.7, 3120.8]
# strictly between adjacent peaks of |F_δ/ε| (tests/data/exudyn_reference.json)
BETWEEN_HZ = [269.4, 373.1, 530.4, 1065.6, 2104.9]
LOW_HZ = [20.0, 100.0, 150.0]  # below the first peak (206.3 Hz)
#: |F_δ| and phase against the linear FRF: the planned step keeps the integrator's
#: frequency warp at ≈ 0.2 % / 0.1°, so 1 % / 2° leaves a clear margin
AMPLITUDE_TOL = 0.01
PHASE_TOL_DEG = 2.0


def run(params: dict) -> dict:
    """Pure: one harmonic run; params {"freq_hz", "amplitude_um"=1, "preset", "form"}."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.harmonic import run_harmonic

    design = load_preset(params.get("preset", "cheng-lim-2001"))
    r = run_harmonic(design, float(params["freq_hz"]),
                     amplitude=float(params.get("amplitude_um", 1.0)) * 1e-6,
                     form=params.get("form", "auto"),
                     progress=params.get("progress"))
    return r.to_dict()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="harmonic TE: time domain vs linear FRF")
    ap.add_argument("--parallel", action="store_true",
                    help="exudyn ParameterVariation with multiprocessing (2 workers)")
    ap.add_argument("--form", "--connector", dest="form",
                    default="auto", choices=("auto", "symbolic", "python"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    from hypoid_exu.cli.progress_bar import progress_bar, run_each

    freqs = CRITICAL_HZ + BETWEEN_HZ + LOW_HZ
    # a bar on a terminal from the start, over the runs one after the other; none for
    # the parallel variation
    with progress_bar("harmonic TE response", quiet=args.parallel) as bar:
        from exudyn.processing import ParameterVariation

        if args.parallel:
            _, results = ParameterVariation(run, parameters={"freq_hz": freqs},
                                            parameterFunctionData={}, useMultiProcessing=True,
                                            numberOfThreads=2, showProgress=False)
        else:
            results = run_each(run, "freq_hz", freqs, bar, form=args.form)
    ok = all(abs(r["relative_error"]) <= AMPLITUDE_TOL
             and abs(r["phase_error_deg"]) <= PHASE_TOL_DEG for r in results)
    if args.json:
        print(json.dumps({"results": results, "passed": ok}))
    else:
        print("  f [Hz]   |F_d| Exudyn [N]   |F_d| FRF [N]   rel. err   phase err [deg]")
        for r in results:
            print(f"  {r['freq_hz']:7.1f}  {r['mesh_force_amplitude_N']:15.5g}"
                  f"  {r['mesh_force_amplitude_frf_N']:14.5g}  {r['relative_error']:+9.2e}"
                  f"  {r['phase_error_deg']:+10.4f}")
        print(f"tolerance {AMPLITUDE_TOL:.0%} / {PHASE_TOL_DEG}°: {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
