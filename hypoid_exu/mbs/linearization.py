"""Exudyn's own linearization of a built model, mapped to the 14 paper coordinates.

``mbs.ComputeLinearizedSystem()`` gives M, K, D on the ODE2 coordinates; they are
reordered to the model order (:data:`.frames.MODEL_COORDINATE_LABELS`) and transformed
with q_paper = T q_model: A_paper = T⁻ᵀ A_model T⁻¹.  ``mbs.ComputeODE2Eigenvalues``
gives the undamped eigenfrequencies (invariant under the mapping) and, in first-order
form with D, the complex eigenvalues.

Exudyn linearizes about the initial configuration of the system, velocities included.
With ``at_speed=True`` that is the model's own initial state (every body at its spin
speed, :func:`~hypoid_exu.mbs.model.quasi_static_state`): D then holds the gyroscopic
terms of the spinning bodies (Exudyn's derivative of the rigid bodies' quadratic velocity
terms), besides the element damping.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import exudyn as exu
import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from ..results import Axes, Result
from .model import ExudynModel
from .simulation import _set_initial_state

__all__ = ["LinearizedModel", "linearize"]


@dataclass(frozen=True, kw_only=True)
class LinearizedModel(Result):
    """M, K, D of the Exudyn model in the paper's physical coordinates (DOF_LABELS).

    Parameters
    ----------
    mass : numpy.ndarray
        M (14×14) [kg, kg m²].
    stiffness : numpy.ndarray
        K (14×14) [N/m, N m/rad, N/rad].
    damping : numpy.ndarray
        D (14×14) [N s/m, ...].
    frequencies_hz : numpy.ndarray
        (14,) undamped eigenfrequencies from ``ComputeODE2Eigenvalues`` of M and K alone
        [Hz], ascending.
    eigenvalues : numpy.ndarray
        (14,) complex eigenvalues λ of M, D, K from ``ComputeODE2Eigenvalues`` in
        first-order form [rad/s]: one of each pair, Im λ >= 0, ascending in Im λ (with D
        the element damping and, at speed, the gyroscopic terms).
    n_rigid : int
        Number of rigid-body modes among them.
    at_speed : bool
        True when linearized about the spinning initial state.
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    frequencies_hz: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    n_rigid: int = 1
    at_speed: bool = False

    @property
    def damped_frequencies_hz(self) -> NDArray[np.float64]:
        """(14,) |Im λ|/2π of :attr:`eigenvalues` [Hz], ascending."""
        return np.abs(self.eigenvalues.imag) / (2.0 * np.pi)

    def to_dict(self) -> dict[str, Any]:
        """Eigenfrequencies [Hz] undamped and damped, the rigid modes, the state."""
        return {"frequencies_hz": self.frequencies_hz.tolist(),
                "damped_frequencies_hz": self.damped_frequencies_hz.tolist(),
                "n_rigid": self.n_rigid, "at_speed": self.at_speed}

    def plot(self, ax: Axes | None = None) -> Axes:
        """Undamped and damped eigenfrequencies of Exudyn's linearization."""
        from ..plotting.results import plot_linearized

        return plot_linearized(self, ax=ax)


def linearize(model: ExudynModel, *, at_speed: bool = False) -> LinearizedModel:
    """Linearize ``model`` about its reference configuration or its spinning state.

    Parameters
    ----------
    model : ExudynModel
        A built model.
    at_speed : bool
        False (default): about the system's initial configuration as built (the reference
        configuration, at rest).  True: about the model's initial state
        (:attr:`ExudynModel.initial_state`: the quasi-static loaded state with every body
        at its spin speed), which is written into the system's initial configuration;
        D then holds the gyroscopic terms.

    Returns
    -------
    LinearizedModel
        M, K, D in the paper's coordinates, the undamped eigenfrequencies [Hz] and the
        complex eigenvalues with D [rad/s].
    """
    mbs = model.mbs
    if at_speed:
        _set_initial_state(model)
    try:
        m, k, d = mbs.ComputeLinearizedSystem()
        f, _ = mbs.ComputeODE2Eigenvalues(convert2Frequencies=True)
        lam, _ = mbs.ComputeODE2Eigenvalues(computeComplexEigenvalues=True,
                                            useAbsoluteValues=False)
    except exu.ExudynError as exc:
        raise SimulationError(f"Exudyn linearization failed: {exc}") from None
    lam = np.asarray(lam, complex)
    # one of each conjugate pair: the upper half by Im λ (the rigid mode's double zero
    # counts once whatever the signs of its round-off)
    upper = lam[np.argsort(lam.imag, kind="stable")][lam.size // 2:]
    idx = model.model_coordinate_indices()
    ti = np.linalg.inv(model.handles.paper_from_model)

    def to_paper(a) -> NDArray[np.float64]:
        a = np.asarray(a, float)[np.ix_(idx, idx)]
        return ti.T @ a @ ti

    return LinearizedModel(mass=to_paper(m), stiffness=to_paper(k), damping=to_paper(d),
                           frequencies_hz=np.sort(np.asarray(f, float)),
                           eigenvalues=upper, at_speed=at_speed)
