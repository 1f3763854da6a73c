"""Frames and elementary rotations of the TCA (docs/tca.md, "Frames").

* S_f (Table 2 frame): pinion axis +y_f through O_f, gear axis parallel to x_f through
  (0, 0, +E), pinion offset below the gear axis (assumption T1 of docs/tca.md).
* Appendix A is written in a machine-aligned frame ("frame A"): r_f = P_AT r_A with
  P_AT = [[0,0,1],[1,0,0],[0,1,0]].
* Drive senses: pinion about −y_f by φ1′, gear about −x_f by φ2′.

All matrices are 3×3 rotations (numpy arrays); translations are carried separately.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "P_AT",
    "R_GEAR_0",
    "rot_x",
    "rxyz_rate_matrix",
    "rot_y",
    "rot_z",
    "pinion_to_fixed",
    "gear_to_fixed",
]

#: frame A -> S_f: x_A -> y_f, y_A -> z_f, z_A -> x_f (Appendix A's axes to Table 2's)
P_AT: NDArray[np.float64] = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])

#: S_2 -> S_f at φ2′ = 0: x_2 -> +y_f, y_2 -> −z_f, z_2 -> −x_f (the gear axis z_2 is −x_f)
R_GEAR_0: NDArray[np.float64] = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def rot_x(a: float) -> NDArray[np.float64]:
    """Right-handed rotation about x.

    Parameters
    ----------
    a : float
        Angle [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        The rotation matrix [-].
    """
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> NDArray[np.float64]:
    """Right-handed rotation about y.

    Parameters
    ----------
    a : float
        Angle [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        The rotation matrix [-].
    """
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> NDArray[np.float64]:
    """Right-handed rotation about z.

    Parameters
    ----------
    a : float
        Angle [rad].

    Returns
    -------
    ndarray, shape (3, 3)
        The rotation matrix [-].
    """
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rxyz_rate_matrix(psi: NDArray[np.float64]) -> NDArray[np.float64]:
    """G(ψ) with global ω = G ψ̇ for A = R_x R_y R_z (independent of ψ2).

    Parameters
    ----------
    psi : numpy.ndarray
        Tait–Bryan angles ψ (3,) [rad].

    Returns
    -------
    numpy.ndarray
        G, 3×3 [-].
    """
    rx, ry = rot_x(psi[0]), rot_y(psi[1])
    return np.column_stack([[1.0, 0.0, 0.0], rx @ [0.0, 1.0, 0.0], rx @ ry @ [0.0, 0.0, 1.0]])


def pinion_to_fixed(phi1: float) -> NDArray[np.float64]:
    """Rotation part of M_f1(φ1′) = Trans(0, H1, 0)·Rot_y(−φ1′)·P_AT: S_1 -> S_f.

    Parameters
    ----------
    phi1 : float
        Pinion roll φ1′ [rad], drive sense (about −y_f).

    Returns
    -------
    ndarray, shape (3, 3)
        Columns = the S_1 axes in S_f [-].
    """
    return rot_y(-phi1) @ P_AT


def gear_to_fixed(phi2: float) -> NDArray[np.float64]:
    """Rotation part of M_f2(φ2′) = Trans(0, 0, E)·Rot_x(−φ2′)·R_0: S_2 -> S_f.

    Parameters
    ----------
    phi2 : float
        Gear roll φ2′ [rad], drive sense (about −x_f).

    Returns
    -------
    ndarray, shape (3, 3)
        Columns = the S_2 axes in S_f [-].
    """
    return rot_x(-phi2) @ R_GEAR_0
