"""``hypoid-exu frf``: CSV tables and PNG figures of Figs 6-8, F_δ and bearing force."""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import DesignError
from ..linear import build_linear_system, modal_analysis
from ..report.paper import TABLE4, has_paper_reference
from ..report.tables import curves_to_columns, write_csv
from ..studies import paper_frf_curves
from .common import add_design_arguments, design_from_args, prepare_out_dir, print_json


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
    p.set_defaults(func=run)


MAX_POINTS = 50_000  #: frequencies per run; ~30 kB of working memory each


def frequency_grid(fmin: float, fmax: float, points: int) -> np.ndarray:
    """Linear grid [Hz]; validated."""
    if not (np.isfinite(fmin) and np.isfinite(fmax) and 0 < fmin < fmax):
        raise DesignError(f"--fmin {fmin} --fmax {fmax}: expected 0 < fmin < fmax [Hz]")
    if not 2 <= points <= MAX_POINTS:
        raise DesignError(f"--points {points}: expected 2 to {MAX_POINTS} (memory grows as"
                          " 14x14 complex matrices per frequency)")
    return np.linspace(fmin, fmax, points)


def write_frf_outputs(design, freq, out, *, simple_mesh=False, plots=True) -> dict:
    """Compute every figure set, write CSV (and PNG); return a summary of F_δ peaks."""
    from scipy.signal import find_peaks

    system = build_linear_system(design, simple_mesh=simple_mesh)
    sets = paper_frf_curves(design, freq, system=system)
    markers = [TABLE4[r][1] for r in TABLE4] if has_paper_reference(design) else []
    files = []
    for key, fc in sets.items():
        write_csv(out / f"{key}.csv", curves_to_columns(fc.freq_hz, fc.curves))
        files.append(f"{key}.csv")
        if plots:
            from ..plotting.linear import plot_frf_curves

            plot_frf_curves(fc.freq_hz, fc.curves, title=f"{design.name}: {fc.title}",
                            ylabel=fc.ylabel, path=out / f"{key}.png", markers=markers)
            files.append(f"{key}.png")
    curves = sets["mesh_force_per_um_te"].curves
    fd = np.abs(curves["F_delta"])
    fb = np.abs(curves["pinion axial bearing force F_b,y1"])
    peaks, _ = find_peaks(fd)
    peaks_b, _ = find_peaks(fb)
    modal = modal_analysis(system)
    return {
        "design": design.name,
        "files": files,
        "mesh_force_peaks_hz": [float(freq[i]) for i in peaks],
        "mesh_force_peaks_N_per_um": [float(fd[i]) for i in peaks],
        "pinion_axial_bearing_force_peaks_hz": [float(freq[i]) for i in peaks_b],
        "pinion_axial_bearing_force_peaks_N_per_um": [float(fb[i]) for i in peaks_b],
        "natural_frequencies_hz": [float(f) for f in modal.frequencies_hz],
    }


def run(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    freq = frequency_grid(args.fmin, args.fmax, args.points)
    out = prepare_out_dir(args.out)
    summary = write_frf_outputs(design, freq, out, simple_mesh=args.simple_mesh,
                                plots=not args.no_plots)
    if args.json:
        print_json(summary)
    else:
        print(f"design {design.name}: wrote {len(summary['files'])} files to {out}")
        for f, a in zip(summary["mesh_force_peaks_hz"], summary["mesh_force_peaks_N_per_um"],
                        strict=True):
            print(f"  F_delta peak {a:8.3f} N/um at {f:7.1f} Hz")
    return 0
