"""``hypoid-exu study spiral-angle | drive-coast``: the paper's Figs 9-13."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import DesignError
from ..report.tables import curves_to_columns, write_csv
from ..studies import SweepResult, drive_coast_study, spiral_angle_study
from .common import add_design_arguments, design_from_args, prepare_out_dir, print_json
from .frf import frequency_grid

#: figure file -> (SweepCase field, title, y label)
SWEEP_FIGURES = {
    "mesh_force": ("mesh_force_per_um", "dynamic mesh force along the line of action",
                   "|F_delta| per µm TE [N]"),
    "pinion_axial_bearing_force": ("pinion_axial_bearing_force_per_um",
                                   "pinion axial bearing force", "|F_b,y1| per µm TE [N]"),
    "G1_x-wy": ("g1_x_wy", "G(1)_{x-wy}/K_m (R-scaled)", "|G(1)_x-wy| / K_m [-]"),
    "G1_y-wy": ("g1_y_wy", "G(1)_{y-wy}/K_m (R-scaled)", "|G(1)_y-wy| / K_m [-]"),
}
PAPER_FIGURE = {("spiral_angle", "mesh_force"): "fig9", ("spiral_angle",
                "pinion_axial_bearing_force"): "fig10", ("spiral_angle", "G1_x-wy"): "fig11",
                ("spiral_angle", "G1_y-wy"): "fig12", ("drive_coast", "mesh_force"): "fig13"}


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
    p.set_defaults(func=run)


def parse_angles(text: str) -> tuple[float, ...]:
    try:
        angles = tuple(float(t) for t in text.split(",") if t.strip())
    except ValueError:
        raise DesignError(f"--angles {text!r}: expected degrees like 41,46,51") from None
    if not angles:
        raise DesignError(f"--angles {text!r}: expected at least one angle")
    return angles


def write_sweep_outputs(result: SweepResult, out: Path, *, plots: bool = True) -> list[str]:
    """CSV per figure (all cases as columns) and PNG; returns the file names."""
    files = []
    for key, (field, title, ylabel) in SWEEP_FIGURES.items():
        if result.name == "drive_coast" and key != "mesh_force":
            continue
        prefix = PAPER_FIGURE.get((result.name, key), "")
        stem = f"{prefix}_{result.name}_{key}" if prefix else f"{result.name}_{key}"
        curves = {c.label: getattr(c, field) for c in result.cases}
        write_csv(out / f"{stem}.csv", curves_to_columns(result.freq_hz, curves))
        files.append(f"{stem}.csv")
        if plots:
            from ..plotting.linear import plot_frf_curves

            plot_frf_curves(result.freq_hz, curves, title=f"{result.name}: {title}\n"
                            f"{result.note}", ylabel=ylabel, path=out / f"{stem}.png")
            files.append(f"{stem}.png")
    return files


def run_study(design, which: str, freq, angles=(41.0, 46.0, 51.0)) -> SweepResult:
    if which == "spiral-angle":
        return spiral_angle_study(design, freq, angles_deg=angles)
    return drive_coast_study(design, freq)


def run(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    freq = frequency_grid(args.fmin, args.fmax, args.points)
    angles = parse_angles(args.angles)
    out = prepare_out_dir(args.out)  # before computing: a bad folder fails at once
    result = run_study(design, args.which, freq, angles)
    files = write_sweep_outputs(result, out)
    if args.json:
        print_json({**result.to_dict(), "files": files})
    else:
        print(f"{result.name} on {design.name} ({result.note})")
        for c in result.cases:
            fr = " / ".join(f"{f:.1f}" for f in c.critical_freq_hz)
            print(f"  {c.label:>16}: critical modes {list(c.critical_modes)} at {fr} Hz")
        print(f"  wrote {len(files)} files to {out}")
    return 0
