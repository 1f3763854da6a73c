"""One contact solve of the TCA system, and the automatic cold start (spec tca.md §9–§10).

The solver is MINPACK's modified Powell hybrid method (``scipy.optimize.root``,
``method='hybr'``) with the analytic Jacobian of :mod:`.system`.  Along a path the start
value comes from a predictor (cubic Hermite through the last two solutions and their
tangents dx/dφ1′), so a corrector needs only a few function evaluations.  The cold start
needs no user start values: it is built from the pitch-cone point (§10).

Every solve reports ``success``, ``message``, ``n_iter`` (function evaluations) and the
``residual`` (max |F|, scaled units: mm and rad); a failure raises ConvergenceError, a
contact off the tooth ContactError, each naming the roll angle and the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares, root

from ..errors import ContactError, ConvergenceError
from ..geometry.blank import BlankCheck
from ..units import DEG, MM
from .system import ContactSystem

__all__ = ["ContactPoint", "ContactSolver", "CorrectorResult", "XTOL", "FTOL", "RESIDUAL_TOL",
           "hermite_predict"]

#: relative step tolerance of hybr (spec §9)
XTOL = 1e-12
#: residual stop of the analytic solver, max |F| in mm and rad: 1e-12 mm = 1 fm
FTOL = 1e-12
#: gear roll offsets [rad] tried by the cold start around the pitch-point gear angle
_COLD_GEAR_OFFSETS = tuple(d * DEG for d in (0.0, -2.0, 2.0, -4.0, 4.0, -6.0, 6.0))
#: chord-Newton steps tried before falling back to hybr
_CHORD_STEPS = 6
#: a solve is accepted if max |F| (mm, rad) is below this: 1e-9 mm = 1 pm in position
RESIDUAL_TOL = 1e-9


@dataclass(frozen=True, kw_only=True)
class ContactPoint:
    """The contact at one pinion roll angle (SI; S_f unless the name says otherwise).

    ``normal`` is the Table-2-sign line of action (outward from the pinion flank, −n_f1).
    """

    pinion_roll: float  # φ1′ [rad]
    gear_roll: float  # φ2′ [rad]
    parameters: NDArray[np.float64]  # (u1 [m], θ1 [rad], φc [rad], u2 [m], θ2 [rad])
    point: NDArray[np.float64]  # [m], S_f
    normal: NDArray[np.float64]  # [-], S_f, Table-2 sign
    point_pinion: NDArray[np.float64]  # [m], pinion frame S_1 (turns with the pinion)
    normal_pinion: NDArray[np.float64]  # [-], S_1, Table-2 sign
    point_gear: NDArray[np.float64]  # [m], gear frame S_2 (turns with the gear)
    normal_gear: NDArray[np.float64]  # [-], S_2, Table-2 sign
    ratio: float  # instantaneous dφ1′/dφ2′ [-] (N2/N1 for conjugate flanks)
    normal_relative_velocity: float  # n·v12 per unit pinion rate [m/rad]; 0 = meshing eq.
    normals_dot: float  # n_f1·n_f2 [-], +1 at a tangency
    blank: BlankCheck | None
    success: bool
    message: str
    n_iter: int
    residual: float  # max |F| [mm, rad] at the solution

    def to_dict(self) -> dict[str, Any]:
        u1, th1, phic, u2, th2 = (float(v) for v in self.parameters)
        return {
            "pinion_roll_deg": self.pinion_roll / DEG,
            "gear_roll_deg": self.gear_roll / DEG,
            "u1_mm": u1 / MM, "theta1_deg": th1 / DEG, "cradle_deg": phic / DEG,
            "u2_mm": u2 / MM, "theta2_deg": th2 / DEG,
            "point_mm": [float(v) / MM for v in self.point],
            "normal": [float(v) for v in self.normal],
            "point_pinion_mm": [float(v) / MM for v in self.point_pinion],
            "normal_pinion": [float(v) for v in self.normal_pinion],
            "point_gear_mm": [float(v) / MM for v in self.point_gear],
            "normal_gear": [float(v) for v in self.normal_gear],
            "ratio": self.ratio,
            "normal_relative_velocity_m_per_rad": self.normal_relative_velocity,
            "normals_dot": self.normals_dot,
            "blank": None if self.blank is None else self.blank.to_dict(),
            "success": self.success, "message": self.message, "n_iter": self.n_iter,
            "residual": self.residual,
        }


class _Converged(Exception):
    """Internal: the residual fell below ftol inside hybr."""

    def __init__(self, x: NDArray[np.float64]) -> None:
        super().__init__("converged")
        self.x = x


@dataclass(frozen=True)
class CorrectorResult:
    """Raw result of one corrector solve (scaled units: mm, rad)."""

    x: NDArray[np.float64]
    nfev: int  # residual evaluations
    residual: float  # max |F|
    message: str
    start_tangent: NDArray[np.float64] | None  # dx/dφ1′ at the start point (analytic)


def _scaled(params_si: NDArray[np.float64], phi2: float) -> NDArray[np.float64]:
    u1, th1, phic, u2, th2 = params_si
    return np.array([u1 / MM, th1, phic, u2 / MM, th2, phi2])


class ContactSolver:
    """Solves the contact system of a pair of flanks at given pinion roll angles.

    ``analytic=False`` solves with hybr's forward-difference Jacobian (the paper's
    method; used as the benchmark reference).
    """

    def __init__(self, system: ContactSystem, *, analytic: bool = True,
                 xtol: float = XTOL, ftol: float = FTOL) -> None:
        self.system = system
        self.analytic = analytic
        self.xtol = xtol
        self.ftol = ftol
        self.last_tangent: NDArray[np.float64] | None = None

    # -- raw corrector -----------------------------------------------------------------
    def correct(self, phi1: float, x0: NDArray[np.float64]) -> CorrectorResult:
        """hybr from the scaled start x0 at φ1′ [rad].

        Analytic mode: the first residual call evaluates F and ∂F/∂x together (hybrj
        always asks for the Jacobian at the start right after F), repeated calls at one
        point are served from memory, and the iteration stops as soon as max |F| <=
        ``ftol`` (MINPACK itself only tests the step size, which for this
        ill-conditioned system, cond ≈ 1e6, keeps iterating at the round-off floor).
        Finite-difference mode is plain ``root(method='hybr')`` (the paper's method).

        Analytic mode first tries a few chord-Newton steps with the Jacobian at the start
        (for a predicted start on a path this is all hybrj would do: its first dogleg
        step is the full Newton step), and falls back to hybr from ``x0`` as soon as a
        step fails to halve max |F|.  The fallback's evaluations are counted too.
        """
        cs = self.system
        memo: dict[str, Any] = {"x": None, "f": None, "j": None, "first": None, "nfev": 0,
                                "first_x": None}

        def fun(x: NDArray[np.float64], phi: float) -> NDArray[np.float64]:
            if memo["x"] is not None and np.array_equal(x, memo["x"]):
                return memo["f"]
            memo["nfev"] += 1
            if memo["first"] is None:
                f, jm, dphi, *_ = cs.evaluate(x, phi)
                memo["j"] = jm
                memo["first"] = (jm, dphi)
                memo["first_x"] = x.copy()
            else:
                f = cs.residual(x, phi)
            memo["x"], memo["f"] = x.copy(), f
            if float(np.max(np.abs(f))) <= self.ftol:
                raise _Converged(x.copy())
            return f

        def jac(x: NDArray[np.float64], phi: float) -> NDArray[np.float64]:
            jm = memo["j"]
            if jm is not None and np.array_equal(x, memo["first_x"]):
                return jm
            return cs.evaluate(x, phi)[1]

        message = ""
        with np.errstate(all="raise"):
            try:
                quick = self._chord_newton(phi1, x0, memo) if self.analytic else None
                if quick is not None:
                    x, res = quick
                    message = f"chord Newton: max |F| <= ftol = {self.ftol:g}"
                    nfev = memo["nfev"]
                elif self.analytic:
                    try:
                        sol = root(fun, x0, args=(phi1,), jac=jac, method="hybr",
                                   options={"xtol": self.xtol})
                        x, message = sol.x, str(sol.message).strip()
                        res = float(np.max(np.abs(cs.residual(x, phi1))))
                    except _Converged as stop:
                        x, message = stop.x, f"max |F| <= ftol = {self.ftol:g}"
                        res = float(np.max(np.abs(memo["f"])))
                    nfev = memo["nfev"]
                else:
                    sol = root(cs.residual, x0, args=(phi1,), method="hybr",
                               options={"xtol": self.xtol})
                    x, message, nfev = sol.x, str(sol.message).strip(), int(sol.nfev)
                    res = float(np.max(np.abs(cs.residual(x, phi1))))
            except (FloatingPointError, ValueError, ZeroDivisionError,
                    np.linalg.LinAlgError) as exc:
                raise ConvergenceError(
                    f"TCA at pinion roll {phi1 / DEG:.4f} deg: the contact iteration left the"
                    f" admissible region ({exc})"
                ) from exc
        if not np.all(np.isfinite(x)) or not math.isfinite(res) or res > RESIDUAL_TOL:
            raise ConvergenceError(
                f"TCA at pinion roll {phi1 / DEG:.4f} deg: hybr did not converge"
                f" ({message}; max |F| = {res:.3g} after {nfev} evaluations)"
            )
        tangent = None
        if memo["first"] is not None:
            jm, dphi = memo["first"]
            try:
                tangent = -np.linalg.solve(jm, dphi)
            except np.linalg.LinAlgError:
                tangent = None
        return CorrectorResult(x=x, nfev=nfev, residual=res, message=message,
                               start_tangent=tangent)

    def _chord_newton(self, phi1: float, x0: NDArray[np.float64], memo: dict[str, Any]
                      ) -> tuple[NDArray[np.float64], float] | None:
        """Chord-Newton corrector: (x, max |F|) if it reaches ``ftol``, else None."""
        cs = self.system
        f, jm, dphi, *_ = cs.evaluate(x0, phi1)
        memo["nfev"] += 1
        # hybr's fallback start is served from memory: F and ∂F/∂x at x0
        memo.update(first=(jm, dphi), j=jm, first_x=x0.copy(), x=x0.copy(), f=f)
        fmax = float(np.max(np.abs(f)))
        x = x0
        try:
            for _ in range(_CHORD_STEPS):
                if fmax <= self.ftol:
                    return x, fmax
                x = x - np.linalg.solve(jm, f)
                f = cs.residual(x, phi1)
                memo["nfev"] += 1
                new = float(np.max(np.abs(f)))
                if not new < 0.5 * fmax:
                    return None
                fmax = new
        except (FloatingPointError, np.linalg.LinAlgError):
            return None
        return (x, fmax) if fmax <= self.ftol else None

    # -- finished contact point ---------------------------------------------------------
    def contact(self, phi1: float, x: NDArray[np.float64], sol_info: tuple, *,
                check_blank: bool = True) -> ContactPoint:
        """Post-process a solution x (scaled) into a ContactPoint; check the blank."""
        cs = self.system
        fvec, jm, dphi, r1, n1, n2 = cs.evaluate(x, phi1)
        try:
            dx = -np.linalg.solve(jm, dphi)
        except np.linalg.LinAlgError as exc:
            raise ConvergenceError(
                f"TCA at pinion roll {phi1 / DEG:.4f} deg: singular contact Jacobian"
                " (line contact or a degenerate tangency)"
            ) from exc
        self.last_tangent = dx  # dx/dφ1′ at this solution (used by the march predictor)
        rate2 = float(dx[5])  # dφ2′/dφ1′
        e = cs.e
        # relative velocity per unit pinion rate, drive senses: ω1 = −y_f, ω2 = −x_f·rate2
        v1 = -np.array([r1[2], 0.0, -r1[0]])  # −e_y × r
        v2 = -rate2 * np.array([0.0, -(r1[2] - e), r1[1]])  # −e_x × (r − E e_z)
        nv = float(n1 @ (v1 - v2)) * MM
        point = r1 * MM
        normal = -n1 / np.linalg.norm(n1)
        surf = cs.surfaces
        u1, th1, phic, u2, th2, phi2 = (float(v) for v in x)
        # member frames: S_1 (pinion, turned by φ1′) and S_2 (gear, turned by φ2′)
        from ..geometry.frames import gear_to_fixed, pinion_to_fixed

        rot1, rot2 = pinion_to_fixed(phi1), gear_to_fixed(phi2)
        p1 = rot1.T @ (point - np.array([0.0, surf.pinion.apex_y, 0.0]))
        p2 = rot2.T @ (point - np.array([0.0, 0.0, surf.offset]))
        blank = surf.blank.check(point) if surf.blank is not None else None
        cp = ContactPoint(
            pinion_roll=phi1,
            gear_roll=phi2,
            parameters=np.array([u1 * MM, th1, phic, u2 * MM, th2]),
            point=point,
            normal=normal,
            point_pinion=p1,
            normal_pinion=rot1.T @ normal,
            point_gear=p2,
            normal_gear=rot2.T @ normal,
            ratio=1.0 / rate2 if rate2 != 0.0 else math.inf,
            normal_relative_velocity=nv,
            normals_dot=float(n1 @ n2),
            blank=blank,
            success=True,
            message=sol_info[0],
            n_iter=int(sol_info[1]),
            residual=float(sol_info[2]),
        )
        if not np.all(np.isfinite(point)) or not np.all(np.isfinite(normal)):
            raise ConvergenceError(f"TCA at pinion roll {phi1 / DEG:.4f} deg: non-finite contact")
        if check_blank:
            self.check_on_tooth(cp)
        return cp

    def check_on_tooth(self, cp: ContactPoint) -> None:
        """Raise ContactError if the contact lies off the flanks (blank, blade tips)."""
        phi = cp.pinion_roll / DEG
        u1, u2 = cp.parameters[0], cp.parameters[3]
        if u1 < 0.0:
            raise ContactError(
                f"TCA at pinion roll {phi:.4f} deg: contact below the pinion root (beyond the"
                f" pinion cutter tip, u1 = {u1 / MM:.3f} mm < 0)"
            )
        if u2 < 0.0:
            raise ContactError(
                f"TCA at pinion roll {phi:.4f} deg: contact below the gear root (beyond the"
                f" gear cutter tip, u2 = {u2 / MM:.3f} mm < 0)"
            )
        if cp.blank is not None and not cp.blank.inside:
            raise ContactError(f"TCA at pinion roll {phi:.4f} deg: contact {cp.blank.reason}")

    # -- solves ------------------------------------------------------------------------
    def solve(self, phi1: float, x0: NDArray[np.float64], *, check_blank: bool = True
              ) -> tuple[ContactPoint, NDArray[np.float64]]:
        """Contact at φ1′ [rad] from the scaled start x0; returns (ContactPoint, x)."""
        c = self.correct(phi1, x0)
        cp = self.contact(phi1, c.x, (c.message, c.nfev, c.residual), check_blank=check_blank)
        return cp, c.x

    def cold_start(self) -> tuple[float, NDArray[np.float64]]:
        """A first contact near the pitch point, without user start values (§10).

        Returns (φ1′ [rad], x scaled).  Steps: gear point at the pitch point (3×3);
        pinion cutter point at the basic cradle position; the full system with φ2′ fixed
        and φ1′ free, by Levenberg–Marquardt, polished by hybr.
        """
        cs = self.system
        surf = cs.surfaces
        pm = surf.pitch_cone.point / MM
        e = cs.e
        # 1. gear: turn P into the gear's mean axial plane, then into the cutter frame
        phi2 = -math.atan2(pm[2] - e, pm[1])
        gear = surf.gear
        from ..geometry.frames import gear_to_fixed

        p2 = gear_to_fixed(phi2).T @ (pm - np.array([0.0, 0.0, e]))
        pt = gear.rotation.T @ (p2 - gear.translation / MM)
        th2 = math.atan2(pt[1], pt[0])
        u2 = -pt[2] / cs.ca_g

        def gear_eq(y: NDArray[np.float64]) -> NDArray[np.float64]:
            return cs.gear(y[0], y[1], y[2], False)[0] - pm

        g = root(gear_eq, [u2, th2, phi2], method="hybr")
        if not g.success:
            raise ConvergenceError(
                f"TCA cold start: no gear flank point at the pitch point ({g.message})"
            )
        u2, th2, phi2 = g.x
        # 2. pinion at the basic position (φc = 0): map P back through the chain, φ1′ = 0
        pin = surf.pinion
        from ..geometry.frames import P_AT

        q = P_AT.T @ (pm - np.array([0.0, cs.h1, 0.0]))
        cm = pin.machine_rotation.T @ (q - pin.machine_translation / MM)
        tt = pin.cutter_rotation.T @ (cm - pin.cutter_translation / MM)
        th1 = math.atan2(tt[1], tt[0])
        u1 = -tt[2] / cs.ca_p

        def pinion_eq(y: NDArray[np.float64]) -> NDArray[np.float64]:
            return cs.pinion(y[0], y[1], 0.0, y[2], False)[0] - pm

        pp = root(pinion_eq, [u1, th1, 0.0], method="hybr")
        u1, th1, phi1 = pp.x if pp.success else (u1, th1, 0.0)

        # 3. full system, φ2′ fixed, φ1′ free: LM, then hybr.  If no tangency is found at
        #    the pitch-point gear angle, retry a few gear angles around it (the contact
        #    of mismatched settings can sit several degrees of roll away).
        phi2_base = phi2
        best = (math.inf, None, phi2)
        for dphi2 in _COLD_GEAR_OFFSETS:
            phi2_try = phi2 + dphi2

            def swapped(y: NDArray[np.float64], phi2_try: float = phi2_try) -> NDArray:
                x = np.array([y[0], y[1], y[2], y[3], y[4], phi2_try])
                return cs.residual(x, y[5])

            y0 = np.array([u1, th1, 0.0, u2, th2, phi1 + dphi2 * surf.ratio])
            with np.errstate(all="raise"):
                try:
                    lm = least_squares(swapped, y0, method="lm", xtol=1e-14, ftol=1e-14)
                    hy = root(swapped, lm.x, method="hybr", options={"xtol": XTOL})
                    res = float(np.max(np.abs(swapped(hy.x))))
                except (FloatingPointError, ValueError, ZeroDivisionError):
                    continue
            if res < best[0]:
                best = (res, hy.x, phi2_try)
            if res <= RESIDUAL_TOL:
                break
        res, y, phi2 = best
        if y is None or res > RESIDUAL_TOL:
            raise ConvergenceError(
                "TCA cold start: no tangency of the flanks for gear roll angles within"
                f" ±{max(_COLD_GEAR_OFFSETS) / DEG:.0f} deg of the pitch point"
                f" (gear roll {phi2_base / DEG:.3f} deg; best max |F| = {res:.3g}): the machine"
                " settings"
                " give no contact near the design point"
            )
        return float(y[5]), np.array([y[0], y[1], y[2], y[3], y[4], phi2])


def hermite_predict(phi_a: float, x_a: NDArray, dx_a: NDArray, phi_b: float, x_b: NDArray,
                    dx_b: NDArray, phi: float) -> NDArray[np.float64]:
    """Cubic Hermite extrapolation of x(φ) from two solutions with their tangents."""
    h = phi_b - phi_a
    t = (phi - phi_a) / h
    h00 = 2 * t**3 - 3 * t**2 + 1
    h10 = t**3 - 2 * t**2 + t
    h01 = -2 * t**3 + 3 * t**2
    h11 = t**3 - t**2
    return h00 * x_a + h10 * h * dx_a + h01 * x_b + h11 * h * dx_b
