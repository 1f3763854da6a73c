"""``hypoid-exu frf``: CSV tables and PNG figures of Figs 6-8, F_δ and bearing force."""

from __future__ import annotations

import argparse

from ..progress import report, span
from ..units import UM
from .common import add_design_arguments, design_from_args, prepare_out_dir, print_json
from .flags import flag_errors
from .progress_bar import progress_bar

#: library parameter -> flag, for error messages
FLAGS = {"fmin": "--fmin", "fmax": "--fmax", "points": "--points"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("frf", help="transfer functions G, R, G_b and F_delta (Figs 6-8)")
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR", help="folder for CSV and PNG files")
    p.add_argument("--fmin", type=float, default=20.0, help="lowest frequency [Hz]")
    p.add_argument("--fmax", type=float, default=4000.0, help="highest frequency [Hz]")
    p.add_argument("--points", type=int, default=3981, help="number of frequencies")
    p.add_argument("--simple-mesh", action="store_true", help="simple mesh model n = (0,0,-/+1)")
    p.add_argument("--no-plots", action="store_true", help="CSV only")
    p.add_argument("--json", action="store_true", help="print the peaks of F_delta as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar (drawn on a terminal)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..report.linear_outputs import write_frf_outputs
    from ..report.paper import has_paper_reference
    from ..studies import frequency_grid, frf_study

    with flag_errors(FLAGS):  # every flag before the design is read
        freq = frequency_grid(args.fmin, args.fmax, args.points)
    out = prepare_out_dir(args.out)
    design = design_from_args(args)
    with progress_bar("frf", quiet=args.quiet) as bar:
        report(bar, 0.0)
        study = frf_study(design, freq, simple_mesh=args.simple_mesh)
        report(bar, 0.3)  # the figures take most of the time
        files = write_frf_outputs(study, out, with_paper=has_paper_reference(design),
                                  plots=not args.no_plots, progress=span(bar, 0.3, 1.0))
        report(bar, 1.0)
    summary = {"design": design.name, "files": files} | study.to_dict()
    if args.json:
        print_json(summary)
    else:
        print(f"design {design.name}: wrote {len(files)} files to {out}")
        for f, a in zip(study.mesh_force_peaks_hz, study.mesh_force_peaks_per_te, strict=True):
            print(f"  F_delta peak {a * UM:8.3f} N/um at {f:8.2f} Hz")
        for note in study.notes:
            print(f"  note: {note}")
    return 0
