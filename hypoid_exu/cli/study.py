"""``hypoid-exu study spiral-angle | drive-coast``: the paper's Figs 9-13."""

from __future__ import annotations

import argparse

from ..design.validators import (
    SPIRAL_ANGLE_EXPECTED,
    SPIRAL_ANGLE_RANGE_DEG,
    in_spiral_angle_range,
)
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


#: the studies, with what each one is (help text of STUDY)
STUDIES = {"spiral-angle": "the pitch-cone mesh at each of --angles (Figs 9-12)",
           "drive-coast": "the drive mesh and its coast counterpart (Fig. 13)"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="parametric studies: spiral angle (Figs 9-12), drive vs"
                                     " coast (Fig. 13)")
    p.add_argument("which", metavar="STUDY", choices=tuple(STUDIES),
                   help="; ".join(f"{k}: {v}" for k, v in STUDIES.items()))
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR", help="folder for CSV and PNG files")
    p.add_argument("--angles", default="41,46,51", metavar="DEG,DEG,...",
                   help="pinion mean spiral angles [deg] of spiral-angle, each > "
                   f"{SPIRAL_ANGLE_RANGE_DEG[0]:g} and < {SPIRAL_ANGLE_RANGE_DEG[1]:g}"
                   " (a leading minus is read as part of the value)")
    p.add_argument("--fmin", type=float, default=20.0, help="lowest frequency [Hz]")
    p.add_argument("--fmax", type=float, default=4000.0, help="highest frequency [Hz]")
    p.add_argument("--points", type=int, default=3981, help="number of frequencies")
    p.add_argument("--json", action="store_true",
                   help="print the cases and the files written as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar (drawn on a terminal)")
    add_case_arguments(p)
    p.set_defaults(func=run)


def parse_angles(text: str) -> tuple[float, ...]:
    """``"41,46,51"`` -> (41.0, 46.0, 51.0) [deg], each in the spiral-angle range."""
    try:
        angles = tuple(float(t) for t in text.split(",") if t.strip())
    except ValueError:
        raise DesignError(f"--angles {text!r}: expected degrees like 41,46,51") from None
    if not angles:
        raise DesignError(f"--angles {text!r}: expected at least one angle")
    outside = [f"{a:g}" for a in angles if not in_spiral_angle_range(a)]
    if outside:
        verb = "is" if len(outside) == 1 else "are"
        raise DesignError(f"--angles {text}: {' and '.join(outside)} {verb} outside the"
                          f" range, expected each {SPIRAL_ANGLE_EXPECTED}")
    return angles


def run(args: argparse.Namespace) -> int:
    from ..report.sweep_outputs import write_sweep_outputs
    from ..studies import frequency_grid, run_study

    with flag_errors(FLAGS):  # every flag before the design is read and anything written
        freq = frequency_grid(args.fmin, args.fmax, args.points)
    angles = parse_angles(args.angles)
    out = prepare_out_dir(args.out)  # before computing: a bad folder fails at once
    design = design_from_args(args)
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
