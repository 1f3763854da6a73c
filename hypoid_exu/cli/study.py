"""``hypoid-exu study spiral-angle | drive-coast``: the paper's Figs 9-13."""

from __future__ import annotations

import argparse

from ..errors import DesignError
from ..progress import report, span
from .common import (
    CASE_FLAGS,
    add_case_arguments,
    add_design_arguments,
    case_cache,
    case_pool,
    design_from_args,
    prepare_out_dir,
    print_json,
)
from .flags import flag_errors
from .frf import FLAGS as FRF_FLAGS
from .progress_bar import progress_bar

#: library parameter -> flag, for error messages
FLAGS = {**FRF_FLAGS, "angles_deg": "--angles", **CASE_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="parametric studies: spiral angle (Figs 9-12), drive vs"
                                     " coast (Fig. 13)")
    p.add_argument("which", choices=("spiral-angle", "drive-coast"))
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--angles", default="41,46,51", help="pinion mean spiral angles [deg]")
    p.add_argument("--fmin", type=float, default=20.0)
    p.add_argument("--fmax", type=float, default=4000.0)
    p.add_argument("--points", type=int, default=3981)
    p.add_argument("--json", action="store_true")
    p.add_argument("--quiet", action="store_true", help="no progress bar (drawn on a terminal)")
    add_case_arguments(p)
    p.set_defaults(func=run)


def parse_angles(text: str) -> tuple[float, ...]:
    try:
        angles = tuple(float(t) for t in text.split(",") if t.strip())
    except ValueError:
        raise DesignError(f"--angles {text!r}: expected degrees like 41,46,51") from None
    if not angles:
        raise DesignError(f"--angles {text!r}: expected at least one angle")
    return angles


def run(args: argparse.Namespace) -> int:
    from ..report.sweep_outputs import write_sweep_outputs
    from ..studies import frequency_grid, run_study

    design = design_from_args(args)
    with flag_errors(FLAGS):
        freq = frequency_grid(args.fmin, args.fmax, args.points)
    angles = parse_angles(args.angles)
    out = prepare_out_dir(args.out)  # before computing: a bad folder fails at once
    with progress_bar(f"study {args.which}", quiet=args.quiet) as bar:
        report(bar, 0.0)
        with flag_errors(FLAGS), case_pool(args) as pool:
            result = run_study(design, args.which.replace("-", "_"), freq, angles_deg=angles,
                               scheduler=pool, cache_dir=case_cache(args, out),
                               progress=span(bar, 0.0, 0.5))
        report(bar, 0.5)
        files = write_sweep_outputs(result, out, progress=span(bar, 0.5, 1.0))
        report(bar, 1.0)
    if args.json:
        print_json({**result.to_dict(), "files": files})
    else:
        print(f"{result.name} on {design.name} ({result.note})")
        for c in result.cases:
            fr = " / ".join(f"{f:.1f}" for f in c.critical_freq_hz)
            print(f"  {c.label:>16}: critical modes {list(c.critical_modes)} at {fr} Hz")
        print(f"  wrote {len(files)} files to {out}")
    return 0
