"""Broadband TE run: one periodic multi-sine, FRF estimated from the time data.

The multi-sine (Schroeder phases, equal lines on a grid of ``resolution_hz``) is
periodic with T = 1/resolution.  The run waits until every elastic mode has decayed by
``transient_tol`` (ln(1/tol)/min σ̃_r at the trapezoidal rule's decay rates for the
step, rounded up to whole periods; :func:`hypoid_exu.planning.plan_broadband`), then
records ``periods`` periods; H1 = P_xy/P_xx (scipy ``csd``/``welch``, one-period boxcar
segments) estimates F_δ/ε, which is compared with the linear module's modal FRF at the
lines nearest the resonance peaks.  The estimate exists only on the lines: each peak also
reports the resonance's own top (the modal FRF maximized between the lines,
:func:`hypoid_exu.post.peaks.refine_peaks`) and how far below it the nearest line lies, so
that a coarse line spacing is not read as a low resonance.  Imports exudyn (through
:mod:`hypoid_exu.mbs`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.frf import frequency_response
from ..linear.modal import modal_analysis
from ..linear.system import build_linear_system
from ..mbs.model import build_model
from ..mbs.simulation import TimeResponse, simulate
from ..mesh.excitation import multisine_te, sampled_on_grid
from ..mesh.laws import from_design
from ..planning import (
    DEFAULT_MAX_STEPS,
    DEFAULT_TRANSIENT_TOL,
    STEPS_PER_SECOND_PYTHON,
    plan_broadband,
)
from ..post.frf_estimate import FRFEstimate, estimate_frf, peak_comparison
from ..post.peaks import refine_peaks
from ..progress import Progress, estimate, report, span, stage
from ..results import Axes, Result
from .prechecks import check_run

__all__ = ["BroadbandRun", "run_broadband", "CRITICAL_MODES"]

#: the five critical modes of Table 4 (1-based mode numbers)
CRITICAL_MODES = (2, 4, 8, 12, 14)

#: share of the progress taken by the time integration (the rest: the analysis)
_INTEGRATION_SHARE = 0.8

@dataclass(frozen=True, kw_only=True)
class BroadbandRun(Result):
    """One broadband run and its FRF estimate.

    Parameters
    ----------
    estimate : FRFEstimate
        H1 of F_δ/ε at the lines [N/m].
    reference : numpy.ndarray
        Modal FRF F_δ/ε at ``estimate.freq_hz`` [N/m].
    peaks : list of dict
        :func:`~hypoid_exu.post.frf_estimate.peak_comparison` at the critical modes, with
        ``resonance_hz`` and ``resonance_abs`` (the modal FRF's top near the mode) and
        ``line_below_resonance`` (reference at the line over the top, minus 1) [-].
    response : TimeResponse
        The recorded time histories.
    band_hz : tuple of float
        Excited band [Hz].
    resolution_hz : float
        Line spacing [Hz].
    rms_m : float
        RMS of ε [m].
    settle_s : float
        Settling time before the recording [s].
    """

    estimate: FRFEstimate
    reference: np.ndarray
    peaks: list[dict[str, float]]
    response: TimeResponse
    band_hz: tuple[float, float]
    resolution_hz: float
    rms_m: float
    settle_s: float

    def max_peak_error(self) -> float:
        """Largest |relative error| of |H1| at the peaks [-]."""
        return max(abs(p["relative_error"]) for p in self.peaks)

    def to_dict(self) -> dict[str, Any]:
        """The broadband ``simulate --json`` object (RMS in µm, as the command takes it)."""
        return {"band_hz": list(self.band_hz), "resolution_hz": self.resolution_hz,
                "te_rms_um": self.rms_m * 1e6, "settle_s": self.settle_s,
                "segments": self.estimate.n_segments, "peaks": self.peaks,
                "max_peak_relative_error": self.max_peak_error(),
                "steps": self.response.steps, "step_s": self.response.step,
                "wall_s": self.response.wall_s, "connector": self.response.form}

    def plot(self, ax: Axes | None = None) -> Axes:
        """The H1 estimate over the modal FRF."""
        from ..plotting.results import plot_broadband

        return plot_broadband(self, ax=ax)


def run_broadband(design: GearSetDesign, band_hz: tuple[float, float], *,
                  rms: float = 1e-6, resolution_hz: float = 1.0, periods: int = 2,
                  form: str = "auto", step: float | None = None,
                  transient_tol: float = DEFAULT_TRANSIENT_TOL,
                  max_steps: int = DEFAULT_MAX_STEPS,
                  verbose: bool = False, progress: Progress | None = None) -> BroadbandRun:
    """Multi-sine TE of RMS ``rms`` [m] over ``band_hz``; H1 estimate vs modal FRF.

    The run is planned by :func:`hypoid_exu.planning.plan_broadband` (which refuses
    runs above ``max_steps`` steps) before the signal is built or anything integrated.

    Parameters
    ----------
    design : GearSetDesign
        The design (stiffness-proportional damping).
    band_hz : tuple of float
        (f_min, f_max) [Hz].
    rms : float
        RMS of ε [m].
    resolution_hz : float
        Line spacing [Hz] (period 1/resolution).
    periods : int
        Recorded periods.
    form : str
        Mesh user-function form ("auto" gives the Python table look-up).
    step : float, optional
        Time step [s]; default from the plan.
    transient_tol : float
        Decay of every elastic mode before the recording [-].
    max_steps : int
        Largest admissible number of steps.
    verbose : bool
        Exudyn's own solver output.
    progress : callable, optional
        Called with the fraction done (:mod:`hypoid_exu.progress`).

    Returns
    -------
    BroadbandRun
    """
    if not (math.isfinite(rms) and rms > 0):
        raise DesignError(f"TE RMS = {rms!r}: expected a finite number > 0 [m]")
    check_run(design, amplitude=rms, amplitude_label="TE RMS")
    from_design(design)
    system = build_linear_system(design)
    modal = modal_analysis(system)
    plan = plan_broadband(modal, band_hz, resolution_hz=resolution_hz, periods=periods,
                          step=step, transient_tol=transient_tol, max_steps=max_steps)
    exc = multisine_te(band_hz[0], band_hz[1], resolution_hz=resolution_hz, rms_m=rms)
    h, period, every, settle = plan.step, plan.period_s, plan.write_every, plan.settle_s
    # thousands of lines: tabulate one period on the step grid (exact at the step times
    # where GA evaluates the force) and use the Python connector's table look-up
    stage(progress, "tabulating the multi-sine")
    table = sampled_on_grid(exc, time_step=h, period=period)
    model = build_model(design, excitation=table, form=form)
    stage(progress, "Exudyn time integration")
    estimate(progress, (settle + periods * period) / h / STEPS_PER_SECOND_PYTHON
             / _INTEGRATION_SHARE)  # the table look-up runs in the Python connector
    resp = simulate(model, step=h, end_time=settle + periods * period, record_from=settle,
                    write_every=every, verbose=verbose,
                    progress=span(progress, 0.0, _INTEGRATION_SHARE))
    # the multi-sine at the recorded times: they lie on the step grid of the table, which
    # holds the exact values there (a look-up instead of thousands of sines per sample,
    # 80 s for 50-4000 Hz on a busy machine; off the grid by rounding only, ~1e-15 s)
    te = table.value(resp.time)
    report(progress, _INTEGRATION_SHARE + 0.4 * (1.0 - _INTEGRATION_SHARE))
    stage(progress, "H1 estimate")
    est = estimate_frf(resp.time, te, resp.mesh_force, segment_s=period,
                       lines_hz=np.asarray(exc.frequencies_hz))
    report(progress, _INTEGRATION_SHARE + 0.7 * (1.0 - _INTEGRATION_SHARE))
    stage(progress, "modal FRF at the lines")
    ref = frequency_response(system, est.freq_hz, modal=modal).mesh_force_per_te
    report(progress, _INTEGRATION_SHARE + 0.9 * (1.0 - _INTEGRATION_SHARE))
    peaks_hz = modal.frequencies_hz[np.array(CRITICAL_MODES) - 1]
    peaks_hz = peaks_hz[(peaks_hz >= band_hz[0]) & (peaks_hz <= band_hz[1])]
    peaks = peak_comparison(est, ref, peaks_hz)
    for pk in peaks:  # what the line spacing cannot show: the resonance's own top
        f0 = pk["peak_hz"]
        lo, hi = f0 * 0.98, f0 * 1.02
        grid = np.linspace(lo, hi, 41)
        mag = np.abs(frequency_response(system, grid, modal=modal).mesh_force_per_te)
        top_hz, top = refine_peaks(
            lambda f: float(np.abs(frequency_response(system, [f], modal=modal)
                                   .mesh_force_per_te[0])), grid, mag, candidates_hz=[f0])
        if top.size:
            k = int(np.argmin(np.abs(top_hz - f0)))
            pk["resonance_hz"], pk["resonance_abs"] = float(top_hz[k]), float(top[k])
            pk["line_below_resonance"] = float(pk["reference_abs"] / top[k] - 1.0)
    return BroadbandRun(estimate=est, reference=ref, peaks=peaks, response=resp,
                        band_hz=band_hz, resolution_hz=resolution_hz, rms_m=rms,
                        settle_s=settle)
