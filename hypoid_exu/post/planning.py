"""Run planning from the linear model: time step, settling time, analysis window.

* **Step.** GA with ρ∞ = 1 is the trapezoidal rule, whose steady-state response to a
  harmonic force at ω equals the exact FRF at the warped frequency
  ω̃ = (2/h) tan(ωh/2), a relative shift Δ ≈ (ωh)²/12.  The resulting error of an output
  H is ≈ Δ·|d ln H / d ln ω| (amplitude and phase together), so the step is chosen from
  the local log-slope of the linear FRF of the compared outputs: (ωh)²/12 ≤ tol / slope.
  Near a lightly damped resonance the slope is ≈ 1/ξ_r, so the step follows the modal
  damping there.  The step is rounded down to a whole number of steps per period of the
  highest frequency (coherent sampling).
* **Settling.** From rest, every elastic mode r carries a free transient of modal
  amplitude ≤ |η̂_r| max(1, ω/ω_r) (it cancels the steady state's displacement and
  velocity at t = 0).  The settling time is the first t at which the summed transient
  contribution to each compared output is below ``transient_tol`` times that output's
  steady amplitude.  The transient decays as the *integrator* damps it, not as the
  continuous system does: the trapezoidal rule maps each modal pole s_r to
  z_r = (1 + s_r h/2)/(1 − s_r h/2), i.e. a decay rate σ̃_r(h) = −ln|z_r|/h
  (:func:`discrete_decay_rate`), which tends to ξ_r ω_r for ω_r h → 0 but to only
  ≈ 4ξ_r/(ω_r h²) for ω_r h ≫ 1 (an unresolved mode is hardly damped: at
  5 Hz with h = 3.45 ms the 3121 Hz mode loses 0.26 % per step).  Unresolved modes are
  still exact in the steady state (the warp acts on the excitation frequency only), so
  the step is not forced down to 1/ω_max; instead the planner tries the accuracy step
  and successive halvings down to ω_max h ≤ 1/2 and keeps the one with the fewest
  total steps (settling with σ̃_r(h) plus the window).
* **Run length.** A plan whose steps exceed ``max_steps`` (default
  :data:`DEFAULT_MAX_STEPS`) is refused before any integration, with the estimated
  steps and wall time and what to change.  The wall time depends on the mesh connector:
  about :data:`STEPS_PER_SECOND` steps/s for the linear fixed mesh with the symbolic
  connector, down to about :data:`STEPS_PER_SECOND_PYTHON` for the Python user functions
  of the spinning and contact meshes (docs/exudyn.md, benchmarks); a caller that knows
  its connector passes its rate, otherwise the message gives the range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError, SimulationError
from ..linear.frf import frequency_response
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem
from ..mesh.excitation import multisine_lines

__all__ = ["HarmonicPlan", "BroadbandPlan", "plan_harmonic", "plan_broadband",
           "output_log_slope", "settling_time", "decay_settling_time", "discrete_decay_rate",
           "check_run_length", "DEFAULT_STEP_TOL", "DEFAULT_TRANSIENT_TOL",
           "DEFAULT_MAX_STEPS", "STEPS_PER_SECOND", "STEPS_PER_SECOND_PYTHON",
           "run_time_estimate"]

DEFAULT_STEP_TOL = 2e-3  # allowed Δ·slope: ≈0.2 % amplitude / 0.1° phase, well inside the
#: 1 % / 2° to which the time domain is compared with the FRF
DEFAULT_TRANSIENT_TOL = 1e-3  # residual transient / steady amplitude at the window start
_MIN_STEPS_PER_PERIOD = 20  # never fewer, whatever the slope (resolves the waveform)
_MIN_WINDOW_PERIODS = 20
_MIN_WINDOW_S = 0.02
_MIN_OMEGA_STEP = 0.5  # step search stops once ω_max·h ≤ this (decay ≈ continuous there)
#: per run: ≈ 1 min of solver time at STEPS_PER_SECOND, ≈ 8 min at STEPS_PER_SECOND_PYTHON
DEFAULT_MAX_STEPS = 5_000_000
#: order of the measured solver speed (GA, modified Newton, sensors on; docs/exudyn.md) for
#: the run-time estimate in messages [steps/s]: the linear fixed mesh with the symbolic
#: connector (measured 9.6e4; with the Python TE function 6e4)
STEPS_PER_SECOND = 1e5
#: the same for the Python mesh user functions of the nonlinear meshes [steps/s]: the
#: contact law on the fixed mesh (measured 2.2e4), the spinning mesh (2.6e4 linear law,
#: 1.0e4-1.4e4 contact law on the TCA table)
STEPS_PER_SECOND_PYTHON = 1e4
_PEAK_STEP_TOL = 0.02  # broadband: allowed warp/ξ_r at each resonance in the band
# (measured 0.3 % at the peaks against the 3 % the broadband check allows)
_OVERSAMPLE = 2.5  # broadband: recorded samples per period of the highest line, at least


def _outputs(system: LinearSystem, freq: NDArray[np.float64],
             modal: ModalResult) -> NDArray[np.complex128]:
    """Compared outputs per unit TE: F_δ, δ_d, pinion bearing x, y, z; (5, n_freq)."""
    frf = frequency_response(system, freq, modal=modal)
    return np.vstack([frf.mesh_force_per_te, frf.dte_per_te,
                      frf.bearing_force_per_te[1:4]])


def output_log_slope(system: LinearSystem, freq_hz: float, *,
                     modal: ModalResult | None = None) -> float:
    """Largest log-slope |d ln H / d ln ω| of the compared outputs at ``freq_hz``.

    Parameters
    ----------
    system : LinearSystem
        The design's linear system.
    freq_hz : float
        Frequency [Hz].
    modal : ModalResult, optional
        Modes of ``system``, if already computed.

    Returns
    -------
    float
        The slope [-] (≈ 1/ξ_r next to a resonance).
    """
    modal = modal or modal_analysis(system)
    eps = 1e-5
    f = np.array([freq_hz * (1 - eps), freq_hz * (1 + eps)])
    y = _outputs(system, f, modal)
    slope = np.abs(np.log(y[:, 1] / y[:, 0])) / (2 * eps)
    return float(np.max(slope))


def _modal_transient_bound(system: LinearSystem, modal: ModalResult,
                           freq_hz: float) -> tuple[NDArray, NDArray, NDArray]:
    """Per mode: transient amplitude bound per unit TE on each output, decay rate σ_r."""
    r0 = modal.n_rigid
    phi, wr, zr = modal.modes[:, r0:], modal.omega[r0:], modal.damping_ratio[r0:]
    w = 2 * math.pi * freq_hz
    d_m = system.mesh_stiffness + 1j * w * system.mesh_damping
    # modal steady amplitude per unit ε: η̂_r = −D_m φ_rᵀv / (ω_r² − ω² + 2iξ_r ω ω_r)
    eta = -d_m * (phi.T @ system.v) / (wr**2 - w**2 + 2j * zr * w * wr)
    a = np.abs(eta) * np.maximum(1.0, w / wr)
    # output of a unit modal transient (at its own frequency ω_r)
    dmr = np.abs(system.mesh_stiffness + 1j * wr * system.mesh_damping)
    vphi = np.abs(phi.T @ system.v)
    kb = system.support_stiffness_matrix
    dbr = np.abs(1 + 1j * wr * system.beta)
    out = np.vstack([dmr * vphi, vphi, np.abs(kb[1:4] @ phi) * dbr])  # (5, n_modes)
    return out * a[None, :], zr * wr, a


def discrete_decay_rate(modal: ModalResult, step: float | None) -> NDArray[np.float64]:
    """Decay rate σ̃_r = −ln|z_r|/h [1/s] of each elastic mode under GA with ρ∞ = 1.

    GA with ρ∞ = 1 is the trapezoidal rule: a modal pole s_r = ω_r(−ξ_r ± √(ξ_r² − 1))
    becomes z_r = (1 + s_r h/2)/(1 − s_r h/2); the slower of the two roots is kept.
    Parameters
    ----------
    modal : ModalResult
        Modes and damping ratios.
    step : float or None
        Time step h [s]; None gives the continuous rate ξ_r ω_r.

    Returns
    -------
    numpy.ndarray
        σ̃_r [1/s], shape (n_modes − n_rigid,).
    """
    r0 = modal.n_rigid
    w, z = modal.omega[r0:], modal.damping_ratio[r0:]
    if step is None:
        return z * w
    root = np.sqrt(z.astype(complex) ** 2 - 1.0)
    s = w[:, None] * (-z[:, None] + np.array([1.0, -1.0])[None, :] * root[:, None])
    a, b = s.real * step / 2, s.imag * step / 2
    # ln|z| = ½[ln|1 + sh/2|² − ln|1 − sh/2|²], with log1p for ω h ≪ 1
    ln_z = 0.5 * (np.log1p(2 * a + a * a + b * b) - np.log1p(-2 * a + a * a + b * b))
    return -ln_z.max(axis=1) / step


def settling_time(system: LinearSystem, freq_hz: float, *, step: float | None = None,
                  transient_tol: float = DEFAULT_TRANSIENT_TOL,
                  modal: ModalResult | None = None) -> float:
    """Time [s] after which the free transient from rest is below ``transient_tol``.

    With ``step`` the modes decay at the trapezoidal rule's rate
    (:func:`discrete_decay_rate`); without it at the continuous ξ_r ω_r.

    Parameters
    ----------
    system : LinearSystem
        The design's linear system.
    freq_hz : float
        Excitation frequency [Hz].
    step : float, optional
        Time step [s].
    transient_tol : float
        Residual transient over the steady amplitude of each compared output [-].
    modal : ModalResult, optional
        Modes of ``system``, if already computed.

    Returns
    -------
    float
        Settling time [s].
    """
    modal = modal or modal_analysis(system)
    bound, _, _ = _modal_transient_bound(system, modal, freq_hz)
    sigma = discrete_decay_rate(modal, step)
    steady = np.abs(_outputs(system, np.array([freq_hz]), modal)[:, 0])
    if np.any(sigma <= 0):
        raise SimulationError("settling time: an elastic mode has no damping; the transient"
                              " never decays (set [damping] beta_s > 0)")

    def worst(t: float) -> float:
        return float(np.max((bound * np.exp(-sigma * t)).sum(axis=1) / steady))

    if worst(0.0) <= transient_tol:
        return 0.0
    lo, hi = 0.0, 1.0 / sigma.min()
    while worst(hi) > transient_tol:
        lo, hi = hi, 2 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if worst(mid) > transient_tol else (lo, mid)
    return hi


def decay_settling_time(modal: ModalResult, *, step: float | None = None,
                        transient_tol: float = DEFAULT_TRANSIENT_TOL) -> float:
    """ln(1/tol)/min_r σ̃_r [s]: every elastic mode decays by ``transient_tol``.

    Parameters
    ----------
    modal : ModalResult
        Modes and damping ratios.
    step : float, optional
        Time step [s]; σ̃_r is the trapezoidal rule's decay rate at it, or ξ_r ω_r
        without it.
    transient_tol : float
        Decay factor [-].

    Returns
    -------
    float
        Settling time [s].
    """
    sigma = discrete_decay_rate(modal, step)
    if np.any(sigma <= 0):
        raise SimulationError("settling time: an elastic mode has no damping")
    return float(math.log(1.0 / transient_tol) / sigma.min())


def _rough_time(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.0f} h"
    return f"{seconds / 86400:.0f} days"


def _check_max_steps(max_steps: int) -> None:
    if not (isinstance(max_steps, (int, np.integer)) and not isinstance(max_steps, bool)
            and max_steps >= 1):
        raise DesignError(f"{max_steps=}: expected a whole number >= 1 [steps]")


def run_time_estimate(steps: float, steps_per_second: float | None = None) -> str:
    """The rough wall time of ``steps`` solver steps, for messages.

    Parameters
    ----------
    steps : float
        Number of steps.
    steps_per_second : float, optional
        The solver speed of the run's connector [steps/s]; without it the range from
        :data:`STEPS_PER_SECOND` (symbolic linear mesh) to
        :data:`STEPS_PER_SECOND_PYTHON` (Python mesh user functions).

    Returns
    -------
    str
        E.g. ``"≈ 13 s at ~1e+04 steps/s"`` or ``"≈ 1 s to 13 s: ~1e+05 steps/s for the
        symbolic linear mesh, ~1e+04 for the Python mesh connector"``.
    """
    if steps_per_second is not None:
        if not (isinstance(steps_per_second, (int, float)) and math.isfinite(steps_per_second)
                and steps_per_second > 0):
            raise DesignError(f"{steps_per_second=}: expected a finite number > 0 [steps/s]")
        return f"≈ {_rough_time(steps / steps_per_second)} at ~{steps_per_second:.0e} steps/s"
    fast, slow = STEPS_PER_SECOND, STEPS_PER_SECOND_PYTHON
    return (f"≈ {_rough_time(steps / fast)} to {_rough_time(steps / slow)}: ~{fast:.0e}"
            f" steps/s for the symbolic linear mesh, ~{slow:.0e} for the Python mesh"
            " connector")


def check_run_length(steps: float, *, what: str, max_steps: int = DEFAULT_MAX_STEPS,
                     hint: str = "", steps_per_second: float | None = None) -> None:
    """Raise a one-line SimulationError when a planned run exceeds ``max_steps``.

    Parameters
    ----------
    steps : float
        Planned number of steps.
    what : str
        The run, for the message.
    max_steps : int
        Largest admissible number of steps.
    hint : str
        What to change, appended to the message (parameter names, e.g. ``step=``).
    steps_per_second : float, optional
        Solver speed of the run [steps/s] for the wall-time estimate, e.g.
        :data:`STEPS_PER_SECOND_PYTHON` for a spinning or contact mesh; default: the
        range of the connectors (:func:`run_time_estimate`).
    """
    _check_max_steps(max_steps)
    if steps > max_steps:
        raise SimulationError(
            f"{what}: the run needs {steps:.3g} steps"
            f" ({run_time_estimate(steps, steps_per_second)}), more than max_steps ="
            f" {max_steps:.3g}" + (f"; {hint}" if hint else ""))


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
    _check_max_steps(max_steps)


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
    if npp_user < _MIN_STEPS_PER_PERIOD:
        raise SimulationError(
            f"step {step:.3g} s cannot resolve {freq_hz:g} Hz: {npp_user:.1f} steps per"
            f" period, need >= {_MIN_STEPS_PER_PERIOD} (use step <="
            f" {1.0 / (_MIN_STEPS_PER_PERIOD * freq_hz):.3g} s, or omit it; the automatic"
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
                  f" ({f_max:.1f} Hz) and needs >= {_MIN_STEPS_PER_PERIOD} steps per period;"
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
    h_auto = min(h_auto, 1.0 / (_MIN_STEPS_PER_PERIOD * freq_hz))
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
    _check_max_steps(max_steps)
    return lo, hi


def _broadband_step(modal: ModalResult, f_max: float, f_top: float,
                    step: float | None) -> float:
    """The given step, or the one keeping the warp below _PEAK_STEP_TOL·ξ_r at each mode
    up to the band's end; either must resolve the top line with >= 20 steps [s]."""
    h_max = 1.0 / (_MIN_STEPS_PER_PERIOD * f_top)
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
