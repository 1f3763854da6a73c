"""Mesh vectors h(φ) along the TCA path of contact: the dynamics' view of the TCA.

For every contact of the working cycle the mesh vectors of eq. 13 (physical form) with
the body centroids of :func:`hypoid_exu.mesh.vectors.mesh_vectors`, and their mean over
the on-tooth part of the cycle (``hypoid-exu tca`` reports them).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..tca import TCAResult, run_tca
from ..units import DEG
from .vectors import MeshPoint, mesh_vectors

__all__ = ["TCAMeshVectors", "tca_mesh_vectors"]


@dataclass(frozen=True, kw_only=True)
class TCAMeshVectors:
    """Mesh vectors h1, h2 (eq. 13, physical form) along the working-cycle path.

    ``h1``/``h2`` hold every path point, on the tooth or not (``on_tooth`` flags them);
    ``h1_mean``/``h2_mean`` average only the on-tooth part of the cycle.

    Attributes
    ----------
    roll : ndarray, shape (n,)
        Pinion roll from φ1* [rad].
    h1, h2 : ndarray, shape (n, 6)
        Mesh vectors (n, R × n) of pinion and gear [-, m].
    on_tooth : ndarray of bool, shape (n,)
        The path point lies on both flanks (blank check).
    h1_mean, h2_mean : ndarray, shape (6,)
        Mean over the on-tooth cycle, uniform in roll [-, m].
    h1_at_mean, h2_at_mean : ndarray, shape (6,)
        At the mean contact point [-, m].
    """

    roll: NDArray[np.float64]
    h1: NDArray[np.float64]
    h2: NDArray[np.float64]
    on_tooth: NDArray[np.bool_]
    h1_mean: NDArray[np.float64]
    h2_mean: NDArray[np.float64]
    h1_at_mean: NDArray[np.float64]
    h2_at_mean: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (deg; h in SI)."""
        return {
            "roll_deg": [float(v) / DEG for v in self.roll],
            "h1": self.h1.tolist(), "h2": self.h2.tolist(),
            "on_tooth": [bool(v) for v in self.on_tooth],
            "h1_mean": self.h1_mean.tolist(), "h2_mean": self.h2_mean.tolist(),
            "h1_at_mean": self.h1_at_mean.tolist(), "h2_at_mean": self.h2_at_mean.tolist(),
        }


def tca_mesh_vectors(design: GearSetDesign, result: TCAResult | None = None) -> TCAMeshVectors:
    """h(φ) along the path of contact and their mean: the input of the dynamic model.

    The body centroids follow mesh_vectors' rule for each point (axis feet of the point).
    The mean is the trapezoidal average over the working cycle **leaving out the points
    off the tooth** (``TCAResult.path_on_tooth`` false, e.g. beyond the gear tip): only
    intervals between two on-tooth points count, divided by their total roll span.  If
    no such interval exists the mean is the value at the mean contact (always on the
    tooth).  The dynamics' mean mesh point (:func:`tca_mesh_point`) is the apex contact
    and does not use this average.

    Parameters
    ----------
    design : GearSetDesign
        The design (its bodies place the centroids).
    result : TCAResult, optional
        A TCA of the design; default :func:`run_tca` of it.

    Returns
    -------
    TCAMeshVectors
        h1, h2 along the path and their means [-, m].
    """
    res = run_tca(design) if result is None else result
    h1, h2 = [], []
    for cp in res.path:
        mv = mesh_vectors(design, MeshPoint.from_values(cp.point, cp.normal))
        h1.append(mv.h1)
        h2.append(mv.h2)
    a1, a2 = np.array(h1), np.array(h2)
    roll = res.path_roll
    on = np.asarray(res.path_on_tooth, bool)
    mv0 = mesh_vectors(design, MeshPoint.from_values(res.mean.point, res.mean.normal))
    # trapezoid weights of the intervals whose both ends are on the tooth
    keep = on[:-1] & on[1:]
    dr = np.diff(roll) * keep
    span = float(dr.sum())
    if span > 0.0:
        w = np.zeros(roll.size)
        w[:-1] += 0.5 * dr
        w[1:] += 0.5 * dr
        m1, m2 = (w @ a1) / span, (w @ a2) / span
    else:
        m1, m2 = mv0.h1.copy(), mv0.h2.copy()
    if not (np.all(np.isfinite(a1)) and np.all(np.isfinite(a2))):
        raise DesignError("TCA: non-finite mesh vectors along the path")
    return TCAMeshVectors(roll=roll.copy(), h1=a1, h2=a2, on_tooth=on.copy(),
                          h1_mean=m1, h2_mean=m2,
                          h1_at_mean=mv0.h1, h2_at_mean=mv0.h2)
