"""The pitch cones of a hypoid pair through a point P, and the flank normal there.

Every pitch-cone quantity (pitch angles and radii, cone distances, offset angle ε′,
spiral angles from the Wildhaber/Gleason ratio condition, the limit radius of
lengthwise curvature of ISO 23509 Method 1) is an explicit function of P in S_f
(:func:`cones_at`); :class:`PitchCone` is the solved result of :mod:`.pitch_point`.

The normal at P follows from the pressure angle (21.1°, assumption T11 of docs/tca.md,
fitted to n_x, n_y of Table 2 row 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..units import DEG, MM

__all__ = ["PITCH_CONE_PRESSURE_ANGLE", "Cones", "PitchCone", "cones_at", "pitch_cone_normal"]

#: drive-side (and, assumed symmetric, coast-side) normal pressure angle of the
#: pitch-cone normal [rad]; assumption T11 of docs/tca.md (reproduces n_x, n_y of
#: Table 2 row 1)
PITCH_CONE_PRESSURE_ANGLE = 21.1 * DEG


@dataclass(frozen=True, kw_only=True)
class PitchCone:
    """Pitch cones of a hypoid pair tangent at the mean point P (all in S_f).

    Lengths [m], angles [rad], vectors [-] unit unless stated.  The arrays are
    read-only (results are cached and shared).
    """

    point: NDArray[np.float64]  # P [m], shape (3,)
    normal_drive: NDArray[np.float64]  # outward normal of the pinion concave flank
    normal_coast: NDArray[np.float64]  # outward normal of the pinion convex flank
    pitch_plane_normal: NDArray[np.float64]  # m, outward from the pinion axis
    pinion_generatrix: NDArray[np.float64]  # g1, apex -> P
    gear_generatrix: NDArray[np.float64]  # g2, apex -> P
    pinion_spiral_angle: float  # β1 [rad]
    gear_spiral_angle: float  # β2 [rad]
    pinion_pitch_angle: float  # γ1 (δ1) [rad]
    gear_pitch_angle: float  # Γ2 (δ2) [rad]
    offset_angle: float  # ε′ in the pitch plane [rad]
    limit_pressure_angle: float  # α_lim [rad]
    limit_curvature_radius: float  # ρ_lim [m]
    pressure_angle: float  # α used for the normals [rad]
    pinion_pitch_radius: float  # r1 [m]
    gear_pitch_radius: float  # r2 [m]
    pinion_cone_distance: float  # A1 [m]
    gear_cone_distance: float  # A2 [m]
    pinion_apex_y: float  # y_f of the pinion pitch apex [m] (H1 of the TCA, T5 of docs/tca.md)
    gear_apex_x: float  # x_f of the gear pitch apex on the gear axis [m]
    n_iter: int  # function evaluations of the last hybr solve
    residual: float  # max |F| at the solution [-]
    success: bool
    message: str

    def normal(self, side: str = "drive") -> NDArray[np.float64]:
        """The Table-2-sign normal of ``side`` ("drive" or "coast") [-], a writable copy."""
        if side == "drive":
            return self.normal_drive.copy()
        if side == "coast":
            return self.normal_coast.copy()
        raise DesignError(f"PitchCone.normal: side={side!r}, expected 'drive' or 'coast'")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form, lengths in mm and angles in degrees."""
        return {
            "point_mm": [float(v) / MM for v in self.point],
            "normal_drive": [float(v) for v in self.normal_drive],
            "normal_coast": [float(v) for v in self.normal_coast],
            "pinion_spiral_angle_deg": self.pinion_spiral_angle / DEG,
            "gear_spiral_angle_deg": self.gear_spiral_angle / DEG,
            "pinion_pitch_angle_deg": self.pinion_pitch_angle / DEG,
            "gear_pitch_angle_deg": self.gear_pitch_angle / DEG,
            "offset_angle_deg": self.offset_angle / DEG,
            "limit_pressure_angle_deg": self.limit_pressure_angle / DEG,
            "limit_curvature_radius_mm": self.limit_curvature_radius / MM,
            "pressure_angle_deg": self.pressure_angle / DEG,
            "pinion_pitch_radius_mm": self.pinion_pitch_radius / MM,
            "gear_pitch_radius_mm": self.gear_pitch_radius / MM,
            "pinion_cone_distance_mm": self.pinion_cone_distance / MM,
            "gear_cone_distance_mm": self.gear_cone_distance / MM,
            "pinion_apex_y_mm": self.pinion_apex_y / MM,
            "gear_apex_x_mm": self.gear_apex_x / MM,
            "n_iter": self.n_iter,
            "residual": self.residual,
            "success": self.success,
            "message": self.message,
        }


class Cones(NamedTuple):
    """The two pitch cones through a point P (lengths in the unit of P, angles [rad])."""

    pitch_plane_normal: NDArray[np.float64]  # m
    pinion_generatrix: NDArray[np.float64]  # g1, apex -> P
    gear_generatrix: NDArray[np.float64]  # g2, apex -> P
    pinion_pitch_angle: float  # δ1
    gear_pitch_angle: float  # δ2
    pinion_pitch_radius: float  # r1
    gear_pitch_radius: float  # r2
    pinion_cone_distance: float  # A1
    gear_cone_distance: float  # A2
    offset_angle: float  # ε′
    pinion_spiral_angle: float  # β1
    gear_spiral_angle: float  # β2
    limit_pressure_angle: float  # α_lim
    limit_curvature_radius: float  # ρ_lim
    pinion_apex: NDArray[np.float64]
    gear_apex: NDArray[np.float64]


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return v / np.linalg.norm(v)


def cones_at(p: NDArray[np.float64], offset: float, ratio: float) -> Cones:
    """Every pitch-cone quantity as an explicit function of the point P.

    Works in any length unit (the caller uses mm for conditioning).
    """
    x, y, z = p
    a1 = np.array([0.0, 1.0, 0.0])
    a2 = np.array([1.0, 0.0, 0.0])
    rho1 = np.array([x, 0.0, z])
    rho2 = np.array([0.0, y, z - offset])
    pinion_pitch_radius = float(np.linalg.norm(rho1))
    gear_pitch_radius = float(np.linalg.norm(rho2))
    e1, e2 = rho1 / pinion_pitch_radius, rho2 / gear_pitch_radius
    m = _unit(np.cross(np.cross(a1, e1), np.cross(a2, e2)))
    if m @ e1 < 0.0:
        m = -m
    sd1, sd2 = abs(float(m @ a1)), abs(float(m @ a2))
    d1, d2 = math.asin(sd1), math.asin(sd2)
    cone1, cone2 = pinion_pitch_radius / sd1, gear_pitch_radius / sd2
    g1 = _unit(a1 - (a1 @ m) * m)
    g2 = _unit(a2 - (a2 @ m) * m)
    # orient apex -> P: the apex P - A g must lie on the axis
    apex1 = p - cone1 * g1
    if math.hypot(apex1[0], apex1[2]) > math.hypot(*(p + cone1 * g1)[[0, 2]]):
        g1 = -g1
        apex1 = p - cone1 * g1
    apex2 = p - cone2 * g2
    alt2 = p + cone2 * g2
    if math.hypot(apex2[1], apex2[2] - offset) > math.hypot(alt2[1], alt2[2] - offset):
        g2 = -g2
        apex2 = p - cone2 * g2
    eps = math.acos(max(-1.0, min(1.0, float(g1 @ g2))))
    beta1 = math.atan((ratio * pinion_pitch_radius / gear_pitch_radius - math.cos(eps))
                      / math.sin(eps))
    beta2 = beta1 - eps
    t1, t2 = math.tan(d1), math.tan(d2)
    tan_alim = -(t1 * t2 / math.cos(eps)) * (
        cone1 * math.sin(beta1) - cone2 * math.sin(beta2)
    ) / (cone1 * t1 + cone2 * t2)
    alim = math.atan(tan_alim)
    tb1, tb2 = math.tan(beta1), math.tan(beta2)
    rho_lim = (1.0 / math.cos(alim)) * (tb1 - tb2) / (
        -tan_alim * (tb1 / (cone1 * t1) + tb2 / (cone2 * t2))
        + 1.0 / (cone1 * math.cos(beta1))
        - 1.0 / (cone2 * math.cos(beta2))
    )
    return Cones(
        pitch_plane_normal=m, pinion_generatrix=g1, gear_generatrix=g2,
        pinion_pitch_angle=d1, gear_pitch_angle=d2,
        pinion_pitch_radius=pinion_pitch_radius, gear_pitch_radius=gear_pitch_radius,
        pinion_cone_distance=cone1, gear_cone_distance=cone2, offset_angle=eps,
        pinion_spiral_angle=beta1, gear_spiral_angle=beta2, limit_pressure_angle=alim,
        limit_curvature_radius=rho_lim, pinion_apex=apex1, gear_apex=apex2,
    )


def pitch_cone_normal(
    m: NDArray[np.float64],
    g1: NDArray[np.float64],
    spiral_angle: float,
    pressure_angle: float,
    side: str = "drive",
) -> NDArray[np.float64]:
    """Table-2-sign flank normal at the pitch point for a left-hand pinion.

    The normal is tilted by the pressure angle out of the pitch plane toward the pinion
    tip (+m); its in-plane part is perpendicular to the tooth trace, which makes the
    spiral angle with the pinion generatrix.  Drive = outward normal of the pinion
    concave flank; coast = outward normal of the convex flank: the same tilt, the
    in-plane part reversed.

    Parameters
    ----------
    m : ndarray, shape (3,)
        Pitch-plane normal, outward from the pinion [-].
    g1 : ndarray, shape (3,)
        Pinion pitch-cone generatrix, apex -> P [-].
    spiral_angle : float
        Pinion spiral angle β1 [rad].
    pressure_angle : float
        Normal pressure angle α [rad].
    side : {"drive", "coast"}
        Flank pair.

    Returns
    -------
    ndarray, shape (3,)
        Unit normal in S_f [-], outward from the pinion flank.
    """
    across = np.cross(m, g1)  # in the pitch plane, perpendicular to the generatrix
    in_plane = -math.sin(spiral_angle) * g1 + math.cos(spiral_angle) * across
    if side == "coast":
        in_plane = -in_plane
    elif side != "drive":
        raise DesignError(f"pitch_cone_normal: side={side!r}, expected 'drive' or 'coast'")
    return _unit(math.cos(pressure_angle) * in_plane + math.sin(pressure_angle) * m)
