"""The plan of one periodic multi-sine run: lines, step, settling and recording."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import DesignError, SimulationError
from ..linear.modal import ModalResult
from ..mesh.excitation import multisine_lines
from .budget import DEFAULT_MAX_STEPS, check_max_steps, check_run_length
from .settling import DEFAULT_TRANSIENT_TOL, MIN_STEPS_PER_EXCITATION_PERIOD, decay_settling_time

__all__ = ["BroadbandPlan", "plan_broadband"]

_PEAK_STEP_TOL = 0.02  # broadband: allowed warp/ξ_r at each resonance in the band
# (measured 0.3 % at the peaks against the 3 % the broadband check allows)
_OVERSAMPLE = 2.5  # broadband: recorded samples per period of the highest line, at least


@dataclass(frozen=True, kw_only=True)
class BroadbandPlan:
    """Step, settling and recording of one periodic multi-sine run (before any signal).

    Parameters
    ----------
    band_hz : tuple of float
        Requested band [Hz].
    resolution_hz : float
        Line spacing [Hz] = 1/period.
    n_lines : int
        Number of lines in the band.
    top_line_hz : float
        Highest line [Hz].
    step : float
        Time step [s], period/steps_per_period.
    steps_per_period : int
        Steps per period of the signal.
    write_every : int
        Record every ``write_every``-th step.
    settle_s : float
        Settling time [s], whole periods.
    periods : int
        Recorded periods.
    transient_tol : float
        Decay factor of every elastic mode before the recording [-].
    """

    band_hz: tuple[float, float]
    resolution_hz: float
    n_lines: int
    top_line_hz: float
    step: float
    steps_per_period: int
    write_every: int
    settle_s: float
    periods: int
    transient_tol: float

    @property
    def period_s(self) -> float:
        """Period of the multi-sine [s]."""
        return 1.0 / self.resolution_hz

    @property
    def steps(self) -> int:
        """Total number of steps (settling and recording)."""
        return int(round(self.settle_s * self.resolution_hz)) * self.steps_per_period \
            + self.periods * self.steps_per_period


def plan_broadband(modal: ModalResult, band_hz: tuple[float, float], *,
                   resolution_hz: float = 1.0, periods: int = 2, step: float | None = None,
                   transient_tol: float = DEFAULT_TRANSIENT_TOL,
                   max_steps: int = DEFAULT_MAX_STEPS) -> BroadbandPlan:
    """Plan a multi-sine run on the lines k·resolution in ``band_hz`` [Hz].

    Step: the warp (ωh)²/12 ≤ tol·ξ_r at each elastic mode inside the band, and ≥ 20
    steps per period of the top line.  Settling: every elastic mode decays by
    ``transient_tol`` at the trapezoidal rule's rate for that step, rounded up to whole
    periods.  A run above ``max_steps`` is refused here, before the signal is built.

    Parameters
    ----------
    modal : ModalResult
        Modes and damping ratios of the design.
    band_hz : tuple of float
        (f_min, f_max) [Hz].
    resolution_hz : float
        Line spacing [Hz].
    periods : int
        Periods to record.
    step : float, optional
        Time step [s]; default the automatic choice.
    transient_tol : float
        Decay factor of every elastic mode before the recording [-].
    max_steps : int
        Largest admissible number of steps.

    Returns
    -------
    BroadbandPlan
    """
    lo, hi = _check_broadband_inputs(band_hz, resolution_hz, periods, max_steps)
    lines = multisine_lines(lo, hi, resolution_hz)  # the excitation's own line grid
    n_lines = int(lines.size)
    if n_lines < 2:
        raise DesignError(f"broadband run: band {lo:g}:{hi:g} Hz holds < 2 lines at"
                          f" {resolution_hz:g} Hz")
    f_top = float(lines[-1])
    h_try = _broadband_step(modal, hi, f_top, step)
    period = 1.0 / resolution_hz
    what = f"broadband {lo:g}-{hi:g} Hz at {resolution_hz:g} Hz resolution"
    hint = ("use a coarser resolution_hz= (the period is 1/resolution), a narrower band"
            + (", a larger step=" if step is not None else "") + ", or raise max_steps=")
    check_run_length(periods * period / h_try, what=what, max_steps=max_steps, hint=hint)
    n_per = math.ceil(period / h_try - 1e-9)
    h = period / n_per
    every = max(1, int(math.floor(1.0 / (2 * _OVERSAMPLE * f_top * h))))
    while n_per % every:
        every -= 1
    t_dec = decay_settling_time(modal, step=h, transient_tol=transient_tol)
    settle = math.ceil(t_dec / period - 1e-9) * period
    plan = BroadbandPlan(band_hz=(lo, hi), resolution_hz=float(resolution_hz),
                         n_lines=n_lines, top_line_hz=f_top, step=h, steps_per_period=n_per,
                         write_every=every, settle_s=settle, periods=periods,
                         transient_tol=transient_tol)
    check_run_length(plan.steps, what=what, max_steps=max_steps, hint=hint)
    return plan


def _check_broadband_inputs(band_hz: tuple[float, float], resolution_hz: float,
                            periods: int, max_steps: int) -> tuple[float, float]:
    lo, hi = (float(x) for x in band_hz)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise DesignError(f"broadband run: band {lo:g}:{hi:g} Hz, expected 0 < FMIN < FMAX")
    if not (isinstance(resolution_hz, (int, float)) and math.isfinite(resolution_hz)
            and resolution_hz > 0):
        raise DesignError(f"broadband run: {resolution_hz=}, expected a finite number > 0"
                          " [Hz]")
    if not (isinstance(periods, int) and periods >= 1):
        raise DesignError(f"broadband run: {periods=}, expected a whole number >= 1")
    check_max_steps(max_steps)
    return lo, hi


def _broadband_step(modal: ModalResult, f_max: float, f_top: float,
                    step: float | None) -> float:
    """The given step, or the one keeping the warp below _PEAK_STEP_TOL·ξ_r at each mode
    up to the band's end; either must resolve the top line with >=
    MIN_STEPS_PER_EXCITATION_PERIOD steps [s]."""
    h_max = 1.0 / (MIN_STEPS_PER_EXCITATION_PERIOD * f_top)
    r0 = modal.n_rigid
    w_r, z_r = modal.omega[r0:], modal.damping_ratio[r0:]
    inside = w_r <= 2 * math.pi * f_max * 1.05
    h_auto = float(np.min(np.sqrt(12 * _PEAK_STEP_TOL * z_r[inside]) / w_r[inside])) \
        if inside.any() else h_max
    h_auto = min(h_auto, h_max)
    if step is not None and not (math.isfinite(step) and step > 0):
        raise DesignError(f"broadband run: {step=}, expected a finite number > 0 [s]")
    h_try = h_auto if step is None else step
    if h_try > h_max:
        raise SimulationError(f"step {h_try:.3g} s cannot resolve the {f_top:g} Hz line (need"
                              f" <= {h_max:.3g} s)")
    return h_try
