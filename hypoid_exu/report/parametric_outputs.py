"""Files of the parametric studies (Figs 9-13): one CSV (all cases as columns) and one
PNG per figure.  Forces per unit TE are shown per µm of TE, as the paper plots them."""

from __future__ import annotations

import re
from pathlib import Path

from ..progress import Progress, report
from ..studies.parametric import SweepResult
from ..units import DEG, UM
from .tables import curves_to_columns, staged_outputs, write_csv

__all__ = ["PARAMETRIC_FIGURES", "PAPER_FIGURE", "ANGLE_STYLES", "SIDE_STYLES", "plain_note",
           "case_legend", "write_parametric_outputs", "parametric_text"]

#: figure file -> (SweepCase field, factor to the shown unit, title, y label)
PARAMETRIC_FIGURES: dict[str, tuple[str, float | None, str, str]] = {
    "mesh_force": ("mesh_force_per_te", UM, "dynamic mesh force along the line of action"
                   " per µm TE", "$|F_\\delta|$ per µm TE [N]"),
    "pinion_axial_bearing_force": ("pinion_axial_bearing_force_per_te", UM,
                                   "pinion axial bearing force per µm TE",
                                   "$|F_{b,y1}|$ per µm TE [N]"),
    "G1_x-wy": ("g1_x_wy", None, "lateral mesh force on the pinion per torsional TE,"
                " $G^{(1)}_{x\\text{-}w_y}/K_m$", "$|G^{(1)}_{x\\text{-}w_y}|/K_m$ [-]"),
    "G1_y-wy": ("g1_y_wy", None, "axial mesh force on the pinion per torsional TE,"
                " $G^{(1)}_{y\\text{-}w_y}/K_m$", "$|G^{(1)}_{y\\text{-}w_y}|/K_m$ [-]"),
}
#: (study, figure) -> the paper's figure number, prefixed to the file name
PAPER_FIGURE = {("spiral_angle", "mesh_force"): "fig9", ("spiral_angle",
                "pinion_axial_bearing_force"): "fig10", ("spiral_angle", "G1_x-wy"): "fig11",
                ("spiral_angle", "G1_y-wy"): "fig12", ("drive_coast", "mesh_force"): "fig13"}
#: how each study's figures are titled
_STUDY_TITLES = {"spiral_angle": "Effect of the pinion spiral angle $\\beta_1$ on the {}",
                 "drive_coast": "Total mesh force spectra of forward drive and coast: {}"}
#: line styles of the paper's captions: Figs 9-12 (·····, 41°; ——, 46°; – – –, 51°) and
#: Fig. 13 (——, drive; – – –, coast)
ANGLE_STYLES: dict[float, str] = {41.0: ":", 46.0: "-", 51.0: "--"}
SIDE_STYLES: dict[str, str] = {"drive": "-", "coast": "--"}
#: an assumption code in a note, e.g. " (T12)": in the report, not in the figures
_CODE = re.compile(r"\s*\((?:[A-Z]\d+)(?:[,;]\s*[A-Z]\d+)*\)")


def plain_note(note: str) -> str:
    """A study's note without its assumption codes, for a figure caption."""
    text = _CODE.sub("", note)
    return text[:1].upper() + text[1:] + "."


def case_legend(result: SweepResult) -> tuple[list[str], list[str] | None]:
    """Legend texts and line styles of a study's cases, as the paper's captions have them.

    Spiral angles in degrees (``β₁ = 41°``); the captions' styles where every angle is
    one of the paper's (else None: the default order) and for drive and coast.
    """
    labels, styles = [], []
    for c in result.cases:
        if c.pinion_spiral_angle is not None:
            deg = round(c.pinion_spiral_angle / DEG, 6)
            labels.append(f"$\\beta_1$ = {deg:g}°")
            styles.append(ANGLE_STYLES.get(deg))
        else:
            labels.append(c.label)
            styles.append(SIDE_STYLES.get(c.label))
    if any(st is None for st in styles) or len(set(styles)) != len(styles):
        return labels, None
    return labels, [st for st in styles if st is not None]


def write_parametric_outputs(result: SweepResult, out: Path, *, plots: bool = True,
                        progress: Progress | None = None) -> list[str]:
    """CSV per figure (all cases as columns) and PNG, all or none.

    Parameters
    ----------
    result : SweepResult
        A study of :mod:`hypoid_exu.studies.parametric`.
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
        return _write_parametric(result, stage, plots=plots, progress=progress)


def _write_parametric(result: SweepResult, out: Path, *, plots: bool,
                 progress: Progress | None) -> list[str]:
    files = []
    for i, (key, (field, factor, title, ylabel)) in enumerate(PARAMETRIC_FIGURES.items()):
        report(progress, i / len(PARAMETRIC_FIGURES))
        if result.name == "drive_coast" and key != "mesh_force":
            continue
        prefix = PAPER_FIGURE.get((result.name, key), "")
        stem = f"{prefix}_{result.name}_{key}" if prefix else f"{result.name}_{key}"
        curves = {c.label: getattr(c, field) for c in result.cases}
        if factor is not None:
            curves = {label: y * factor for label, y in curves.items()}
        write_csv(out / f"{stem}.csv", curves_to_columns(
            result.freq_hz, curves, "N_per_um" if factor == UM else "dimensionless"))
        files.append(f"{stem}.csv")
        if plots:
            from ..plotting.figure import figure_title
            from ..plotting.linear import plot_frf_curves

            labels, styles = case_legend(result)
            words = _STUDY_TITLES.get(result.name, result.name + ": {}").format(title)
            plot_frf_curves(result.freq_hz, curves, title=figure_title(stem, words),
                            ylabel=ylabel, path=out / f"{stem}.png", labels=labels,
                            styles=styles, caption=plain_note(result.note))
            files.append(f"{stem}.png")
    return files


def parametric_text(result: SweepResult, design_name: str) -> list[str]:
    """What ``hypoid-exu study spiral-angle | drive-coast`` prints for people."""
    lines = [f"{result.name} on {design_name} ({result.note})"]
    for c in result.cases:
        fr = " / ".join(f"{f:.1f}" for f in c.critical_freq_hz)
        lines.append(f"  {c.label:>16}: critical modes {list(c.critical_modes)} at {fr} Hz")
    return lines
