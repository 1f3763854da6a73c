"""The mesh force law, pure numpy.

The law is written once and evaluated three ways: with numpy arrays (post-processing,
tests), inside a Python user function of the Exudyn connector, and recorded as a symbolic
expression that Exudyn evaluates in C++ (``xp = exudyn.symbolic``), so it uses only
arithmetic — no Python ``if`` on values (it would be frozen when a symbolic function is
recorded).  The excitation ε(t) lives in :mod:`hypoid_exu.mesh.excitation`.

Convention (docs/conventions.md, as :mod:`hypoid_exu.linear.frf`): the mesh stores the
energy ½K_m(δ + ε)² with δ = vᵀq, so

    F_δ = K_m (δ + ε) + C_m (δ̇ + ε̇)                      [N]

and the generalised mesh force on the coordinates is −F_δ v.  A connector splits the law
into its tangent part (constant matrices K_m v vᵀ, C_m v vᵀ, which the solver's Jacobian
and Exudyn's linearization see) and the remainder :meth:`LinearMeshForceLaw.residual_force`
(here K_m ε + C_m ε̇) that its user function applies.  A nonlinear law (backlash,
time-varying stiffness) keeps this interface: tangent matrices at the operating point
and a residual that depends on δ, δ̇, ε, ε̇ and t.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import DesignError
from .excitation import TEExcitation

__all__ = ["LinearMeshForceLaw"]


@dataclass(frozen=True, kw_only=True)
class LinearMeshForceLaw:
    """F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇): the linear, time-invariant mesh spring of eq. 30.

    Parameters
    ----------
    stiffness : float
        Mesh stiffness K_m [N/m], > 0.
    damping : float
        Mesh damping C_m [N s/m], >= 0.
    """

    stiffness: float
    damping: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.stiffness) and self.stiffness > 0.0):
            raise DesignError(f"mesh force law: stiffness={self.stiffness!r}, expected > 0 [N/m]")
        if not (math.isfinite(self.damping) and self.damping >= 0.0):
            raise DesignError(f"mesh force law: damping={self.damping!r}, expected >= 0 [N s/m]")

    @property
    def tangent_stiffness(self) -> float:
        """∂F/∂δ [N/m] (constant for this law)."""
        return self.stiffness

    @property
    def tangent_damping(self) -> float:
        """∂F/∂δ̇ [N s/m]."""
        return self.damping

    def force(self, delta: Any, delta_rate: Any, te: Any, te_rate: Any) -> Any:
        """Mesh force F_δ [N] along n.

        Parameters
        ----------
        delta, delta_rate : float, array or symbol
            Dynamic transmission error δ [m] and its rate δ̇ [m/s].
        te, te_rate : float, array or symbol
            Transmission error ε [m] and its rate ε̇ [m/s].

        Returns
        -------
        F_δ [N], of the inputs' kind.
        """
        return self.stiffness * (delta + te) + self.damping * (delta_rate + te_rate)

    def residual_force(self, delta: Any, delta_rate: Any, te: Any, te_rate: Any) -> Any:
        """F_δ − K_t δ − C_t δ̇ [N]: the part a connector with tangent matrices must add."""
        return self.stiffness * te + self.damping * te_rate

    def excitation_residual(self, excitation: TEExcitation, t: Any, xp: Any = np, *,
                            scale: float = 1.0) -> Any:
        """scale·residual_force at ε(t), ε̇(t), for a law whose residual is linear in ε.

        Evaluated through :meth:`TEExcitation.linear_combination`, i.e. one sine per
        harmonic (the form the connector's user functions use) [N].
        """
        return excitation.linear_combination(t, xp, scale * self.stiffness,
                                             scale * self.damping)
