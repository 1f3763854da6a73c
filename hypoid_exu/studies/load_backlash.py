"""Load × backlash study: where the jumps of a separating mesh begin.

For every load torque and normal backlash of a grid, a harmonic TE is swept up and down
through a frequency band with continuation
(:func:`~hypoid_exu.studies.continuation.sweep_te_harmonic`, ``[mesh] law =
"contact"``): the AC RMS of the mesh force against frequency, the jumps and the band
where the two branches differ.  Each (load, backlash, direction) is an
independent case, run through :func:`~hypoid_exu.studies.runner.run_cases` (a local
process pool, a Dask cluster, the case cache).

The Wang & Lim criterion: contact is first lost where the dynamic mesh force reaches the
mean mesh force.  Below that point the response is linear, so the linear FRF predicts it:
the lowest frequency of the band where |F_δ/ε|(f)·ε reaches the mean force T_L/|λ₂|.
Each cell reports that prediction beside the up sweep's first contact loss; a light load
loses contact early and jumps, a heavy one stays linear through the band.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.frf import frequency_response
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem, build_linear_system
from ..progress import Progress
from ..results import Axes, Result
from .continuation import sweep_te_harmonic
from .params import StudyParam
from .runner import Case, CasePool, run_cases
from .sweep_branches import ContinuationSweep, join_sweeps

__all__ = ["LoadBacklashCell", "LoadBacklashStudy", "load_backlash_study", "branch_case",
           "predicted_first_loss", "DEFAULT_LOADS_NM", "DEFAULT_BACKLASH_UM",
           "DEFAULT_BAND_HZ", "DEFAULT_AMPLITUDE", "LOAD_BACKLASH_PARAMS"]

#: load torques of the default grid [N m] (the design load is 1355.8 N m): at a TE of
#: 0.3 um the linear FRF's peak force reaches the mean force up to 178 N m, so the two
#: lighter loads lose contact in the band and the heaviest stays in contact
DEFAULT_LOADS_NM = (50.0, 100.0, 200.0)
#: normal backlash values of the default grid [um]: the separated teeth travel a few
#: tenths of a micrometre at this TE, so they reach the coast flank at the small value
#: and fly free at the large one (the response scales with the TE, the load and the
#: backlash together: the contact law is piecewise linear)
DEFAULT_BACKLASH_UM = (0.1, 50.0)
#: the same in metres
DEFAULT_BACKLASH = tuple(b * 1e-6 for b in DEFAULT_BACKLASH_UM)
#: frequency band and step [Hz]: through the 1420 Hz mode (largest modal index)
DEFAULT_BAND_HZ = (1150.0, 1450.0, 25.0)
#: TE amplitude [m]
DEFAULT_AMPLITUDE = 0.3e-6
#: the result format of a case (change it when old cached cases would be wrong)
CASE_VERSION = "1"
#: the parameters of the study (the study registry, :mod:`.registry`)
LOAD_BACKLASH_PARAMS = (
    StudyParam(name="loads", flag="--loads-Nm", unit="N m", default=DEFAULT_LOADS_NM,
               kind="list", metavar="T,T,...",
               help="load torques [N m], > 0 (the drive flanks)"),
    StudyParam(name="backlash", flag="--backlash-um", unit="um", default=DEFAULT_BACKLASH,
               kind="list", scale=1e-6, low=0.0, metavar="B,B,...",
               help="normal backlash values [um]"),
    StudyParam(name="freqs_hz", flag="--te-harmonic", unit="Hz", default=None, kind="grid",
               example="1150:1450:25", metavar="A:B:STEP",
               default_text=":".join(f"{v:g}" for v in DEFAULT_BAND_HZ),
               help="TE frequencies [Hz]"),
    StudyParam(name="amplitude", flag="--amplitude-um", unit="um", default=DEFAULT_AMPLITUDE,
               kind="number", scale=1e-6, low=0.0, metavar="A", help="TE amplitude [um]"),
    StudyParam(name="method", flag="--method", unit="", default="time", kind="choice",
               choices=("time", "hb"),
               help="time-domain sweeps or harmonic balance with continuation and"
                    " stability (seconds per cell)"),
)


def branch_case(design: GearSetDesign, load_torque: float, backlash: float, direction: str,
                freqs_hz: Any, amplitude: float,
                progress: Progress | None = None) -> ContinuationSweep:
    """One case: the ``direction`` branch of the sweep at one load and backlash."""
    d = replace(design, mesh=replace(design.mesh, law="contact", backlash=float(backlash)))
    return sweep_te_harmonic(d, np.asarray(freqs_hz, float), amplitude=amplitude,
                             load_torque=load_torque, direction=direction, progress=progress)


def predicted_first_loss(design: GearSetDesign, freqs_hz: NDArray[np.float64],
                         amplitude: float, mean_force: float,
                         resolution_hz: float = 0.5, *, system: LinearSystem | None = None,
                         modal: ModalResult | None = None) -> float | None:
    """Lowest frequency of the band where the linear |F_δ| = |F_δ/ε|·ε reaches
    ``mean_force`` (to ``resolution_hz``), or None if it stays below [Hz]; ``system``
    and ``modal`` of ``design`` if already built."""
    system = build_linear_system(design) if system is None else system
    modal = modal_analysis(system) if modal is None else modal
    f = np.arange(float(freqs_hz[0]), float(freqs_hz[-1]) + resolution_hz, resolution_hz)
    amp = np.abs(frequency_response(system, f, modal=modal).mesh_force_per_te) * amplitude
    over = np.nonzero(amp >= abs(mean_force))[0]
    return float(f[over[0]]) if over.size else None


@dataclass(frozen=True, kw_only=True)
class LoadBacklashCell:
    """One load and backlash: its up and down branches and where contact is lost.

    Parameters
    ----------
    load_torque : float
        Preload on the load [N m].
    backlash : float
        Normal backlash [m].
    sweep : ContinuationSweep
        Both branches and their jumps.
    mean_force : float
        Mean mesh force of the first up point [N] (the static T_L/|λ₂|).
    predicted_first_loss_hz : float or None
        Wang & Lim's first contact loss from the linear FRF [Hz].
    """

    load_torque: float
    backlash: float
    sweep: ContinuationSweep
    mean_force: float
    predicted_first_loss_hz: float | None

    @property
    def first_loss_hz(self) -> float | None:
        """The up sweep's first contact loss [Hz] (None: none in the band)."""
        up = self.sweep.branch("up")
        return None if up is None else up.first_contact_loss()

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"load_torque_Nm": self.load_torque,
                "backlash_um": round(self.backlash * 1e6, 9),
                "mesh_force_mean_N": self.mean_force,
                "predicted_first_loss_hz": self.predicted_first_loss_hz,
                "first_loss_hz": self.first_loss_hz, **self.sweep.to_dict()}


@dataclass(frozen=True, kw_only=True)
class LoadBacklashStudy(Result):
    """The grid of :class:`LoadBacklashCell`, loads × backlash values."""

    design_name: str
    freqs_hz: NDArray[np.float64]
    amplitude: float
    cells: tuple[LoadBacklashCell, ...]

    def cell(self, load_torque: float, backlash: float) -> LoadBacklashCell:
        """The cell of a load [N m] and backlash [m]."""
        for c in self.cells:
            if math.isclose(c.load_torque, load_torque) and math.isclose(c.backlash, backlash):
                return c
        raise KeyError((load_torque, backlash))

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``hypoid-exu study load-backlash --json``."""
        return {"design": self.design_name, "study": "load_backlash",
                "te_amplitude_um": self.amplitude * 1e6, "freq_hz": self.freqs_hz.tolist(),
                "cells": [c.to_dict() for c in self.cells]}

    def plot(self, ax: Axes | None = None) -> Axes:
        """First contact loss over load and backlash."""
        from ..plotting.results import plot_load_backlash_study

        return plot_load_backlash_study(self, ax=ax)


def _values(values: Sequence[float], name: str, unit: str, *, positive: bool) -> list[float]:
    out = [float(v) for v in values]
    if not out or any(not math.isfinite(v) or (v <= 0.0 if positive else v == 0.0)
                      for v in out):
        raise DesignError(f"{name}={list(values)!r}: expected finite values"
                          f" {'> 0' if positive else '!= 0'} [{unit}]")
    if len(set(out)) != len(out):
        raise DesignError(f"{name}={list(values)!r}: a value is given twice")
    return out


def load_backlash_study(design: GearSetDesign, *, loads: Sequence[float] = DEFAULT_LOADS_NM,
                        backlash: Sequence[float] = DEFAULT_BACKLASH,
                        freqs_hz: Any = None, amplitude: float = DEFAULT_AMPLITUDE,
                        cache_dir: str | Path | None = None,
                        scheduler: str | CasePool | None = None, workers: int | None = None,
                        method: str = "time",
                        progress: Progress | None = None) -> LoadBacklashStudy:
    """Sweep up and down at every load torque × backlash; one case per branch.

    Parameters
    ----------
    design : GearSetDesign
        The design; its mesh gets the contact law and each backlash.
    loads : sequence of float
        Load torques [N m] > 0 (they press the drive flanks; the study's linear reference
        and Wang & Lim's prediction are the drive flank's).
    backlash : sequence of float
        Normal backlash values [m] > 0.
    freqs_hz : array_like, optional
        Increasing TE frequencies [Hz] (default 1150-1450 Hz in 20 Hz steps).
    amplitude : float
        TE amplitude [m].
    cache_dir, scheduler, workers
        Where cases run and are kept (:func:`~hypoid_exu.studies.runner.run_cases`).
    method : str
        "time": time-domain sweeps, one case per branch; "hb": harmonic balance
        (:func:`~hypoid_exu.studies.hb_sweep.hb_sweep`, both branches at once, in this
        process: a cell takes seconds), its points carrying their stability.
    progress : callable, optional
        Fraction of the cases done.

    Returns
    -------
    LoadBacklashStudy
    """
    ts = _values(loads, "loads", "N m", positive=True)
    bs = _values(backlash, "backlash", "m", positive=True)
    if method not in ("time", "hb"):
        raise DesignError(f"method={method!r}: expected 'time' or 'hb'")
    if freqs_hz is None:
        lo, hi, step = DEFAULT_BAND_HZ
        freqs_hz = np.arange(lo, hi + 0.5 * step, step)
    f = np.asarray(freqs_hz, float)
    if method == "hb":
        return _hb_study(design, ts, bs, f, float(amplitude), progress)
    combos = [(t, b, d) for t in ts for b in bs for d in ("up", "down")]
    cases = [Case(func=branch_case, version=CASE_VERSION, progress_keyword="progress",
                  label=f"{d} sweep at {t:g} N m, backlash {b * 1e6:g} um",
                  inputs={"design": design, "load_torque": t, "backlash": b, "direction": d,
                          "freqs_hz": f, "amplitude": float(amplitude)},
                  estimate_s=3.0 * f.size)
             for t, b, d in combos]
    results = run_cases(cases, cache_dir=cache_dir, scheduler=scheduler, workers=workers,
                        progress=progress)
    by_key = {(t, b, d): r for (t, b, d), r in zip(combos, results, strict=True)}
    system = build_linear_system(design)
    modal = modal_analysis(system)
    cells = []
    for t in ts:
        for b in bs:
            sweep = join_sweeps(by_key[t, b, "up"], by_key[t, b, "down"])
            mean = sweep.branches[0].points[0].mean_force
            cells.append(LoadBacklashCell(
                load_torque=t, backlash=b, sweep=sweep, mean_force=mean,
                predicted_first_loss_hz=predicted_first_loss(design, f, amplitude, mean,
                                                             system=system, modal=modal)))
    return LoadBacklashStudy(design_name=design.name, freqs_hz=f, amplitude=float(amplitude),
                             cells=tuple(cells))


def _hb_study(design: GearSetDesign, loads: list[float], backlash: list[float],
              f: NDArray[np.float64], amplitude: float,
              progress: Progress | None) -> LoadBacklashStudy:
    """The study by harmonic balance: one up/down sweep per cell."""
    from ..progress import span
    from .hb_sweep import hb_sweep

    system = build_linear_system(design)
    modal = modal_analysis(system)
    cells, n = [], len(loads) * len(backlash)
    for i, (t, b) in enumerate((t, b) for t in loads for b in backlash):
        d = replace(design, mesh=replace(design.mesh, law="contact", backlash=float(b)))
        sweep = hb_sweep(d, f, amplitude=amplitude, load_torque=t,
                         progress=span(progress, i / n, (i + 1) / n)).sweep
        mean = sweep.branches[0].points[0].mean_force
        cells.append(LoadBacklashCell(
            load_torque=t, backlash=b, sweep=sweep, mean_force=mean,
            predicted_first_loss_hz=predicted_first_loss(design, f, amplitude, mean,
                                                         system=system, modal=modal)))
    return LoadBacklashStudy(design_name=design.name, freqs_hz=f, amplitude=amplitude,
                             cells=tuple(cells))
