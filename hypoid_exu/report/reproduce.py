"""``hypoid-exu reproduce``: every stage that exists, run on the paper's baseline, with
the paper's values beside ours in ``report.md``.

Stages are sections; each writes its figures and tables into the output folder and
returns Markdown.  The folder is filled completely or not at all: everything is built in
a temporary sibling folder and moved in at the end.  The heavy independent parts (the
Exudyn runs of the time-domain section) are cases of :mod:`hypoid_exu.studies.runner`,
run on a pool of processes if one is given and kept in a case cache; the linear, study
and TCA computations take well under a second each and run in this process (the
studies' cases cached too).
"""

from __future__ import annotations

import importlib
import inspect
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..design import load_preset
from ..linear import build_linear_system, modal_analysis
from ..progress import Progress, estimate, report, span, stage
from ..studies import frequency_grid, frf_study, mode_shape_study
from ..studies.campbell_diagram import campbell, rpm_grid
from ..studies.runner import CasePool
from ..units import UM
from .campbell_outputs import write_campbell_outputs
from .linear_outputs import (
    MESH_FORCE_FILE,
    scaled_copies,
    write_frf_outputs,
    write_modes_outputs,
)
from .paper import TABLE4, has_paper_reference
from .study_outputs import study_sections
from .tables import write_text_atomic

__all__ = ["reproduce", "linear_section", "campbell_section", "OPTIONAL_SECTIONS"]

#: sections contributed by other stages: (module, function), skipped if not installed; the
#: registered studies' sections (:func:`.study_outputs.study_sections`) come before them
OPTIONAL_SECTIONS: tuple[tuple[str, str], ...] = (
    ("hypoid_exu.report.tca_section", "tca_section"),
    ("hypoid_exu.report.time_domain_section", "time_domain_section"),
    ("hypoid_exu.report.updown_sweep_section", "updown_sweep_section"),
)


def _table4_rows(name: str) -> list[str]:
    m = modal_analysis(build_linear_system(load_preset(name)))
    rows = []
    for r, (t_p, f_p, desc_p) in TABLE4.items():
        f, t = m.frequencies_hz[r - 1], m.modal_index[r - 1]
        rows.append(f"| {r} | {f_p:.1f} | {f:.2f} | {(f / f_p - 1) * 100:+.2f} % | {t_p:.3f} |"
                    f" {t:.3f} | {desc_p} | {m.descriptions[r - 1]} |")
    return rows


def linear_section(out: Path, *, progress: Progress | None = None) -> str:
    """Table 4, Fig. 5 energies and Figs 4, 6-8 of the linear module."""
    lines = ["## Linear 14-DOF modal module (Table 4, Figs 4-8)", ""]
    head = ("| mode | paper f [Hz] | ours f [Hz] | error | paper T_r | ours T_r |"
            " paper description | ours |")
    sep = "|---|---|---|---|---|---|---|---|"
    for name, note in (
        ("cheng-lim-2001", "Table 4 reproduction set: I_py = 0.0094 kg m², pinion centroid"
                           " +1.1 mm (assumptions A5, A6 of docs/assumptions.md)"),
        ("cheng-lim-2001-table3", "Table 3 taken literally: I_py = 0.0083 kg m², centroids at"
                                  " the foot points — does not reproduce Table 4"),
        ("cheng-lim-2001-tca", "The whole chain: mesh point and normal from the tooth contact"
                               " analysis of the Table 1 machine settings, then the dynamics"),
        ("cheng-lim-2001-pitch-cone", "Mesh point and normal from the pitch-cone method"
                                      " (Table 2, row 1)"),
    ):
        stage(progress, f"Table 4 of {name}")
        lines += [f"### Table 4 — preset `{name}`", "", note, "", head, sep,
                  *_table4_rows(name), ""]
    design = load_preset("cheng-lim-2001")
    m = modal_analysis(build_linear_system(design))
    lines += ["### Fig. 5 — modal strain-energy fractions (`cheng-lim-2001`)", "",
              "| mode | f [Hz] | " + " | ".join(m.energy_groups) + " |",
              "|---|---|" + "---|" * len(m.energy_groups)]
    for r in TABLE4:
        e = m.strain_energy[r - 1]
        lines.append(f"| {r} | {m.frequencies_hz[r - 1]:.1f} | "
                     + " | ".join(f"{x:.3f}" for x in e) + " |")
    with_paper = has_paper_reference(design)
    report(progress, 0.1)
    stage(progress, "Figs 4, 5 (mode shapes, strain energy)")
    shapes = mode_shape_study(design)
    write_modes_outputs(shapes, out, with_paper=with_paper)
    report(progress, 0.2)
    stage(progress, "Figs 6-8 (transfer functions)")
    frf = frf_study(design, frequency_grid(20.0, 4000.0, 3981))
    report(progress, 0.3)
    write_frf_outputs(frf, out, with_paper=with_paper, progress=span(progress, 0.3, 1.0))
    lines += ["", f"Critical modes drawn (largest T_r): {list(shapes.modes)}.", "",
              "![Fig. 4 mode shapes](fig4_mode_shapes.png)", "",
              "![Fig. 5 strain energy](fig5_strain_energy.png)", "",
              "### Figs 6-8 — transfer functions (R-scaled, normalised to K_m)", "",
              "Damping: stiffness-proportional, β = 4.48e-6 s (2 % at 1419.7 Hz); the paper"
              " gives no damping value, so peak heights are ours, peak frequencies are the"
              " model's. Line styles as the paper's captions (Fig. 6: solid, dashed,"
              " dash-dot, dotted; Fig. 7: solid, dashed, dotted); Fig. 8's caption is"
              " unreadable in the text, so it is drawn as Fig. 7.", "",
              "| F_δ peak [Hz] | |F_δ| per µm TE [N] |", "|---|---|"]
    lines += [f"| {f:.1f} | {a * UM:.1f} |" for f, a in zip(frf.mesh_force_peaks_hz,
                                                           frf.mesh_force_peaks_per_te,
                                                           strict=True)]
    lines += [""] + [f"![{k}]({k}.png)" for k in (
        "fig6_G1_per_torsional_te", "fig7a_R11_x", "fig7b_R11_y", "fig7c_R11_z",
        "fig8a_R11_wx", "fig8b_R11_wy", "fig8c_R11_wz", MESH_FORCE_FILE,
        "pinion_axial_bearing_force")] + [""]
    copies = scaled_copies(frf)
    if copies:
        lines += ["**Scaled copies.** " + " ".join(
            f"Fig. {k[3:5]}: {text}" for k, text in copies.items()) + " The mesh couples the"
            " pinion and the gear along one line, so the transfer matrix R11 has rank one"
            " and its rows differ by a factor; the figures are kept as the paper numbers"
            " them.", ""]
    return "\n".join(lines)


def campbell_section(out: Path, *, progress: Progress | None = None) -> str:
    """Campbell diagram of the baseline, 0 to 8000 rpm, and its critical speeds."""
    design = load_preset("cheng-lim-2001")
    result = campbell(design, rpm_grid(0.0, 8000.0, 81), progress=span(progress, 0.0, 0.3))
    write_campbell_outputs(result, out, progress=span(progress, 0.3, 1.0))
    lines = ["## Campbell diagram (the model at speed; not in the paper)", "",
             "Natural frequencies of the undamped driveline with the gyroscopic terms of the"
             " spinning pinion and gear (docs/linear.md), against pinion speed; dashed: the"
             f" mesh orders k·N₁·rpm/60 (N₁ = {result.pinion_teeth}). Critical speeds: an"
             " order line meets a mode of the critical class (largest T_r at rest:"
             f" {', '.join(map(str, result.critical_modes))}). Modes are numbered in sorted"
             " order.", "",
             "| order | mode | speed [rpm] | f [Hz] | whirl |", "|---|---|---|---|---|"]
    lines += [f"| {c.order} | {c.mode} | {c.speed_rpm:.1f} | {c.frequency_hz:.2f} |"
              f" {c.whirl_direction} |" for c in result.critical_speeds]
    lines += [""] + [f"Modes {', '.join(map(str, m.modes))} cross between {m.speed_rpm[0]:g}"
                     f" and {m.speed_rpm[1]:g} rpm." for m in result.mode_swaps]
    lines += ["![Campbell diagram](campbell.png)", ""]
    return "\n".join(lines)


def _optional_sections() -> list[tuple[str, Callable[..., str]]]:
    found = []
    for module_name, func in OPTIONAL_SECTIONS:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name == module_name:
                continue
            raise
        found.append((module_name, getattr(module, func)))
    return found


def _run_options(section: Callable[..., str], pool: CasePool,
                 cache_dir: str | Path | None) -> dict[str, Any]:
    """The keywords ``scheduler`` and ``cache_dir`` for a section that takes them."""
    try:
        takes = inspect.signature(section).parameters
    except (TypeError, ValueError):  # no signature to read: give it none
        return {}
    options: dict[str, Any] = {"scheduler": pool, "cache_dir": cache_dir}
    return {k: v for k, v in options.items() if k in takes}


#: expected duration of each section [s] on a busy 2-core machine (measured with
#: ``reproduce``, case cache empty, 509 s in all): the sections' shares of the progress bar
SECTION_ESTIMATE_S = {"linear_section": 75.0, "campbell_section": 5.0,
                      "studies_section": 35.0, "tca_section": 7.0,
                      "time_domain_section": 110.0, "updown_sweep_section": 270.0}
#: what the progress bar says while a section runs
SECTION_STAGES = {"linear_section": "Table 4, Figs 4-8", "campbell_section": "Campbell diagram",
                  "studies_section": "Figs 9-13", "tca_section": "tooth contact analysis",
                  "time_domain_section": "Exudyn runs", "updown_sweep_section": "up/down sweep"}


def reproduce(out_dir: str | Path, *, progress: Progress | None = None,
              scheduler: str | CasePool | None = "serial",
              cache_dir: str | Path | None = None) -> Path:
    """Run every stage on the baseline; write figures, CSV and ``report.md`` into out_dir.

    Parameters
    ----------
    out_dir : str or Path
        Output folder, filled completely or not at all (the case cache aside).
    progress : callable, optional
        Called with the share of the stages done (:mod:`hypoid_exu.progress`).
    scheduler : str, CasePool or None
        Where the heavy cases (the Exudyn runs) go, as for
        :func:`hypoid_exu.studies.runner.run_cases`; default this process.  A local pool
        starts at once, so that its processes are up when the first Exudyn run comes.
    cache_dir : str or Path, optional
        Folder of the case cache; None: no cache.  Sections that take a ``scheduler`` or
        ``cache_dir`` keyword get them.

    Returns
    -------
    Path
        ``report.md`` in ``out_dir``.
    """
    out = Path(out_dir)
    out.parent.mkdir(parents=True, exist_ok=True)
    pool = scheduler if isinstance(scheduler, CasePool) else CasePool(scheduler)
    work = Path(tempfile.mkdtemp(prefix=f".{out.name}-", dir=out.parent))
    try:
        parts = ["# hypoid-exu: reproduction of Cheng & Lim (J. Sound Vib. 2001)", "",
                 "Paper values beside ours. Assumptions: docs/assumptions.md. Figures carry"
                 " the paper's numbers; Figs S1-S9 are ours, not in the paper.", ""]
        sections = ([linear_section, campbell_section, *study_sections()]
                    + [f for _, f in _optional_sections()])
        report(progress, 0.0)
        # each section's share of the progress is its share of the expected time
        cost = np.array([SECTION_ESTIMATE_S.get(f.__name__, 10.0) for f in sections])
        edges = np.concatenate(([0.0], np.cumsum(cost) / cost.sum()))
        estimate(progress, float(cost.sum()))
        if any("scheduler" in _run_options(f, pool, cache_dir) for f in sections):
            stage(progress, "starting the worker processes")
            pool.start()
        for i, section in enumerate(sections):
            name = section.__name__
            stage(progress, SECTION_STAGES.get(
                name, name.removesuffix("_section").replace("_", " ")))
            parts.append(section(work, progress=span(progress, edges[i], edges[i + 1]),
                                 **_run_options(section, pool, cache_dir)))
            report(progress, edges[i + 1])
        stage(progress, "writing report.md")
        write_text_atomic(work / "report.md", "\n".join(parts))
        out.mkdir(parents=True, exist_ok=True)
        for item in work.iterdir():
            target = out / item.name
            if target.is_dir():
                shutil.rmtree(target)
            item.replace(target)
    finally:
        shutil.rmtree(work, ignore_errors=True)
        if pool is not scheduler:
            pool.close()
    return out / "report.md"


