"""The automatic cold start of the TCA: a first contact near the pitch point (docs/tca.md, step 4).

No user start values: the start is built from the pitch-cone point, the gear flank point
there, the pinion point at the same place, and then the full tangency by
Levenberg–Marquardt polished by hybr, retried at a few gear roll angles around it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares, root

from ..errors import ConvergenceError
from ..geometry.frames import P_AT, gear_to_fixed
from ..units import DEG, MM
from .corrector import NUMERIC_ERRORS, RESIDUAL_TOL, XTOL, max_abs
from .system import MESHING_SCALE, ContactSystem

__all__ = ["first_contact"]

#: gear roll offsets [rad] tried by the cold start around the pitch-point gear angle
_COLD_GEAR_OFFSETS = tuple(d * DEG for d in (0.0, -2.0, 2.0, -4.0, 4.0, -6.0, 6.0))
#: cradle angles [rad] from which the cold start looks for the generated flank at the
#: pitch point when the cutter at the basic position does not reach it
_COLD_CRADLE_STARTS = tuple(d * DEG for d in (0.0, -10.0, 10.0, -20.0, 20.0, -30.0, 30.0))


def first_contact(system: ContactSystem) -> tuple[float, NDArray[np.float64]]:
    """A first contact near the pitch point, without user start values.

    Returns (φ1′ [rad], x scaled).  Steps: the gear flank point at the pitch point
    (3×3); the pinion cutter point of the same point at the basic cradle position;
    the full system with φ2′ fixed and φ1′ free, by Levenberg–Marquardt, polished by
    hybr (hybr alone can jump to a far-away root from such a start, the Jacobian
    being nearly singular along the long axis of the contact ellipse).
    """
    pm = system.surfaces.pitch_cone.point / MM
    u2, th2, phi2 = _gear_point_at(system, pm)
    u1, th1, phic, phi1 = _pinion_point_at(system, pm)
    return _tangency_near(system, np.array([u1, th1, phic, u2, th2]), phi1, phi2)


def _gear_point_at(system: ContactSystem, pm: NDArray[np.float64]
                   ) -> tuple[float, float, float]:
    """(u2 [mm], θ2, φ2′) of the gear flank point at the pitch point pm [mm]."""
    cs = system
    gear = cs.surfaces.gear
    # turn P into the gear's mean axial plane, then into the cutter frame
    phi2 = -math.atan2(pm[2] - cs.offset_mm, pm[1])
    p2 = gear_to_fixed(phi2).T @ (pm - np.array([0.0, 0.0, cs.offset_mm]))
    pt = gear.rotation.T @ (p2 - gear.translation / MM)
    th2 = math.atan2(pt[1], pt[0])
    u2 = -pt[2] / cs.gear_blade_cos

    def gear_eq(y: NDArray[np.float64]) -> NDArray[np.float64]:
        return cs.gear(y[0], y[1], y[2], False)[0] - pm

    g = root(gear_eq, [u2, th2, phi2], method="hybr")
    if not g.success:
        raise ConvergenceError(
            f"TCA cold start: no gear flank point at the pitch point ({g.message})"
        )
    u2, th2, phi2 = g.x
    return u2, th2, phi2


def _pinion_point_at(system: ContactSystem, pm: NDArray[np.float64]
                     ) -> tuple[float, float, float, float]:
    """(u1 [mm], θ1, φc, φ1′) of a pinion point at pm [mm], near the envelope.

    First the cutter point at pm at the basic cradle position (φc = 0).  If the
    cutter cone at φc = 0 does not reach the circle of pm about the pinion axis
    (as for a flank generated far from the basic position, e.g. a convex flank cut
    with the concave flank's cradle), the point of the generated flank itself: pm
    on the cutter at the cradle angle where the generation meshing equation holds.
    """
    cs = system
    pin = cs.surfaces.pinion
    # map P back through the chain with φc = 0, φ1′ = 0
    q = P_AT.T @ (pm - np.array([0.0, cs.pinion_apex_y_mm, 0.0]))
    cm = pin.machine_rotation.T @ (q - pin.machine_translation / MM)
    tt = pin.cutter_rotation.T @ (cm - pin.cutter_translation / MM)
    th1 = math.atan2(tt[1], tt[0])
    u1 = -tt[2] / cs.pinion_blade_cos

    def pinion_eq(y: NDArray[np.float64]) -> NDArray[np.float64]:
        return cs.pinion(y[0], y[1], 0.0, y[2], False)[0] - pm

    pp = root(pinion_eq, [u1, th1, 0.0], method="hybr")
    if pp.success:
        u1, th1, phi1 = pp.x
        return u1, th1, 0.0, phi1
    envelope = _envelope_point_at(system, pm, u1, th1)
    return envelope if envelope is not None else (u1, th1, 0.0, 0.0)


def _envelope_point_at(system: ContactSystem, pm: NDArray[np.float64], u1: float,
                       th1: float) -> tuple[float, float, float, float] | None:
    """(u1 [mm], θ1, φc, φ1′) of the generated flank at pm [mm], or None.

    Solves r_f1 = pm and f = 0 (4×4) from cradle angles within ±30° of the basic
    position, keeping the solution nearest to it.
    """
    cs = system

    def eq(y: NDArray[np.float64]) -> NDArray[np.float64]:
        out = np.empty(4)
        out[0:3] = cs.pinion(y[0], y[1], y[2], y[3], False)[0] - pm
        out[3] = MESHING_SCALE * cs.meshing_only(y[0], y[1], y[2])
        return out

    best: tuple[float, float, float, float] | None = None
    for phic in _COLD_CRADLE_STARTS:
        with np.errstate(all="raise"):
            try:
                sol = root(eq, [u1, th1, phic, cs.ratio_of_roll * phic], method="hybr",
                           options={"xtol": XTOL})
                ok = sol.success and max_abs(eq(sol.x)) <= RESIDUAL_TOL
            except NUMERIC_ERRORS:
                continue
        if ok and (best is None or abs(sol.x[2]) < abs(best[2])):
            best = (float(sol.x[0]), float(sol.x[1]), float(sol.x[2]), float(sol.x[3]))
    return best


def _tangency_near(system: ContactSystem, start: NDArray[np.float64], phi1: float,
                   phi2: float) -> tuple[float, NDArray[np.float64]]:
    """Full system with φ2′ fixed and φ1′ free, at φ2′ and a few gear angles around it.

    ``start`` = (u1, θ1, φc, u2, θ2) scaled; the contact of mismatched settings can sit
    several degrees of roll away from the pitch point, hence the retries.
    """
    ratio = system.surfaces.ratio
    best: tuple[float, NDArray[np.float64] | None, float] = (math.inf, None, phi2)
    for dphi2 in _COLD_GEAR_OFFSETS:
        phi2_try = phi2 + dphi2
        swapped = _fixed_gear_residual(system, phi2_try)
        y0 = np.array([*start, phi1 + dphi2 * ratio])
        with np.errstate(all="raise"):
            try:
                lm = least_squares(swapped, y0, method="lm", xtol=1e-14, ftol=1e-14)
                hy = root(swapped, lm.x, method="hybr", options={"xtol": XTOL})
                res = max_abs(swapped(hy.x))
            except (FloatingPointError, ValueError, ZeroDivisionError):
                continue
        if res < best[0]:
            best = (res, hy.x, phi2_try)
        if res <= RESIDUAL_TOL:
            break
    res, y, phi2_found = best
    if y is None or res > RESIDUAL_TOL:
        raise ConvergenceError(
            "TCA cold start: no tangency of the flanks for gear roll angles within"
            f" ±{max(_COLD_GEAR_OFFSETS) / DEG:.0f} deg of the pitch point"
            f" (gear roll {phi2 / DEG:.3f} deg; best max |F| = {res:.3g}): the machine"
            " settings give no contact near the design point"
        )
    return float(y[5]), np.array([y[0], y[1], y[2], y[3], y[4], phi2_found])


def _fixed_gear_residual(system: ContactSystem, phi2: float
                         ) -> Callable[[NDArray[np.float64]], NDArray[np.float64]]:
    """F with φ2′ fixed and φ1′ as the sixth unknown: y = (u1, θ1, φc, u2, θ2, φ1′)."""
    cs = system

    def swapped(y: NDArray[np.float64]) -> NDArray[np.float64]:
        x = np.array([y[0], y[1], y[2], y[3], y[4], phi2])
        return cs.residual(x, y[5])

    return swapped

