"""Files of a time-domain run: CSV time histories and summaries, PNG figures, JSON.

The set of files is written all-or-nothing: everything goes into a hidden staging
folder inside ``out`` first and is moved into ``out`` (one rename per file) only once
every file has been written; on any error the staging folder is removed and ``out``
keeps its previous content.  (The numbers come from :mod:`hypoid_exu.post`; this module
only writes them.)
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..linear.frf import frequency_response
from ..linear.system import LinearSystem
from ..post.spectrum import amplitude_spectrum
from .tables import staged_outputs, write_csv, write_text_atomic

if TYPE_CHECKING:  # the studies import exudyn; the report imports them only to type
    from ..post.compare import OutputComparison
    from ..studies.broadband import BroadbandRun
    from ..studies.harmonic import HarmonicRun, HarmonicStudy

__all__ = ["write_harmonic_outputs", "write_broadband_outputs", "write_json",
           "staged_outputs"]


def _write_csv(path: Path, columns: dict[str, Any]) -> None:
    write_csv(path, columns)


def write_json(path: Path, obj: Any) -> None:
    """One JSON file, written completely or not at all."""
    write_text_atomic(path, json.dumps(obj, indent=1, allow_nan=False) + "\n")


def _tag(freq_hz: float) -> str:
    return f"{freq_hz:.1f}".replace(".", "p") + "Hz"


def write_harmonic_outputs(study: HarmonicStudy, system: LinearSystem, out: Path, *,
                           plots: bool = True) -> list[str]:
    """Per frequency: ``simulate_<f>Hz.csv`` (window time history) and ``.png``; plus
    ``simulate_summary.csv`` (one row per frequency; with the contact law also the mean
    and AC RMS force, the contact-loss and coast-contact fractions and the first three
    harmonics) and ``simulate.json`` (the ``simulate --json`` object: the study's
    ``to_dict()`` and ``"files"``, the names written, itself included).  All or none.
    Returns the names."""
    with staged_outputs(out) as stage:
        return _write_harmonic(study, system, stage, plots=plots)


def write_broadband_outputs(run: BroadbandRun, design_name: str, out: Path, *,
                            plots: bool = True) -> list[str]:
    """``simulate_broadband.csv`` (H1 vs modal FRF per line), ``.png`` and ``.json``
    (the ``simulate --json`` object, with ``"files"``; all or none).  Returns the names."""
    with staged_outputs(out) as stage:
        return _write_broadband(run, design_name, stage, plots=plots)


def _write_harmonic(study: HarmonicStudy, system: LinearSystem, out: Path, *,
                    plots: bool) -> list[str]:
    files: list[str] = []
    fmax = max(r.comparison.freq_hz for r in study.runs)
    fgrid = np.linspace(10.0, max(4000.0, 1.3 * fmax), 3000)
    frf_curve = np.abs(frequency_response(system, fgrid).mesh_force_per_te)
    several = len(study.runs) > 1
    for i, run in enumerate(study.runs):
        c, resp, plan = run.comparison, run.response, run.plan
        n = plan.window_periods * plan.steps_per_period
        cols = {k: v[-n:] for k, v in resp.to_columns().items()}
        name = f"simulate_{_tag(c.freq_hz)}"
        _write_csv(out / f"{name}.csv", cols)
        files.append(f"{name}.csv")
        if plots:
            from ..plotting.figure import figure_title
            from ..plotting.time_domain import plot_harmonic_run

            spec = amplitude_spectrum(cols["time_s"], cols["tooth_force_N"], window="rect")
            mf = c.mesh_force
            plot_harmonic_run(
                time=cols["time_s"], tooth_force=cols["tooth_force_N"], te=cols["te_m"],
                spectrum_freq_hz=spec.freq_hz, spectrum_amplitude=spec.amplitude,
                frf_freq_hz=fgrid, frf_amplitude=frf_curve * c.te_amplitude,
                freq_hz=c.freq_hz, amplitude_td=mf.amplitude, amplitude_frf=mf.amplitude_frf,
                title=figure_title(
                    "simulate_harmonic",
                    f"Exudyn time domain, TE {c.te_amplitude * 1e6:g} µm at {c.freq_hz:g} Hz,"
                    f" {_versus_frf(mf, contact=run.contact is not None)}"
                    f" ({study.design_name})", suffix=chr(ord("a") + i) if several else ""),
                path=out / f"{name}.png")
            files.append(f"{name}.png")
    summary: dict[str, list[float]] = {"freq_hz": []}
    for run in study.runs:
        summary["freq_hz"].append(run.comparison.freq_hz)
        for oname, o in run.comparison.outputs.items():
            u = o.unit
            summary.setdefault(f"{oname}_amplitude_{u}", []).append(o.amplitude)
            summary.setdefault(f"{oname}_amplitude_frf_{u}", []).append(o.amplitude_frf)
            summary.setdefault(f"{oname}_relative_error", []).append(o.relative_error)
            summary.setdefault(f"{oname}_phase_error_deg", []).append(o.phase_error_deg)
        summary.setdefault("steps", []).append(run.response.steps)
        summary.setdefault("step_s", []).append(run.response.step)
        summary.setdefault("wall_s", []).append(run.response.wall_s)
    summary.update(_contact_columns(study.runs))
    _write_csv(out / "simulate_summary.csv", summary)
    files.append("simulate_summary.csv")
    files.append("simulate.json")
    write_json(out / "simulate.json", {**study.to_dict(), "files": files})
    return files


def _versus_frf(mf: OutputComparison, *, contact: bool) -> str:
    """How a run's mesh force compares with the linear FRF, for the figure title.

    A linear-law run must match the FRF: the difference is its verification ``error``.
    A contact-law run differs from it by the nonlinear effect of the contact: its 1st
    harmonic ``vs linear FRF``.
    """
    if contact:
        return (f"1st harmonic vs linear FRF {100 * mf.relative_error:+.1f} %, phase"
                f" {mf.phase_error_deg:+.1f}°")
    return f"error {100 * mf.relative_error:+.3f} %, {mf.phase_error_deg:+.3f}°"


def _contact_columns(runs: Sequence[HarmonicRun]) -> dict[str, list[float]]:
    """The contact-law summary of every run (:class:`~hypoid_exu.studies.harmonic.
    ContactSummary`, the keys of its JSON), or no columns if the runs have none."""
    contacts = [r.contact for r in runs if r.contact is not None]
    if not runs or len(contacts) < len(runs):
        return {}
    cols: dict[str, list[float]] = {
        "load_torque_Nm": [r.load_torque for r in runs],
        "mesh_force_mean_N": [c.mean for c in contacts],
        "mesh_force_rms_ac_N": [c.rms_ac for c in contacts],
        "contact_loss_fraction": [c.contact_loss_fraction for c in contacts],
        "coast_contact_fraction": [c.coast_contact_fraction for c in contacts],
    }
    for k in range(len(contacts[0].harmonics)):
        cols[f"harmonic{k + 1}_N"] = [c.harmonics[k] for c in contacts]
    return cols


def _write_broadband(run: BroadbandRun, design_name: str, out: Path, *, plots: bool) -> list[str]:
    est = run.estimate
    _write_csv(out / "simulate_broadband.csv", {
        "freq_hz": est.freq_hz,
        "h1_abs_N_per_m": np.abs(est.h1),
        "h1_phase_deg": np.degrees(np.angle(est.h1)),
        "modal_frf_abs_N_per_m": np.abs(run.reference),
        "modal_frf_phase_deg": np.degrees(np.angle(run.reference)),
        "coherence": est.coherence,
    })
    files = ["simulate_broadband.csv"]
    if plots:
        from ..plotting.figure import figure_title
        from ..plotting.time_domain import plot_frf_estimate

        plot_frf_estimate(freq_hz=est.freq_hz, estimate=est.h1, reference=run.reference,
                          peaks_hz=[p["peak_hz"] for p in run.peaks],
                          title=figure_title(
                              "simulate_broadband",
                              f"Mesh force per unit TE from Exudyn time data, broadband TE"
                              f" {run.band_hz[0]:g}-{run.band_hz[1]:g} Hz, max peak error"
                              f" {100 * run.max_peak_error():.2f} % ({design_name})"),
                          path=out / "simulate_broadband.png")
        files.append("simulate_broadband.png")
    files.append("simulate_broadband.json")
    write_json(out / "simulate_broadband.json",
               {"design": design_name, **run.to_dict(), "files": files})
    return files
