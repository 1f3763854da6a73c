"""``hypoid-exu campbell``: natural frequencies against pinion speed, mesh-order lines and
critical speeds (Campbell diagram)."""

from __future__ import annotations

import argparse
import math

from ..errors import DesignError
from ..progress import report, span
from .common import (
    add_design_arguments,
    add_output_arguments,
    design_from_args,
    prepare_out_dir,
    print_json,
)
from .flags import flag_errors
from .progress_bar import progress_bar

#: library parameter -> flag, for error messages
FLAGS = {"rpm": "--rpm", "points": "--points", "orders": "--orders"}
#: defaults of --rpm and --points
DEFAULT_RPM = "0:8000"
DEFAULT_POINTS = 81


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("campbell", help="Campbell diagram: natural frequencies against pinion"
                                        " speed, mesh orders, critical speeds")
    add_design_arguments(p)
    p.add_argument("--rpm", default=DEFAULT_RPM, metavar="MIN:MAX",
                   help=f"pinion speed range [rpm], 0 <= MIN < MAX (default {DEFAULT_RPM})")
    p.add_argument("--points", type=int, default=DEFAULT_POINTS,
                   help=f"number of speeds, evenly spaced (default {DEFAULT_POINTS})")
    p.add_argument("--orders", default="1,2,3", metavar="K1,K2,...",
                   help="mesh orders of the order lines f = k*N1*rpm/60 (default 1,2,3)")
    p.add_argument("--spin-consistent", action="store_true",
                   help="the mesh coupling of the spinning Exudyn model (pinion spin coupled"
                   " by N1/N2 times the gear lever arm) instead of the paper's mean point")
    add_output_arguments(p, "campbell.csv, campbell.png and campbell.json")
    p.set_defaults(func=run)


def parse_rpm(text: str) -> tuple[float, float]:
    """``"0:8000"`` -> (0.0, 8000.0) [rpm]."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise DesignError(f"--rpm {text!r}: expected MIN:MAX in rpm, e.g. 0:8000") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 <= lo < hi):
        raise DesignError(f"--rpm {text!r}: expected 0 <= MIN < MAX [rpm]")
    return lo, hi


def parse_orders(text: str) -> tuple[int, ...]:
    """``"1,2,3"`` -> (1, 2, 3)."""
    try:
        orders = tuple(int(t) for t in text.split(",") if t.strip())
    except ValueError:
        raise DesignError(f"--orders {text!r}: expected whole numbers >= 1 like 1,2,3") from None
    if not orders or min(orders) < 1:
        raise DesignError(f"--orders {text!r}: expected whole numbers >= 1 like 1,2,3")
    return orders


def format_table(result) -> str:
    """The critical speeds as text: order, mode, speed [rpm], frequency [Hz], whirl."""
    lines = [f"design {result.design_name}: critical modes {list(result.critical_modes)},"
             f" mesh orders {list(result.orders)} (N1 = {result.pinion_teeth}),"
             f" {result.speed_rpm[0]:g} to {result.speed_rpm[-1]:g} rpm"]
    if not result.critical_speeds:
        lines.append("  no order line meets a critical mode in this speed range")
        return "\n".join(lines)
    lines.append(f"{'order':>5} {'mode':>4} {'speed [rpm]':>11} {'f [Hz]':>9}  whirl")
    for c in result.critical_speeds:
        lines.append(f"{c.order:>5} {c.mode:>4} {c.speed_rpm:11.1f} {c.frequency_hz:9.2f}"
                     f"  {c.whirl_direction}")
    for s in result.mode_swaps:
        lines.append(f"  modes {', '.join(map(str, s.modes))} cross between"
                     f" {s.speed_rpm[0]:g} and {s.speed_rpm[1]:g} rpm (numbered in sorted"
                     " order)")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from ..report.campbell_outputs import campbell_summary, write_campbell_outputs
    from ..studies.campbell_diagram import campbell, rpm_grid

    design = design_from_args(args)
    lo, hi = parse_rpm(args.rpm)
    orders = parse_orders(args.orders)
    with flag_errors(FLAGS):
        grid = rpm_grid(lo, hi, args.points)
    out = prepare_out_dir(args.out) if args.out is not None else None  # a bad folder fails at once
    files: list[str] = []
    with progress_bar("campbell", quiet=args.quiet) as bar:
        report(bar, 0.0)
        with flag_errors(FLAGS):
            result = campbell(design, grid, orders=orders,
                              spin_consistent=args.spin_consistent,
                              progress=span(bar, 0.0, 0.5 if out else 1.0))
        if out is not None:
            files = write_campbell_outputs(result, out, plots=not args.no_plots,
                                           progress=span(bar, 0.5, 1.0))
        report(bar, 1.0)
    if args.json:
        print_json(campbell_summary(result, files) if out is not None else result.to_dict())
    else:
        print(format_table(result))
        if out is not None:
            print(f"  wrote {', '.join(files)} to {out}")
    return 0
