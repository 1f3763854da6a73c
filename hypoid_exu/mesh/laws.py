"""Mesh force laws: the normal force of one tooth pair from its approach.

The approach c of a pair is its compression along the normal [m], positive when the
teeth press into each other; ċ is its rate [m/s].  A law turns (c, ċ) into the normal
force F ≥ 0 of that pair (compression positive) and gives the tangent (∂F/∂c, ∂F/∂ċ)
that the implicit solver's Jacobian uses.  The connector sums the forces of all pairs and
both flanks and applies each at its contact point (docs/nonlinear.md).

Laws are called with plain floats, once per pair and flank, inside the time integration:
keep them to arithmetic.  Any object with the methods of :class:`MeshForceLaw` is a law
(structural typing); :class:`LinearMeshLaw` and :class:`ContactLaw` are the two shipped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from ..errors import DesignError

__all__ = ["ContactLaw", "LinearMeshLaw", "MeshForceLaw"]


@runtime_checkable
class MeshForceLaw(Protocol):
    """What the mesh connector needs from a force law.

    ``two_sided`` True means the law also pulls (negative F): it then acts on one
    effective pair only and never separates, as the paper's mesh spring.
    """

    two_sided: bool

    def force(self, approach: float, approach_rate: float, time: float,
              pinion_roll: float) -> float:
        """Normal force F [N] of one pair from its approach c [m] and rate ċ [m/s].

        ``time`` [s] and ``pinion_roll`` φ₁ [rad] allow laws that vary in time or with
        the mesh position.
        """
        ...

    def tangent(self, approach: float, approach_rate: float, time: float,
                pinion_roll: float) -> tuple[float, float]:
        """(∂F/∂c [N/m], ∂F/∂ċ [N s/m]) at the same arguments."""
        ...


def _check_positive(where: str, name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            math.isfinite(value) and value > 0.0):
        raise DesignError(f"{where}: {name}={value!r}, expected a finite number > 0")
    return float(value)


def _check_nonnegative(where: str, name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            math.isfinite(value) and value >= 0.0):
        raise DesignError(f"{where}: {name}={value!r}, expected a finite number >= 0")
    return float(value)


@dataclass(frozen=True, kw_only=True)
class LinearMeshLaw:
    """F = K_m·c + C_m·ċ: the paper's two-sided mesh spring (eq. 30), never separating.

    Parameters
    ----------
    stiffness : float
        Mesh stiffness K_m [N/m].
    damping : float
        Mesh damping C_m [N s/m].
    """

    stiffness: float
    damping: float = 0.0
    two_sided: bool = True

    def __post_init__(self) -> None:
        _check_positive("linear mesh law", "stiffness", self.stiffness)
        _check_nonnegative("linear mesh law", "damping", self.damping)

    def force(self, approach: float, approach_rate: float, time: float,
              pinion_roll: float) -> float:
        return self.stiffness * approach + self.damping * approach_rate

    def tangent(self, approach: float, approach_rate: float, time: float,
                pinion_roll: float) -> tuple[float, float]:
        return self.stiffness, self.damping


@dataclass(frozen=True, kw_only=True)
class ContactLaw:
    """One-sided pair contact: F = max(0, k_p·c^e + c_p·ċ) while c > 0, else 0.

    Rigid teeth joined by a pair spring: load sharing between pairs and the variation of
    the mesh stiffness over the cycle follow from the gaps between pairs, not from inputs.
    The damping acts only in contact and the force never pulls.

    Parameters
    ----------
    pair_stiffness : float
        k_p [N/m^e] (for e = 1: [N/m]).
    pair_damping : float
        c_p [N s/m] (the paper's convention: c_p = β·k_p).
    exponent : float
        e ≥ 1: 1 a linear spring, 1.5 Hertzian point contact.
    """

    pair_stiffness: float
    pair_damping: float = 0.0
    exponent: float = 1.0
    two_sided: bool = False

    def __post_init__(self) -> None:
        _check_positive("contact law", "pair_stiffness", self.pair_stiffness)
        _check_nonnegative("contact law", "pair_damping", self.pair_damping)
        e = _check_positive("contact law", "exponent", self.exponent)
        if e < 1.0 or e > 3.0:
            raise DesignError(f"contact law: exponent={self.exponent!r}, expected a number in"
                              " [1, 3] (1 linear, 1.5 Hertz)")

    def force(self, approach: float, approach_rate: float, time: float,
              pinion_roll: float) -> float:
        if approach <= 0.0:
            return 0.0
        spring = (self.pair_stiffness * approach if self.exponent == 1.0
                  else self.pair_stiffness * approach ** self.exponent)
        f = spring + self.pair_damping * approach_rate
        return f if f > 0.0 else 0.0

    def tangent(self, approach: float, approach_rate: float, time: float,
                pinion_roll: float) -> tuple[float, float]:
        if approach <= 0.0 or self.force(approach, approach_rate, time, pinion_roll) <= 0.0:
            return 0.0, 0.0
        k = (self.pair_stiffness if self.exponent == 1.0 else
             self.exponent * self.pair_stiffness * approach ** (self.exponent - 1.0))
        return k, self.pair_damping
