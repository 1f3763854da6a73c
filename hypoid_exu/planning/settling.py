"""Step accuracy and settling of a run, from the linear model: the log-slope of the
compared outputs, the decay rate of each mode under the trapezoidal rule and the time the
transient from rest takes to fall below a tolerance (the package docstring tells why)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from ..linear.frf import frequency_response
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem

__all__ = ["output_log_slope", "settling_time", "decay_settling_time", "discrete_decay_rate",
           "DEFAULT_STEP_TOL", "DEFAULT_TRANSIENT_TOL", "MIN_STEPS_PER_EXCITATION_PERIOD"]

DEFAULT_STEP_TOL = 2e-3  # allowed Δ·slope: ≈0.2 % amplitude / 0.1° phase, well inside the
#: 1 % / 2° to which the time domain is compared with the FRF
DEFAULT_TRANSIENT_TOL = 1e-3  # residual transient / steady amplitude at the window start
#: fewest steps per period of the excitation (a harmonic TE, or the top line of a
#: multi-sine), whatever the slope: resolves the waveform the fixed-mesh runs compare with
#: the FRF.  Not the spinning runs' bound, which counts steps per mesh (tooth-pass) period
#: for the order spectrum (:data:`hypoid_exu.studies.spinning.MIN_STEPS_PER_MESH_PERIOD`).
MIN_STEPS_PER_EXCITATION_PERIOD = 20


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
