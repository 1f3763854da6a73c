"""Design-level entry points of the TCA: cached run, mesh point, mesh vectors.

``run_tca(design)`` is cached per (blank data, machine settings, side, options): the
dynamics commands (modal, frf, simulate) may ask for the mesh point many times.  The
cached TCAResult is shared by every caller; its arrays are read-only.

Drive reads the pinion settings from ``[pinion_machine]``; coast needs the settings of
the pinion convex flank as ``pinion_settings`` (the design has no table for them).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearMachineSettings, GearSetBlank, GearSetDesign, PinionMachineSettings
from ..errors import DesignError
from ..geometry.mesh_point import MeshPoint
from ..geometry.surfaces import TCA_TABLES, pinion_settings_of_side, tooth_surfaces_from_tables
from ..geometry.tables import _require_tables
from ..units import DEG
from .analysis import STEPS_PER_PITCH, TCAResult, run_tca_surfaces

__all__ = ["run_tca", "tca_mesh_point", "TCAMeshVectors", "tca_mesh_vectors"]

_CACHE_SIZE = 32


@functools.lru_cache(maxsize=_CACHE_SIZE)
def _run_cached(gearset: GearSetBlank, gear_machine: GearMachineSettings,
                pinion_machine: PinionMachineSettings, side: str, cutter_tilt: float | None,
                steps_per_pitch: int, strict_blank: bool) -> TCAResult:
    surfaces = tooth_surfaces_from_tables(gearset, gear_machine, pinion_machine, side=side,
                                          cutter_tilt=cutter_tilt)
    return run_tca_surfaces(surfaces, steps_per_pitch=steps_per_pitch, strict_blank=strict_blank)


def run_tca(design: GearSetDesign, *, side: str | None = None,
            pinion_settings: PinionMachineSettings | None = None,
            cutter_tilt: float | None = None, steps_per_pitch: int = STEPS_PER_PITCH,
            strict_blank: bool = False) -> TCAResult:
    """Tooth contact analysis of a design from its machine settings (cached).

    Parameters
    ----------
    design : GearSetDesign
        Needs ``[gearset]``, ``[gear_machine]`` and, for drive without
        ``pinion_settings``, ``[pinion_machine]``.
    side : {"drive", "coast"}, optional
        Flank pair, default ``[mesh] side``: drive = pinion concave / gear convex flank,
        coast = pinion convex / gear concave flank (the same gear slot).
    pinion_settings : PinionMachineSettings, optional
        The machine settings of the pinion flank of ``side`` (lengths [m], angles
        [rad]).  Coast needs them (the convex flank, inside blade); for drive they
        replace ``[pinion_machine]``.
    cutter_tilt : float, optional
        Overrides the cutter tilt of the pinion settings [rad].
    steps_per_pitch : int
        March steps per pinion pitch (>= 8).
    strict_blank : bool
        Turn contact off the tooth inside the working cycle into a ContactError.

    Returns
    -------
    TCAResult
        Mean contact, path and TE (SI; TE [rad]); shared by every call with the same
        tables and options, its arrays read-only.

    Raises
    ------
    DesignError
        If a table is missing, the side is unknown, or coast has no pinion settings.
    ConvergenceError, ContactError
        If the contact cannot be solved or lies off the tooth (see run_tca_surfaces).
    """
    side = design.mesh.side if side is None else side
    # coast reads its pinion settings from the caller, drive from [pinion_machine]
    _require_tables(design, TCA_TABLES if side == "drive" else TCA_TABLES[:2], user="TCA")
    gearset, gear_machine = design.gearset, design.gear_machine
    assert gearset is not None and gear_machine is not None
    pinion_machine = pinion_settings_of_side(design, side, pinion_settings)
    tilt = None if cutter_tilt is None else float(cutter_tilt)
    return _run_cached(gearset, gear_machine, pinion_machine, side, tilt, int(steps_per_pitch),
                       bool(strict_blank))


def tca_mesh_point(design: GearSetDesign) -> MeshPoint:
    """The TCA mean contact point and Table-2-sign normal in S_f, as a MeshPoint.

    This is the single contact at the mean position (the TE apex), not an average over
    the path, so off-tooth points of the working cycle do not enter it; the apex contact
    itself is checked to be on the tooth (ContactError otherwise).

    Parameters
    ----------
    design : GearSetDesign
        As for :func:`run_tca`; ``[mesh] side`` picks the flanks (coast raises
        DesignError: the design has no settings for the pinion convex flank).

    Returns
    -------
    MeshPoint
        Mean contact point [m] and unit normal [-] in S_f (a fresh copy).
    """
    res = run_tca(design)
    if not (np.all(np.isfinite(res.mean.point)) and np.all(np.isfinite(res.mean.normal))):
        raise DesignError("TCA: non-finite mean contact point")  # pragma: no cover
    return MeshPoint.from_values(res.mean.point, res.mean.normal)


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
    # mesh_vectors belongs to the next stage (mesh), imported at call time
    from ..mesh.vectors import mesh_vectors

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
