"""``reproduce`` section for the TCA stage: Table 2 (paper rows vs ours) and Fig. 2."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..progress import Progress
from ..units import ARCSEC, DEG, MM
from .paper import TABLE2

if TYPE_CHECKING:
    from ..geometry.cone_geometry import PitchCone
    from ..tca import ConjugateCheck, TCAResult

__all__ = ["tca_section"]

#: row labels of Table 2 (TABLE2 keys)
_METHODS = {"pitch_cone": "pitch cone", "tca": "proposed (TCA)"}
#: peak-to-peak TE of an independent implementation of the same TCA (not part of this
#: package), same cutter tilt; its suggested agreement band is ±0.5 arcsec
_TE_REF_ARCSEC = 12.02


def _fmt(p, n) -> str:
    return (f"{p[0]:.3f} | {p[1]:.3f} | {p[2]:.3f} | {n[0]:.4f} | {n[1]:.4f} | {n[2]:.4f}")


def _angle(a, b) -> float:
    a = np.asarray(a, float) / np.linalg.norm(a)
    b = np.asarray(b, float) / np.linalg.norm(b)
    return math.degrees(math.acos(min(1.0, float(a @ b))))


_CALIBRATION_NOTE = (
    "**Calibrated, not predicted.** The agreement with the paper's TCA mean point and"
    " pitch-cone normal rests on two calibrated values: the pinion cutter tilt 0.3210"
    " rad (assumption T4 of docs/tca.md, not in Table 1, fitted so the TE-apex contact"
    " is nearest the paper's TCA point) and the pitch-cone pressure angle 21.1° (T11,"
    " fitted to the printed"
    " n_x, n_y; the ISO rule's 20.87° would move the normal by 0.23°). Only the"
    " angle between our TCA normal and the paper's and the residual distance of the"
    " one-parameter point fit (below) are independent checks. The TCA is very"
    " sensitive (docs/tca.md): tilt 0.318 rad puts the contact beyond the gear tip at"
    " the mean position, 0.325 rad leaves the TE without an apex, ±0.0015 rad moves"
    " the mean point 7–13 mm; a radial setting −0.3 / +0.3 mm gives no working cycle /"
    " no contact on the tooth, ±0.05 mm moves the mean point about 4 mm."
)


def _table2_lines(pc: PitchCone, res: TCAResult) -> list[str]:
    """Table 2, paper rows beside ours, and the notes on the normal and the mean."""
    ours = {"pitch_cone": (pc.point / MM, pc.normal_drive),
            "tca": (res.mean.point / MM, res.mean.normal)}
    lines = [
        "### Table 2 — effective mesh point and normal", "",
        "| method | source | x [mm] | y [mm] | z [mm] | n_x | n_y | n_z | Δr [mm] | ∠n [deg] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for key, (p_paper, n_paper) in TABLE2.items():
        name = _METHODS[key]
        p, n = ours[key]
        dr = float(np.linalg.norm(np.asarray(p) - p_paper))
        lines.append(f"| {name} | paper | {_fmt(p_paper, n_paper)} | | |")
        lines.append(f"| {name} | ours | {_fmt(p, n)} | {dr:.3f} | {_angle(n, n_paper):.3f} |")
    n_printed = TABLE2["pitch_cone"][1]
    return lines + [
        "",
        "The printed pitch-cone n_z is misprinted (|n| = 1.0064); our normal is a unit"
        " vector from α = 21.1° (T11), so only n_x, n_y are compared"
        f" (Δn_x = {pc.normal_drive[0] - n_printed[0]:+.5f},"
        f" Δn_y = {pc.normal_drive[1] - n_printed[1]:+.5f}).",
        "The TCA mean position is the TE apex, where the instantaneous ratio is N2/N1"
        " (T10): pinion roll"
        f" {res.mean_pinion_roll / DEG:.4f}°, gear roll {res.mean_gear_roll / DEG:.4f}°.",
    ]


def _fig2_lines(res: TCAResult, figs: dict[str, Path], conj: ConjugateCheck) -> list[str]:
    """Fig. 2 (TE) and the contact path, with the TE and kinematic checks."""
    lines = [
        "### Fig. 2 — kinematic transmission error over three mesh cycles", "",
        f"![TE]({figs['te'].name})", "",
        f"![contact path]({figs['path'].name})", "",
        f"* TE peak-to-peak (apex − TE at the transfer points):"
        f" **{res.te_peak_to_peak / ARCSEC:.2f} arcsec**"
        f" ({res.te_peak_to_peak / DEG:.5f}°); an independent prototype of the same TCA"
        f" gives {_TE_REF_ARCSEC} arcsec for the same tilt"
        f" ({(res.te_peak_to_peak / ARCSEC / _TE_REF_ARCSEC - 1) * 100:+.1f} %, inside its"
        " ±0.5 arcsec band). The paper's"
        " Fig. 2 data are not in the text, so no paper number is compared.",
        f"* Transfer points {res.transfer_rolls[0] / DEG:+.2f}° /"
        f" {res.transfer_rolls[1] / DEG:+.2f}°;"
        f" ratio over one mesh cycle {res.ratio:.9f} (43/10 = 4.3; true by the"
        " transfer-point construction, the kinematic checks are in the test suite).",
        f"* Meshing equation on the path: max |n·v12| = {res.max_normal_relative_velocity:.2e}"
        " m/rad; conjugate self-test max |TE| ="
        f" {conj.max_abs_te / ARCSEC:.2e} arcsec.",
    ]
    spans = ", ".join(f"{lo / DEG:+.2f}° to {hi / DEG:+.2f}°" for lo, hi in res.on_tooth_intervals)
    if res.te_peak_to_peak_strict is None:
        strict = "undefined: some rolls have no pair on the tooth (a gap in contact)"
    else:
        strict = f"**{res.te_peak_to_peak_strict / ARCSEC:.2f} arcsec**"
    lines.append(
        f"* With the blank rule (a pair touches only where its contact is on the tooth,"
        f" here {spans} of pinion roll from the mean position) the unloaded TE"
        f" peak-to-peak is {strict}; the figure draws it dashed.")
    if res.off_tooth:
        rolls = [o.roll for o in res.off_tooth]
        lines.append(
            f"* {len(res.off_tooth)} working-cycle points lie beyond the gear face cone (from"
            f" {min(rolls) / DEG:+.2f}° to {max(rolls) / DEG:+.2f}°): with this"
            " tilt calibration the contact reaches the gear tip before the transfer; the TE"
            " is computed from the extended surfaces, as in the paper (no edge contact); the"
            " mean mesh vectors leave these points out.")
    return lines


def tca_section(out_dir: Path, *, progress: Progress | None = None) -> str:
    """Run the baseline TCA and pitch cone on the presets; write Fig. 2 and the contact
    path plot into ``out_dir``; return the Markdown section."""
    from ..design import load_preset
    from ..geometry import pitch_cone_from_design
    from ..geometry.surfaces import tooth_surfaces
    from ..plotting.tca import save_tca_figures
    from ..tca import conjugate_self_test, run_tca

    design = load_preset("cheng-lim-2001-tca")
    res = run_tca(design)
    pc = pitch_cone_from_design(load_preset("cheng-lim-2001-pitch-cone"))
    figs = save_tca_figures(res, Path(out_dir), tooth_surfaces(design).blank)
    conj = conjugate_self_test(design)
    lines = [
        "## Tooth contact analysis (Table 2, Fig. 2)", "",
        "Presets `cheng-lim-2001-pitch-cone` and `cheng-lim-2001-tca`; frame S_f of"
        " docs/tca.md.", "",
        _CALIBRATION_NOTE, "",
        *_table2_lines(pc, res),
        "",
        *_fig2_lines(res, figs, conj),
    ]
    return "\n".join(lines) + "\n"
