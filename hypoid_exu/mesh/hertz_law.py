"""Hertzian pair contact: F = k_h·c^(3/2) with damping proportional to the contact stiffness.

The spring is Hertz's point contact of two curved flanks, F_s = k_h·c^{3/2} for c > 0 (an
ideal elastic contact of constant curvatures; the exponent is fixed, unlike
:class:`~hypoid_exu.mesh.force_law.ContactLaw`'s free exponent).  The damping rule is
separate: the damping coefficient is β times the contact stiffness,

    C(c) = β·dF_s/dc = (3/2)·β·k_h·√c,    F = max(0, F_s + C(c)·ċ),

so that at every operating point the linearised pair has C = βK, the paper's
stiffness-proportional convention (β = ``[damping] beta_s``), and the damping vanishes
with the contact stiffness as the teeth touch: a pair that meets at a finite approach
rate starts from zero force (no step c_p·ċ as a spring-damper has), without a
build-up depth as the contact law needs.  The force never pulls (the max), and the law
is exactly zero for c <= 0 (:meth:`HertzLaw.zero_below` = 0).  Why not Hunt–Crossley's
F = k_h c^{3/2}(1 + αċ): its damping ratio at a static approach c₀ is ∝ α·c₀, so the
linearised damping would change with the load, and α needs a restitution coefficient
and impact speed that the design file does not hold.

The tangent ∂F/∂c = (3/2)k_h√c + (3/4)βk_h·ċ/√c grows as 1/√c at first touch while ċ ≠ 0
(the force itself stays continuous); it is the exact derivative Newton needs.

The pair loop of the spinning kernel is compiled for this law through
:meth:`HertzLaw.compiled_form` (:func:`hertz_pair` and :func:`evaluate_hertz`, see
:mod:`hypoid_exu.mesh.compiled`).  ``[mesh] law = "hertz"`` selects it in the design file
(:mod:`hypoid_exu.mesh.laws`); the pair stiffness is ``pair_stiffness_N_per_m`` read as
k_h [N/m^1.5] or calibrated, as for the contact law, so that the cycle-mean mesh
stiffness at the design load is K_m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from .compiled import evaluate, unpack

__all__ = ["HertzLaw", "evaluate_hertz", "hertz_force", "hertz_pair"]


def hertz_force(k: float, beta: float, c: float, cd: float) -> tuple[float, float, float]:
    """(F [N], ∂F/∂c [N/m], ∂F/∂ċ [N s/m]) of :class:`HertzLaw` with k_h = k [N/m^1.5] and
    β = beta [s] at the approach c [m] and its rate ċ = cd [m/s]."""
    if c <= 0.0:
        return 0.0, 0.0, 0.0
    root = math.sqrt(c)
    stiffness = 1.5 * k * root  # dF_s/dc
    damping = beta * stiffness  # C(c)
    f = k * c * root + damping * cd
    if f <= 0.0:  # separating faster than the spring pushes: the teeth do not pull
        return 0.0, 0.0, 0.0
    return f, stiffness + 0.75 * beta * k / root * cd, damping


_hertz = numba.njit(cache=True)(hertz_force)


@numba.njit(cache=True)
def hertz_pair(p: NDArray[np.float64], c: float, cd: float) -> tuple[float, float, float]:
    """:func:`hertz_force` with p = [k_h, β], the compiled loop's scalar law."""
    return _hertz(p[0], p[1], c, cd)


@numba.njit(cache=True)
def evaluate_hertz(b: NDArray[np.float64], mode: int) -> int:
    """The compiled pair loop of the Hertz law."""
    inp, data, cells, force, jac, rows, work, relief = unpack(b)
    return evaluate(inp, mode, data, cells, force, jac, rows, work, relief, hertz_pair)


def _check(name: str, value: float, lower: float, strict: bool) -> None:
    ok = (not isinstance(value, bool) and isinstance(value, (int, float))
          and math.isfinite(value) and (value > lower if strict else value >= lower))
    if not ok:
        raise DesignError(f"Hertz law: {name}={value!r}, expected a finite number"
                          f" {'>' if strict else '>='} {lower:g}")


@dataclass(frozen=True, kw_only=True)
class HertzLaw:
    """One-sided Hertzian pair contact (see the module docstring).

    Parameters
    ----------
    stiffness : float
        k_h [N/m^1.5], > 0.
    damping_factor : float
        β [s] >= 0: the damping coefficient is β·dF_s/dc.
    """

    stiffness: float
    damping_factor: float = 0.0
    two_sided: bool = False

    def __post_init__(self) -> None:
        _check("stiffness", self.stiffness, 0.0, True)
        _check("damping_factor", self.damping_factor, 0.0, False)
        if self.two_sided:
            raise DesignError("Hertz law: two_sided=True, expected False (a Hertzian"
                              " contact only pushes)")

    @property
    def pair_stiffness(self) -> float:
        """k_h [N/m^1.5] (the name the designs and results give a pair stiffness)."""
        return self.stiffness

    def force(self, approach: float, approach_rate: float, time: float,
              pinion_roll: float) -> float:
        return hertz_force(self.stiffness, self.damping_factor, approach, approach_rate)[0]

    def tangent(self, approach: float, approach_rate: float, time: float,
                pinion_roll: float) -> tuple[float, float]:
        _, k, d = hertz_force(self.stiffness, self.damping_factor, approach, approach_rate)
        return k, d

    def zero_below(self) -> float:
        """0: no force and no tangent at c <= 0."""
        return 0.0

    def compiled_form(self) -> tuple[Any, NDArray[np.float64]] | None:
        """The compiled pair loop of this exact class (a subclass runs the Python loop)."""
        if type(self) is not HertzLaw:
            return None
        return evaluate_hertz, np.array([self.stiffness, self.damping_factor])
