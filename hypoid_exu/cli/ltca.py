"""``hypoid-exu ltca``: loaded tooth contact analysis over one mesh cycle at one or more
torques: loaded pattern, loaded TE, load sharing, mesh stiffness; Hertz check."""

from __future__ import annotations

import argparse
import math

from ..errors import DesignError
from ..progress import report, span
from ..units import ARCSEC, UM
from .common import (
    add_design_arguments,
    add_output_arguments,
    geometry_from_args,
    prepare_out_dir,
    print_json,
)
from .flags import flag_errors
from .progress_bar import progress_bar

__all__ = ["register", "run", "parse_torques"]

#: library parameter -> flag, for error messages
FLAGS = {"torque": "--torque-Nm", "compliance": "--compliance", "rolls": "--rolls",
         "paint": "--paint-um"}


def register(sub: argparse._SubParsersAction) -> None:
    from ..ltca import COMPLIANCE_MODELS, DEFAULT_ROLLS, PAINT_THICKNESS

    p = sub.add_parser("ltca", help="loaded tooth contact analysis: pattern, loaded TE, load"
                                    " sharing and mesh stiffness against torque")
    add_design_arguments(p)
    p.add_argument("--torque-Nm", metavar="T1[,T2...]", default=None,
                   help="gear torques [N m], > 0 (default: the design's [load]"
                        " mean_torque_Nm)")
    p.add_argument("--compliance", choices=COMPLIANCE_MODELS, default="plate",
                   help="tooth bending and shear of both members (finite-element or plate"
                        " model) plus the half-space, or the half-space alone")
    p.add_argument("--rolls", type=int, default=DEFAULT_ROLLS,
                   help="roll positions over one mesh cycle, >= 21")
    p.add_argument("--paint-um", type=float, default=PAINT_THICKNESS / UM,
                   help="marking-compound layer of the loaded pattern [µm], > 0")
    add_output_arguments(p, "the pattern, TE, torque and stiffness pictures, ltca_cycle.csv"
                            " and ltca.json")
    p.set_defaults(func=run)


def parse_torques(text: str | None, default: float) -> tuple[float, ...]:
    """``"500,1355.8"`` -> (500.0, 1355.8) [N m]; None -> (default,)."""
    if text is None:
        if not default > 0.0:
            raise DesignError("--torque-Nm: the design's [load] mean_torque_Nm is 0; give the"
                              " torques, e.g. --torque-Nm 500,1355.8")
        return (float(default),)
    try:
        values = tuple(float(t) for t in text.split(","))
    except ValueError:
        raise DesignError(f"--torque-Nm {text!r}: expected gear torques [N m] > 0 like"
                          " 500,1355.8") from None
    bad = [v for v in values if not (math.isfinite(v) and v > 0.0)]
    if bad:
        raise DesignError(f"--torque-Nm {text!r}: {bad[0]!r} is not a finite torque > 0"
                          " [N m]")
    twice = sorted({v for v in values if values.count(v) > 1})
    if twice:
        raise DesignError(f"--torque-Nm {text!r}: {twice[0]:g} is given more than once;"
                          " expected each torque once")
    return values


def _paint(value: float) -> float:
    if not (math.isfinite(value) and value > 0.0):
        raise DesignError(f"--paint-um {value!r}: expected a layer thickness > 0 [µm]")
    return value * UM


def _print(name: str, results, hertz) -> None:
    first = results[0]
    print(f"{name}: loaded TCA, drive flanks, {first.compliance} compliance, blank rule"
          f" {first.blank_rule!r}; unloaded TE p-p"
          f" {first.unloaded_te_peak_to_peak / ARCSEC:.2f} arcsec")
    print(f"{'torque [N m]':>12} {'TE p-p [arcsec]':>15} {'TE p-p [µm]':>11}"
          f" {'k mean [N/m]':>12} {'pairs':>5} {'p max [MPa]':>11}  edge")
    for r in results:
        te = r.loaded_te_peak_to_peak
        print(f"{r.torque:12.1f} {te / ARCSEC:15.2f} {te * r.reference_lever_arm / UM:11.2f}"
              f" {r.mean_stiffness:12.4g} {r.mean_pairs_in_contact:5.2f}"
              f" {r.max_pressure / 1e6:11.0f}  {'yes' if r.edge_contact else 'no'}")
    h = hertz.hertz
    print(f"  Hertz check at {h.load:.0f} N (mean-point curvatures {h.kappa_a:.4g},"
          f" {h.kappa_b:.4g} 1/m): semi-axes {hertz.semi_axes[0] * 1e3:.3f} x"
          f" {hertz.semi_axes[1] * 1e3:.4f} mm (Hertz {h.semi_major * 1e3:.3f} x"
          f" {h.semi_minor * 1e3:.4f}), approach {hertz.approach / UM:.3f} µm (Hertz"
          f" {h.approach / UM:.3f})")
    if any(r.edge_contact for r in results):
        print("  note: the loaded area reaches a flank boundary (edge contact): the peak"
              " pressure there is not resolved by the cells (it grows as they shrink); the"
              " loaded TE and the mesh stiffness converge with the cells (docs/ltca.md)")


def run(args: argparse.Namespace) -> int:
    from ..ltca import mean_point_hertz, run_ltca
    from ..report.ltca_outputs import ltca_summary, write_ltca_outputs

    design = geometry_from_args(args)
    load = getattr(design, "load", None)
    torques = parse_torques(args.torque_Nm, getattr(load, "mean_torque", 0.0))
    paint = _paint(args.paint_um)
    if args.no_plots and args.out is None:
        raise DesignError("--no-plots: applies to the files of --out, which is not given")
    out = prepare_out_dir(args.out) if args.out is not None else None
    results = []
    files: list[str] = []
    with progress_bar("ltca", quiet=args.quiet) as bar:
        report(bar, 0.0)
        n = len(torques)
        with flag_errors(FLAGS):
            for k, torque in enumerate(torques):
                results.append(run_ltca(design, torque, compliance=args.compliance,
                                        rolls=args.rolls, paint=paint,
                                        progress=span(bar, 0.95 * k / n, 0.95 * (k + 1) / n)))
            hertz = mean_point_hertz(design, max(torques))
        summary = ltca_summary(design.name, results, hertz)
        if out is not None:
            files = write_ltca_outputs(results, summary, out, plots=not args.no_plots)
        report(bar, 1.0)
    if args.json:
        print_json(summary | ({"files": files} if out is not None else {}))
    else:
        _print(design.name, results, hertz)
        if out is not None:
            print(f"  wrote {', '.join(files)} to {out}")
    return 0
