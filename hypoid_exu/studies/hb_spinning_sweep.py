"""Speed sweeps of the spinning driveline by harmonic balance: the steady mesh-order
spectrum against the held pinion speed.

Every speed of the grid is one periodic state of :mod:`hypoid_exu.studies.hb_spinning`,
started from the previous speed's (natural continuation, as a stepped sweep that carries
its state over), up, down or both.  The result has the branches, jumps and hysteresis of
the time-domain speed sweep (:func:`~hypoid_exu.studies.continuation.sweep_speed`), the
mesh orders 1 … 12 of every point with its Floquet stability
(:mod:`hypoid_exu.studies.hb_spinning_stability`), the harmonics used and their check: the
point with the largest AC RMS solved again with 2H.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from threadpoolctl import threadpool_limits

from ..design.spec import GearSetDesign
from ..errors import DesignError, HypoidExuError
from ..linear.frf import frequency_response
from ..linear.system import build_linear_system
from ..progress import Progress, estimate, report
from ..results import Axes, Result
from .continuation import ContinuationSweep, SweepBranch, SweepPoint, find_jumps
from .hb_spinning import (
    SpinningHBPoint,
    SpinningHBSystem,
    default_harmonics,
    solve_spinning_hb,
    spinning_hb_system,
)
from .hb_spinning_stability import spinning_floquet

__all__ = ["HBSpeedSweep", "hb_speed_sweep"]

#: wall time of one point for the progress estimate [s] (measured: 0.4-2.3 s, TCA preset)
_POINT_S = 1.5


@dataclass(frozen=True, kw_only=True)
class HBSpeedSweep(Result):
    """A speed sweep by harmonic balance.

    Parameters
    ----------
    sweep : ContinuationSweep
        Branches (points with their Floquet stability, "stable"), jumps and hysteresis,
        as the time-domain speed sweep has them.
    points : tuple of tuple of SpinningHBPoint
        The periodic states of every branch, in sweep order (spectra, governor torque).
    multipliers : tuple of tuple of complex
        The leading Floquet multiplier of every point, same layout.
    harmonics_used : int
        H [-].
    harmonics_check : dict
        ``speed_rpm``, ``rms_change`` (AC RMS with 2H against H, relative) and
        ``order_change`` (largest relative change of mesh orders 1-3).
    subharmonic : int
        ν [-].
    failures : tuple of (float, str)
        Speeds [rpm] whose Newton solve failed, with the message; the other points are
        kept.
    wall_s : float
        Wall time [s].
    """

    sweep: ContinuationSweep
    points: tuple[tuple[SpinningHBPoint, ...], ...]
    multipliers: tuple[tuple[complex, ...], ...]
    harmonics_used: int
    harmonics_check: dict[str, Any]
    subharmonic: int
    failures: tuple[tuple[float, str], ...] = ()
    wall_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``hypoid-exu sweep --rpm ... --method hb --json``."""
        spectrum = [{"branch": b.direction, "pinion_speed_rpm": p.speed_rpm,
                     "mesh_frequency_hz": p.mesh_frequency_hz,
                     "mesh_force_orders_N": list(p.mesh_force_orders),
                     "mesh_force_time_harmonics_N": list(p.mesh_force_time_harmonics),
                     "governor_torque_Nm": p.governor_torque,
                     "pairs_in_contact_mean": p.pairs_in_contact_mean,
                     "leading_multiplier": [mu.real, mu.imag], "n_iter": p.n_iter}
                    for b, pts, mus in zip(self.sweep.branches, self.points, self.multipliers,
                                           strict=True)
                    for p, mu in zip(pts, mus, strict=True)]
        return {**self.sweep.to_dict(), "method": "hb", "harmonics_used": self.harmonics_used,
                "harmonics_check": self.harmonics_check, "subharmonic": self.subharmonic,
                "spectrum": spectrum,
                "formulation": ("harmonic balance in mesh orders at a held pinion speed:"
                                " spinning mesh from the mesh table, rigid spin prescribed,"
                                " engine torque holding the speed"),
                "failures": [{"value": v, "message": m} for v, m in self.failures]}

    def plot(self, ax: Axes | None = None) -> Axes:
        """AC RMS of the mesh force against speed along the branches."""
        from ..plotting.results import plot_continuation

        return plot_continuation(self.sweep, ax=ax)


def _linear_amplitude(design: GearSetDesign, system: Any, point: SpinningHBPoint,
                      load_torque: float) -> float:
    """|F_δ/ε|(f_m)·ε₁ with the gyroscopic FRF (NaN without a first TE harmonic)."""
    m = design.mesh
    if system is None or load_torque < 0.0:
        return math.nan
    eps1 = float(m.te_amplitudes[m.te_orders.index(1)])
    frf = frequency_response(system, [point.mesh_frequency_hz],
                             pinion_speed=point.speed_rpm * math.pi / 30.0)
    return abs(complex(frf.mesh_force_per_te[0])) * eps1


def _check(system: SpinningHBSystem, best: SpinningHBPoint) -> dict[str, Any]:
    """The point of largest AC RMS solved with twice the harmonics."""
    twice = solve_spinning_hb(system, best.speed_rpm, harmonics=2 * best.harmonics_used,
                              subharmonic=best.subharmonic, start=best)
    orders = [abs(a - b) / max(b, 1e-300) for a, b in zip(
        twice.mesh_force_order_amplitudes, best.mesh_force_order_amplitudes, strict=True)]
    return {"speed_rpm": best.speed_rpm, "harmonics": 2 * best.harmonics_used,
            "rms_change": abs(twice.mesh_force_rms_ac - best.mesh_force_rms_ac)
            / max(best.mesh_force_rms_ac, 1e-300), "order_change": max(orders)}


def hb_speed_sweep(design: GearSetDesign, rpm: Sequence[float] | Any, *,
                   load_torque: float | None = None, direction: str = "both",
                   harmonics: int | None = None, subharmonic: int = 1,
                   check_harmonics: bool = True,
                   progress: Progress | None = None) -> HBSpeedSweep:
    """The speed sweep of :func:`~hypoid_exu.studies.continuation.sweep_speed` on the same
    grid, by harmonic balance at each held speed.

    Parameters
    ----------
    design : GearSetDesign
        The design (its mesh table and law, as ``simulate --speed-rpm`` uses them).
    rpm : array_like
        Increasing pinion speeds [rpm] > 0.
    load_torque : float, optional
        Load torque [N m]; default ``[load] mean_torque_Nm``.
    direction : str
        "up", "down" or "both".
    harmonics : int, optional
        H >= 1 for every speed; default :func:`~hypoid_exu.studies.hb_spinning.
        default_harmonics` at the lowest speed (the most mesh orders below the highest
        natural frequency).
    subharmonic : int
        ν >= 1: periodic states of ν mesh periods.
    check_harmonics : bool
        Solve the point of largest AC RMS again with 2H and report the change.
    progress : callable, optional
        Fraction of the points done.

    Returns
    -------
    HBSpeedSweep
    """
    from .continuation import _grid, _orders

    v = _grid(rpm, "pinion speeds", "rpm")
    for name, val in (("harmonics", harmonics), ("subharmonic", subharmonic)):
        if val is not None and (isinstance(val, bool) or not isinstance(val, int) or val < 1):
            raise DesignError(f"{name}={val!r}: expected a whole number >= 1")
    t0 = time.perf_counter()
    system = spinning_hb_system(design, load_torque=load_torque)
    h = (default_harmonics(system, float(v[0]), subharmonic) if harmonics is None
         else harmonics)
    lin_system = None
    if 1 in design.mesh.te_orders and design.mesh.law == "linear":
        lin_system = build_linear_system(design, spin_consistent=True)
    order = _orders(direction, v)
    total = sum(len(x) for _, x in order)
    estimate(progress, total * _POINT_S)
    branches, states, failures, done = [], [], [], 0
    mults: list[tuple[complex, ...]] = []
    with threadpool_limits(limits=1, user_api="blas"):
        for name, values in order:
            points: list[SweepPoint] = []
            solved: list[SpinningHBPoint] = []
            leading: list[complex] = []
            for r in values:
                try:
                    p = solve_spinning_hb(system, float(r), harmonics=h,
                                          subharmonic=subharmonic,
                                          start=solved[-1] if solved else None)
                except HypoidExuError as exc:
                    failures.append((float(r), str(exc)))
                else:
                    fl = spinning_floquet(system, p)
                    leading.append(fl.leading)
                    points.append(SweepPoint(
                        value=float(r), excitation_hz=p.mesh_frequency_hz,
                        mean_force=p.tooth_force_mean, rms_ac=p.mesh_force_rms_ac,
                        harmonics=p.mesh_force_order_amplitudes,
                        contact_loss_fraction=p.contact_loss_fraction,
                        coast_contact_fraction=p.coast_contact_fraction,
                        linear_amplitude=_linear_amplitude(design, lin_system, p,
                                                           system.load_torque),
                        continued=bool(solved), stable=fl.stable))
                    solved.append(p)
                done += 1
                report(progress, done / total)
            branches.append(SweepBranch(direction=name, points=tuple(points)))
            states.append(tuple(solved))
            mults.append(tuple(leading))
        everything = [p for s in states for p in s]
        check: dict[str, Any] = {}
        if check_harmonics and everything:
            check = _check(system, max(everything, key=lambda p: p.mesh_force_rms_ac))
    wall = time.perf_counter() - t0
    jumps = tuple(j for b in branches for j in find_jumps(b))
    sweep = ContinuationSweep(design_name=design.name, variable="rpm", branches=tuple(branches),
                              jumps=jumps, load_torque=system.load_torque, amplitude=None,
                              law=design.mesh.law, wall_s=wall)
    return HBSpeedSweep(sweep=sweep, points=tuple(states), multipliers=tuple(mults),
                        harmonics_used=h,
                        harmonics_check=check, subharmonic=subharmonic,
                        failures=tuple(failures), wall_s=wall)
