"""``hypoid-exu modes``: Fig. 4 mode shapes and Fig. 5 strain-energy bars."""

from __future__ import annotations

import argparse

from ..errors import DesignError
from ..progress import report
from .common import add_design_arguments, design_from_args, prepare_out_dir
from .flags import flag_errors
from .progress_bar import progress_bar

#: library parameter -> flag, for error messages
FLAGS = {"modes": "--modes"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("modes", help="mode shapes (Fig. 4) and strain energy bars (Fig. 5)")
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR",
                   help="folder for fig4_mode_shapes.png, fig5_strain_energy.png and"
                   " strain_energy.csv")
    p.add_argument("--modes", default="critical",
                   help='mode numbers, e.g. "2,4,8,12,14", or "critical" (the five with the '
                        "largest T_r)")
    p.add_argument("--quiet", action="store_true", help="no progress bar (drawn on a terminal)")
    p.set_defaults(func=run)


def parse_modes(text: str) -> list[int] | None:
    """``"critical"`` -> None (the critical modes), ``"2,4,8"`` -> [2, 4, 8]."""
    if text == "critical":
        return None
    try:
        return [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise DesignError(f'--modes {text!r}: expected "critical" or numbers like 2,4,8') from None


def run(args: argparse.Namespace) -> int:
    from ..report.linear_outputs import write_modes_outputs
    from ..report.paper import has_paper_reference
    from ..studies import mode_shape_study

    modes = parse_modes(args.modes)  # every flag before the design is read
    out = prepare_out_dir(args.out)
    design = design_from_args(args)
    with progress_bar("modes", quiet=args.quiet) as bar:
        report(bar, 0.0)
        with flag_errors(FLAGS):
            study = mode_shape_study(design, modes)
        report(bar, 0.3)  # the figures take most of the time
        write_modes_outputs(study, out, with_paper=has_paper_reference(design))
        report(bar, 1.0)
    print(f"design {design.name}: modes {list(study.modes)} -> {out}/fig4_mode_shapes.png, "
          "fig5_strain_energy.png, strain_energy.csv")
    return 0
