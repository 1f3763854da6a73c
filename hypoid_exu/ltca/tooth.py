"""Tooth bending and shear compliance of one member: the common interface and its cache.

The loaded contact needs, for each member (pinion, gear), the deflection along the flank
normal at flank point i under a unit normal force at flank point j of the same tooth:
the far-field part of the contact compliance (docs/ltca.md, "Tooth compliance").  The
local flattening under the load is not in it: the loaded contact adds the half-space
(Boussinesq) part itself.

Two models share the interface :class:`ToothCompliance`:

* ``"plate"`` (:mod:`.tooth_plate`): the tooth as a cantilever of varying thickness in
  each normal section (bending, shear, compression and root rotation), spread along the
  face width by a plate-like influence function;
* ``"fe"`` (:mod:`.tooth_fe`): a finite-element tooth (scikit-fem) with its root and a
  rim slab, one sparse factorisation serving every load case.

:func:`~hypoid_exu.ltca.tooth_models.tooth_compliance` builds a member's model once per
(design tables, member, model, side) and keeps it in process (``functools.lru_cache``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from .halfspace import POISSON_STEEL, YOUNG_STEEL

__all__ = [
    "MEMBERS",
    "STEEL_POISSON_RATIO",
    "STEEL_YOUNG_MODULUS",
    "ToothCompliance",
    "check_flank_points",
]

#: the two members of the pair
MEMBERS = ("pinion", "gear")

#: Young's modulus [Pa] and Poisson's ratio [-] of the gear steel: the half-space's (the
#: design file has no material table)
STEEL_YOUNG_MODULUS = YOUNG_STEEL
STEEL_POISSON_RATIO = POISSON_STEEL

_CACHE_SIZE = 16


@dataclass(frozen=True, kw_only=True)
class ToothCompliance:
    """Influence coefficients of one member's tooth (bending + shear, no flattening).

    Attributes
    ----------
    member : str
        "pinion" or "gear".
    model : str
        "fe" (scikit-fem tooth) or "plate" (the approximate plate/beam model).
    """

    member: str
    model: str

    def __post_init__(self) -> None:
        if self.member not in MEMBERS:
            raise DesignError(f"ToothCompliance: member={self.member!r}, expected one of"
                              f" {MEMBERS}")

    def matrix(self, points: NDArray[np.float64], normals: NDArray[np.float64]
               ) -> NDArray[np.float64]:
        """Compliance matrix of flank points of one tooth.

        Parameters
        ----------
        points : ndarray, shape (n, 3)
            Flank points [m] in the member's own frame (S_1 pinion, S_2 gear), on the
            flank of the model's side, of the tooth whose contact is pair 0 at the mean
            position.
        normals : ndarray, shape (n, 3)
            Unit flank normals [-] at the points, in the same frame (either sign: the
            matrix depends on products n_i n_j only when all share one convention).

        Returns
        -------
        ndarray, shape (n, n)
            C [m/N]: deflection along ``normals[i]`` at ``points[i]`` under a unit force
            along ``normals[j]`` at ``points[j]``; bending + shear of the tooth, the
            local contact flattening excluded.
        """
        pts, nrm = check_flank_points(points, normals)
        return self._matrix(pts, nrm)

    def _matrix(self, points: NDArray[np.float64], normals: NDArray[np.float64]
                ) -> NDArray[np.float64]:
        """The model's matrix of checked points and normals; each model defines it."""
        raise NotImplementedError(f"{type(self).__name__} has no compliance model"
                                  )  # pragma: no cover - every model overrides it


def check_flank_points(points: NDArray[np.float64], normals: NDArray[np.float64]
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Validate flank points and normals: finite (n, 3) arrays, normals of unit length.

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
        Points [m] and unit normals [-].

    Returns
    -------
    tuple of ndarray
        The two arrays as float64.

    Raises
    ------
    DesignError
        If a shape differs, a value is not finite or a normal is not of unit length.
    """
    pts = np.asarray(points, dtype=np.float64)
    nrm = np.asarray(normals, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or nrm.shape != pts.shape:
        raise DesignError(f"tooth compliance: points {pts.shape} and normals {nrm.shape}:"
                          " expected two arrays of shape (n, 3)")
    if not (np.all(np.isfinite(pts)) and np.all(np.isfinite(nrm))):
        raise DesignError("tooth compliance: points or normals not finite")
    length = np.linalg.norm(nrm, axis=1)
    if pts.shape[0] and np.max(np.abs(length - 1.0)) > 1e-6:
        raise DesignError(f"tooth compliance: |normal| = {length.min():.6g}.."
                          f"{length.max():.6g}, expected unit vectors")
    return pts, nrm
