"""Coast-flank path without coast machine settings: the exact conjugate of the gear flank.

Table 1 gives only the pinion concave (drive) settings.  On the coast side the pinion
convex flank meets the gear concave flank, which the Formate cutter's outside blades cut
in the same slot as the drive flank.  Without settings for the pinion convex flank, that
flank is taken as the exact conjugate of the gear concave flank: the envelope the gear
flank sweeps in the pinion when both turn at exactly N₁/N₂.  Such a pair has zero
transmission error and line contact; its path is represented by the point of each
instantaneous contact line at the mean cone distance of the gear (mid-face).  The result
is honest geometry for the gear flank and an approximation for the pinion flank, stated
with the results (docs/nonlinear.md).

The path is found directly on the gear flank: at pinion roll φ₁′ the gear stands at
φ₂* + (N₁/N₂)(φ₁′ − φ₁*), and the contact point (u₂, θ₂) satisfies the meshing equation
n·v₁₂ = 0 (relative velocity of the conjugate pinion and the gear at the point) and lies
at the mean cone distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import root

from ..design.spec import GeometryDesign
from ..errors import ConvergenceError, DesignError
from ..geometry.blank import gear_blank
from ..geometry.gear_surface import FormateGear, formate_gear
from ..geometry.pitch_point import pitch_cone_from_design
from .analysis import TCAResult

__all__ = ["CoastPath", "conjugate_coast_path"]

_PINION_AXIS = np.array([0.0, -1.0, 0.0])  # drive sense of the pinion in S_f
_GEAR_AXIS = np.array([-1.0, 0.0, 0.0])  # drive sense of the gear
_RESIDUAL_TOL = 1e-10  # [m/rad] meshing equation, [-] scaled cone-distance condition
_REACH = 1.25  # pinion pitches searched each way from the mean position


@dataclass(frozen=True, kw_only=True)
class CoastPath:
    """Coast contact of pair 0 along the pinion roll (SI, S_f).

    ``normal`` is outward from the pinion (convex) flank, toward the gear, as every
    normal of the package; ``roll`` is measured from the drive mean position φ₁*.
    """

    roll: NDArray[np.float64]  # [rad], uniform
    point: NDArray[np.float64]  # (n, 3) [m]
    normal: NDArray[np.float64]  # (n, 3) [-]
    on_tooth: NDArray[np.bool_]  # (n,)
    cone_distance: float  # mid-face cone distance used [m]


def _equations(gear: FormateGear, blank, rho: float, phi2_mean: float, cone: float,
               scale: float):
    c2 = np.array([0.0, 0.0, gear.offset])

    def f(p: NDArray[np.float64], x: float) -> NDArray[np.float64]:
        r, n = gear.point_fixed(float(p[0]), float(p[1]), phi2_mean + rho * x)
        v12 = np.cross(_PINION_AXIS, r) - rho * np.cross(_GEAR_AXIS, r - c2)
        a, _ = blank.section(r)
        return np.array([float(n @ v12), (a - cone) / scale])

    return f


def _solve(f, x: float, start: NDArray[np.float64]) -> NDArray[np.float64] | None:
    sol = root(f, start, args=(x,), method="hybr", options={"xtol": 1e-13})
    if not sol.success or np.max(np.abs(sol.fun)) > _RESIDUAL_TOL:
        return None
    return np.asarray(sol.x, float)


def conjugate_coast_path(design: GeometryDesign, drive: TCAResult) -> CoastPath:
    """The coast path of ``design`` on the drive TCA's roll grid (see the module docstring).

    Parameters
    ----------
    design : GeometryDesign
        With ``[gearset]`` and ``[gear_machine]``.
    drive : TCAResult
        The drive-side TCA: its mean position and roll step are used.

    Returns
    -------
    CoastPath
        Samples over ±1.25 pinion pitches around the mean position where the conjugate
        contact exists, with on-tooth flags (gear blank and cutter tip).
    """
    design.require_tables("gearset", "gear_machine", purpose="the coast flank")
    gs, gm = design.gearset, design.gear_machine
    assert gs is not None and gm is not None
    gear = formate_gear(gm, gs.offset, "concave")
    pc = pitch_cone_from_design(design)
    blank = gear_blank(gs, apex_x=pc.gear_apex_x, pitch_angle=pc.gear_pitch_angle)
    rho = gs.pinion_teeth / gs.gear_teeth
    cone = blank.mean_cone_distance
    f = _equations(gear, blank, rho, drive.mean_gear_roll, cone, scale=gs.face_width)
    step = float(drive.marched_roll[1] - drive.marched_roll[0])
    reach = _REACH * 2.0 * math.pi / gs.pinion_teeth
    n_side = int(reach / step)
    start = np.array([float(drive.mean.parameters[3]), float(drive.mean.parameters[4])])
    p0 = _solve(f, 0.0, start)
    if p0 is None:  # scan the cutter angle around the drive contact
        for dth in np.linspace(-0.3, 0.3, 61):
            p0 = _solve(f, 0.0, start + np.array([0.0, dth]))
            if p0 is not None:
                break
    if p0 is None:
        raise ConvergenceError("coast flank: no conjugate contact on the gear concave flank"
                               " near the mean position")
    params = {0: p0}
    for direction in (1, -1):
        prev, prev2 = p0, None
        for k in range(1, n_side + 1):
            guess = prev if prev2 is None else 2.0 * prev - prev2
            p = _solve(f, direction * k * step, guess)
            if p is None:
                break  # the contact line leaves the flank surface's valid range
            params[direction * k] = p
            prev2, prev = prev, p
    keys = sorted(params)
    if keys != list(range(keys[0], keys[-1] + 1)) or len(keys) < 4:
        raise ConvergenceError("coast flank: the conjugate path has gaps")  # pragma: no cover
    rolls = np.array([k * step for k in keys])
    pts, nrm, on = [], [], []
    for k in keys:
        u2, th2 = params[k]
        r, n = gear.point_fixed(float(u2), float(th2), drive.mean_gear_roll + rho * k * step)
        pts.append(r)
        nrm.append(-n)  # the gear normal points into the pinion; ours points to the gear
        on.append(bool(u2 >= 0.0 and blank.check(r).inside))
    on_arr = np.array(on)
    if not on_arr.any():
        raise DesignError("coast flank: the conjugate contact never lies on the gear tooth")
    return CoastPath(roll=rolls, point=np.array(pts), normal=np.array(nrm), on_tooth=on_arr,
                     cone_distance=cone)
