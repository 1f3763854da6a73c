"""The plan of one harmonic run: the step from the output log-slope, rounded to whole
steps per period, the settling time under that step and a coherent analysis window."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..errors import DesignError, SimulationError
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem
from .budget import DEFAULT_MAX_STEPS, check_max_steps, check_run_length
from .settling import (
    DEFAULT_STEP_TOL,
    DEFAULT_TRANSIENT_TOL,
    MIN_STEPS_PER_EXCITATION_PERIOD,
    output_log_slope,
    settling_time,
)

__all__ = ["HarmonicPlan", "plan_harmonic"]

_MIN_WINDOW_PERIODS = 20
_MIN_WINDOW_S = 0.02
_MIN_OMEGA_STEP = 0.5  # step search stops once ω_max·h ≤ this (decay ≈ continuous there)


@dataclass(frozen=True, kw_only=True)
class HarmonicPlan:
    """Step, settling time and coherent analysis window of one harmonic run.

    Parameters
    ----------
    freq_hz : float
        Excitation frequency [Hz].
    step : float
        Time step [s], 1/(freq·steps_per_period).
    steps_per_period : int
        Steps per excitation period.
    settle_s : float
        Start of the analysis window [s] (whole periods).
    window_periods : int
        Periods in the analysis window.
    window_s : float
        Length of the window [s].
    duration_s : float
        Settling plus window [s].
    log_slope : float
        |d ln H/d ln ω| used for the step [-].
    step_tol, transient_tol : float
        The planning tolerances [-].
    notes : tuple of str
        What the planner changed or warns about.
    """

    freq_hz: float
    step: float
    steps_per_period: int
    settle_s: float
    window_periods: int
    window_s: float
    duration_s: float
    log_slope: float
    step_tol: float
    transient_tol: float
    notes: tuple[str, ...] = ()

    @property
    def steps(self) -> int:
        """Total number of steps of the run."""
        return int(round(self.duration_s / self.step))

    def to_dict(self) -> dict[str, Any]:
        """Every field and the step count (SI, units in the names)."""
        return {k: getattr(self, k) for k in (
            "freq_hz", "step", "steps_per_period", "settle_s", "window_periods", "window_s",
            "duration_s", "log_slope", "step_tol", "transient_tol")} | {
            "steps": self.steps, "notes": list(self.notes)}


def _check_harmonic_inputs(freq_hz: float, duration: float | None, max_steps: int) -> None:
    if not (math.isfinite(freq_hz) and freq_hz > 0):
        raise DesignError(f"harmonic run: {freq_hz=}, expected > 0 [Hz]")
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        raise DesignError(f"harmonic run: {duration=}, expected a finite number > 0 [s]")
    check_max_steps(max_steps)


@dataclass(frozen=True, kw_only=True)
class _StepChoice:
    """Steps per period and the settling time they imply (see :func:`settling_time`)."""

    steps_per_period: int
    transient_s: float  # time for the transient to decay [s]
    settle_s: float  # transient_s rounded up to whole periods [s]
    notes: tuple[str, ...] = ()


class _HarmonicContext:
    """What every planning step of one harmonic run needs: system, modes, frequency."""

    def __init__(self, system: LinearSystem, modal: ModalResult, freq_hz: float,
                 transient_tol: float) -> None:
        self.system, self.modal, self.freq_hz = system, modal, freq_hz
        self.transient_tol = transient_tol
        self.period = 1.0 / freq_hz

    def settle_for(self, npp: int) -> tuple[float, float]:
        """(transient decay time, start of the window in whole periods) [s] at period/npp."""
        t_set = settling_time(self.system, self.freq_hz, step=self.period / npp,
                              transient_tol=self.transient_tol, modal=self.modal)
        return t_set, math.ceil(t_set / self.period - 1e-9) * self.period


def _automatic_step(ctx: _HarmonicContext, h_auto: float, n_win: int) -> _StepChoice:
    """The accuracy step, then halvings while the top mode is unresolved: the fewest
    total steps win (unresolved modes decay slowly, see the module docstring)."""
    period = ctx.period
    w_max = float(ctx.modal.omega.max())
    npp = math.ceil(period / h_auto)
    best: tuple[int, int, float, float] | None = None
    while True:
        t_set, settle = ctx.settle_for(npp)
        total = (round(settle / period) + n_win) * npp
        if best is None or total < best[0]:
            best = (total, npp, t_set, settle)
        if w_max * period / npp <= _MIN_OMEGA_STEP or total > 4 * best[0]:
            break
        npp *= 2
    _, npp, t_set, settle = best
    notes: tuple[str, ...] = ()
    if npp > math.ceil(period / h_auto):
        notes = (f"step {period / npp:.3g} s below the accuracy step {h_auto:.3g} s:"
                 " fewer steps in total, as the highest modes then settle faster",)
    return _StepChoice(steps_per_period=npp, transient_s=t_set, settle_s=settle, notes=notes)


def _given_step(ctx: _HarmonicContext, step: float, h_auto: float, slope: float,
                max_steps: int) -> _StepChoice:
    """A step given by the caller: checked, rounded to whole steps per period."""
    if not (math.isfinite(step) and step > 0):
        raise DesignError(f"harmonic run: {step=}, expected a finite number > 0 [s]")
    freq_hz, period = ctx.freq_hz, ctx.period
    npp_user = period / step
    if npp_user < MIN_STEPS_PER_EXCITATION_PERIOD:
        raise SimulationError(
            f"step {step:.3g} s cannot resolve {freq_hz:g} Hz: {npp_user:.1f} steps per"
            f" period, need >= {MIN_STEPS_PER_EXCITATION_PERIOD} (use step <="
            f" {1.0 / (MIN_STEPS_PER_EXCITATION_PERIOD * freq_hz):.3g} s, or omit it; the automatic"
            f" step here is {h_auto:.3g} s)")
    check_run_length(npp_user, what=f"{freq_hz:g} Hz with step {step:.3g} s",
                     max_steps=max_steps, hint="use a larger step= or omit it")
    npp = math.ceil(npp_user - 1e-9)
    notes = []
    if abs(npp - npp_user) > 1e-9:
        notes.append(f"step rounded from {step:.6g} s to {period / npp:.6g} s for"
                     " a whole number of steps per period")
    if step > 1.5 * h_auto:
        err = 100 * (2 * math.pi * freq_hz * step) ** 2 / 12 * slope
        notes.append(f"step {step:.3g} s is above the accuracy step {h_auto:.3g} s;"
                     f" expected FRF deviation ≈ {err:.2g} %")
    t_set, settle = ctx.settle_for(npp)
    return _StepChoice(steps_per_period=npp, transient_s=t_set, settle_s=settle,
                       notes=tuple(notes))


def _window_periods(ctx: _HarmonicContext, choice: _StepChoice, n_win: int,
                    duration: float | None) -> int:
    """Periods in the analysis window: the minimum, or all that ``duration`` leaves."""
    if duration is None:
        return n_win
    period, settle = ctx.period, choice.settle_s
    need = settle + n_win * period
    if duration < need - 1e-12:
        raise SimulationError(
            f"duration {duration:g} s is too short for {ctx.freq_hz:g} Hz: the transient"
            f" needs {choice.transient_s:.3g} s to decay to {ctx.transient_tol:g} of the"
            " steady amplitude (modal damping at step"
            f" {period / choice.steps_per_period:.3g} s) plus a {n_win}-period window;"
            f" use >= {need:.3g} s or omit it")
    return int(math.floor((duration - settle) / period + 1e-9))


def _length_hint(ctx: _HarmonicContext, *, step_given: bool, duration_given: bool,
                 settle: float, n_win: int, step: float) -> str:
    """What to change when the planned run is longer than ``max_steps``."""
    f_max = float(ctx.modal.frequencies_hz.max())
    freq_hz = ctx.freq_hz
    if duration_given:
        advice = "use a shorter duration= or omit it"
    elif step_given:
        advice = "use a larger step= or omit it"
    elif freq_hz > f_max:
        advice = (f"{freq_hz:g} Hz is {freq_hz / f_max:.3g} x the highest natural frequency"
                  f" ({f_max:.1f} Hz) and needs >= {MIN_STEPS_PER_EXCITATION_PERIOD} steps per"
                  " period;"
                  " choose a lower frequency")
    else:  # the automatic plan itself is long: say what it consists of
        return (f"(settling {settle:.3g} s plus a {n_win}-period window at the accuracy"
                f" step {step:.3g} s) raise max_steps=")
    return f"{advice}, or raise max_steps="


def plan_harmonic(system: LinearSystem, freq_hz: float, *, step: float | None = None,
                  duration: float | None = None, step_tol: float = DEFAULT_STEP_TOL,
                  transient_tol: float = DEFAULT_TRANSIENT_TOL,
                  max_steps: int = DEFAULT_MAX_STEPS,
                  modal: ModalResult | None = None) -> HarmonicPlan:
    """Plan a harmonic TE run at ``freq_hz`` for an accurate FFT against the linear FRF.

    A step that cannot resolve the frequency, a duration too short for the transient to
    decay, or a run of more than ``max_steps`` steps is an error (raised here, before
    anything is integrated).

    Parameters
    ----------
    system : LinearSystem
        The design's linear system.
    freq_hz : float
        Excitation frequency [Hz], > 0.
    step : float, optional
        Time step [s]; default the automatic choice (module docstring).
    duration : float, optional
        Simulated time [s]; default settling plus the minimum window.
    step_tol : float
        Allowed frequency warp times FRF log-slope [-].
    transient_tol : float
        Residual transient over the steady amplitude at the window start [-].
    max_steps : int
        Largest admissible number of steps.
    modal : ModalResult, optional
        Modes of ``system``, if already computed.

    Returns
    -------
    HarmonicPlan
    """
    _check_harmonic_inputs(freq_hz, duration, max_steps)
    modal = modal or modal_analysis(system)
    ctx = _HarmonicContext(system, modal, freq_hz, transient_tol)
    slope = output_log_slope(system, freq_hz, modal=modal)
    w = 2 * math.pi * freq_hz
    h_auto = math.sqrt(12.0 * step_tol / max(slope, 1.0)) / w
    h_auto = min(h_auto, 1.0 / (MIN_STEPS_PER_EXCITATION_PERIOD * freq_hz))
    period = ctx.period
    n_win = max(_MIN_WINDOW_PERIODS, math.ceil(_MIN_WINDOW_S / period))
    choice = (_automatic_step(ctx, h_auto, n_win) if step is None
              else _given_step(ctx, step, h_auto, slope, max_steps))
    npp, settle = choice.steps_per_period, choice.settle_s
    h = period / npp
    n_win = _window_periods(ctx, choice, n_win, duration)
    steps = (round(settle / period) + n_win) * npp
    hint = _length_hint(ctx, step_given=step is not None, duration_given=duration is not None,
                        settle=settle, n_win=n_win, step=h)
    check_run_length(steps, what=f"{freq_hz:g} Hz", max_steps=max_steps, hint=hint)
    return HarmonicPlan(freq_hz=freq_hz, step=h, steps_per_period=npp, settle_s=settle,
                        window_periods=n_win, window_s=n_win * period,
                        duration_s=settle + n_win * period, log_slope=slope,
                        step_tol=step_tol, transient_tol=transient_tol, notes=choice.notes)
