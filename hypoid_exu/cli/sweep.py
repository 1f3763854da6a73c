"""``hypoid-exu sweep``: steady-state sweeps with continuation, up, down or both.

Each point starts from the previous point's settled state, so a mesh that separates
(``[mesh] law = "contact"``) shows its two branches and the jumps between them
(:mod:`hypoid_exu.studies.continuation`).
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..errors import DesignError
from .common import (
    add_design_arguments,
    add_output_arguments,
    design_from_args,
    prepare_out_dir,
    print_json,
)
from .flags import flag_errors
from .progress_bar import progress_bar
from .ranges import parse_grid, parse_number

#: library parameter -> flag
FLAGS = {"load_torque": "--load-torque-Nm", "direction": "--direction",
         "amplitude": "--amplitude-um", "harmonics": "--harmonics",
         "subharmonic": "--subharmonic"}
_DEFAULT_AMPLITUDE_UM = 1.0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "sweep", help="up/down steady-state sweeps with continuation: branches and jumps",
        description="Steps a harmonic TE frequency (standing, preloaded driveline) or the"
        " pinion speed (spinning driveline, speed governor on) through a range; every point"
        " starts from the previous point's settled state, so a mesh that separates (law ="
        " 'contact') stays on its branch until the branch ends and then jumps.  Reports the"
        " mesh force's mean, AC RMS and 1st-3rd harmonics, the contact-loss fraction, the"
        " jumps and where the up and down branches differ.")
    add_design_arguments(p)
    var = p.add_mutually_exclusive_group(required=True)
    var.add_argument("--te-harmonic", metavar="A:B:STEP",
                     help="TE frequencies [Hz], e.g. 1150:1450:10")
    var.add_argument("--rpm", metavar="A:B:STEP",
                     help="pinion speeds [rpm], e.g. 7000:9000:100")
    p.add_argument("--direction", choices=("up", "down", "both"), default="both",
                   help="sweep direction (default both: up, then down from the top)")
    p.add_argument("--amplitude-um", metavar="A", default=None,
                   help=f"TE amplitude of --te-harmonic [um] (default {_DEFAULT_AMPLITUDE_UM:g})")
    p.add_argument("--load-torque-Nm", metavar="T", default=None,
                   help="torque on the load [N m] (default: 0 for --te-harmonic, >= 0 there;"
                   " [load] mean_torque_Nm for --rpm); the force law and backlash are the"
                   " design file's [mesh] law and backlash_um")
    p.add_argument("--method", choices=("time", "hb"), default="time",
                   help="time: time integration point by point from the previous point's"
                   " state (default); hb: harmonic balance with pseudo-arclength"
                   " continuation and Floquet stability (--te-harmonic): the whole"
                   " curve of periodic solutions, its folds and bifurcations, and the"
                   " branches a stepped sweep on the grid follows; with --rpm the periodic"
                   " state in mesh orders at each held speed (no stability)")
    p.add_argument("--harmonics", metavar="H", default=None,
                   help="harmonics of --method hb (default: 16, doubled until doubling"
                   " changes the AC RMS by less than 0.5 %%; --rpm: enough mesh orders"
                   " to pass the highest natural frequency by 60 %% at the lowest speed)")
    p.add_argument("--subharmonic", metavar="NU", default=None,
                   help="--method hb: periodic states of NU excitation (mesh) periods,"
                   " harmonics of 1/NU of the excitation frequency (default 1)")
    add_output_arguments(p, "sweep.csv, sweep.png and sweep.json")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    with flag_errors(FLAGS):
        if args.te_harmonic is not None:
            values = parse_grid("--te-harmonic", args.te_harmonic, "Hz", "1150:1450:10")
        else:
            values = parse_grid("--rpm", args.rpm, "rpm", "7000:9000:100")
            if args.amplitude_um is not None:
                raise DesignError("--amplitude-um does not apply to --rpm sweeps (the"
                                  " spinning driveline is excited by the design's own TE)")
        amp = parse_number("--amplitude-um", args.amplitude_um, unit="um", low=0.0)
        torque = parse_number("--load-torque-Nm", args.load_torque_Nm, unit="N m")
        harmonics, subharmonic = _harmonics(args), _subharmonic(args)
        design = design_from_args(args)
        out = prepare_out_dir(args.out) if args.out is not None else None
        from ..studies.continuation import sweep_speed, sweep_te_harmonic
        from ..studies.prechecks import check_run

        check_run(design, load_torque=torque, load_label="--load-torque-Nm",
                  amplitude=None if args.rpm is not None
                  else (_DEFAULT_AMPLITUDE_UM if amp is None else amp) * 1e-6,
                  amplitude_label="--amplitude-um")

        n = len(values) * (2 if args.direction == "both" else 1)
        sweep: Any
        with progress_bar(f"sweep {n} points", quiet=args.quiet) as bar:
            if args.method == "hb" and args.rpm is not None:
                from ..studies.hb_spinning_sweep import hb_speed_sweep

                sweep = hb_speed_sweep(design, values, load_torque=torque,
                                       direction=args.direction, harmonics=harmonics,
                                       subharmonic=subharmonic, progress=bar)
            elif args.method == "hb":
                from ..studies.hb_sweep import hb_sweep

                sweep = hb_sweep(
                    design, values,
                    amplitude=(_DEFAULT_AMPLITUDE_UM if amp is None else amp) * 1e-6,
                    load_torque=0.0 if torque is None else torque, direction=args.direction,
                    harmonics=harmonics, subharmonic=subharmonic, progress=bar)
            elif args.te_harmonic is not None:
                sweep = sweep_te_harmonic(
                    design, values,
                    amplitude=(_DEFAULT_AMPLITUDE_UM if amp is None else amp) * 1e-6,
                    load_torque=0.0 if torque is None else torque, direction=args.direction,
                    progress=bar)
            else:
                sweep = sweep_speed(design, values, load_torque=torque,
                                    direction=args.direction, progress=bar)
    files: list[str] = []
    if out is not None:
        from ..report.nvh_outputs import write_updown_sweep_outputs

        files = write_updown_sweep_outputs(sweep, out, plots=not args.no_plots)
    if args.json:
        print_json({**sweep.to_dict(), "files": files})
        return 0
    for line in summary_lines(sweep):
        print(line)
    if files:
        print(f"wrote {len(files)} files to {args.out}")
    return 0


def _harmonics(args: argparse.Namespace) -> int | None:
    """--harmonics as a whole number >= 1 (None: the convergence rule), for --method hb."""
    return _whole("--harmonics", args.harmonics, args.method)


def _subharmonic(args: argparse.Namespace) -> int:
    """--subharmonic as a whole number >= 1 (default 1), for --method hb."""
    nu = _whole("--subharmonic", args.subharmonic, args.method)
    return 1 if nu is None else nu


def _whole(flag: str, text: str | None, method: str) -> int | None:
    if text is None:
        return None
    if method != "hb":
        raise DesignError(f"{flag} applies to --method hb only")
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 1.0 and value == int(value)):
        raise DesignError(f"{flag} {text!r}: expected a whole number >= 1")
    return int(value)


def summary_lines(result: Any) -> list[str]:
    """Lines for people: one row per point and branch, then the jumps and hysteresis;
    for a harmonic-balance sweep each point's stability, the bifurcations and the
    harmonics used."""
    sweep = getattr(result, "sweep", result)
    curve = getattr(result, "curve", None)
    u = sweep.unit
    lines = [f"design {sweep.design_name}: {sweep.variable} sweep, law {sweep.law}, load"
             f" {sweep.load_torque:g} N m"
             + (f", TE {sweep.amplitude * 1e6:g} um" if sweep.amplitude is not None else ""),
             f"  branch  {'value [' + u + ']':>12}  mean F [N]  AC RMS [N]  H1 [N]  linear H1 [N]"
             "   loss" + ("  stable" if curve is not None or hasattr(result, "harmonics_used")
                          else "")]
    for b in sweep.branches:
        for p in b.points:
            lin = f"{p.linear_amplitude:13.4g}" if p.linear_amplitude == p.linear_amplitude \
                else f"{'-':>13}"
            lines.append(f"  {b.direction:>6}  {p.value:12.6g}  {p.mean_force:10.5g}"
                         f"  {p.rms_ac:10.4g}  {p.harmonics[0]:6.4g}  {lin}"
                         f"  {p.contact_loss_fraction:5.3f}"
                         + ("" if p.stable is None else f"  {'yes' if p.stable else 'NO'}"))
    for b in sweep.branches:
        first = b.first_contact_loss()
        lines.append(f"  {b.direction} sweep: first contact loss "
                     + (f"at {first:g} {u}" if first is not None else "nowhere"))
    for j in sweep.jumps:
        lines.append(f"  jump {j.kind} on the {j.direction} sweep between {j.from_value:g} and"
                     f" {j.to_value:g} {u}: AC RMS {j.rms_before:.4g} -> {j.rms_after:.4g} N")
    if not sweep.jumps:
        lines.append("  no jumps")
    lines += [f"  note: {n}" for n in getattr(sweep, "notes", ())]
    band = sweep.hysteresis()
    if band is not None:
        where = (f"at {band[0]:g} {u}" if band[0] == band[1]
                 else f"from {band[0]:g} to {band[1]:g} {u}")
        lines.append(f"  up and down branches differ {where}")
    if curve is not None:
        lines.extend(_hb_lines(result, u))
    elif hasattr(result, "harmonics_used"):  # harmonic balance of the spinning driveline
        chk = result.harmonics_check
        lines.append(f"  harmonic balance: {result.harmonics_used} harmonics of the mesh"
                     f" frequency / {result.subharmonic}"
                     + (f" (doubling changes the AC RMS by {chk['rms_change'] * 100:.2g} % at"
                        f" {chk['speed_rpm']:g} {u})" if chk else "")
                     + f", {result.wall_s:.3g} s")
        lines += [f"  not converged at {v:g} {u}: {m}" for v, m in result.failures]
    return lines


def _hb_lines(result: Any, unit: str) -> list[str]:
    """Harmonics, bifurcations, points without a stable periodic state, failures."""
    curve = result.curve
    chk = curve.harmonics_check
    lines = [f"  harmonic balance: {curve.harmonics_used} harmonics (doubling changes the AC"
             f" RMS by {chk['rms_change'] * 100:.2g} % at {chk['freq_hz']:.5g} {unit}),"
             f" {len(curve.points)} curve points, {curve.wall_s:.3g} s"]
    for b in curve.bifurcations:
        mu = "" if b.multiplier is None else f", multiplier |mu| = {abs(b.multiplier):.4g}"
        lines.append(f"  {b.kind} at {b.value:.6g} {unit}{mu}")
    for br in result.sweep.branches:
        bad = [p.value for p in br.points if p.stable is False]
        if bad:
            none = [v for v in bad if not any(s for _, s in curve.solutions_at(v))]
            lines.append(f"  {br.direction} sweep: unstable periodic state at"
                         f" {', '.join(f'{v:g}' for v in bad)} {unit} (the response there is"
                         " not periodic)" + (f"; no stable periodic solution at all at"
                                             f" {', '.join(f'{v:g}' for v in none)} {unit}"
                                             if none else ""))
    for value, message in result.failures:
        lines.append(f"  not converged at {value:g} {unit}: {message}")
    return lines
