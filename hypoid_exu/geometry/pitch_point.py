"""Pitch-cone synthesis of the effective mesh point P (Table 2 row 1; docs/tca.md step 10).

The unknown is the pitch point P in S_f (pinion axis = y_f, gear axis parallel to x_f
through (0, 0, +E), pinion offset below the gear axis).  Three conditions fix it:

1. the pinion mean spiral angle from the Wildhaber/Gleason ratio condition
   ``N2/N1 = r2 cos β2 / (r1 cos β1)`` with ``β2 = β1 − ε′`` equals the design value;
2. the gear cone distance equals the mean cone distance A_m2;
3. the limit radius of lengthwise curvature (ISO 23509 Method 1) equals the cutter
   radius r_c0.

The normal at P follows from the pressure angle (21.1°, assumption T11 of docs/tca.md,
fitted to n_x, n_y of Table 2 row 1).  Every quantity is an explicit function of P
(:func:`.cone_geometry.cones_at`), so the solve is a 3×3 MINPACK ``hybr`` system; other
spiral angles are reached by continuation from 46° in 1° steps.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetBlank, GeometryDesign
from ..design.validators import SPIRAL_ANGLE_EXPECTED, in_spiral_angle_range
from ..errors import ConvergenceError, DesignError
from ..units import DEG, MM
from .arrays import read_only
from .cone_geometry import PITCH_CONE_PRESSURE_ANGLE, PitchCone, cones_at, pitch_cone_normal
from .mesh_point import MeshPoint
from .tables import _require_tables

__all__ = ["pitch_cone", "pitch_cone_from_blank", "pitch_cone_from_design",
           "pitch_cone_mesh_point"]

#: spiral angle of the cold start: the baseline's 46°, where the start point below converges
_START_SPIRAL = 46.0 * DEG
_STEP = 1.0 * DEG  # continuation step in the pinion spiral angle
_XTOL = 1e-13  # relative step tolerance of hybr; the point comes out to ~1e-11 mm
_FTOL = 1e-9  # accepted max |residual| (radians / relative) after the solve
_CACHE_SIZE = 64


def _check_inputs(pinion_hand: str, pinion_spiral_angle: float, pressure_angle: float
                  ) -> None:
    if pinion_hand != "left":
        raise DesignError(
            f"[gearset] pinion_hand = {pinion_hand!r}: the pitch-cone normal is implemented"
            ' for a left-hand pinion only (expected "left")'
        )
    if not in_spiral_angle_range(pinion_spiral_angle / DEG):
        raise DesignError(
            f"pitch cone: pinion spiral angle = {pinion_spiral_angle / DEG:.6g} deg: expected"
            f" {SPIRAL_ANGLE_EXPECTED} (the construction degenerates toward 90 deg)"
        )
    if not 0.0 < pressure_angle < 45.0 * DEG:
        raise DesignError(
            f"pitch cone: pressure_angle = {pressure_angle / DEG:.3f} deg: expected (0, 45) deg"
        )


def _cold_start(ratio: float, offset_mm: float, cone_distance_mm: float
                ) -> NDArray[np.float64]:
    """Start point P [mm] for the baseline spiral angle, from the ratio alone.

    Pitch angle arctan(N2/N1) and offset angle asin(E/r2) of a bevel-like guess; its
    natural z = E − r2 sin ε is exactly 0, where the Jacobian is singular by symmetry
    (hybr stalls), so z = E/10 (the pitch point lies a little above the pinion axis,
    toward the gear axis), which converges for 30°..60°.
    """
    gam0 = math.atan(ratio)
    gear_pitch_radius0 = cone_distance_mm * math.sin(gam0)
    eps0 = math.asin(offset_mm / gear_pitch_radius0)
    return np.array([-cone_distance_mm * math.cos(gam0), gear_pitch_radius0 * math.cos(eps0),
                     0.1 * offset_mm])


def _spiral_targets(pinion_spiral_angle: float) -> NDArray[np.float64]:
    """Continuation path of β1 [rad] from the cold start to the wanted value."""
    n_steps = max(1, math.ceil(abs(pinion_spiral_angle - _START_SPIRAL) / _STEP))
    targets = np.linspace(_START_SPIRAL, pinion_spiral_angle, n_steps + 1)
    if abs(pinion_spiral_angle - _START_SPIRAL) < 1e-15:
        targets = targets[:1]
    return targets


def _solve_one(target: float, x0: NDArray[np.float64], offset: float, ratio: float,
               cone_distance: float, cutter_radius: float) -> tuple[Any, float]:
    """One 3×3 hybr solve for P [mm] at the spiral angle ``target``: (solution, max |F|)."""
    # imported here: the mesh stage imports this package for MeshPoint, and
    # ``import hypoid_exu`` stays free of scipy.optimize
    from scipy.optimize import root

    def fun(p: NDArray[np.float64]) -> NDArray[np.float64]:
        c = cones_at(p, offset, ratio)
        return np.array([
            c.pinion_spiral_angle - target,
            c.gear_cone_distance / cone_distance - 1.0,
            c.limit_curvature_radius / cutter_radius - 1.0,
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


def _continue(targets: NDArray[np.float64], x: NDArray[np.float64], offset_mm: float,
              ratio: float, cone_distance_mm: float, cutter_radius_mm: float
              ) -> tuple[NDArray[np.float64], Any, float]:
    """Solve along the spiral-angle path: (P [mm], last solution, its max |F|)."""
    sol: Any = None
    res = math.inf
    for target in targets:
        sol, res = _solve_one(float(target), x, offset_mm, ratio, cone_distance_mm,
                              cutter_radius_mm)
        if res > _FTOL or sol.x[0] >= 0.0:
            why = (f"{sol.message.strip()}; max |F| = {res:.3g}" if res > _FTOL
                   else f"mirror root on the +x_f side, x = {sol.x[0]:.4g} mm")
            raise ConvergenceError(
                f"pitch cone: pinion spiral angle {target / DEG:.3f} deg: hybr did not"
                f" converge ({why})"
            )
        x = sol.x
    return x, sol, res


def _pitch_cone_result(x: NDArray[np.float64], offset_mm: float, ratio: float,
                       pressure_angle: float, sol: Any, res: float) -> PitchCone:
    c = cones_at(x, offset_mm, ratio)
    m, g1, beta1 = c.pitch_plane_normal, c.pinion_generatrix, c.pinion_spiral_angle
    return PitchCone(
        point=read_only(x * MM),
        normal_drive=read_only(pitch_cone_normal(m, g1, beta1, pressure_angle, "drive")),
        normal_coast=read_only(pitch_cone_normal(m, g1, beta1, pressure_angle, "coast")),
        pitch_plane_normal=read_only(m),
        pinion_generatrix=read_only(g1),
        gear_generatrix=read_only(c.gear_generatrix),
        pinion_spiral_angle=beta1,
        gear_spiral_angle=c.gear_spiral_angle,
        pinion_pitch_angle=c.pinion_pitch_angle,
        gear_pitch_angle=c.gear_pitch_angle,
        offset_angle=c.offset_angle,
        limit_pressure_angle=c.limit_pressure_angle,
        limit_curvature_radius=c.limit_curvature_radius * MM,
        pressure_angle=pressure_angle,
        pinion_pitch_radius=c.pinion_pitch_radius * MM,
        gear_pitch_radius=c.gear_pitch_radius * MM,
        pinion_cone_distance=c.pinion_cone_distance * MM,
        gear_cone_distance=c.gear_cone_distance * MM,
        pinion_apex_y=float(c.pinion_apex[1]) * MM,
        gear_apex_x=float(c.gear_apex[0]) * MM,
        n_iter=int(sol.nfev),
        residual=res,
        success=True,
        message=str(sol.message).strip(),
    )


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
    """Solve the pitch-cone conditions (module docstring) for the mean point P.

    Parameters
    ----------
    pinion_teeth, gear_teeth : int
        Tooth numbers N1, N2 [-].
    offset : float
        Hypoid offset E [m]; the pinion lies below the gear axis for E > 0.
    mean_cone_distance : float
        Gear mean cone distance A_m2 [m].
    cutter_radius : float
        Nominal gear cutter radius r_c0 [m].
    pinion_spiral_angle : float
        Pinion mean spiral angle β1 [rad], in the open range
        :data:`~hypoid_exu.design.validators.SPIRAL_ANGLE_RANGE_DEG`, (0, 80°).
    pressure_angle : float
        Normal pressure angle α of the normals [rad], in (0, 45°).
    pinion_hand : str
        Only "left" is implemented.

    Returns
    -------
    PitchCone
        Mean point [m], drive and coast normals [-] and the cone data (read-only
        arrays).

    Raises
    ------
    DesignError
        For inputs out of range.
    ConvergenceError
        If the 3×3 solve fails on the way from the cold start.
    """
    _check_inputs(pinion_hand, pinion_spiral_angle, pressure_angle)
    ratio = gear_teeth / pinion_teeth
    e_mm, a_mm, rc_mm = offset / MM, mean_cone_distance / MM, cutter_radius / MM
    if not 0.0 < abs(e_mm) < a_mm:
        raise DesignError(
            f"pitch cone: offset = {e_mm:.4g} mm: expected 0 < |E| < A_m2 = {a_mm:.4g} mm"
        )
    x, sol, res = _continue(_spiral_targets(pinion_spiral_angle), _cold_start(ratio, e_mm, a_mm),
                            e_mm, ratio, a_mm, rc_mm)
    return _pitch_cone_result(x, e_mm, ratio, pressure_angle, sol, res)


@functools.lru_cache(maxsize=_CACHE_SIZE)
def _cached_pitch_cone(n1: int, n2: int, offset: float, cone: float, rc: float, beta: float,
                       alpha: float, hand: str) -> PitchCone:
    return pitch_cone(
        pinion_teeth=n1, gear_teeth=n2, offset=offset, mean_cone_distance=cone,
        cutter_radius=rc, pinion_spiral_angle=beta, pressure_angle=alpha, pinion_hand=hand,
    )


def pitch_cone_from_blank(
    gearset: GearSetBlank,
    cutter_radius: float,
    *,
    pinion_spiral_angle: float | None = None,
    pressure_angle: float = PITCH_CONE_PRESSURE_ANGLE,
) -> PitchCone:
    """Pitch cone from the ``[gearset]`` blank data and the gear cutter radius (cached).

    Parameters
    ----------
    gearset : GearSetBlank
        Tooth numbers, offset, mean cone distance, spiral angle and hand.
    cutter_radius : float
        Nominal gear cutter radius r_c0 [m] (``[gear_machine] nominal_radius_mm``).
    pinion_spiral_angle : float, optional
        Overrides ``[gearset] pinion_mean_spiral_angle_deg`` [rad].
    pressure_angle : float
        Normal pressure angle α [rad].

    Returns
    -------
    PitchCone
        Shared by every call with the same inputs; its arrays are read-only.
    """
    beta = gearset.pinion_mean_spiral_angle if pinion_spiral_angle is None \
        else pinion_spiral_angle
    return _cached_pitch_cone(
        gearset.pinion_teeth, gearset.gear_teeth, float(gearset.offset),
        float(gearset.mean_cone_distance), float(cutter_radius), float(beta),
        float(pressure_angle), gearset.pinion_hand,
    )


def pitch_cone_from_design(
    design: GeometryDesign,
    *,
    pinion_spiral_angle: float | None = None,
    pressure_angle: float = PITCH_CONE_PRESSURE_ANGLE,
) -> PitchCone:
    """Pitch cone of a design from ``[gearset]`` and the gear cutter nominal radius (cached).

    Parameters
    ----------
    design : GeometryDesign
        Needs the ``[gearset]`` and ``[gear_machine]`` tables.
    pinion_spiral_angle : float, optional
        Overrides ``[gearset] pinion_mean_spiral_angle_deg`` [rad] (the paper's study
        uses 41°, 46°, 51°).
    pressure_angle : float
        Normal pressure angle α [rad].

    Returns
    -------
    PitchCone
        Shared by every call with the same inputs; its arrays are read-only.

    Raises
    ------
    DesignError
        If a table is missing or a value is out of range.
    """
    _require_tables(design, ("gearset", "gear_machine"), user="pitch cone",
                    needs="[gearset] (blank data) and [gear_machine] (nominal_radius_mm, the"
                          " gear cutter radius)")
    gearset, gear_machine = design.gearset, design.gear_machine
    assert gearset is not None and gear_machine is not None  # checked above
    return pitch_cone_from_blank(gearset, gear_machine.nominal_radius,
                                 pinion_spiral_angle=pinion_spiral_angle,
                                 pressure_angle=pressure_angle)


def pitch_cone_mesh_point(design: GeometryDesign) -> MeshPoint:
    """The pitch-cone mesh point and normal of a design, for the dynamic model.

    Parameters
    ----------
    design : GeometryDesign
        Needs ``[gearset]`` and ``[gear_machine]``; ``[mesh] side`` picks the normal.

    Returns
    -------
    MeshPoint
        Pitch point P [m] and the unit normal of that side [-], in S_f.
    """
    pc = pitch_cone_from_design(design)
    return MeshPoint.from_values(pc.point, pc.normal(design.side))
