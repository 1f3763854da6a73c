"""Report section "Parametric studies (Figs 9-13)": the spiral-angle and drive/coast
studies of the study registry on the baseline, their tables, the paper's claims checked
on their numbers (:mod:`.trend_text`) and their figures."""

from __future__ import annotations

from pathlib import Path

from ..design import load_preset
from ..progress import Progress
from ..studies import frequency_grid, run_study
from ..units import UM
from .parametric_outputs import write_parametric_outputs
from .trend_text import trend_lines

__all__ = ["studies_section"]


def studies_section(out: Path, *, progress: Progress | None = None,
                    cache_dir: str | Path | None = None) -> str:
    """Figs 9-13: spiral-angle and drive/coast studies on the baseline.

    Their five cases take a fraction of a second each: they run in this process, kept
    in ``cache_dir`` if given.
    """
    design = load_preset("cheng-lim-2001")
    freq = frequency_grid(20.0, 4000.0, 3981)
    lines = ["## Parametric studies (Figs 9-13)", ""]
    for which, title in (("spiral_angle", "Pinion spiral angle β₁ (Figs 9-12)"),
                         ("drive_coast", "Drive vs coast (Fig. 13)")):
        result = run_study(design, which, freq_hz=freq, cache_dir=cache_dir)
        files = write_parametric_outputs(result, out)
        lines += [f"### {title}", "", result.note + ".", "",
                  "| case | critical modes | f [Hz] | T_r | peak F_δ per µm [N] |",
                  "|---|---|---|---|---|"]
        for c in result.cases:
            lines.append(f"| {c.label} | {', '.join(map(str, c.critical_modes))} | "
                         + " / ".join(f"{f:.1f}" for f in c.critical_freq_hz) + " | "
                         + " / ".join(f"{t:.3f}" for t in c.critical_modal_index)
                         + f" | {abs(c.mesh_force_per_te * UM).max():.0f} |")
        lines += [""] + trend_lines(result, result.trends())
        lines += [f"![{f}]({f})" for f in files if f.endswith(".png")] + [""]
    lines += ["Figs 9-12 draw 41° dotted, 46° solid, 51° dashed and Fig. 13 drive solid,"
              " coast dashed, as the paper's captions; the coast mesh is an approximation"
              " (A9).", ""]
    return "\n".join(lines)
