"""Report section "Up/down sweep with contact loss": the baseline's mesh with the contact
law under a light preload, a harmonic TE swept up and down through the 1420 Hz mode.

Not in the paper (its model is linear): it shows what the linear theory cannot, the two
branches of a separating mesh and the jumps between them, with Wang & Lim's criterion of
first contact loss checked against the linear FRF.  The sweep is computed by harmonic
balance with continuation and stability (:mod:`hypoid_exu.studies.hb_sweep`) on a
10 Hz grid: the whole curve of periodic solutions, its folds, and the branches a stepped
sweep follows.  A short time-domain down sweep (two points, a case of the case runner)
checks the separating branch where its periodic state is stable.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..design import DEFAULT_PRESET, load_preset
from ..progress import Progress, span
from ..studies.runner import Case, CasePool, run_cases

__all__ = ["updown_sweep_section", "SWEEP_FREQUENCIES_HZ", "SWEEP_LOAD_NM", "SWEEP_TE_M",
           "CHECK_FREQUENCIES_HZ"]

#: the report's sweep grid [Hz]: 1150-1450 Hz in 10 Hz steps, through the hysteresis loop
#: of the light preload (its jumps: up between 1330 and 1340 Hz, down between 1220 and
#: 1210 Hz)
SWEEP_FREQUENCIES_HZ = tuple(float(f) for f in np.arange(1150.0, 1451.0, 10.0))
#: the time-domain check: a down sweep from 1340 Hz (where only the separating branch
#: exists) to 1300 Hz, where that branch's periodic state is stable
CHECK_FREQUENCIES_HZ = (1300.0, 1340.0)
#: preload on the load [N m] and TE amplitude [m]
SWEEP_LOAD_NM = 50.0
SWEEP_TE_M = 0.3e-6
#: backlash [m]: wide enough that the separated teeth never reach the coast flank
SWEEP_BACKLASH_M = 50e-6


def updown_sweep_section(out_dir: Path, *, progress: Progress | None = None,
                  scheduler: str | CasePool | None = "serial",
                  cache_dir: str | Path | None = None) -> str:
    """Markdown section with the up/down sweep; its CSV, PNG and JSON in ``out_dir``."""
    from dataclasses import replace

    from ..studies.hb_sweep import hb_sweep
    from ..studies.load_backlash import branch_case, predicted_first_loss
    from .nvh_outputs import write_updown_sweep_outputs

    design = load_preset(DEFAULT_PRESET)
    freqs = np.asarray(SWEEP_FREQUENCIES_HZ)
    contact = replace(design, mesh=replace(design.mesh, law="contact",
                                           backlash=SWEEP_BACKLASH_M))
    result = hb_sweep(contact, freqs, amplitude=SWEEP_TE_M, load_torque=SWEEP_LOAD_NM,
                      progress=span(progress, 0.0, 0.2))
    sweep = result.sweep
    check = Case(func=branch_case, label="time-domain check of the report's sweep",
                 version="1", progress_keyword="progress", estimate_s=60.0,
                 inputs={"design": design, "load_torque": SWEEP_LOAD_NM,
                         "backlash": SWEEP_BACKLASH_M, "direction": "down",
                         "freqs_hz": np.asarray(CHECK_FREQUENCIES_HZ),
                         "amplitude": SWEEP_TE_M})
    (td,) = run_cases([check], scheduler=scheduler, cache_dir=cache_dir,
                      progress=span(progress, 0.2, 1.0))
    td_points = td.branches[0].points
    branches = sweep.branches
    out = Path(out_dir) / "sweep"
    files = write_updown_sweep_outputs(result, out, time_points=(
        np.array([p.value for p in td_points]), np.array([p.rms_ac for p in td_points])))
    ub, db = branches
    mean = ub.points[0].mean_force
    pred = predicted_first_loss(design, freqs, SWEEP_TE_M, mean)
    lines = ["## Up/down sweep with contact loss (not in the paper)", "",
             f"The baseline's mesh with the contact law (backlash {SWEEP_BACKLASH_M * 1e6:g}"
             f" µm), preloaded by {SWEEP_LOAD_NM:g} N m on the load (mean mesh force"
             f" {mean:.0f} N), under a harmonic TE of {SWEEP_TE_M * 1e6:g} µm swept up and"
             f" down through the 1420 Hz mode in {freqs[1] - freqs[0]:g} Hz steps by harmonic"
             f" balance ({result.curve.harmonics_used} harmonics) with pseudo-arclength"
             " continuation and Floquet stability (docs/nonlinear.md, harmonic balance):"
             " the lines of Fig. S9 are the periodic solutions, stable solid and unstable"
             " dashed; the markers the points a stepped sweep reaches.", "",
             "| f [Hz] | linear H1 [N] | up: AC RMS [N] | up: contact loss | up: stable"
             " | down: AC RMS [N] | down: contact loss | down: stable |",
             "|---|---|---|---|---|---|---|---|"]
    dn = {p.value: p for p in db.points}
    yes = {True: "yes", False: "no", None: "-"}
    for p in ub.points:
        q = dn.get(p.value)
        if q is None:
            continue
        lines.append(f"| {p.value:g} | {p.linear_amplitude:.0f} | {p.rms_ac:.0f} |"
                     f" {p.contact_loss_fraction:.2f} | {yes[p.stable]} | {q.rms_ac:.0f} |"
                     f" {q.contact_loss_fraction:.2f} | {yes[q.stable]} |")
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
    events = "; ".join(f"{b.kind} at {b.value:.1f} Hz" for b in result.curve.bifurcations)
    lines += ["", differ, "", f"Events on the curve: {events}.", ""]
    ref = td_points[-1]  # the down sweep's last point, on the stable separating branch
    hb_ref = dn.get(ref.value)
    if hb_ref is not None:
        lines += [f"Time-domain check (down sweep {CHECK_FREQUENCIES_HZ[-1]:g} ->"
                  f" {ref.value:g} Hz, each point settled until the nearest mode decayed to"
                  f" 1 %): at {ref.value:g} Hz AC RMS {ref.rms_ac:.1f} N, 1st harmonic"
                  f" {ref.harmonics[0]:.1f} N; harmonic balance {hb_ref.rms_ac:.1f} N and"
                  f" {hb_ref.harmonics[0]:.1f} N"
                  f" ({(hb_ref.rms_ac / ref.rms_ac - 1) * 100:+.2f} %,"
                  f" {(hb_ref.harmonics[0] / ref.harmonics[0] - 1) * 100:+.2f} %).", ""]
    lines += [f"![Fig. S9](sweep/{files[1]})" if len(files) > 2 else "", ""]
    return "\n".join(lines)
