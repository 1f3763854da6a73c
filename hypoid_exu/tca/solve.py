"""One contact solve of the TCA system, and the automatic cold start (docs/tca.md, steps 3–4).

:class:`ContactSolver` ties together the corrector (:mod:`.corrector`: chord Newton,
then MINPACK's modified Powell hybrid method with the analytic Jacobian of
:mod:`.system`), the post-processing of a solution into a :class:`.ContactPoint` with
its tangent dx/dφ1′ for the predictor (:mod:`.predictor`), and the cold start
(:mod:`.cold_start`), which needs no user start values.

Every solve reports ``success``, ``message``, ``n_iter`` (function evaluations) and the
``residual`` (max |F|, scaled units: mm and rad); a failure raises ConvergenceError, a
contact off the tooth ContactError, each naming the roll angle and the reason.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..errors import ContactError, ConvergenceError
from ..geometry.arrays import read_only
from ..geometry.frames import gear_to_fixed, pinion_to_fixed
from ..units import DEG, MM
from .cold_start import first_contact
from .contact_point import ContactPoint, SolvedContact
from .corrector import FTOL, XTOL, CorrectorResult, correct
from .system import ContactSystem

__all__ = ["ContactSolver"]


class ContactSolver:
    """Solves the contact system of a pair of flanks at given pinion roll angles.

    Solutions ``x`` are in the solver's scaled units: (u1 [mm], θ1 [rad], φc [rad],
    u2 [mm], θ2 [rad], φ2′ [rad]).

    Parameters
    ----------
    system : ContactSystem
        The contact system of the two flanks.
    analytic : bool
        True: chord Newton, then hybr, with the analytic Jacobian; False: plain hybr with
        MINPACK's forward-difference Jacobian (the paper's method; the benchmark's
        reference).
    xtol : float
        Relative step tolerance of hybr [-].
    ftol : float
        Residual stop, max |F| [mm, rad] (analytic mode).
    """

    def __init__(self, system: ContactSystem, *, analytic: bool = True,
                 xtol: float = XTOL, ftol: float = FTOL) -> None:
        self.system = system
        self.analytic = analytic
        self.xtol = xtol
        self.ftol = ftol

    # -- raw corrector -----------------------------------------------------------------
    def correct(self, phi1: float, x0: NDArray[np.float64]) -> CorrectorResult:
        """Solve the contact system at φ1′ [rad] from the scaled start x0 (mm, rad).

        Returns a CorrectorResult; see :func:`.corrector.correct` (chord Newton, then
        hybr, in analytic mode; plain hybr otherwise).  Raises ConvergenceError if the
        iteration fails or ends above RESIDUAL_TOL.
        """
        return correct(self.system, phi1, x0, analytic=self.analytic, xtol=self.xtol,
                       ftol=self.ftol)

    # -- finished contact point ---------------------------------------------------------
    def finish(self, phi1: float, solution: CorrectorResult, *,
               check_blank: bool = True) -> SolvedContact:
        """Post-process a corrector solution at φ1′ [rad] into a contact; check the blank.

        Parameters
        ----------
        phi1 : float
            Pinion roll φ1′ [rad] of the solution.
        solution : CorrectorResult
            The solution (scaled units) and its solver report.
        check_blank : bool
            Raise ContactError if the contact lies off the tooth.

        Returns
        -------
        SolvedContact
            The ContactPoint (SI) with the scaled solution and its tangent dx/dφ1′.
        """
        cs = self.system
        x = solution.x
        _, jm, dphi, point1, normal1, normal2 = cs.evaluate(x, phi1)
        try:
            dx = -np.linalg.solve(jm, dphi)
        except np.linalg.LinAlgError as exc:
            raise ConvergenceError(
                f"TCA at pinion roll {phi1 / DEG:.4f} deg: singular contact Jacobian"
                " (line contact or a degenerate tangency)"
            ) from exc
        rate2 = float(dx[5])  # dφ2′/dφ1′
        offset_mm = cs.offset_mm
        # relative velocity per unit pinion rate, drive senses: ω1 = −y_f, ω2 = −x_f·rate2
        v1 = -np.array([point1[2], 0.0, -point1[0]])  # −e_y × r
        if cs.gear_moved:  # about the moved gear axis through its moved crossing point
            v2 = -rate2 * np.cross(cs.gear_axis, point1 - cs.gear_origin_mm)
        else:
            v2 = -rate2 * np.array([0.0, -(point1[2] - offset_mm), point1[1]])  # −e_x × (r − E e_z)
        nv = float(normal1 @ (v1 - v2)) * MM
        point = point1 * MM
        normal = -normal1 / np.linalg.norm(normal1)
        surf = cs.surfaces
        u1, th1, phic, u2, th2, phi2 = (float(v) for v in x)
        # member frames: S_1 (pinion, turned by φ1′) and S_2 (gear, turned by φ2′)
        rot1, rot2 = pinion_to_fixed(phi1), gear_to_fixed(phi2)
        p1 = rot1.T @ (point - np.array([0.0, surf.pinion.apex_y, 0.0]))
        if cs.gear_moved:  # S_2 turned with the gear axis, its origin moved
            if cs.gear_turn is not None:
                rot2 = cs.gear_turn @ rot2
            p2 = rot2.T @ (point - cs.gear_origin_mm * MM)
        else:
            p2 = rot2.T @ (point - np.array([0.0, 0.0, surf.offset]))
        blank = surf.blank.check(point) if surf.blank is not None else None
        cp = ContactPoint(
            pinion_roll=phi1,
            gear_roll=phi2,
            parameters=read_only(np.array([u1 * MM, th1, phic, u2 * MM, th2])),
            point=read_only(point),
            normal=read_only(normal),
            point_pinion=read_only(p1),
            normal_pinion=read_only(rot1.T @ normal),
            point_gear=read_only(p2),
            normal_gear=read_only(rot2.T @ normal),
            ratio=1.0 / rate2 if rate2 != 0.0 else math.inf,
            normal_relative_velocity=nv,
            normals_dot=float(normal1 @ normal2),
            blank=blank,
            success=True,
            message=solution.message,
            n_iter=int(solution.nfev),
            residual=float(solution.residual),
        )
        if not np.all(np.isfinite(point)) or not np.all(np.isfinite(normal)):
            raise ConvergenceError(f"TCA at pinion roll {phi1 / DEG:.4f} deg: non-finite contact")
        if check_blank:
            self.check_on_tooth(cp)
        return SolvedContact(contact=cp, x=x, tangent=dx, n_evaluations=solution.nfev)

    def check_on_tooth(self, cp: ContactPoint) -> None:
        """Raise ContactError, naming the roll angle [deg] and the reason, if the contact
        lies off the flanks (blank, blade tips)."""
        off = cp.off_tooth
        if off is not None:
            raise ContactError(
                f"TCA at pinion roll {cp.pinion_roll / DEG:.4f} deg: contact {off.message}")

    # -- solves ------------------------------------------------------------------------
    def solve_contact(self, phi1: float, x0: NDArray[np.float64], *, check_blank: bool = True
                      ) -> SolvedContact:
        """Contact at φ1′ [rad] from the scaled start x0 (mm, rad): correct, then finish.

        Returns a SolvedContact; raises ConvergenceError, or ContactError (if
        ``check_blank``) for a contact off the tooth.
        """
        return self.finish(phi1, self.correct(phi1, x0), check_blank=check_blank)

    def solve(self, phi1: float, x0: NDArray[np.float64], *, check_blank: bool = True
              ) -> tuple[ContactPoint, NDArray[np.float64]]:
        """Contact at φ1′ [rad] from the scaled start x0; returns (ContactPoint, x)."""
        solved = self.solve_contact(phi1, x0, check_blank=check_blank)
        return solved.contact, solved.x

    def cold_start(self) -> tuple[float, NDArray[np.float64]]:
        """A first contact near the pitch point, without user start values.

        Returns (φ1′ [rad], x scaled).  Steps: the gear flank point at the pitch point
        (3×3); the pinion cutter point of the same point at the basic cradle position;
        the full system with φ2′ fixed and φ1′ free, by Levenberg–Marquardt, polished by
        hybr (hybr alone can jump to a far-away root from such a start, the Jacobian
        being nearly singular along the long axis of the contact ellipse).
        """
        return first_contact(self.system)
