"""Floquet stability of a periodic state of the spinning driveline.

The variation δx about the harmonic-balance state obeys the linear periodic equations

    M δẍ + (C + G(Ω) + D_t(t)) δẋ + (K + K_t(t)) δx = 0

with K_t, D_t the mesh kernel's tangent along the periodic state (sampled at the AFT's
times, held constant over each sample interval).  The monodromy matrix of one period is
the product of the exact transition matrices exp(A_n Δt) of the first-order form
(``scipy.linalg.expm``); its eigenvalues are the Floquet multipliers, stable when all lie
inside the unit circle.  The variation is taken on the 13 coordinates M-orthogonal to the
rigid spin (δx = P y, Pᵀ M u = 0, Galerkin): the speed is held.  With the rigid spin
free, a change of speed changes the mesh period and grows secularly (a Jordan pair of
multipliers at 1, which the piecewise-constant tangent splits by ~1e-3 and which would
hide a real multiplier near 1); the governor that holds the speed in the time domain
acts at about 1 Hz, far below the mesh frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from .hb import _fourier_basis
from .hb_spinning import _NODES, SpinningHBPoint, SpinningHBSystem

__all__ = ["SpinningFloquet", "spinning_floquet", "STABILITY_TOL"]

#: |μ| above 1 + this is unstable
STABILITY_TOL = 1e-6


@dataclass(frozen=True, kw_only=True)
class SpinningFloquet:
    """Floquet multipliers of one periodic state.

    Parameters
    ----------
    multipliers : numpy.ndarray
        (26,) complex μ, by decreasing modulus [-].
    leading : complex
        The largest multiplier [-].
    stable : bool
        |leading| <= 1 + :data:`STABILITY_TOL`.
    """

    multipliers: NDArray[np.complex128]
    leading: complex
    stable: bool


def spinning_floquet(system: SpinningHBSystem, point: SpinningHBPoint, *,
                     samples: int | None = None) -> SpinningFloquet:
    """The Floquet multipliers of ``point`` (a state of :func:`~hypoid_exu.studies.
    hb_spinning.solve_spinning_hb` on ``system``) over its period ν·T_m, the tangent
    held over ``samples`` intervals of it (default 256 per mesh period and at least 8·H:
    TCA preset, contact law, 2000 rpm, the leading |μ| = 0.98909 against 0.98906 with
    2048)."""
    omega = point.speed_rpm * math.pi / 30.0
    w_b = system.pinion_teeth * omega / point.subharmonic
    n = samples if samples is not None else max(
        256 * point.subharmonic, 1 << math.ceil(math.log2(8 * point.harmonics_used)))
    period = 2.0 * math.pi / w_b
    t = period * np.arange(n) / n
    e, de = _fourier_basis(n, point.harmonics_used)
    u = system.rigid * omega
    q = t[:, None] * u[None, :] + e @ point.coefficients
    qd = u[None, :] + (de * w_b) @ point.coefficients
    basis = scipy.linalg.null_space((system.mass @ system.rigid)[None, :])  # (14, 13)
    nodes = basis[_NODES]
    m = basis.T @ system.mass @ basis
    minv = np.linalg.inv(m)
    k0 = basis.T @ system.stiffness @ basis
    c0 = basis.T @ (system.damping + omega * system.gyroscopic) @ basis
    r = basis.shape[1]
    a = np.zeros((2 * r, 2 * r))
    a[:r, r:] = np.eye(r)
    phi = np.eye(2 * r)
    dt = period / n
    for i in range(n):
        kt, dk = system.kernel.tangent(q[i, _NODES].tolist(), qd[i, _NODES].tolist(),
                                       float(t[i]))
        a[r:, :r] = -minv @ (k0 + nodes.T @ kt @ nodes)
        a[r:, r:] = -minv @ (c0 + nodes.T @ dk @ nodes)
        phi = scipy.linalg.expm(a * dt) @ phi
    mu = np.asarray(np.linalg.eigvals(phi), dtype=complex)
    mu = mu[np.argsort(-np.abs(mu))]
    lead = complex(mu[0])
    return SpinningFloquet(multipliers=mu, leading=lead,
                           stable=bool(abs(lead) <= 1.0 + STABILITY_TOL))
