"""The corrector of one contact solve: chord Newton, then MINPACK hybr (docs/tca.md, step 3).

The solver is MINPACK's modified Powell hybrid method (``scipy.optimize.root``,
``method='hybr'``) with the analytic Jacobian of :mod:`.system`; along a path the start
value comes from the predictor (:mod:`.predictor`), so a corrector needs only a few
function evaluations.  The result reports the residual evaluations and the ``residual``
(max |F|, scaled units: mm and rad); a failure raises ConvergenceError naming the roll
angle and the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import root

from ..errors import ConvergenceError
from ..units import DEG
from .system import ContactSystem

__all__ = ["FTOL", "NUMERIC_ERRORS", "RESIDUAL_TOL", "XTOL", "CorrectorResult", "correct",
           "max_abs"]

#: relative step tolerance of hybr
XTOL = 1e-12
#: residual stop of the analytic solver, max |F| in mm and rad: 1e-12 mm = 1 fm
FTOL = 1e-12
#: chord-Newton steps tried before falling back to hybr
_CHORD_STEPS = 6
#: a solve is accepted if max |F| (mm, rad) is below this: 1e-9 mm = 1 pm in position
RESIDUAL_TOL = 1e-9
#: numerical failures of an iteration that left the admissible region
NUMERIC_ERRORS = (FloatingPointError, ValueError, ZeroDivisionError, np.linalg.LinAlgError)


@dataclass(frozen=True)
class CorrectorResult:
    """Raw result of one corrector solve (scaled units: mm, rad)."""

    x: NDArray[np.float64]
    nfev: int  # residual evaluations
    residual: float  # max |F|
    message: str
    start_tangent: NDArray[np.float64] | None  # dx/dφ1′ at the start point (analytic)


class _HybrCallbacks:
    """F and ∂F/∂x at one roll angle for hybr, with the corrector's bookkeeping.

    * :meth:`start` evaluates F and ∂F/∂x together at the start x0 (the chord-Newton
      steps use them; hybrj, if it runs, asks for both there first);
    * a repeated call at the same x is served from memory (scipy evaluates the start once
      to check it before MINPACK evaluates it again);
    * the first iterate with max |F| <= ``ftol`` is recorded: MINPACK tests only the
      step size, which for this ill-conditioned system (cond ≈ 1e6) keeps iterating at
      the round-off floor, so that iterate, not hybr's last one, is the solution.
    """

    def __init__(self, system: ContactSystem, phi1: float, ftol: float) -> None:
        self.system = system
        self.phi1 = phi1
        self.ftol = ftol
        self.n_evaluations = 0
        self.start_x: NDArray[np.float64] | None = None
        self.start_jacobian: NDArray[np.float64] | None = None
        self.start_dphi: NDArray[np.float64] | None = None
        self.converged_x: NDArray[np.float64] | None = None
        self.converged_f: NDArray[np.float64] | None = None
        self._last_x: NDArray[np.float64] | None = None
        self._last_f: NDArray[np.float64] | None = None

    def start(self, x0: NDArray[np.float64]
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Evaluate F and ∂F/∂x at the start x0 and remember them: (F, ∂F/∂x)."""
        f, jm, dphi, *_ = self.system.evaluate(x0, self.phi1)
        self.n_evaluations += 1
        self.start_x, self.start_jacobian, self.start_dphi = x0.copy(), jm, dphi
        self._last_x, self._last_f = x0.copy(), f
        return f, jm

    def residual(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """F(x) for hybr."""
        if self._last_x is not None and np.array_equal(x, self._last_x):
            assert self._last_f is not None
            return self._last_f
        self.n_evaluations += 1
        f = self.system.residual(x, self.phi1)
        self._last_x, self._last_f = x.copy(), f
        if self.converged_x is None and float(np.max(np.abs(f))) <= self.ftol:
            self.converged_x, self.converged_f = x.copy(), f
        return f

    def jacobian(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """∂F/∂x for hybr; the start's from memory."""
        if (self.start_x is not None and self.start_jacobian is not None
                and np.array_equal(x, self.start_x)):
            return self.start_jacobian
        return self.system.evaluate(x, self.phi1)[1]

    def start_tangent(self) -> NDArray[np.float64] | None:
        """dx/dφ1′ at the start point, from the Jacobian evaluated there (None if singular)."""
        if self.start_jacobian is None or self.start_dphi is None:
            return None
        try:
            tangent = -np.linalg.solve(self.start_jacobian, self.start_dphi)
        except np.linalg.LinAlgError:
            return None
        return np.asarray(tangent, dtype=np.float64)



def max_abs(f: NDArray[np.float64]) -> float:
    """max |F| of a residual vector [its unit]."""
    return float(np.max(np.abs(f)))



def correct(system: ContactSystem, phi1: float, x0: NDArray[np.float64], *, analytic: bool,
            xtol: float, ftol: float) -> CorrectorResult:
    """Solve the contact system at φ1′ [rad] from the scaled start x0 (mm, rad).

    Returns a CorrectorResult (scaled solution, residual evaluations, max |F|
    [mm, rad], message).

    Analytic mode first tries a few chord-Newton steps with the Jacobian at the start
    (for a predicted start on a path this is all hybrj would do: its first dogleg
    step is the full Newton step) and stops as soon as max |F| <= ``ftol``.  If a
    step fails to halve max |F| it falls back to hybr with the analytic Jacobian from
    ``x0`` (see :class:`_HybrCallbacks`); the fallback's evaluations are counted too.
    Finite-difference mode is plain ``root(method='hybr')`` (the paper's method).

    Raises ConvergenceError if the iteration fails or ends above RESIDUAL_TOL.
    """
    callbacks = _HybrCallbacks(system, phi1, ftol)
    with np.errstate(all="raise"):
        try:
            if analytic:
                x, res, message, nfev = _correct_analytic(system, phi1, x0, callbacks,
                                                          xtol=xtol, ftol=ftol)
            else:
                x, res, message, nfev = _correct_finite_difference(system, phi1, x0,
                                                                   xtol=xtol)
        except NUMERIC_ERRORS as exc:
            raise ConvergenceError(
                f"TCA at pinion roll {phi1 / DEG:.4f} deg: the contact iteration left the"
                f" admissible region ({exc})"
            ) from exc
    if not np.all(np.isfinite(x)) or not math.isfinite(res) or res > RESIDUAL_TOL:
        raise ConvergenceError(
            f"TCA at pinion roll {phi1 / DEG:.4f} deg: hybr did not converge"
            f" ({message}; max |F| = {res:.3g} after {nfev} evaluations)"
        )
    return CorrectorResult(x=x, nfev=nfev, residual=res, message=message,
                           start_tangent=callbacks.start_tangent())


def _correct_analytic(system: ContactSystem, phi1: float, x0: NDArray[np.float64],
                      callbacks: _HybrCallbacks, *, xtol: float, ftol: float
                      ) -> tuple[NDArray[np.float64], float, str, int]:
    """Chord Newton, else hybr with the analytic Jacobian: (x, max |F|, message, nfev)."""
    quick = _chord_newton(system, phi1, x0, callbacks, ftol=ftol)
    if quick is not None:
        x, res = quick
        return x, res, f"chord Newton: max |F| <= ftol = {ftol:g}", callbacks.n_evaluations
    sol = root(callbacks.residual, x0, jac=callbacks.jacobian, method="hybr",
               options={"xtol": xtol})
    if callbacks.converged_x is not None and callbacks.converged_f is not None:
        x, res = callbacks.converged_x, max_abs(callbacks.converged_f)
        message = f"max |F| <= ftol = {ftol:g}"
    else:
        x, message = sol.x, str(sol.message).strip()
        res = max_abs(system.residual(x, phi1))
    return x, res, message, callbacks.n_evaluations


def _correct_finite_difference(system: ContactSystem, phi1: float, x0: NDArray[np.float64],
                               *, xtol: float) -> tuple[NDArray[np.float64], float, str, int]:
    """Plain hybr with MINPACK's forward-difference Jacobian: (x, max |F|, message, nfev)."""
    sol = root(system.residual, x0, args=(phi1,), method="hybr", options={"xtol": xtol})
    x = sol.x
    return x, max_abs(system.residual(x, phi1)), str(sol.message).strip(), int(sol.nfev)


def _chord_newton(system: ContactSystem, phi1: float, x0: NDArray[np.float64],
                  callbacks: _HybrCallbacks, *, ftol: float
                  ) -> tuple[NDArray[np.float64], float] | None:
    """Chord-Newton corrector: (x, max |F|) if it reaches ``ftol``, else None."""
    # F and ∂F/∂x at x0, also kept for hybr's fallback start
    f, jm = callbacks.start(x0)
    fmax = max_abs(f)
    x = x0
    try:
        for _ in range(_CHORD_STEPS):
            if fmax <= ftol:
                return x, fmax
            x = x - np.linalg.solve(jm, f)
            f = system.residual(x, phi1)
            callbacks.n_evaluations += 1
            new = max_abs(f)
            if not new < 0.5 * fmax:
                return None
            fmax = new
    except (FloatingPointError, np.linalg.LinAlgError):
        return None
    return (x, fmax) if fmax <= ftol else None
