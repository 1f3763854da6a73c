"""Files of the speed studies: up/down sweeps and run-ups, each set all or none.

``write_updown_sweep_outputs``:

* ``sweep.csv`` — one row per point and branch: ``branch`` (0 up, 1 down), the sweep value
  (``te_frequency_Hz`` or ``pinion_speed_rpm``), excitation frequency, mean and AC RMS of
  the mesh force, its 1st-3rd harmonics, contact-loss and coast-contact fractions and the
  linear model's 1st harmonic;
* ``sweep.png`` — the up and down branches in one figure with their jumps and the linear
  model, contact loss below;
* ``sweep.json`` — the sweep's ``to_dict()`` with ``"files"``.

``write_runup_outputs``:

* ``runup.csv`` — one row per order-tracking block: speed, mean mesh force, amplitudes of
  the mesh orders of the mesh force and of the pinion bearing force components, and the
  linear prediction of order 1 where there is one;
* ``runup_orders.png`` — order curves against speed with the critical speeds;
* ``runup_spectrogram.png`` — the spectrogram (waterfall) with the mesh-order lines and
  the natural frequencies at speed;
* ``runup.json`` — the run-up's ``to_dict()`` (with the critical speeds in the range)
  and ``"files"``.

``write_load_backlash_outputs``: ``load_backlash.csv`` (one row per cell, branch and
frequency: load, backlash, branch (0 up, 1 down), frequency, AC RMS, 1st harmonic, contact loss),
``load_backlash.png`` (one panel per load) and ``load_backlash.json`` (the study's
``to_dict()`` with ``"files"``).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .tables import staged_outputs, write_csv
from .time_domain_outputs import write_json

if TYPE_CHECKING:  # the studies import exudyn; the report imports them only to type
    from ..studies.continuation import ContinuationSweep
    from ..studies.hb_sweep import HBSweep
    from ..studies.load_backlash import LoadBacklashStudy
    from ..studies.runup import RunUp

__all__ = ["SWEEP_FILES", "RUNUP_FILES", "LOAD_BACKLASH_FILES", "write_updown_sweep_outputs",
           "write_runup_outputs", "write_load_backlash_outputs", "load_backlash_text"]

SWEEP_FILES = ("sweep.csv", "sweep.png", "sweep.json")
RUNUP_FILES = ("runup.csv", "runup_orders.png", "runup_spectrogram.png", "runup.json")
LOAD_BACKLASH_FILES = ("load_backlash.csv", "load_backlash.png", "load_backlash.json")


def write_updown_sweep_outputs(result: ContinuationSweep | HBSweep, out: Path, *,
                               plots: bool = True, time_points: Any = None) -> list[str]:
    """Write the CSV, PNG and JSON of a :class:`~hypoid_exu.studies.continuation.ContinuationSweep`
    or of a harmonic-balance :class:`~hypoid_exu.studies.hb_sweep.HBSweep` (its points'
    stability in the CSV, its curve in the figure; ``time_points`` (values, AC RMS [N])
    of time-domain runs on it) into ``out``, all or none; returns the names written."""
    sweep = cast("ContinuationSweep", getattr(result, "sweep", result))  # HBSweep.sweep
    curve = getattr(result, "curve", None)
    with staged_outputs(out) as stage:
        csv_name, png_name, json_name = SWEEP_FILES
        key = "te_frequency_Hz" if sweep.variable == "te_harmonic" else "pinion_speed_rpm"
        rows = [(b.direction, p) for b in sweep.branches for p in b.points]
        cols: dict[str, Any] = {
            "branch": np.array([0.0 if d == "up" else 1.0 for d, _ in rows]),
            key: np.array([p.value for _, p in rows]),
            "excitation_Hz": np.array([p.excitation_hz for _, p in rows]),
            "mesh_force_mean_N": np.array([p.mean_force for _, p in rows]),
            "mesh_force_rms_ac_N": np.array([p.rms_ac for _, p in rows]),
        }
        for k in range(3):
            cols[f"mesh_force_harmonic{k + 1}_N"] = np.array([p.harmonics[k] for _, p in rows])
        cols["contact_loss_fraction"] = np.array([p.contact_loss_fraction for _, p in rows])
        cols["coast_contact_fraction"] = np.array([p.coast_contact_fraction for _, p in rows])
        cols["linear_harmonic1_N"] = np.array([p.linear_amplitude for _, p in rows])
        if curve is not None or any(p.stable is not None for _, p in rows):
            cols["stable"] = np.array([1.0 if p.stable else 0.0 for _, p in rows])
        write_csv(stage / csv_name, cols)
        files = [csv_name]
        if plots:
            from ..plotting.nvh import plot_sweep

            branches = {b.direction: (b.values, b.rms_ac, b.contact_loss)
                        for b in sweep.branches}
            first = sweep.branches[0]
            lin = np.array([p.linear_amplitude for p in first.points]) / np.sqrt(2.0)
            linear = (first.values, lin) if np.all(np.isfinite(lin)) else None
            what = ("harmonic TE of"
                    f" {sweep.amplitude * 1e6:g} um" if sweep.amplitude is not None
                    else "pinion speed")
            plot_sweep(branches=branches, linear=linear,
                       jumps=[(j.value, j.direction, j.kind) for j in sweep.jumps],
                       unit=sweep.unit,
                       title=(f"{sweep.design_name}: up and down sweep of the {what},"
                              f" load {sweep.load_torque:g} N m, {sweep.law} mesh"),
                       path=stage / png_name, curve=None if curve is None else [
                           (np.array([p.freq_hz for p in s]),
                            np.array([p.solution.rms_ac for p in s]),
                            np.array([p.solution.contact_loss_fraction for p in s]),
                            np.array([p.stable for p in s])) for s in curve.segments()],
                       time_points=time_points)
            files.append(png_name)
        files.append(json_name)
        write_json(stage / json_name, {**result.to_dict(), "files": files})
        return files


def write_runup_outputs(runup: RunUp, out: Path, *, plots: bool = True) -> list[str]:
    """Write the CSV, PNGs and JSON of a :class:`~hypoid_exu.studies.runup.RunUp` into
    ``out``, all or none; returns the names written."""
    with staged_outputs(out) as stage:
        csv_name, orders_png, spec_png, json_name = RUNUP_FILES
        cols: dict[str, Any] = {"pinion_speed_rpm": runup.block_rpm,
                                "mesh_force_mean_N": runup.tooth_force_mean}
        for i, k in enumerate(runup.orders):
            cols[f"mesh_force_order{k}_N"] = runup.mesh_force_orders[i]
        for j, c in enumerate("xyz"):
            for i, k in enumerate(runup.orders):
                cols[f"pinion_bearing_force_{c}_order{k}_N"] = runup.bearing_force_orders[j, i]
        if runup.linear_order1 is not None:
            cols["linear_order1_N"] = runup.linear_order1
        write_csv(stage / csv_name, cols)
        files = [csv_name]
        if plots:
            from ..plotting.nvh import plot_runup_orders, plot_runup_spectrogram

            head = (f"{runup.design_name}: run-up {runup.rpm_start:g} to {runup.rpm_end:g} rpm"
                    f" in {runup.duration:g} s, load {runup.load_torque:g} N m")
            plot_runup_orders(rpm=runup.block_rpm, orders=runup.orders,
                              mesh_force=runup.mesh_force_orders,
                              bearing=runup.bearing_force_orders, linear=runup.linear_order1,
                              critical=[(c["rpm"], c["order"], c["mode"])
                                        for c in runup.critical_speeds],
                              title=f"Mesh-order tracking, {head}", path=stage / orders_png)
            plot_runup_spectrogram(rpm=runup.spectrogram_rpm, freq_hz=runup.spectrogram_hz,
                                   amplitude=runup.spectrogram,
                                   pinion_teeth=runup.pinion_teeth, orders=runup.orders,
                                   campbell_rpm=runup.campbell_rpm,
                                   campbell_hz=runup.campbell_hz,
                                   title=f"Spectrogram of the mesh force, {head}",
                                   path=stage / spec_png)
            files += [orders_png, spec_png]
        files.append(json_name)
        write_json(stage / json_name, {**runup.to_dict(), "files": files})
        return files


def write_load_backlash_outputs(study: LoadBacklashStudy, out: Path, *,
                                plots: bool = True) -> list[str]:
    """Write the CSV, PNG and JSON of a
    :class:`~hypoid_exu.studies.load_backlash.LoadBacklashStudy` into ``out``, all or
    none; returns the names written."""
    with staged_outputs(out) as stage:
        csv_name, png_name, json_name = LOAD_BACKLASH_FILES
        rows = [(c, b, p) for c in study.cells for b in c.sweep.branches for p in b.points]
        write_csv(stage / csv_name, {
            "load_torque_Nm": np.array([c.load_torque for c, _, _ in rows]),
            "backlash_um": np.array([c.backlash * 1e6 for c, _, _ in rows]),
            "branch": np.array([0.0 if b.direction == "up" else 1.0 for _, b, _ in rows]),
            "te_frequency_Hz": np.array([p.value for _, _, p in rows]),
            "mesh_force_mean_N": np.array([p.mean_force for _, _, p in rows]),
            "mesh_force_rms_ac_N": np.array([p.rms_ac for _, _, p in rows]),
            "mesh_force_harmonic1_N": np.array([p.harmonics[0] for _, _, p in rows]),
            "contact_loss_fraction": np.array([p.contact_loss_fraction for _, _, p in rows]),
            "linear_harmonic1_N": np.array([p.linear_amplitude for _, _, p in rows]),
        })
        files = [csv_name]
        if plots:
            from ..plotting.nvh import plot_load_backlash

            cells = [{"load": c.load_torque, "backlash_um": c.backlash * 1e6,
                      "branches": {b.direction: (b.values, b.rms_ac) for b in c.sweep.branches},
                      "predicted": c.predicted_first_loss_hz} for c in study.cells]
            plot_load_backlash(cells=cells, unit="Hz", path=stage / png_name,
                               title=(f"{study.design_name}: mesh force under a harmonic TE of"
                                      f" {study.amplitude * 1e6:g} um, up and down sweeps,"
                                      " loads x backlash"))
            files.append(png_name)
        files.append(json_name)
        write_json(stage / json_name, {**study.to_dict(), "files": files})
        return files


def load_backlash_text(study: Any, design_name: str) -> list[str]:
    """What ``hypoid-exu study load-backlash`` prints for people: per cell the first
    contact loss seen and predicted, the jumps and where the branches differ."""
    freqs = study.freqs_hz
    lines = [f"load-backlash on {design_name}: TE {study.amplitude * 1e6:g} um, up and down"
             f" sweeps {freqs[0]:g}-{freqs[-1]:g} Hz"]
    for c in study.cells:
        pred = (f"{c.predicted_first_loss_hz:.1f} Hz" if c.predicted_first_loss_hz is not None
                else "none in the band")
        seen = f"{c.first_loss_hz:g} Hz" if c.first_loss_hz is not None else "none"
        band = c.sweep.hysteresis()
        loop = (f"branches differ {band[0]:g}-{band[1]:g} Hz" if band is not None
                else "branches agree")
        jumps = ", ".join(f"jump {j.kind} on the {j.direction} sweep between"
                          f" {j.from_value:g} and {j.to_value:g} Hz"
                          for j in c.sweep.jumps) or "no jumps"
        if band is not None and band[0] == band[1]:
            loop = f"branches differ at {band[0]:g} Hz"
        lines.append(f"  {c.load_torque:g} N m, backlash {c.backlash * 1e6:g} um: first"
                     f" contact loss on the up sweep {seen} (the linear FRF reaches the mean"
                     f" force at {pred}); {jumps}; {loop}")
    return lines
