"""What every mesh kernel offers: the row states of its pairs and the kernel interface.

A kernel turns the 12 node coordinates of pinion and gear (and their rates) into the
approach of every tooth pair and the generalised mesh forces (:mod:`hypoid_exu.mesh.kernel`
for the spinning mesh, :mod:`hypoid_exu.mesh.fixed_kernel` for the paper's fixed mesh).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .force_law import MeshForceLaw

__all__ = ["MeshKernel", "MeshRows", "samples", "te_value"]

N_COORD = 12  # pinion node (6) + gear node (6)


@dataclass(frozen=True, kw_only=True)
class MeshRows:
    """State of every pair and flank at one or many instants (rows × samples).

    Arrays are (n_rows, n_samples); ``flank`` and ``pair`` name the rows.
    """

    flank: tuple[str, ...]
    pair: tuple[int, ...]
    roll: NDArray[np.float64]  # x of the pair [rad] from the mean position
    approach: NDArray[np.float64]  # c [m], compression positive
    approach_rate: NDArray[np.float64]  # ċ [m/s]
    force: NDArray[np.float64]  # F [N], compression positive
    in_range: NDArray[np.bool_]  # the contact lies on the tooth (blank rule)
    lever_arm2: NDArray[np.float64]  # λ₂ [m] (signed: negative on the coast flank)
    edge: NDArray[np.bool_]  # the pair is past its edge, in the relief zone
    two_sided: bool = False  # the law pulls as well: its pair never separates

    @property
    def in_contact(self) -> NDArray[np.bool_]:
        """Rows whose teeth touch on the tooth: in range and approach c > 0 (every row in
        range for a two-sided law, whose spring never separates)."""
        if self.two_sided:
            return self.in_range.copy()
        return self.in_range & (self.approach > 0.0)

    @property
    def edge_loaded(self) -> NDArray[np.bool_]:
        """Rows compressed past their edge (edge-contact risk, not modelled)."""
        return self.edge & (self.approach > 0.0)

    def total_force(self) -> NDArray[np.float64]:
        """Net normal tooth force (n_samples,) [N]: Σ F of the drive rows − Σ F of the
        coast rows, positive when the drive flanks are pressed (a coast-flank contact
        pushes the other way)."""
        sign = np.array([-1.0 if f == "coast" else 1.0 for f in self.flank])
        return sign @ self.force if self.force.size else np.zeros(self.force.shape[1:])

    def torque_on_gear(self) -> NDArray[np.float64]:
        """Σ F·λ₂ (n_samples,) [N m]: the drive-sense torque of the mesh on the gear."""
        return np.sum(self.force * self.lever_arm2, axis=0)


class MeshKernel:
    """Common interface of the mesh kernels (see the module docstring)."""

    #: rows: (flank, pair) of every evaluated pair
    rows: tuple[tuple[str, int], ...]
    #: force of one pair
    law: MeshForceLaw

    def generalized_force(self, q: Sequence[float], qd: Sequence[float], t: float
                          ) -> list[float]:
        """−Σ F·∂c/∂q on the 12 node coordinates (pinion, gear) [N, N m]."""
        raise NotImplementedError  # pragma: no cover - abstract

    def tangent(self, q: Sequence[float], qd: Sequence[float], t: float
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(K, D): derivatives of the left-hand side −f w.r.t. q and q̇ (12 × 12)."""
        raise NotImplementedError  # pragma: no cover - abstract

    def states(self, q: NDArray[np.float64], qd: NDArray[np.float64],
               t: NDArray[np.float64]) -> MeshRows:
        """Row states for samples q, qd (12, n) at times t (n,)."""
        raise NotImplementedError  # pragma: no cover - abstract

    def force_into(self, q: Sequence[float], qd: Sequence[float], t: float
                   ) -> tuple[NDArray[np.float64], int]:
        """(generalised force (12,), contact mask): the connector's force user function.

        A kernel may return a buffer that its next call overwrites.  The mask has bit r
        set when row r has a positive approach; 0 means the kernel does not report it
        (the connector then never asks for a new Jacobian on a contact change).
        """
        return np.asarray(self.generalized_force(q, qd, t), float), 0

    def jacobian_into(self, q: Sequence[float], qd: Sequence[float], t: float,
                      stiffness_factor: float, damping_factor: float
                      ) -> tuple[NDArray[np.float64], int]:
        """(stiffness_factor·K + damping_factor·D (12, 12), contact mask), as
        :meth:`force_into`."""
        k, d = self.tangent(q, qd, t)
        return stiffness_factor * k + damping_factor * d, 0

    def user_functions(self) -> tuple[Any, Any]:
        """(force, jacobian): :meth:`force_into` and :meth:`jacobian_into` as plain
        functions of (q, q̇, t) and (q, q̇, t, stiffness_factor, damping_factor), for a
        caller that evaluates them at every Newton iteration."""
        return self.force_into, self.jacobian_into


def te_value(excitation: Any, t: float) -> tuple[float, float]:
    """(ε [m], ε̇ [m/s]) of a TE in time at t [s]; zeros without one."""
    if excitation is None:
        return 0.0, 0.0
    return float(excitation.value(t, math)), float(excitation.rate(t, math))


def samples(q: Any, qd: Any, t: Any
            ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(q (12, n), q̇ (12, n), t (n,)) as float arrays from one state or n samples."""
    q = np.asarray(q, float)
    qd = np.asarray(qd, float)
    t = np.atleast_1d(np.asarray(t, float))
    if q.ndim == 1:
        q, qd = q[:, None], qd[:, None]
    return q, qd, t
