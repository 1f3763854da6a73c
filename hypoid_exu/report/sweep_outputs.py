"""Files of the parametric studies (Figs 9-13): one CSV (all cases as columns) and one
PNG per figure.  Forces per unit TE are shown per µm of TE, as the paper plots them."""

from __future__ import annotations

from pathlib import Path

from ..progress import Progress, report
from ..studies.sweeps import SweepResult
from ..units import UM
from .tables import curves_to_columns, staged_outputs, write_csv

__all__ = ["SWEEP_FIGURES", "PAPER_FIGURE", "write_sweep_outputs"]

#: figure file -> (SweepCase field, factor to the shown unit, title, y label)
SWEEP_FIGURES: dict[str, tuple[str, float | None, str, str]] = {
    "mesh_force": ("mesh_force_per_te", UM, "dynamic mesh force along the line of action",
                   "|F_delta| per µm TE [N]"),
    "pinion_axial_bearing_force": ("pinion_axial_bearing_force_per_te", UM,
                                   "pinion axial bearing force", "|F_b,y1| per µm TE [N]"),
    "G1_x-wy": ("g1_x_wy", None, "G(1)_{x-wy}/K_m (R-scaled)", "|G(1)_x-wy| / K_m [-]"),
    "G1_y-wy": ("g1_y_wy", None, "G(1)_{y-wy}/K_m (R-scaled)", "|G(1)_y-wy| / K_m [-]"),
}
#: (study, figure) -> the paper's figure number, prefixed to the file name
PAPER_FIGURE = {("spiral_angle", "mesh_force"): "fig9", ("spiral_angle",
                "pinion_axial_bearing_force"): "fig10", ("spiral_angle", "G1_x-wy"): "fig11",
                ("spiral_angle", "G1_y-wy"): "fig12", ("drive_coast", "mesh_force"): "fig13"}


def write_sweep_outputs(result: SweepResult, out: Path, *, plots: bool = True,
                        progress: Progress | None = None) -> list[str]:
    """CSV per figure (all cases as columns) and PNG, all or none.

    Parameters
    ----------
    result : SweepResult
        A study of :mod:`hypoid_exu.studies.sweeps`.
    out : Path
        Output folder (exists).
    plots : bool
        Write the PNG files too.
    progress : callable, optional
        Called with the share of the figures written (:mod:`hypoid_exu.progress`).

    Returns
    -------
    list of str
        The written file names, in order.
    """
    with staged_outputs(out) as stage:
        return _write_sweep(result, stage, plots=plots, progress=progress)


def _write_sweep(result: SweepResult, out: Path, *, plots: bool,
                 progress: Progress | None) -> list[str]:
    files = []
    for i, (key, (field, factor, title, ylabel)) in enumerate(SWEEP_FIGURES.items()):
        report(progress, i / len(SWEEP_FIGURES))
        if result.name == "drive_coast" and key != "mesh_force":
            continue
        prefix = PAPER_FIGURE.get((result.name, key), "")
        stem = f"{prefix}_{result.name}_{key}" if prefix else f"{result.name}_{key}"
        curves = {c.label: getattr(c, field) for c in result.cases}
        if factor is not None:
            curves = {label: y * factor for label, y in curves.items()}
        write_csv(out / f"{stem}.csv", curves_to_columns(result.freq_hz, curves))
        files.append(f"{stem}.csv")
        if plots:
            from ..plotting.linear import plot_frf_curves

            plot_frf_curves(result.freq_hz, curves, title=f"{result.name}: {title}\n"
                            f"{result.note}", ylabel=ylabel, path=out / f"{stem}.png")
            files.append(f"{stem}.png")
    return files
