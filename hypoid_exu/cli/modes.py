"""``hypoid-exu modes``: Fig. 4 mode shapes and Fig. 5 strain-energy bars."""

from __future__ import annotations

import argparse

import numpy as np

from ..errors import DesignError
from ..linear import build_linear_system, modal_analysis
from ..report.paper import TABLE4, has_paper_reference
from ..report.tables import write_csv
from .common import add_design_arguments, design_from_args, prepare_out_dir


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("modes", help="mode shapes (Fig. 4) and strain energy bars (Fig. 5)")
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--modes", default="critical",
                   help='mode numbers, e.g. "2,4,8,12,14", or "critical" (the five with the '
                        "largest T_r)")
    p.set_defaults(func=run)


def critical_modes(modal, count: int = 5) -> list[int]:
    """Mode numbers (1-based) of the ``count`` elastic modes with the largest T_r."""
    order = np.argsort(modal.modal_index)[::-1][:count]
    return sorted(int(i) + 1 for i in order)


def parse_modes(text: str, modal) -> list[int]:
    if text == "critical":
        return critical_modes(modal)
    try:
        modes = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise DesignError(f'--modes {text!r}: expected "critical" or numbers like 2,4,8') from None
    n = len(modal.omega)
    bad = [m for m in modes if not modal.n_rigid < m <= n]
    if not modes or bad:
        raise DesignError(f"--modes {text!r}: expected elastic mode numbers "
                          f"{modal.n_rigid + 1}..{n}")
    return sorted(set(modes))


def write_modes_outputs(design, out, modes_text: str = "critical") -> list[int]:
    from ..plotting.linear import plot_mode_shapes, plot_strain_energy

    system = build_linear_system(design)
    modal = modal_analysis(system)
    modes = parse_modes(modes_text, modal)
    paper = {r: v[1] for r, v in TABLE4.items()} if has_paper_reference(design) else None
    plot_strain_energy(modal, modes, out / "fig5_strain_energy.png", paper_freq=paper)
    plot_mode_shapes(system, modal, modes, out / "fig4_mode_shapes.png")
    cols = {"mode": np.arange(1, len(modal.omega) + 1), "freq_hz": modal.frequencies_hz,
            "modal_index": modal.modal_index}
    for g, name in enumerate(modal.energy_groups):
        cols[f"strain_energy_{name}"] = modal.strain_energy[:, g]
    write_csv(out / "strain_energy.csv", cols)
    return modes


def run(args: argparse.Namespace) -> int:
    design = design_from_args(args)
    out = prepare_out_dir(args.out)
    modes = write_modes_outputs(design, out, args.modes)
    print(f"design {design.name}: modes {modes} -> {out}/fig4_mode_shapes.png, "
          "fig5_strain_energy.png, strain_energy.csv")
    return 0
