"""The effective mesh point: a point of contact and the line of action there, in S_f.

It is produced by the geometry stage (pitch cone) and the TCA, and consumed by the mesh
stage (``hypoid_exu.mesh`` re-exports it).  Frame and sign of the normal as in
docs/conventions.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import DesignError

__all__ = ["MeshPoint"]

#: |n| accepted by the constructor: a unit vector to rounding (from_values normalises)
_UNIT_TOL = 1e-9
#: |n| accepted (and then normalised) by MeshPoint.from_values
_NORMALISE_TOL = 1e-3


def _is_vector3(value: object) -> bool:
    return (isinstance(value, np.ndarray) and value.dtype == np.float64
            and value.shape == (3,) and bool(np.all(np.isfinite(value))))


@dataclass(frozen=True, kw_only=True)
class MeshPoint:
    """Effective mesh point and line of action in the fixed frame S_f.

    The constructor only validates; :meth:`from_values` converts sequences and
    normalises the normal.

    Parameters
    ----------
    position : ndarray of float, shape (3,)
        Mesh point P in S_f [m].
    normal : ndarray of float, shape (3,)
        Unit line of action n in S_f [-], outward from the pinion flank in contact
        (docs/conventions.md); |n| must be 1 to 1e-9.

    Raises
    ------
    DesignError
        If an array is not a finite float array of shape (3,) or ``normal`` is not unit.
    """

    position: NDArray[np.float64]
    normal: NDArray[np.float64]

    def __post_init__(self) -> None:
        if not _is_vector3(self.position):
            raise DesignError(
                f"MeshPoint: position={self.position!r}, expected a finite float array of"
                " shape (3,) [m] (MeshPoint.from_values converts sequences)")
        if not _is_vector3(self.normal):
            raise DesignError(
                f"MeshPoint: normal={self.normal!r}, expected a finite float array of"
                " shape (3,) (MeshPoint.from_values converts sequences)")
        norm = float(np.linalg.norm(self.normal))
        if abs(norm - 1.0) > _UNIT_TOL:
            raise DesignError(
                f"MeshPoint: |normal|={norm:.12f}, expected a unit vector"
                " (MeshPoint.from_values normalises)")

    @classmethod
    def from_values(cls, position: ArrayLike, normal: ArrayLike) -> MeshPoint:
        """A MeshPoint from any three numbers each, with the normal normalised.

        Parameters
        ----------
        position : array_like, shape (3,)
            Mesh point P in S_f [m]; copied as a float array.
        normal : array_like, shape (3,)
            Line of action in S_f [-]; |n| within 1e-3 of 1, divided by |n|.

        Returns
        -------
        MeshPoint
            The point with ``normal`` a unit vector [m], [-].

        Raises
        ------
        DesignError
            If a value is not three finite numbers or |normal| is not close to 1.
        """
        p = np.array(position, dtype=float)
        n = np.array(normal, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise DesignError(f"MeshPoint: position={position!r}, expected 3 finite numbers [m]")
        if n.shape != (3,) or not np.all(np.isfinite(n)):
            raise DesignError(f"MeshPoint: normal={normal!r}, expected 3 finite numbers")
        norm = float(np.linalg.norm(n))
        if not np.isclose(norm, 1.0, atol=_NORMALISE_TOL):
            raise DesignError(f"MeshPoint: |normal|={norm:.4f}, expected a unit vector")
        return cls(position=p, normal=n / norm)
