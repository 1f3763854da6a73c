"""Frames and the coordinate mapping between the Exudyn model and the 14 paper DOFs.

Pure numpy (no exudyn import).  Conventions (docs/conventions.md, docs/exudyn.md):

* Exudyn global frame = S_f rotated by Q = R_y(−π/2): x_f → z, y_f → y, z_f → −x, so
  that the pinion axis is global y and the gear axis global z (no spin axis along x).
* Each body's Exudyn local frame is the paper frame S_l cyclically relabelled,
  (x', y', z') = (Z_l, X_l, Y_l): the paper's rotation axis Y_l becomes local z', and
  the spin is the third Tait–Bryan angle ψ2 of an Rxyz node.  The body rotation matrix
  is A_l = Q Λ_l P with P = [e3, e1, e2].
* An Rxyz node's coordinates are (u_x, u_y, u_z, Δψ0, Δψ1, Δψ2): global displacement
  and angle increments; global small rotation θ = G(ψ_ref) Δψ with the rate matrix G.
  In the paper's body frame: u_l = Λ_lᵀQᵀu, w_l = Λ_lᵀQᵀ G Δψ.  With ψ1_ref = 0 the
  paper's w_y equals Δψ2 exactly.
* Model coordinate order (14): w_E, pinion node (6), w_o, gear node (6) — the same
  block layout as ``hypoid_exu.linear.DOF_LABELS``.  q_paper = T q_model.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..geometry.frames import rot_x, rot_y, rot_z, rxyz_rate_matrix
from ..mesh.vectors import MeshVectors

__all__ = [
    "GLOBAL_FROM_SF",
    "LOCAL_FROM_PAPER",
    "MODEL_COORDINATE_LABELS",
    "body_rotation_matrix",
    "rxyz_angles",
    "rxyz_rate_matrix",
    "node_to_paper_block",
    "paper_from_model_matrix",
    "mesh_vector_model",
]

#: Q: vectors in S_f -> Exudyn global components
GLOBAL_FROM_SF: NDArray[np.float64] = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0],
                                                [1.0, 0.0, 0.0]])
#: P: columns are the Exudyn local axes (x', y', z') in paper body axes (X, Y, Z)
LOCAL_FROM_PAPER: NDArray[np.float64] = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0],
                                                  [1.0, 0.0, 0.0]])

MODEL_COORDINATE_LABELS: tuple[str, ...] = (
    "engine", "pinion_ux", "pinion_uy", "pinion_uz", "pinion_psi0", "pinion_psi1",
    "pinion_psi2", "load", "gear_ux", "gear_uy", "gear_uz", "gear_psi0", "gear_psi1",
    "gear_psi2",
)


def body_rotation_matrix(paper_frame: NDArray[np.float64]) -> NDArray[np.float64]:
    """A_l = Q Λ_l P: Exudyn local axes of a body in Exudyn global components.

    Parameters
    ----------
    paper_frame : numpy.ndarray
        Λ_l, 3×3: the body's paper frame S_l in S_f [-].

    Returns
    -------
    numpy.ndarray
        A_l, 3×3 [-].
    """
    return GLOBAL_FROM_SF @ paper_frame @ LOCAL_FROM_PAPER


def rxyz_angles(rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    """Tait–Bryan angles ψ with A = R_x(ψ0) R_y(ψ1) R_z(ψ2).

    Parameters
    ----------
    rotation : numpy.ndarray
        A, 3×3 rotation matrix [-], not gimbal-locked.

    Returns
    -------
    numpy.ndarray
        ψ (3,) [rad].
    """
    a = np.asarray(rotation, float)
    psi1 = np.arcsin(np.clip(a[0, 2], -1.0, 1.0))
    psi0 = np.arctan2(-a[1, 2], a[2, 2])
    psi2 = np.arctan2(-a[0, 1], a[0, 0])
    out = np.array([psi0, psi1, psi2])
    if not np.allclose(rot_x(psi0) @ rot_y(psi1) @ rot_z(psi2), a, atol=1e-12):
        raise ValueError("rxyz_angles: matrix is not a rotation or is gimbal-locked")
    return out


def node_to_paper_block(paper_frame: NDArray[np.float64]) -> NDArray[np.float64]:
    """6×6 map from Rxyz node coordinates to the paper's (x, y, z, w_x, w_y, w_z) in S_l.

    Parameters
    ----------
    paper_frame : numpy.ndarray
        Λ_l, 3×3: the body's paper frame S_l in S_f [-].

    Returns
    -------
    numpy.ndarray
        6×6 [-] (block-diagonal: translations, small rotations).
    """
    a = body_rotation_matrix(paper_frame)
    g = rxyz_rate_matrix(rxyz_angles(a))
    lt = paper_frame.T @ GLOBAL_FROM_SF.T
    out = np.zeros((6, 6))
    out[:3, :3] = lt
    out[3:, 3:] = lt @ g
    return out


def paper_from_model_matrix(mv: MeshVectors) -> NDArray[np.float64]:
    """T (14×14): q_paper = T q_model (model order :data:`MODEL_COORDINATE_LABELS`).

    Parameters
    ----------
    mv : MeshVectors
        The mesh geometry (body frames).

    Returns
    -------
    numpy.ndarray
        T, 14×14 [-].
    """
    t = np.zeros((14, 14))
    t[0, 0] = 1.0  # engine rotation about the pinion axis = ψ2 direction
    t[1:7, 1:7] = node_to_paper_block(mv.pinion_frame)
    t[7, 7] = 1.0
    t[8:14, 8:14] = node_to_paper_block(mv.gear_frame)
    return t


def mesh_vector_model(mv: MeshVectors) -> NDArray[np.float64]:
    """b (12,): δ = b·[q_pinion_node, q_gear_node], i.e. Tᵀv restricted to the nodes.

    Parameters
    ----------
    mv : MeshVectors
        The mesh geometry.

    Returns
    -------
    numpy.ndarray
        b (12,) [-] for displacements, [m] for angles.
    """
    t = paper_from_model_matrix(mv)
    b14 = t.T @ mv.v
    return np.concatenate((b14[1:7], b14[8:14]))
