"""Pitch-cone synthesis of the effective mesh point (spec tca.md §17, Table 2 row 1).

The unknown is the pitch point P in S_f (pinion axis = y_f, gear axis parallel to x_f
through (0, 0, +E), pinion offset below the gear axis).  Three conditions fix it:

1. the pinion mean spiral angle from the Wildhaber/Gleason ratio condition
   ``N2/N1 = r2 cos β2 / (r1 cos β1)`` with ``β2 = β1 − ε′`` equals the design value;
2. the gear cone distance equals the mean cone distance A_m2;
3. the limit radius of lengthwise curvature (ISO 23509 Method 1) equals the cutter
   radius r_c0.

The normal at P follows from the pressure angle (assumption T11, 21.1°).  Every
quantity is an explicit function of P, so the solve is a 3×3 MINPACK ``hybr`` system;
other spiral angles are reached by continuation from 46° in 1° steps (§17.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import root

from ..design.spec import GearSetDesign
from ..errors import ConvergenceError, DesignError
from ..units import DEG, MM

__all__ = [
    "PITCH_CONE_PRESSURE_ANGLE",
    "PitchCone",
    "pitch_cone",
    "pitch_cone_from_design",
    "pitch_cone_mesh_point",
    "pitch_cone_normal",
]

#: drive-side (and, assumed symmetric, coast-side) normal pressure angle of the
#: pitch-cone normal [rad]; assumption T11 (reproduces n_x, n_y of Table 2 row 1)
PITCH_CONE_PRESSURE_ANGLE = 21.1 * DEG

_START_SPIRAL = 46.0 * DEG  # cold start known to converge (§17.3)
_STEP = 1.0 * DEG  # continuation step in the pinion spiral angle (§17.3)
_XTOL = 1e-13  # relative step tolerance of hybr; the point comes out to ~1e-11 mm
_FTOL = 1e-9  # accepted max |residual| (radians / relative) after the solve


@dataclass(frozen=True, kw_only=True)
class PitchCone:
    """Pitch cones of a hypoid pair tangent at the mean point P (all in S_f).

    Lengths [m], angles [rad], vectors [-] unit unless stated.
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
    pinion_apex_y: float  # y_f of the pinion pitch apex [m] (H1 of reading ii, T5)
    gear_apex_x: float  # x_f of the gear pitch apex on the gear axis [m]
    n_iter: int  # function evaluations of the last hybr solve
    residual: float  # max |F| at the solution [-]
    success: bool
    message: str

    def normal(self, side: str = "drive") -> NDArray[np.float64]:
        """The Table-2-sign normal of ``side`` ("drive" or "coast") [-]."""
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


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return v / np.linalg.norm(v)


def _cones(p: NDArray[np.float64], offset: float, ratio: float) -> dict[str, Any]:
    """Every pitch-cone quantity as an explicit function of the point P (§17.2).

    Works in any length unit (the caller uses mm for conditioning).
    """
    x, y, z = p
    a1 = np.array([0.0, 1.0, 0.0])
    a2 = np.array([1.0, 0.0, 0.0])
    rho1 = np.array([x, 0.0, z])
    rho2 = np.array([0.0, y, z - offset])
    r1, r2 = float(np.linalg.norm(rho1)), float(np.linalg.norm(rho2))
    e1, e2 = rho1 / r1, rho2 / r2
    m = _unit(np.cross(np.cross(a1, e1), np.cross(a2, e2)))
    if m @ e1 < 0.0:
        m = -m
    sd1, sd2 = abs(float(m @ a1)), abs(float(m @ a2))
    d1, d2 = math.asin(sd1), math.asin(sd2)
    cone1, cone2 = r1 / sd1, r2 / sd2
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
    beta1 = math.atan((ratio * r1 / r2 - math.cos(eps)) / math.sin(eps))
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
    return {
        "m": m, "g1": g1, "g2": g2, "d1": d1, "d2": d2, "r1": r1, "r2": r2,
        "A1": cone1, "A2": cone2, "eps": eps, "beta1": beta1, "beta2": beta2,
        "alim": alim, "rho_lim": rho_lim, "apex1": apex1, "apex2": apex2,
    }


def pitch_cone_normal(
    m: NDArray[np.float64],
    g1: NDArray[np.float64],
    spiral_angle: float,
    pressure_angle: float,
    side: str = "drive",
) -> NDArray[np.float64]:
    """Table-2-sign flank normal at the pitch point for a left-hand pinion (§17.4).

    ``m`` is the pitch-plane normal (outward from the pinion), ``g1`` the pinion
    generatrix (apex -> P), ``spiral_angle`` β1 [rad], ``pressure_angle`` α [rad].
    Drive = outward normal of the pinion concave flank; coast = outward normal of the
    convex flank: the same tilt toward the pinion tip (+m), the in-plane part reversed.
    """
    h1 = np.cross(m, g1)
    in_plane = -math.sin(spiral_angle) * g1 + math.cos(spiral_angle) * h1
    if side == "coast":
        in_plane = -in_plane
    elif side != "drive":
        raise DesignError(f"pitch_cone_normal: side={side!r}, expected 'drive' or 'coast'")
    return _unit(math.cos(pressure_angle) * in_plane + math.sin(pressure_angle) * m)


def _solve_one(target: float, x0: NDArray[np.float64], offset: float, ratio: float,
               cone_distance: float, cutter_radius: float):
    def fun(p: NDArray[np.float64]) -> NDArray[np.float64]:
        c = _cones(p, offset, ratio)
        return np.array([
            c["beta1"] - target,
            c["A2"] / cone_distance - 1.0,
            c["rho_lim"] / cutter_radius - 1.0,
        ])

    with np.errstate(all="raise"):
        try:
            sol = root(fun, x0, method="hybr", options={"xtol": _XTOL})
            res = float(np.max(np.abs(fun(sol.x))))
        except (FloatingPointError, ValueError, ZeroDivisionError) as exc:
            raise ConvergenceError(
                f"pitch cone: pinion spiral angle {target / DEG:.3f} deg: the iteration left"
                f" the admissible region ({exc})"
            ) from exc
    return sol, res


def pitch_cone(
    *,
    pinion_teeth: int,
    gear_teeth: int,
    offset: float,
    mean_cone_distance: float,
    cutter_radius: float,
    pinion_spiral_angle: float,
    pressure_angle: float = PITCH_CONE_PRESSURE_ANGLE,
    pinion_hand: str = "left",
) -> PitchCone:
    """Solve the pitch-cone conditions (§17.2) for the mean point P.

    offset E [m] (pinion below the gear axis for E > 0), mean_cone_distance A_m2 [m],
    cutter_radius r_c0 [m] (nominal gear cutter radius), pinion_spiral_angle β1 [rad],
    pressure_angle α [rad].  Raises ConvergenceError if the 3×3 solve fails.
    """
    if pinion_hand != "left":
        raise DesignError(
            f"[gearset] pinion_hand = {pinion_hand!r}: the pitch-cone normal is implemented"
            ' for a left-hand pinion only (expected "left")'
        )
    if not 0.0 < pinion_spiral_angle < 80.0 * DEG:
        raise DesignError(
            f"pitch cone: pinion_spiral_angle = {pinion_spiral_angle / DEG:.3f} deg:"
            " expected a value in (0, 80) deg"
        )
    if not 0.0 < pressure_angle < 45.0 * DEG:
        raise DesignError(
            f"pitch cone: pressure_angle = {pressure_angle / DEG:.3f} deg: expected (0, 45) deg"
        )
    ratio = gear_teeth / pinion_teeth
    e_mm, a_mm, rc_mm = offset / MM, mean_cone_distance / MM, cutter_radius / MM
    if not 0.0 < abs(e_mm) < a_mm:
        raise DesignError(
            f"pitch cone: offset = {e_mm:.4g} mm: expected 0 < |E| < A_m2 = {a_mm:.4g} mm"
        )
    # cold start at 46 deg (§17.3).  The recipe's z⁰ = E − r2⁰ sin ε⁰ is exactly 0, where
    # the Jacobian is singular by symmetry (hybr stalls); z⁰ = E/10 (the pitch point lies
    # a little above the pinion axis, toward the gear axis) converges for 30°..60°.
    gam0 = math.atan(ratio)
    r20 = a_mm * math.sin(gam0)
    eps0 = math.asin(e_mm / r20)
    x = np.array([-a_mm * math.cos(gam0), r20 * math.cos(eps0), 0.1 * e_mm])
    n_steps = max(1, math.ceil(abs(pinion_spiral_angle - _START_SPIRAL) / _STEP))
    targets = np.linspace(_START_SPIRAL, pinion_spiral_angle, n_steps + 1)
    if abs(pinion_spiral_angle - _START_SPIRAL) < 1e-15:
        targets = targets[:1]
    sol = None
    res = math.inf
    for target in targets:
        sol, res = _solve_one(float(target), x, e_mm, ratio, a_mm, rc_mm)
        if res > _FTOL or sol.x[0] >= 0.0:
            why = (f"{sol.message.strip()}; max |F| = {res:.3g}" if res > _FTOL
                   else f"mirror root on the +x_f side, x = {sol.x[0]:.4g} mm")
            raise ConvergenceError(
                f"pitch cone: pinion spiral angle {target / DEG:.3f} deg: hybr did not"
                f" converge ({why})"
            )
        x = sol.x
    assert sol is not None
    c = _cones(x, e_mm, ratio)
    m, g1 = c["m"], c["g1"]
    beta1 = c["beta1"]
    return PitchCone(
        point=x * MM,
        normal_drive=pitch_cone_normal(m, g1, beta1, pressure_angle, "drive"),
        normal_coast=pitch_cone_normal(m, g1, beta1, pressure_angle, "coast"),
        pitch_plane_normal=m,
        pinion_generatrix=g1,
        gear_generatrix=c["g2"],
        pinion_spiral_angle=beta1,
        gear_spiral_angle=c["beta2"],
        pinion_pitch_angle=c["d1"],
        gear_pitch_angle=c["d2"],
        offset_angle=c["eps"],
        limit_pressure_angle=c["alim"],
        limit_curvature_radius=c["rho_lim"] * MM,
        pressure_angle=pressure_angle,
        pinion_pitch_radius=c["r1"] * MM,
        gear_pitch_radius=c["r2"] * MM,
        pinion_cone_distance=c["A1"] * MM,
        gear_cone_distance=c["A2"] * MM,
        pinion_apex_y=float(c["apex1"][1]) * MM,
        gear_apex_x=float(c["apex2"][0]) * MM,
        n_iter=int(sol.nfev),
        residual=res,
        success=True,
        message=str(sol.message).strip(),
    )


def pitch_cone_from_design(
    design: GearSetDesign,
    *,
    pinion_spiral_angle: float | None = None,
    pressure_angle: float = PITCH_CONE_PRESSURE_ANGLE,
) -> PitchCone:
    """Pitch cone of a design from ``[gearset]`` and the gear cutter nominal radius.

    ``pinion_spiral_angle`` [rad] overrides ``[gearset] pinion_mean_spiral_angle_deg``
    (the paper's study uses 41°, 46°, 51°).
    """
    if design.gearset is None:
        raise DesignError("pitch cone: the design has no [gearset] table (blank data)")
    if design.gear_machine is None:
        raise DesignError(
            "pitch cone: the design has no [gear_machine] table (needs nominal_radius_mm,"
            " the gear cutter radius)"
        )
    gs = design.gearset
    beta = gs.pinion_mean_spiral_angle if pinion_spiral_angle is None else pinion_spiral_angle
    return _cached_pitch_cone(
        gs.pinion_teeth, gs.gear_teeth, float(gs.offset), float(gs.mean_cone_distance),
        float(design.gear_machine.nominal_radius), float(beta), float(pressure_angle),
        gs.pinion_hand,
    )


_CACHE: dict[tuple, PitchCone] = {}


def _cached_pitch_cone(n1: int, n2: int, offset: float, cone: float, rc: float, beta: float,
                       alpha: float, hand: str) -> PitchCone:
    key = (n1, n2, offset, cone, rc, beta, alpha, hand)
    if key not in _CACHE:
        if len(_CACHE) > 64:
            _CACHE.clear()
        _CACHE[key] = pitch_cone(
            pinion_teeth=n1, gear_teeth=n2, offset=offset, mean_cone_distance=cone,
            cutter_radius=rc, pinion_spiral_angle=beta, pressure_angle=alpha,
            pinion_hand=hand,
        )
    return _CACHE[key]


def pitch_cone_mesh_point(design: GearSetDesign):
    """The pitch-cone mesh point and normal (side of ``[mesh] side``) as a MeshPoint."""
    from ..mesh.vectors import MeshPoint

    pc = pitch_cone_from_design(design)
    return MeshPoint(position=pc.point.copy(), normal=pc.normal(design.mesh.side))
