"""``hypoid-exu simulate``: Exudyn time-domain TE response compared with the linear FRF."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from ..errors import DesignError
from .common import add_design_arguments, design_from_args, prepare_out_dir, print_json
from .flags import flag_errors

#: default of --max-steps (hypoid_exu.post.planning.DEFAULT_MAX_STEPS, not imported here to
#: keep ``hypoid-exu --help`` light)
_DEFAULT_MAX_STEPS = 5_000_000
#: library parameter -> flag, for the messages of the planning and the runs
FLAGS = {"step": "--step", "duration": "--duration", "max_steps": "--max-steps",
         "resolution_hz": "--resolution-hz", "verbose": "--verbose", "kind": "--connector"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="Exudyn time integration under TE excitation, FFT vs linear FRF",
        description="Integrates the Exudyn model (implicit generalized-alpha, rho_inf = 1)"
        " under a harmonic TE at each frequency (one run each) or one broadband multi-sine;"
        " the step follows the FRF slope at the excited frequency, the settling time the"
        " modal damping; the steady state is analysed with a coherent FFT.")
    add_design_arguments(p)
    exc = p.add_mutually_exclusive_group(required=True)
    exc.add_argument("--te-harmonic", metavar="F1,F2,...",
                     help="excitation frequencies [Hz], one run each")
    exc.add_argument("--te-broadband", metavar="FMIN:FMAX",
                     help="one multi-sine run over the band [Hz]; FRF estimated from the data")
    p.add_argument("--amplitude-um", type=float, default=1.0,
                   help="TE amplitude per line (harmonic) or RMS (broadband) [um]; default 1")
    p.add_argument("--connector", choices=("auto", "symbolic", "python"), default="auto",
                   help="mesh user-function form (default auto: symbolic when possible)")
    p.add_argument("--step", type=float, metavar="S",
                   help="time step [s] (default: automatic, reported)")
    p.add_argument("--duration", type=float, metavar="S",
                   help="simulated time [s] (harmonic; default: settling + window)")
    p.add_argument("--resolution-hz", type=float, default=1.0,
                   help="broadband line spacing [Hz] (default 1)")
    p.add_argument("--max-steps", type=float, default=_DEFAULT_MAX_STEPS, metavar="N",
                   help="refuse a run (per frequency) planned with more steps than this,"
                   f" before integrating (default {_DEFAULT_MAX_STEPS:.0e}, about a minute)")
    p.add_argument("--out", metavar="DIR", help="folder for CSV, PNG and JSON files")
    p.add_argument("--no-plots", action="store_true", help="no PNG files")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--verbose", action="store_true", help="Exudyn's own solver output")
    p.set_defaults(func=run)


def _frequencies(text: str) -> list[float]:
    try:
        freqs = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise DesignError(f"--te-harmonic {text!r}: expected comma-separated numbers"
                          " [Hz]") from None
    if not freqs:
        raise DesignError(f"--te-harmonic {text!r}: expected at least one frequency [Hz]")
    return freqs


def parse_band(text: str) -> tuple[float, float]:
    """``"50:4000"`` -> (50.0, 4000.0) [Hz]."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise DesignError(f"--te-broadband {text!r}: expected FMIN:FMAX in Hz,"
                          " e.g. 50:4000") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise DesignError(f"--te-broadband {text!r}: expected 0 < FMIN < FMAX [Hz]")
    return lo, hi


def _positive(name: str, value: float | None, unit: str) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise DesignError(f"{name} {value!r}: expected a finite number > 0 [{unit}]")


def _max_steps(value: float) -> int:
    if not (math.isfinite(value) and value >= 1 and value == int(value)):
        raise DesignError(f"--max-steps {value!r}: expected a whole number >= 1")
    return int(value)


def run(args: argparse.Namespace) -> int:
    with flag_errors(FLAGS):
        amp = args.amplitude_um
        _positive("--amplitude-um", amp, "um")
        _positive("--step", args.step, "s")
        _positive("--duration", args.duration, "s")
        _positive("--resolution-hz", args.resolution_hz, "Hz")
        max_steps = _max_steps(args.max_steps)
        design = design_from_args(args)
        # a bad --out fails now, not after the runs; the files are written all or none
        out = prepare_out_dir(args.out) if args.out else None
        if args.te_broadband:
            return _broadband(args, design, out, amp, max_steps)
        return _harmonic(args, design, out, amp, max_steps)


def _broadband(args: argparse.Namespace, design: Any, out: Path | None, amp: float,
               max_steps: int) -> int:
    from ..report.time_domain_outputs import write_broadband_outputs
    from ..studies.broadband import run_broadband

    band = parse_band(args.te_broadband)
    if args.duration is not None:
        raise DesignError("--duration applies to --te-harmonic only (broadband runs wait"
                          " for the modal decay and record two periods)")
    res = run_broadband(design, band, rms=amp * 1e-6, resolution_hz=args.resolution_hz,
                        connector=args.connector, step=args.step, max_steps=max_steps,
                        verbose=args.verbose)
    files = (write_broadband_outputs(res, design.name, out, plots=not args.no_plots)
             if out else [])
    if args.json:
        print_json({"design": design.name, **res.to_dict(), "files": files})
        return 0
    print(f"design {design.name}: broadband {band[0]:g}-{band[1]:g} Hz,"
          f" {res.response.steps} steps of {res.response.step:.3g} s,"
          f" {res.response.wall_s:.1f} s wall")
    for pk in res.peaks:
        print(f"  peak {pk['peak_hz']:8.1f} Hz: |H1| {pk['estimate_abs'] * 1e-6:9.3f}"
              f" vs modal {pk['reference_abs'] * 1e-6:9.3f} N/um"
              f" ({100 * pk['relative_error']:+.3f} %)")
    return 0


def _harmonic(args: argparse.Namespace, design: Any, out: Path | None, amp: float,
              max_steps: int) -> int:
    from ..linear import build_linear_system
    from ..report.time_domain_outputs import write_harmonic_outputs
    from ..studies.harmonic import run_harmonic_study

    study = run_harmonic_study(design, _frequencies(args.te_harmonic), amplitude=amp * 1e-6,
                               connector=args.connector, step=args.step,
                               duration=args.duration, max_steps=max_steps,
                               verbose=args.verbose)
    files = []
    if out:
        files = write_harmonic_outputs(study, build_linear_system(design), out,
                                       plots=not args.no_plots)
    if args.json:
        print_json({**study.to_dict(), "files": files})
        return 0
    print(f"design {design.name}: TE {amp:g} um, connector {study.connector}")
    print("   f [Hz]   |F_d| Exudyn [N]  |F_d| FRF [N]   rel. err   phase [deg]"
          "     steps    step [s]")
    for r in study.runs:
        c = r.comparison.mesh_force
        print(f"  {r.comparison.freq_hz:7.5g}  {c.amplitude:15.5g}  {c.amplitude_frf:13.5g}"
              f"  {c.relative_error:+9.2e}  {c.phase_error_deg:+11.4f}"
              f"  {r.response.steps:8d}  {r.response.step:10.3g}")
        for note in r.plan.notes:
            print(f"    note: {note}")
    if files:
        print(f"wrote {len(files)} files to {args.out}")
    return 0
