"""Node coordinates of the two gear bodies and the edge relief of a flank.

:class:`BodyCoordinates` maps one rigid-body node's 6 coordinates to the small
displacement and tilt in S_f and to the drive-sense roll (docs/nonlinear.md);
:func:`body_coordinates` builds it for an Rxyz node; :func:`edge_relief` is the steep
tip relief past a pair's roll range that the kernels and the loaded cycle share.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError

__all__ = ["EDGE_RELIEF_MAX", "EDGE_RELIEF_RATE", "EDGE_RELIEF_ROLL", "BodyCoordinates",
           "body_coordinates", "edge_relief"]

#: past the end of a pair's roll range (the blank edge under the "strict" rule, the end of
#: the table under "extend") the flank recedes like a steep tip relief: r = κ·u², u the
#: roll past the edge; 100 µm at 0.5° of roll, so a loaded pair unloads within a fraction
#: of a degree and the force stays a smooth gradient (edge contact is not modelled)
EDGE_RELIEF_ROLL = math.radians(0.5)  # [rad] roll over which the relief reaches 100 µm
EDGE_RELIEF_RATE = 100e-6 / EDGE_RELIEF_ROLL ** 2  # κ [m/rad^2]
EDGE_RELIEF_MAX = 1e-3  # [m] relief beyond which a pair is not evaluated


def edge_relief(x: float, lo: float, hi: float) -> tuple[float, float]:
    """(r [m], dr/dx [m/rad]) of the edge relief at roll x for the roll range [lo, hi]."""
    if x < lo:
        u = lo - x
        return EDGE_RELIEF_RATE * u * u, -2.0 * EDGE_RELIEF_RATE * u
    if x > hi:
        u = x - hi
        return EDGE_RELIEF_RATE * u * u, 2.0 * EDGE_RELIEF_RATE * u
    return 0.0, 0.0


@dataclass(frozen=True, kw_only=True)
class BodyCoordinates:
    """Map of one rigid-body node's 6 coordinates to small motions in S_f.

    Node coordinates: (u_x, u_y, u_z, α, β, ψ) — displacement, two tilt angles and the
    spin angle about the body axis.

    Parameters
    ----------
    centroid : ndarray, shape (3,)
        Node reference position C_l in S_f [m].
    translation : ndarray, shape (3, 3)
        S_f displacement = translation @ (u_x, u_y, u_z) [-].
    tilt : ndarray, shape (3, 2)
        Small rotation in S_f perpendicular to the axis = tilt @ (α, β) [-].
    spin_mixing : ndarray, shape (2,)
        Rotation about the body axis = ψ + spin_mixing @ (α, β) [-].
    spin_sign : float
        +1 or −1: the drive-sense roll is spin_sign × the rotation about the axis.
    """

    centroid: NDArray[np.float64]
    translation: NDArray[np.float64]
    tilt: NDArray[np.float64]
    spin_mixing: NDArray[np.float64]
    spin_sign: float

    def __post_init__(self) -> None:
        for name, shape in (("centroid", (3,)), ("translation", (3, 3)), ("tilt", (3, 2)),
                            ("spin_mixing", (2,))):
            a = np.asarray(getattr(self, name), float)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise DesignError(f"body coordinates: {name} has shape {a.shape}, expected"
                                  f" {shape} finite values")
        if self.spin_sign not in (1.0, -1.0):
            raise DesignError(f"body coordinates: spin_sign={self.spin_sign!r}, expected ±1")


_AXIS_TOL = 1e-9  # |local z × body axis| admitted for "spins about local z"
_ON_AXIS_TOL = 1e-9  # [m] distance of a node from its body axis


def body_coordinates(*, position: Any, angles: Any, body: str, offset: float,
                     global_from_sf: Any, origin: Any = None,
                     name: str = "node") -> BodyCoordinates:
    """Coordinate map of a rigid-body node with Tait-Bryan angles A = R_x R_y R_z(ψ).

    The node must spin about its local z axis (its third angle) and that axis must be
    the body's axis: pinion y_f, gear the line (t, 0, E) ∥ x_f; the node must lie on it.
    Small rotations θ = G(ψ)Δψ (G: :func:`hypoid_exu.geometry.frames.rxyz_rate_matrix`,
    independent of the spin angle), so the map holds at any spin.

    Parameters
    ----------
    position : array_like, shape (3,)
        Node reference position in global coordinates [m].
    angles : array_like, shape (3,)
        Node reference angles ψ [rad].
    body : {"pinion", "gear"}
        Which gear body.
    offset : float
        Hypoid offset E [m].
    global_from_sf : array_like, shape (3, 3)
        Rotation from S_f to global components.
    origin : array_like, shape (3,), optional
        Global position of the S_f origin [m] (default 0).
    name : str
        The node's name in messages.

    Returns
    -------
    BodyCoordinates
    """
    from ..geometry.frames import rot_x, rot_y, rot_z, rxyz_rate_matrix
    from .table import drive_axes

    if body not in ("pinion", "gear"):
        raise DesignError(f"body coordinates: body={body!r}, expected 'pinion' or 'gear'")
    q_mat = np.asarray(global_from_sf, float)
    o = np.zeros(3) if origin is None else np.asarray(origin, float)
    psi = np.asarray(angles, float)
    a = rot_x(psi[0]) @ rot_y(psi[1]) @ rot_z(psi[2])
    axis_f = q_mat.T @ a[:, 2]
    a1, a2 = drive_axes()
    drive = a1 if body == "pinion" else a2
    if np.linalg.norm(np.cross(axis_f, drive)) > _AXIS_TOL:
        raise DesignError(
            f"hypoid mesh: {name} has its local z axis along {np.round(axis_f, 6).tolist()}"
            f" in S_f, expected the {body} axis {np.abs(drive).tolist()} (the spin is the"
            " node's third rotation angle)")
    centroid = q_mat.T @ (np.asarray(position, float) - o)
    foot = np.zeros(3) if body == "pinion" else np.array([0.0, 0.0, offset])
    rel = centroid - foot
    dist = float(np.linalg.norm(rel - (rel @ drive) * drive))
    if dist > _ON_AXIS_TOL:
        raise DesignError(f"hypoid mesh: {name} lies {dist * 1e3:.4g} mm off the {body} axis;"
                          " expected the node on its spin axis")
    tilt_g = rxyz_rate_matrix(psi)[:, :2]
    tilt = (np.eye(3) - np.outer(axis_f, axis_f)) @ q_mat.T @ tilt_g
    return BodyCoordinates(centroid=centroid, translation=q_mat.T.copy(), tilt=tilt,
                           spin_mixing=a[:, 2] @ tilt_g,
                           spin_sign=float(np.sign(axis_f @ drive)))
