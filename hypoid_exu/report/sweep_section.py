"""Report section "Up/down sweep with contact loss": the baseline's mesh with the contact
law under a light preload, a harmonic TE swept up and down through the 1420 Hz mode.

Not in the paper (its model is linear): it shows what the linear theory cannot, the two
branches of a separating mesh and the jumps between them, with Wang & Lim's criterion of
first contact loss checked against the linear FRF.  The two branches are two cases of
the case runner (they run side by side on a local pool).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..design import DEFAULT_PRESET, load_preset
from ..progress import Progress
from ..studies.runner import Case, CasePool, run_cases

__all__ = ["sweep_section", "SWEEP_FREQUENCIES_HZ", "SWEEP_LOAD_NM", "SWEEP_TE_M"]

#: frequencies of the report's sweep [Hz]: below, inside and above the hysteresis loop of
#: the light preload (its jumps: up between 1330 and 1340 Hz, down between 1220 and 1210)
SWEEP_FREQUENCIES_HZ = (1200.0, 1280.0, 1340.0, 1380.0, 1420.0)
#: preload on the load [N m] and TE amplitude [m]
SWEEP_LOAD_NM = 50.0
SWEEP_TE_M = 0.3e-6
#: backlash [m]: wide enough that the separated teeth never reach the coast flank
SWEEP_BACKLASH_M = 50e-6


def sweep_section(out_dir: Path, *, progress: Progress | None = None,
                  scheduler: str | CasePool | None = "serial",
                  cache_dir: str | Path | None = None) -> str:
    """Markdown section with the up/down sweep; its CSV, PNG and JSON in ``out_dir``."""
    from ..studies.continuation import join_sweeps
    from ..studies.load_backlash import branch_case, predicted_first_loss
    from .nvh_outputs import write_sweep_outputs

    design = load_preset(DEFAULT_PRESET)
    freqs = np.asarray(SWEEP_FREQUENCIES_HZ)
    cases = [Case(func=branch_case, label=f"{d} sweep of the report", version="1",
                  progress_keyword="progress", estimate_s=30.0,
                  inputs={"design": design, "load_torque": SWEEP_LOAD_NM,
                          "backlash": SWEEP_BACKLASH_M, "direction": d, "freqs_hz": freqs,
                          "amplitude": SWEEP_TE_M}) for d in ("up", "down")]
    up, down = run_cases(cases, scheduler=scheduler, cache_dir=cache_dir, progress=progress)
    sweep = join_sweeps(up, down)
    branches = sweep.branches
    out = Path(out_dir) / "sweep"
    files = write_sweep_outputs(sweep, out)
    ub, db = branches
    mean = ub.points[0].mean_force
    pred = predicted_first_loss(design, freqs, SWEEP_TE_M, mean)
    lines = ["## Up/down sweep with contact loss (not in the paper)", "",
             f"The baseline's mesh with the contact law (backlash {SWEEP_BACKLASH_M * 1e6:g}"
             f" µm), preloaded by {SWEEP_LOAD_NM:g} N m on the load (mean mesh force"
             f" {mean:.0f} N), under a harmonic TE of {SWEEP_TE_M * 1e6:g} µm swept up and"
             " down through the 1420 Hz mode; every point starts from the previous one's"
             " settled state (docs/nonlinear.md, speed studies).", "",
             "| f [Hz] | linear H1 [N] | up: AC RMS [N] | up: contact loss | down: AC RMS [N]"
             " | down: contact loss |", "|---|---|---|---|---|---|"]
    dn = {p.value: p for p in db.points}
    for p in ub.points:
        q = dn[p.value]
        lines.append(f"| {p.value:g} | {p.linear_amplitude:.0f} | {p.rms_ac:.0f} |"
                     f" {p.contact_loss_fraction:.2f} | {q.rms_ac:.0f} |"
                     f" {q.contact_loss_fraction:.2f} |")
    first = ub.first_contact_loss()
    band = sweep.hysteresis()
    lines += ["", "Wang & Lim's criterion (contact is first lost where the dynamic mesh force"
              " reaches the mean force): the linear FRF reaches the mean force at "
              + (f"{pred:.1f} Hz" if pred is not None else "no frequency of the band")
              + "; the up sweep first loses contact at "
              + (f"{first:g} Hz" if first is not None else "no point") + "."]
    for j in sweep.jumps:
        lines.append(f"- jump {j.kind} on the {j.direction} sweep between {j.from_value:g} and"
                     f" {j.to_value:g} Hz (AC RMS {j.rms_before:.0f} -> {j.rms_after:.0f} N)")
    if band is None:
        differ = "The branches agree at every point."
    elif band[0] == band[1]:
        differ = f"The branches differ at {band[0]:g} Hz (hysteresis)."
    else:
        differ = f"The branches differ from {band[0]:g} to {band[1]:g} Hz (hysteresis)."
    lines += ["", differ, "",
              f"![Fig. S9](sweep/{files[1]})" if len(files) > 2 else "", ""]
    return "\n".join(lines)
