"""Mesh force laws: the normal force of one tooth pair from its approach.

The approach c of a pair is its compression along the normal [m], positive when the
teeth press into each other; ċ is its rate [m/s].  A law turns (c, ċ) into the normal
force F ≥ 0 of that pair (compression positive) and gives the tangent (∂F/∂c, ∂F/∂ċ)
that the implicit solver's Jacobian uses.  The connector sums the forces of all pairs and
both flanks and applies each at its contact point (docs/nonlinear.md).

Laws are called with plain floats, once per pair and flank, inside the time integration:
keep them to arithmetic.  Any object with the methods of :class:`MeshForceLaw` is a law
(structural typing); :class:`LinearMeshLaw` and :class:`ContactLaw` are shipped here,
:class:`~hypoid_exu.mesh.hertz_law.HertzLaw` in its own module, and
:mod:`hypoid_exu.mesh.laws` maps the design file's ``[mesh] law`` to them.

A law declares where it is zero (:meth:`MeshForceLaw.zero_below`): the kernels skip a
pair whose approach lies below that bound and evaluate every other pair, so a law that
pushes at c <= 0 keeps its force.  A law may also offer a compiled form
(:class:`CompiledMeshLaw`): a numba-compiled pair loop and its parameters, which the
spinning kernel then runs instead of its Python loop (:mod:`hypoid_exu.mesh.compiled`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from .contact_force import contact_force

__all__ = ["DEFAULT_DAMPING_DEPTH", "DEFAULT_SMOOTHING", "SKIP_FACTOR", "CompiledMeshLaw",
           "ContactLaw", "LinearMeshLaw", "MeshForceLaw", "contact_force"]

#: a smoothed one-sided law is skipped this many smoothing widths s below contact: its
#: force there is below 1e-4·k·s (0.1 mN for k = 1e9 N/m, s = 0.01 µm)
SKIP_FACTOR = 50.0


@runtime_checkable
class MeshForceLaw(Protocol):
    """What the mesh connector needs from a force law.

    ``two_sided`` True means the law also pulls (negative F): it then acts on one
    effective pair only and never separates, as the paper's mesh spring.
    """

    @property
    def two_sided(self) -> bool:
        """True for a law that pulls as well as pushes (one effective pair)."""
        ...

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

    def zero_below(self) -> float:
        """Approach c [m] below which the law's force and tangent are zero, whatever ċ,
        the time and the roll: the kernels skip such a pair.  −inf for a law that pushes
        (or pulls) at every approach; a law whose force only becomes negligible (a
        smoothed kink) returns where it is below round-off of the mesh loads."""
        ...


@runtime_checkable
class CompiledMeshLaw(Protocol):
    """A law that the spinning kernel can evaluate in its compiled pair loop."""

    def compiled_form(self) -> tuple[Any, NDArray[np.float64]] | None:
        """(entry, parameters) or None (then the kernel runs its Python loop).

        ``entry(blob, mode) -> int`` is a numba-compiled function of the packed kernel
        that calls :func:`hypoid_exu.mesh.compiled.evaluate` with the law's scalar
        function ``pair(p, c, ċ) -> (F, ∂F/∂c, ∂F/∂ċ)`` (see
        :mod:`hypoid_exu.mesh.compiled_laws`); ``parameters`` (at most
        :data:`hypoid_exu.mesh.compiled.LAW_SLOTS` numbers) is the ``p`` it receives.
        """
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

    def zero_below(self) -> float:
        """−inf: the spring pushes and pulls at every approach."""
        return -math.inf

    def compiled_form(self) -> tuple[Any, NDArray[np.float64]] | None:
        """The compiled pair loop of this exact class (a subclass runs the Python loop)."""
        if type(self) is not LinearMeshLaw:
            return None
        from .compiled_laws import evaluate_linear

        return evaluate_linear, np.array([self.stiffness, self.damping])


#: default smoothing width of the contact law's kinks [m]: 0.01 µm, a thousandth of a
#: typical tooth approach, enough for Newton not to cycle between contact states
DEFAULT_SMOOTHING = 1e-8
#: default approach over which the contact damping builds up [m]: 0.1 µm, a few
#: hundredths of a loaded tooth approach (the damping of a preloaded pair is unchanged)
DEFAULT_DAMPING_DEPTH = 1e-7


@dataclass(frozen=True, kw_only=True)
class ContactLaw:
    """One-sided pair contact: F = max(0, k_p·c^e + ρ(c)·c_p·ċ) while c > 0, else 0.

    Rigid teeth joined by a pair spring: load sharing between pairs and the variation of
    the mesh stiffness over the cycle follow from the gaps between pairs, not from inputs.
    The damping acts only in contact and the force never pulls.

    The damping builds up over the first ``damping_depth`` of approach, ρ = 3u² − 2u³
    with u = min(1, c/d) (the penetration-dependent damping of multibody impact models):
    a pair that meets at an approach rate ċ starts with zero force instead of the step
    c_p·ċ of a plain spring-damper, which no finite time step can follow — a tooth that
    engages at its edge meets at metres per second.  Beyond d the law is the
    spring-damper; d = 0 gives it everywhere.

    The two kinks (touching at c = 0, the force reaching zero while the teeth separate
    fast) are rounded over ``smoothing`` s: with c⁺ = ½(c + √(c² + s²)), H = dc⁺/dc and
    f = k_p (c⁺)^e + c_p ċ, the force is F = H·½(f + √(f² + (k_p s)²)).  Away from the
    kinks the law is exact to (s/c)² (a separated pair at 1 µm carries ~1e-4·k_p·s);
    an implicit integrator's Newton iteration then converges instead of cycling between
    "in contact" and "separated" near a kink.  s = 0 gives the sharp law.

    Parameters
    ----------
    pair_stiffness : float
        k_p [N/m^e] (for e = 1: [N/m]).
    pair_damping : float
        c_p [N s/m] (the paper's convention: c_p = β·k_p).
    exponent : float
        e ≥ 1: 1 a linear spring, 1.5 Hertzian point contact.
    smoothing : float
        s [m] >= 0, default :data:`DEFAULT_SMOOTHING`.
    damping_depth : float
        d [m] >= 0, default :data:`DEFAULT_DAMPING_DEPTH`.
    """

    pair_stiffness: float
    pair_damping: float = 0.0
    exponent: float = 1.0
    smoothing: float = DEFAULT_SMOOTHING
    damping_depth: float = DEFAULT_DAMPING_DEPTH
    two_sided: bool = False

    def __post_init__(self) -> None:
        _check_positive("contact law", "pair_stiffness", self.pair_stiffness)
        _check_nonnegative("contact law", "pair_damping", self.pair_damping)
        _check_nonnegative("contact law", "smoothing", self.smoothing)
        _check_nonnegative("contact law", "damping_depth", self.damping_depth)
        e = _check_positive("contact law", "exponent", self.exponent)
        if e < 1.0 or e > 3.0:
            raise DesignError(f"contact law: exponent={self.exponent!r}, expected a number in"
                              " [1, 3] (1 linear, 1.5 Hertz)")

    def _parts(self, c: float, cd: float) -> tuple[float, float, float]:
        """(F, dF/dc, dF/dċ) with the smoothing of the class docstring."""
        return contact_force(self.pair_stiffness, self.pair_damping, self.exponent,
                             self.smoothing, self.damping_depth, c, cd)

    def force(self, approach: float, approach_rate: float, time: float,
              pinion_roll: float) -> float:
        return self._parts(approach, approach_rate)[0]

    def tangent(self, approach: float, approach_rate: float, time: float,
                pinion_roll: float) -> tuple[float, float]:
        _, k, d = self._parts(approach, approach_rate)
        return k, d

    def zero_below(self) -> float:
        """0 for the sharp law (s = 0: exactly zero for c <= 0); −:data:`SKIP_FACTOR`·s
        for the smoothed law, whose force decays as (s/c)² away from contact."""
        return -SKIP_FACTOR * self.smoothing

    def compiled_form(self) -> tuple[Any, NDArray[np.float64]] | None:
        """The compiled pair loop of this exact class (a subclass runs the Python loop)."""
        if type(self) is not ContactLaw:
            return None
        from .compiled_laws import evaluate_contact

        return evaluate_contact, np.array([self.pair_stiffness, self.pair_damping,
                                           self.exponent, self.smoothing, self.damping_depth])
