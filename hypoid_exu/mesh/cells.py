"""The mesh coupling of many contact cells, eq. 30a: K_e = Σ_s k_s v_s v_sᵀ.

The paper writes the mesh coupling as a sum over the cells s of the contact area, each
with its stiffness k_s at the point R_s with the normal n_s, and then replaces the sum by
one effective point with a constant K_m (eq. 30a, "≅"). A loaded tooth contact analysis
gives the cells; this module assembles their sum on the 14 DOF of the linear model and
the single point it implies, so that the cost of the paper's approximation can be
measured (docs/ltca.md).

Every cell's mesh vector uses the body centroids and frames of one :class:`MeshVectors`
(the bodies do not move with the cells): v_s = {0, −h1_s, 0, h2_s} with
h_l,s = (n_s, R_l,s × n_s) in S_l, R_l,s the cell point from the centroid C_l.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..geometry.mesh_point import MeshPoint
from ..ltca.coupling import cell_matrix, cell_rows
from .vectors import MeshVectors

__all__ = ["CellCoupling", "cell_coupling", "cell_mesh_vectors", "implied_point"]


def cell_mesh_vectors(vectors: MeshVectors, points: NDArray[np.float64],
                      normals: NDArray[np.float64], *,
                      tooth_ratio: float | None = None) -> NDArray[np.float64]:
    """The 14-vectors v_s (rows) of cells at ``points`` with ``normals`` (S_f, (n, 3)).

    δ_s = v_s·q is the approach of cell s, in the sign of eq. 14 (docs/conventions.md).
    With ``tooth_ratio`` N₁/N₂ the pinion-spin entry of each cell is the kinematically
    consistent (N₁/N₂)·λ₂,s (as ``build_linear_system(spin_consistent=True)`` does for one
    point): a rigid rotation of the driveline at the tooth ratio compresses no cell.
    Cells spread over the flanks have lever-arm ratios λ₁,s/λ₂,s that scatter about
    N₁/N₂ (the flanks are eased off); with their own λ₁,s the rolling driveline would be
    held by a spurious torsional spring.

    Returns
    -------
    numpy.ndarray
        (n, 14) [-, m].
    """
    rows = cell_rows(points, normals, vectors.pinion_centroid_f, vectors.gear_centroid_f)
    out = np.zeros((rows.shape[0], 14))
    # the S_f rows in each body's frame S_l (a rotation keeps the cross products);
    # eq. 14: δ = h2·q2 − h1·q1, h_l = (n, R_l × n) in S_l
    for cols, part, frame in ((slice(1, 7), rows[:, 0:6], vectors.pinion_frame),
                              (slice(8, 14), rows[:, 6:12], vectors.gear_frame)):
        out[:, cols] = np.hstack([part[:, :3] @ frame, part[:, 3:] @ frame])
    out[:, 8:14] *= -1.0
    out[:, 1:7] *= -1.0
    if tooth_ratio is not None:
        c1, c2 = vectors.drive_cosines()
        # δ = h2·q2 − h1·q1: pinion entry −h1_wy = −(c2/c1)(N1/N2) h2_wy (eq. 14 signs)
        out[:, 5] = -(c2 / c1) * tooth_ratio * out[:, 12]
    return out


@dataclass(frozen=True, kw_only=True)
class CellCoupling:
    """Σ k_s v_s v_sᵀ of a set of cells and the one-point mesh it implies (SI).

    Attributes
    ----------
    matrix : numpy.ndarray
        (14, 14) mesh stiffness matrix of the cells, eq. 30a's left side [N/m, N, N m].
    stiffness : float
        Σ k_s: the mesh stiffness K_m of the cells [N/m].
    point : MeshPoint
        The implied effective point [m] and normal in S_f: the normal of the resultant
        Σ k_s n_s, the point on its line of action nearest the stiffness-weighted centroid
        of the cells.
    vectors : MeshVectors
        The bodies' centroids and frames the matrix is built on.
    mean_vector : numpy.ndarray
        (14,) v̄ = Σ k_s v_s / Σ k_s: the mesh force of the cells is
        Σ k_s (v_s·q + ε) = K_m (v̄·q + ε) for a TE ε common to all cells, so v̄ is the
        excitation and mesh-force vector of the cell model [-, m].
    single_point_matrix : numpy.ndarray
        (14, 14) K_m v vᵀ at the implied point: eq. 30a's right side.
    relative_difference : float
        ‖matrix − single_point_matrix‖_F / ‖matrix‖_F [-]: 0 when one point represents
        the cells exactly.  The entries mix N/m, N and N m, so the norm is led by the
        translations; the shift of the modes (linear module) is the physical measure.
    n_cells : int
        Number of cells with k_s > 0.
    """

    matrix: NDArray[np.float64]
    stiffness: float
    point: MeshPoint
    vectors: MeshVectors
    mean_vector: NDArray[np.float64]
    single_point_matrix: NDArray[np.float64]
    relative_difference: float
    n_cells: int


def implied_point(points: NDArray[np.float64], normals: NDArray[np.float64],
                   k: NDArray[np.float64]) -> MeshPoint:
    """The one point and normal that cells (n, 3) with stiffnesses k (n,) imply: the
    normal of the resultant Σ k_s n_s, the point on its line of action (the central axis
    of the cells' force system per unit approach) nearest their stiffness-weighted
    centroid."""
    force = k @ normals  # resultant per unit approach
    norm = float(np.linalg.norm(force))
    if norm < 1e-12 * float(k.sum()):
        raise DesignError("cell_coupling: the cell normals cancel out; no effective normal")
    unit = force / norm
    moment = k @ np.cross(points, normals)
    on_axis = np.cross(force, moment) / norm**2  # the central axis' point nearest O_f
    centroid = (k @ points) / k.sum()
    point = on_axis + np.dot(centroid - on_axis, unit) * unit
    return MeshPoint.from_values(point, unit)


def cell_coupling(vectors: MeshVectors, points: NDArray[np.float64],
                  normals: NDArray[np.float64], stiffness: NDArray[np.float64], *,
                  tooth_ratio: float | None = None) -> CellCoupling:
    """Assemble eq. 30a over cells and compare it with its single-point form.

    Parameters
    ----------
    vectors : MeshVectors
        Centroids and frames of the bodies (those of the design's mean mesh point).
    points, normals : numpy.ndarray
        (n, 3) cell points [m] and unit normals in S_f.
    stiffness : numpy.ndarray
        (n,) k_s [N/m] ≥ 0 (cells out of contact carry 0). For a cycle mean, pass the
        cells of every roll position with k_s divided by the number of positions.
    tooth_ratio : float, optional
        N₁/N₂: spin-consistent cells (:func:`cell_mesh_vectors`); the implied point's
        vector is made consistent the same way.

    Returns
    -------
    CellCoupling
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    k = np.asarray(stiffness, dtype=float).reshape(-1)
    if not (p.shape[0] == n.shape[0] == k.shape[0]):
        raise DesignError(f"cell_coupling: {p.shape[0]} points, {n.shape[0]} normals and"
                          f" {k.shape[0]} stiffnesses; expected one of each per cell")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(n)) and np.all(np.isfinite(k))):
        raise DesignError("cell_coupling: expected finite cell points, normals and stiffnesses")
    if np.any(k < 0.0) or not np.any(k > 0.0):
        raise DesignError("cell_coupling: expected stiffnesses >= 0 [N/m] with at least one"
                          " cell in contact")
    if np.max(np.abs(np.linalg.norm(n, axis=1) - 1.0)) > 1e-6:
        raise DesignError("cell_coupling: expected unit normals")
    v = cell_mesh_vectors(vectors, p, n, tooth_ratio=tooth_ratio)
    matrix = cell_matrix(v, k)
    km = float(k.sum())
    point = implied_point(p, n, k)
    single = cell_mesh_vectors(vectors, point.position[None, :], point.normal[None, :],
                               tooth_ratio=tooth_ratio)[0]
    single_matrix = km * np.outer(single, single)
    diff = float(np.linalg.norm(matrix - single_matrix) / np.linalg.norm(matrix))
    return CellCoupling(matrix=matrix, stiffness=km, point=point, vectors=vectors,
                        mean_vector=(k @ v) / km,
                        single_point_matrix=single_matrix, relative_difference=diff,
                        n_cells=int(np.count_nonzero(k)))
