"""The paper's fixed mesh: a time-invariant mesh vector and a force law (non-spinning runs).

c = −(b·q + ε(t)) with the constant mesh vector b of eq. 14 on the node coordinates;
a one-sided law adds the coast flank with the mirrored normal and the backlash
(docs/nonlinear.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from .coordinates import BodyCoordinates
from .excitation import TEExcitation
from .force_law import MeshForceLaw
from .kernel_base import N_COORD as _N_COORD
from .kernel_base import MeshKernel, MeshRows, samples
from .kernel_base import te_value as _te_value
from .laws import as_law

__all__ = ["FixedMeshKernel", "fixed_kernel", "fixed_mesh_vector"]


class FixedMeshKernel(MeshKernel):
    """The paper's time-invariant mesh with a force law: c = −(b·q + ε(t)).

    Parameters
    ----------
    law : MeshForceLaw
        Force of the pair from its approach.
    drive_vector : array_like, shape (12,)
        b with δ = b·q on the node coordinates (eq. 14 in node coordinates).
    coast_vector : array_like, shape (12,) or None
        The same for the coast flank (mirrored normal); None: no coast contact.
    backlash : float
        Normal backlash B_n [m] subtracted from the coast approach.
    coast_te_factor : float
        |λ₂,coast/λ₂,drive|: the TE, a gear angle error, moves the coast flank by this
        factor times ε, in the opposite sense.
    excitation : object or None
        ε(t) [m] along the drive normal.
    """

    def __init__(self, law: MeshForceLaw, *, drive_vector: Any, coast_vector: Any = None,
                 backlash: float = 0.0, coast_te_factor: float = 1.0,
                 excitation: Any = None) -> None:
        law = as_law(law, "mesh kernel")
        if not (math.isfinite(backlash) and backlash >= 0.0):
            raise DesignError(f"mesh kernel: backlash={backlash!r}, expected >= 0 [m]")
        self.law = law
        self.excitation = excitation
        vectors = [("drive", np.asarray(drive_vector, float), 0.0, 1.0)]
        if coast_vector is not None and not law.two_sided:
            vectors.append(("coast", np.asarray(coast_vector, float), float(backlash),
                            -float(coast_te_factor)))
        for name, b, _, _ in vectors:
            if b.shape != (_N_COORD,) or not np.all(np.isfinite(b)):
                raise DesignError(f"mesh kernel: {name} mesh vector has shape {b.shape},"
                                  " expected 12 finite values")
        self._vectors = tuple((name, tuple(float(x) for x in -b), off, te)
                              for name, b, off, te in vectors)
        self.rows = tuple((name, 0) for name, _, _, _ in vectors)

    @property
    def gradients(self) -> tuple[NDArray[np.float64], ...]:
        """∇c (12,) of each row: −b of its flank [-, m]."""
        return tuple(np.array(g) for _, g, _, _ in self._vectors)

    def _loop(self, q: Sequence[float], qd: Sequence[float], t: float, mode: int) -> Any:
        eps, eps_rate = _te_value(self.excitation, t)
        f = [0.0] * _N_COORD
        kmat, dmat = np.zeros((_N_COORD, _N_COORD)), np.zeros((_N_COORD, _N_COORD))
        rows = []
        for _, g, off, te in self._vectors:
            c_app = sum(gi * qi for gi, qi in zip(g, q, strict=True)) - te * eps - off
            c_rate = sum(gi * vi for gi, vi in zip(g, qd, strict=True)) - te * eps_rate
            if mode == 2:
                rows.append((0.0, c_app, c_rate, self.law.force(c_app, c_rate, t, 0.0), True,
                             0.0))
            elif mode == 0:
                force = self.law.force(c_app, c_rate, t, 0.0)
                for m in range(_N_COORD):
                    f[m] -= force * g[m]
            else:
                kt, dt = self.law.tangent(c_app, c_rate, t, 0.0)
                gg = np.outer(g, g)
                kmat += kt * gg
                dmat += dt * gg
        return f if mode == 0 else ((kmat, dmat) if mode == 1 else rows)

    def generalized_force(self, q: Sequence[float], qd: Sequence[float], t: float
                          ) -> list[float]:
        return self._loop(q, qd, t, 0)

    def tangent(self, q: Sequence[float], qd: Sequence[float], t: float
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return self._loop(q, qd, t, 1)

    def states(self, q: NDArray[np.float64], qd: NDArray[np.float64],
               t: NDArray[np.float64]) -> MeshRows:
        q, qd, t = samples(q, qd, t)
        if self.excitation is None:
            eps = eps_rate = np.zeros(t.size)
        else:
            eps = np.asarray(self.excitation.value(t, np), float) * np.ones(t.size)
            eps_rate = np.asarray(self.excitation.rate(t, np), float) * np.ones(t.size)
        n_rows = len(self.rows)
        c = np.zeros((n_rows, t.size))
        cd = np.zeros((n_rows, t.size))
        for i, (_, g, off, te) in enumerate(self._vectors):
            ga = np.asarray(g)
            c[i] = ga @ q - te * eps - off
            cd[i] = ga @ qd - te * eps_rate
        force = np.vectorize(lambda a, b, tt: self.law.force(a, b, tt, 0.0),
                             otypes=[float])(c, cd, t[None, :]) if c.size else c
        return MeshRows(flank=tuple(r[0] for r in self.rows), pair=tuple(r[1] for r in self.rows),
                        roll=np.zeros_like(c), approach=c, approach_rate=cd, force=force,
                        in_range=np.ones_like(c, bool), lever_arm2=np.zeros_like(c),
                        edge=np.zeros_like(c, bool), two_sided=self.law.two_sided)


def fixed_mesh_vector(point: NDArray[np.float64], normal: NDArray[np.float64], *,
                      pinion: BodyCoordinates, gear: BodyCoordinates,
                      offset: float) -> NDArray[np.float64]:
    """b (12,) with the paper's δ = b·q on the node coordinates (eq. 14), for any node frames.

    The mesh deflection δ is the separation of the gear's flank point from the pinion's
    along n (docs/conventions.md); each body's spin enters through its own lever arm
    (λ₁ for the pinion, as the paper; not the tooth ratio).

    Parameters
    ----------
    point, normal : ndarray, shape (3,)
        Mesh point P [m] and normal n [-] in S_f.
    pinion, gear : BodyCoordinates
        Coordinate maps of the two nodes.
    offset : float
        Hypoid offset E [m].

    Returns
    -------
    ndarray, shape (12,)
        b [-] for displacements, [m] for angles.
    """
    from .table import lever_arms

    p = np.asarray(point, float)
    n = np.asarray(normal, float)
    lam1, lam2 = (float(v) for v in lever_arms(p, n, offset))
    a1 = np.cross(p - pinion.centroid, n)
    a2 = np.cross(p - gear.centroid, n)
    g = np.concatenate([n @ pinion.translation,
                        a1 @ pinion.tilt + pinion.spin_sign * lam1 * pinion.spin_mixing,
                        [pinion.spin_sign * lam1],
                        -(n @ gear.translation),
                        -(a2 @ gear.tilt) - gear.spin_sign * lam2 * gear.spin_mixing,
                        [-gear.spin_sign * lam2]])
    return -g


def fixed_kernel(*, point: NDArray[np.float64], normal: NDArray[np.float64],
                 pinion: BodyCoordinates, gear: BodyCoordinates, offset: float,
                 law: MeshForceLaw, backlash: float = 0.0,
                 excitation: TEExcitation | None = None) -> FixedMeshKernel:
    """The paper's fixed mesh at a mean point, with the mirrored coast flank for a
    one-sided law (docs/nonlinear.md).

    Parameters
    ----------
    point, normal : ndarray, shape (3,)
        Mean point [m] and drive normal [-] in S_f.
    pinion, gear : BodyCoordinates
        Node coordinate maps.
    offset : float
        Hypoid offset E [m].
    law : MeshForceLaw
        Force of the pair.
    backlash : float
        Normal backlash [m] on the coast flank.
    excitation : TEExcitation, optional
        TE ε(t) [m].

    Returns
    -------
    FixedMeshKernel
    """
    from .table import lever_arms
    from .vectors import mirrored_coast_normal

    b_drive = fixed_mesh_vector(point, normal, pinion=pinion, gear=gear, offset=offset)
    coast_vector = None
    factor = 1.0
    if not law.two_sided:
        nc = mirrored_coast_normal(point, normal, offset)
        coast_vector = fixed_mesh_vector(point, nc, pinion=pinion, gear=gear, offset=offset)
        factor = abs(float(lever_arms(point, nc, offset)[1])
                     / float(lever_arms(point, normal, offset)[1]))
    return FixedMeshKernel(law, drive_vector=b_drive, coast_vector=coast_vector,
                           backlash=backlash, coast_te_factor=factor, excitation=excitation)
