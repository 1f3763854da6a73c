"""The cells' mesh coupling of eq. 30a: one row h_s per contact cell, Σ_s k_s h_sᵀh_s.

Both the loaded contact's own matrices (:class:`.result.LoadedRoll`) and the linear
module's cell coupling (:mod:`hypoid_exu.mesh.cells`) are built on these rows.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["cell_matrix", "cell_rows"]


def cell_rows(points: NDArray[np.float64], normals: NDArray[np.float64],
              centre1: NDArray[np.float64], centre2: NDArray[np.float64]
              ) -> NDArray[np.float64]:
    """h_s (n, 12) of cells at ``points`` with ``normals`` (S_f, (n, 3)) on the small
    motions (u1, θ1, u2, θ2) of the pinion and gear bodies in S_f, centred at ``centre1``
    and ``centre2``: h_s = (n_s, (r_s − c1) × n_s, −n_s, −(r_s − c2) × n_s) [-, m].
    h_s·q is the approach of cell s (pinion flank into the gear)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    return np.hstack([n, np.cross(p - np.asarray(centre1, float), n), -n,
                      -np.cross(p - np.asarray(centre2, float), n)])


def cell_matrix(rows: NDArray[np.float64], stiffness: NDArray[np.float64]
                ) -> NDArray[np.float64]:
    """Σ_s k_s h_sᵀh_s of cell rows (n, m) with stiffnesses k_s (n,) [N/m]: (m, m)."""
    h = np.asarray(rows, float)
    return np.asarray((h * np.asarray(stiffness, float)[:, None]).T @ h, float)
