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
  velocity at t = 0), decaying as exp(−ξ_r ω_r t).  The settling time is the first t at
  which the summed transient contribution to each compared output is below
  ``transient_tol`` times that output's steady amplitude.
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

__all__ = ["HarmonicPlan", "plan_harmonic", "output_log_slope", "settling_time",
           "decay_settling_time", "DEFAULT_STEP_TOL", "DEFAULT_TRANSIENT_TOL"]

DEFAULT_STEP_TOL = 2e-3  # allowed Δ·slope: ≈0.2 % amplitude / 0.1° phase (acceptance 1 %/2°)
DEFAULT_TRANSIENT_TOL = 1e-3  # residual transient / steady amplitude at the window start
_MIN_STEPS_PER_PERIOD = 20  # never fewer, whatever the slope (resolves the waveform)
_MIN_WINDOW_PERIODS = 20
_MIN_WINDOW_S = 0.02


def _outputs(system: LinearSystem, freq: NDArray[np.float64],
             modal: ModalResult) -> NDArray[np.complex128]:
    """Compared outputs per unit TE: F_δ, δ_d, pinion bearing x, y, z; (5, n_freq)."""
    frf = frequency_response(system, freq, modal=modal)
    return np.vstack([frf.mesh_force_per_te, frf.dte_per_te,
                      frf.bearing_force_per_te[1:4]])


def output_log_slope(system: LinearSystem, freq_hz: float, *,
                     modal: ModalResult | None = None) -> float:
    """max over the compared outputs of |d ln H / d ln ω| at ``freq_hz`` [-]."""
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
    d_m = system.mesh_stiffness + 1j * w * system.mesh_damping_coefficient
    # modal steady amplitude per unit ε: η̂_r = −D_m φ_rᵀv / (ω_r² − ω² + 2iξ_r ω ω_r)
    eta = -d_m * (phi.T @ system.v) / (wr**2 - w**2 + 2j * zr * w * wr)
    a = np.abs(eta) * np.maximum(1.0, w / wr)
    # output of a unit modal transient (at its own frequency ω_r)
    dmr = np.abs(system.mesh_stiffness + 1j * wr * system.mesh_damping_coefficient)
    vphi = np.abs(phi.T @ system.v)
    kb = system.support_stiffness_matrix
    dbr = np.abs(1 + 1j * wr * system.beta)
    out = np.vstack([dmr * vphi, vphi, np.abs(kb[1:4] @ phi) * dbr])  # (5, n_modes)
    return out * a[None, :], zr * wr, a


def settling_time(system: LinearSystem, freq_hz: float, *, transient_tol: float =
                  DEFAULT_TRANSIENT_TOL, modal: ModalResult | None = None) -> float:
    """Time [s] after which the free transient from rest is below ``transient_tol``."""
    modal = modal or modal_analysis(system)
    bound, sigma, _ = _modal_transient_bound(system, modal, freq_hz)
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


def decay_settling_time(modal: ModalResult, *, transient_tol: float =
                        DEFAULT_TRANSIENT_TOL) -> float:
    """ln(1/tol)/min_r(ξ_r ω_r) [s]: every elastic mode decays by ``transient_tol``."""
    r0 = modal.n_rigid
    sigma = modal.damping_ratio[r0:] * modal.omega[r0:]
    if np.any(sigma <= 0):
        raise SimulationError("settling time: an elastic mode has no damping")
    return float(math.log(1.0 / transient_tol) / sigma.min())


@dataclass(frozen=True, kw_only=True)
class HarmonicPlan:
    """Step, settling time and coherent analysis window of one harmonic run."""

    freq_hz: float  # [Hz]
    step: float  # [s], 1/(freq·steps_per_period)
    steps_per_period: int
    settle_s: float  # [s], start of the analysis window (whole periods)
    window_periods: int
    window_s: float  # [s]
    duration_s: float  # settle + window [s]
    log_slope: float  # |d ln H/d ln ω| used for the step [-]
    step_tol: float
    transient_tol: float
    notes: tuple[str, ...] = ()

    @property
    def steps(self) -> int:
        return int(round(self.duration_s / self.step))

    def to_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in (
            "freq_hz", "step", "steps_per_period", "settle_s", "window_periods", "window_s",
            "duration_s", "log_slope", "step_tol", "transient_tol")} | {
            "steps": self.steps, "notes": list(self.notes)}


def plan_harmonic(system: LinearSystem, freq_hz: float, *, step: float | None = None,
                  duration: float | None = None, step_tol: float = DEFAULT_STEP_TOL,
                  transient_tol: float = DEFAULT_TRANSIENT_TOL,
                  modal: ModalResult | None = None) -> HarmonicPlan:
    """Plan a harmonic TE run at ``freq_hz`` for an accurate FFT against the linear FRF.

    ``step``/``duration`` override the automatic choices; a step that cannot resolve
    the frequency or a duration too short for the transient to decay is an error.
    """
    if not (math.isfinite(freq_hz) and freq_hz > 0):
        raise DesignError(f"harmonic run: {freq_hz=}, expected > 0 [Hz]")
    modal = modal or modal_analysis(system)
    notes: list[str] = []
    slope = output_log_slope(system, freq_hz, modal=modal)
    w = 2 * math.pi * freq_hz
    h_auto = math.sqrt(12.0 * step_tol / max(slope, 1.0)) / w
    h_auto = min(h_auto, 1.0 / (_MIN_STEPS_PER_PERIOD * freq_hz))
    if step is None:
        npp = math.ceil(1.0 / (freq_hz * h_auto))
    else:
        if not (math.isfinite(step) and step > 0):
            raise DesignError(f"harmonic run: {step=}, expected > 0 [s]")
        npp_user = 1.0 / (freq_hz * step)
        if npp_user < _MIN_STEPS_PER_PERIOD:
            raise SimulationError(
                f"step {step:.3g} s cannot resolve {freq_hz:g} Hz: {npp_user:.1f} steps per"
                f" period, need >= {_MIN_STEPS_PER_PERIOD} (use step <="
                f" {1.0 / (_MIN_STEPS_PER_PERIOD * freq_hz):.3g} s, or omit it; the automatic"
                f" step here is {h_auto:.3g} s)")
        npp = math.ceil(npp_user - 1e-9)
        if abs(npp - npp_user) > 1e-9:
            notes.append(f"step rounded from {step:.6g} s to {1 / (freq_hz * npp):.6g} s for"
                         " a whole number of steps per period")
        if step > 1.5 * h_auto:
            err = 100 * (w * step) ** 2 / 12 * slope
            notes.append(f"step {step:.3g} s is above the accuracy step {h_auto:.3g} s;"
                         f" expected FRF deviation ≈ {err:.2g} %")
    h = 1.0 / (freq_hz * npp)
    period = 1.0 / freq_hz
    n_win = max(_MIN_WINDOW_PERIODS, math.ceil(_MIN_WINDOW_S / period))
    t_set = settling_time(system, freq_hz, transient_tol=transient_tol, modal=modal)
    settle = math.ceil(t_set / period - 1e-9) * period
    if duration is not None:
        need = settle + n_win * period
        if duration < need - 1e-12:
            raise SimulationError(
                f"duration {duration:g} s is too short for {freq_hz:g} Hz: the transient needs"
                f" {t_set:.3g} s to decay to {transient_tol:g} of the steady amplitude (modal"
                f" damping) plus a {n_win}-period window; use >= {need:.3g} s or omit it")
        n_win = int(math.floor((duration - settle) / period + 1e-9))
    return HarmonicPlan(freq_hz=freq_hz, step=h, steps_per_period=npp, settle_s=settle,
                        window_periods=n_win, window_s=n_win * period,
                        duration_s=settle + n_win * period, log_slope=slope,
                        step_tol=step_tol, transient_tol=transient_tol, notes=tuple(notes))
