"""Exudyn's own linearization of a built model, mapped to the 14 paper coordinates.

``mbs.ComputeLinearizedSystem()`` gives M, K, D on the ODE2 coordinates; they are
reordered to the model order (:data:`.frames.MODEL_COORDINATE_LABELS`) and transformed
with q_paper = T q_model: A_paper = T⁻ᵀ A_model T⁻¹.  ``mbs.ComputeODE2Eigenvalues``
gives the undamped eigenfrequencies (invariant under the mapping).
"""

from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from .model import ExudynModel

__all__ = ["LinearizedModel", "linearize"]


@dataclass(frozen=True, kw_only=True)
class LinearizedModel:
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
        (14,) undamped eigenfrequencies from ``ComputeODE2Eigenvalues`` [Hz], ascending.
    n_rigid : int
        Number of rigid-body modes among them.
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    frequencies_hz: NDArray[np.float64]
    n_rigid: int = 1


def linearize(model: ExudynModel) -> LinearizedModel:
    """Linearize ``model`` about its reference configuration (zero mean speed).

    Parameters
    ----------
    model : ExudynModel
        A built model.

    Returns
    -------
    LinearizedModel
        M, K, D in the paper's coordinates and the eigenfrequencies [Hz].
    """
    mbs = model.mbs
    try:
        m, k, d = mbs.ComputeLinearizedSystem()
        f, _ = mbs.ComputeODE2Eigenvalues(convert2Frequencies=True)
    except exu.ExudynError as exc:
        raise SimulationError(f"Exudyn linearization failed: {exc}") from None
    idx = model.model_coordinate_indices()
    ti = np.linalg.inv(model.handles.paper_from_model)

    def to_paper(a) -> NDArray[np.float64]:
        a = np.asarray(a, float)[np.ix_(idx, idx)]
        return ti.T @ a @ ti

    return LinearizedModel(mass=to_paper(m), stiffness=to_paper(k), damping=to_paper(d),
                           frequencies_hz=np.sort(np.asarray(f, float)))
