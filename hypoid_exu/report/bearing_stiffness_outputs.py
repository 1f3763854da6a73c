"""Files, command-line lines and report section of the bearing-stiffness study
(:mod:`hypoid_exu.studies.bearing_stiffness`).

``bearing_stiffness_<bearing>.csv``: one row per scale (``stiffness_ratio``), the radial
stiffness and, per followed mode r, its frequency ``mode<r>_freq_Hz``, modal index
``mode<r>_modal_index`` and strain-energy share in the scaled supports
``mode<r>_bearing_energy_fraction``; ``bearing_stiffness_<bearing>.json``: the
study's ``to_dict()`` with ``"files"``.  All or none.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..design import DEFAULT_PRESET, load_preset
from ..progress import Progress, report, span
from ..studies.bearing_stiffness import BEARINGS, BearingStiffnessStudy, bearing_stiffness_study
from .tables import staged_outputs, write_csv
from .time_domain_outputs import write_json

__all__ = ["write_bearing_stiffness_outputs", "bearing_stiffness_text",
           "bearing_stiffness_section"]


def write_bearing_stiffness_outputs(result: BearingStiffnessStudy, out: Path, *,
                                    progress: Progress | None = None) -> list[str]:
    """Write the CSV and JSON of ``result`` into ``out`` (exists), all or none.

    Returns
    -------
    list of str
        The written file names, in order.
    """
    stem = f"bearing_stiffness_{result.bearing}"
    with staged_outputs(out) as stage:
        cols: dict[str, Any] = {"stiffness_ratio": result.scales,
                                "radial_stiffness_N_per_m":
                                    np.array([c.radial_stiffness for c in result.cases])}
        for j, r in enumerate(result.modes):
            cols[f"mode{r}_freq_Hz"] = result.frequency_table()[:, j]
            cols[f"mode{r}_modal_index"] = np.array([c.modal_index[j] for c in result.cases])
            cols[f"mode{r}_bearing_energy_fraction"] = np.array(
                [c.bearing_energy[j] for c in result.cases])
        write_csv(stage / f"{stem}.csv", cols)
        files = [f"{stem}.csv", f"{stem}.json"]
        write_json(stage / f"{stem}.json", {**result.to_dict(), "files": files})
    report(progress, 1.0)
    return files


def bearing_stiffness_text(result: BearingStiffnessStudy, design_name: str) -> list[str]:
    """What ``hypoid-exu study bearing-stiffness`` prints for people."""
    lines = [f"bearing-stiffness on {design_name}: {result.bearing} radial stiffness"
             f" {result.reference_stiffness:.3g} N/m scaled; modes"
             f" {', '.join(map(str, result.modes))} followed"]
    for c in result.cases:
        fr = " / ".join(f"{f:.1f}" for f in c.frequencies_hz)
        lines.append(f"  x{c.scale:<6g}: {fr} Hz; critical modes {list(c.critical_modes)}")
    return lines


def _table(result: BearingStiffnessStudy) -> list[str]:
    head = "| scale | k [N/m] | " + " | ".join(f"f{r} [Hz]" for r in result.modes) + \
        " | critical modes |"
    lines = [head, "|---|---|" + "---|" * len(result.modes) + "---|"]
    for c in result.cases:
        lines.append(f"| {c.scale:g} | {c.radial_stiffness:.3g} | "
                     + " | ".join(f"{f:.1f}" for f in c.frequencies_hz)
                     + f" | {', '.join(map(str, c.critical_modes))} |")
    at_one = next((c for c in result.cases if c.scale == 1.0), None)
    if at_one is not None:
        lines += ["", "At scale 1, each mode's T_r and strain-energy share in the scaled"
                  " supports: " + "; ".join(
                      f"mode {r}: {t:.3f}, {e:.2f}" for r, t, e in
                      zip(result.modes, at_one.modal_index, at_one.bearing_energy,
                          strict=True)) + "."]
    return lines


def bearing_stiffness_section(out: Path, *, progress: Progress | None = None) -> str:
    """Markdown section: the baseline's pinion and gear radial bearing stiffness scaled,
    its CSV and JSON files in ``out``."""
    design = load_preset(DEFAULT_PRESET)
    lines = ["## Bearing stiffness against the critical modes (not in the paper)", "",
             "Each body's radial bearing stiffness (Table 3, both radial directions) scaled"
             " by 0.25 to 4; the critical modes of Table 4 followed by their number. A"
             " stiffer support raises no natural frequency less than another (stiffness"
             " added to a fixed mass), so each column rises or stays; the modes whose"
             " strain energy sits in the scaled supports move most.", ""]
    for i, bearing in enumerate(BEARINGS):
        part = span(progress, i / len(BEARINGS), (i + 1) / len(BEARINGS))
        result = bearing_stiffness_study(design, bearing=bearing, progress=part)
        files = write_bearing_stiffness_outputs(result, out)
        lines += [f"### {bearing.capitalize()} bearing", "", *_table(result), "",
                  "Files: " + ", ".join(f"`{f}`" for f in files) + ".", ""]
    return "\n".join(lines)
