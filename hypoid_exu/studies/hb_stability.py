"""Stability of a harmonic-balance solution: Floquet multipliers of the full driveline.

The variational equation of the 14-DOF system about the periodic state q*(t) is linear
with periodic coefficients.  In the elastic modal coordinates η (mass-normalised, modal
damping 2ζ_rω_r, the rigid mode left out: no mesh row moves it, its two multipliers are
exactly 1 and say nothing about the contact),

    δη̈ + 2ζωδη̇ + ω²δη = Σ_j p_j (κ_j(t) p_jᵀδη + d_j(t) p_jᵀδη̇),   p_j = Φᵀg_j

with κ_j = ∂F_nl,j/∂c and d_j = ∂F_nl,j/∂ċ sampled on the HB solution (K_m and C_m on an
open drive pair, 0 in contact; the coast row's −∂F/∂c while it is hit).  The monodromy
matrix is the product over one response period of the exact transition matrices
exp(A_i Δt) of the tangent sampled on twice the AFT's samples (piecewise constant);
equal tangents in a row share one transition matrix raised to their count.  The
eigenvalues μ of the monodromy are the Floquet multipliers: the solution is stable when
every |μ| < 1.  A real multiplier leaving through +1 is a fold, through −1 a period
doubling, a complex pair a Neimark–Sacker bifurcation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .hb import HBProblem, HBSolution

__all__ = ["FloquetResult", "Bifurcation", "floquet", "multiplier_kind", "STABILITY_TOL"]

#: a multiplier with |μ| above 1 + this is unstable
STABILITY_TOL = 1e-6
#: time samples of the tangent per response period, per AFT sample
_REFINE = 2
#: tangents closer than this fraction of K_m (C_m) share a transition matrix
_QUANTUM = 1e-3


@dataclass(frozen=True, kw_only=True)
class FloquetResult:
    """Floquet multipliers of one periodic state.

    Parameters
    ----------
    multipliers : numpy.ndarray
        (2·n_elastic,) complex multipliers, largest modulus first.
    stable : bool
        Every |μ| ≤ 1 + :data:`STABILITY_TOL`.
    """

    multipliers: NDArray[np.complex128]
    stable: bool

    @property
    def saddle(self) -> bool:
        """A real multiplier above 1: the middle branch between two folds, which a state
        leaves monotonically (a period doubling or Neimark-Sacker instability instead
        leaves a period-2 orbit or a torus close to the periodic one)."""
        mu = self.multipliers
        real = np.abs(mu.imag) <= 1e-8 * np.maximum(np.abs(mu), 1e-300)
        return bool(np.any(real & (mu.real > 1.0 + STABILITY_TOL)))

    @property
    def leading(self) -> complex:
        """The multiplier of largest modulus."""
        return complex(self.multipliers[0])

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the leading multiplier and its modulus."""
        m = self.leading
        return {"stable": self.stable, "saddle": self.saddle,
                "leading_multiplier": [m.real, m.imag], "leading_multiplier_abs": abs(m)}


def multiplier_kind(mu: complex) -> str:
    """The bifurcation a multiplier leaving the unit circle at ``mu`` means: "fold"
    (through +1), "period doubling" (through −1) or "Neimark-Sacker" (a complex pair)."""
    ang = abs(np.angle(mu))
    if ang < 0.05 or abs(mu.imag) < 1e-6 and mu.real > 0.0:
        return "fold"
    if np.pi - ang < 0.05 or abs(mu.imag) < 1e-6 and mu.real < 0.0:
        return "period doubling"
    return "Neimark-Sacker"


def floquet(problem: HBProblem, solution: HBSolution) -> FloquetResult:
    """Floquet multipliers of ``solution`` (a state of ``problem``) by the monodromy of the
    sampled variational equation over one response period ν/f.

    Parameters
    ----------
    problem : HBProblem
        The problem the solution solves.
    solution : HBSolution
        The periodic state.

    Returns
    -------
    FloquetResult
    """
    mod = problem.modal
    r0 = mod.n_rigid
    wr, zr = mod.omega[r0:], mod.damping_ratio[r0:]
    p = problem.vectors @ mod.modes[:, r0:]  # (n_rows, n_el)
    n = wr.size
    c, cd = problem.fine_series(solution.coefficients, solution.freq_hz, _REFINE)
    _, kt, dt = problem.row_forces(c, cd)
    km, cm = problem.system.mesh_stiffness, problem.system.mesh_damping
    lin = np.zeros((problem.n_rows, 1))
    lin[0] = 1.0
    knl, dnl = lin * km - kt, lin * cm - dt  # ∂F_nl/∂c, ∂F_nl/∂ċ (n_rows, M)
    m = c.shape[1]
    period = 2.0 * np.pi / problem.response_omega(solution.freq_hz)
    h = period / m
    keys = np.vstack([np.round(knl / km / _QUANTUM),
                      np.round(dnl / (cm if cm > 0.0 else 1.0) / _QUANTUM)]).astype(np.int64)
    starts = np.flatnonzero(np.concatenate([[True], np.any(keys[:, 1:] != keys[:, :-1],
                                                           axis=0)]))
    lengths = np.diff(np.concatenate([starts, [m]]))
    a0 = np.zeros((2 * n, 2 * n))
    a0[:n, n:] = np.eye(n)
    a0[n:, :n] = -np.diag(wr ** 2)
    a0[n:, n:] = -np.diag(2.0 * zr * wr)
    pp = np.einsum("ri,rj->rij", p, p)
    # one sample's transition matrix per run, by a Taylor series of exp(A h): ‖A h‖ is
    # below 0.01 (the highest mode times a few hundredths of its period), so the
    # 6th-order series is exact to rounding
    a = np.repeat(a0[None], starts.size, axis=0)
    a[:, n:, :n] += np.einsum("rk,rij->kij", knl[:, starts], pp)
    a[:, n:, n:] += np.einsum("rk,rij->kij", dnl[:, starts], pp)
    a *= h
    e = np.eye(2 * n)[None] + a
    term = a
    for order in range(2, 7):
        term = term @ a / order
        e = e + term
    for k in np.flatnonzero(lengths > 1):
        e[k] = np.linalg.matrix_power(e[k], int(lengths[k]))
    while e.shape[0] > 1:  # the product in time order, pairwise (later on the left)
        if e.shape[0] % 2:
            e = np.concatenate([e, np.eye(2 * n)[None]])
        e = e[1::2] @ e[0::2]
    mono = e[0]
    mu = np.linalg.eigvals(mono)
    mu = mu[np.argsort(-np.abs(mu))]
    return FloquetResult(multipliers=mu.astype(np.complex128),
                         stable=bool(np.abs(mu[0]) <= 1.0 + STABILITY_TOL))


@dataclass(frozen=True, kw_only=True)
class Bifurcation:
    """An event on the curve: kind, frequency [Hz], the multiplier that shows it."""

    kind: str
    value: float
    multiplier: complex | None
    segment: int

    def to_dict(self) -> dict[str, Any]:
        m = self.multiplier
        return {"kind": self.kind, "value": self.value, "segment": self.segment,
                "multiplier": None if m is None else [m.real, m.imag],
                "multiplier_abs": None if m is None else abs(m)}
