"""Steady-state sweeps with continuation: up and down through a resonance, with jumps.

A mesh that can separate (``[mesh] law = "contact"``) is a softening oscillator: once
the dynamic mesh force reaches the mean force the teeth lose contact, the resonance bends
toward lower frequencies and the response becomes multi-valued near it.  Which branch a
run settles on depends on where it starts, so a sweep starts every point from the
previous point's settled state (a continuation) instead of from the static state:

* an upward sweep stays on the low (in-contact) branch until that branch ends, where the
  dynamic force reaches the mean force (Wang & Lim's criterion of first contact loss),
  and jumps up;
* a downward sweep stays on the high (separating) branch down to lower frequencies, and
  jumps down where that branch ends.

Between the two jump frequencies the branches differ (hysteresis); outside they agree.

Two sweep variables:

* ``te_harmonic`` — a standing, preloaded driveline excited by a harmonic TE
  ε = A·sin(2πft) at frequencies f (:func:`sweep_te_harmonic`): every point lasts whole
  excitation periods, so it ends where the next starts its excitation (phase 0);
* ``rpm`` — the spinning driveline at pinion speeds (:func:`sweep_speed`), excited by its
  own TE at the mesh orders; every point continues the previous one's vibration with the
  rigid spin moved to the new speed.

The points, branches and jumps of a sweep are :mod:`.sweep_branches`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.frf import frequency_response
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem, build_linear_system
from ..mesh.excitation import HarmonicTE
from ..mesh.mesh_of_design import tooth_numbers
from ..planning import DEFAULT_MAX_STEPS, discrete_decay_rate, plan_harmonic
from ..post.tension import tension_fraction
from ..progress import Progress, estimate, span
from .prechecks import check_run
from .sweep_branches import (
    HYSTERESIS_TOL,
    JUMP_FACTOR,
    LOSS_JUMP,
    ContinuationSweep,
    Jump,
    SweepBranch,
    SweepPoint,
    find_jumps,
    join_sweeps,
)

if TYPE_CHECKING:
    from .spinning import SpinningRun

__all__ = ["SweepPoint", "SweepBranch", "Jump", "ContinuationSweep", "sweep_te_harmonic",
           "sweep_speed", "find_jumps", "join_sweeps", "DIRECTIONS", "JUMP_FACTOR", "LOSS_JUMP",
           "HYSTERESIS_TOL",
           "SETTLE_PERIODS",
           "WINDOW_PERIODS", "continued_settle_time"]

DIRECTIONS = ("up", "down", "both")
#: a continued point settles until the mode nearest its excitation has decayed to this
#: fraction (the step between two points excites mostly that mode), at least
#: SETTLE_PERIODS excitation periods
CONTINUED_SETTLE_TOL = 0.01
#: excitation periods a continued harmonic point settles at least before its window
SETTLE_PERIODS = 150
#: excitation periods of a harmonic point's analysis window
WINDOW_PERIODS = 30
#: mesh periods a continued speed point settles, and its analysis window
SPEED_SETTLE_PERIODS = 60
SPEED_WINDOW_PERIODS = 40


def _grid(values: Any, name: str, unit: str) -> NDArray[np.float64]:
    v = np.asarray(values, float).ravel()
    if v.size < 2 or not np.all(np.isfinite(v)) or np.any(v <= 0.0):
        raise DesignError(f"{name}: expected at least two finite values > 0 [{unit}], got"
                          f" {np.asarray(values).tolist()!r}")
    if np.any(np.diff(v) <= 0.0):
        raise DesignError(f"{name}: expected increasing values [{unit}] (the direction is"
                          " chosen separately: up, down or both)")
    return v


def _orders(direction: str, v: NDArray[np.float64]) -> list[tuple[str, NDArray[np.float64]]]:
    if direction not in DIRECTIONS:
        raise DesignError(f"direction={direction!r}: expected one of {', '.join(DIRECTIONS)}")
    out = []
    if direction in ("up", "both"):
        out.append(("up", v))
    if direction in ("down", "both"):
        out.append(("down", v[::-1]))
    return out


def continued_settle_time(modal: ModalResult, freq_hz: float, *, periods: int,
                          step: float | None = None,
                          tol: float = CONTINUED_SETTLE_TOL) -> float:
    """Settling of a continued point [s]: the elastic mode nearest ``freq_hz`` decays to
    ``tol`` (its rate under the time step, :func:`~hypoid_exu.planning.discrete_decay_rate`),
    and at least ``periods`` periods of ``freq_hz`` pass."""
    sigma = discrete_decay_rate(modal, step)
    f_el = modal.frequencies_hz[modal.n_rigid:]
    r = int(np.argmin(np.abs(f_el - freq_hz)))
    return max(periods / freq_hz, math.log(1.0 / tol) / float(sigma[r]))


def _harmonic_point(design: GearSetDesign, system: LinearSystem, modal: ModalResult,
                    freq: float, *, amplitude: float, load_torque: float, form: str,
                    start: Any, settle_periods: int, window_periods: int, max_steps: int,
                    progress: Progress | None, resume: Any = None
                    ) -> tuple[SweepPoint, Any, float]:
    """One point: from ``start`` (continued, short settling) or, with ``start`` None, with
    the full settling from the static state or from ``resume``."""
    from ..mbs.model import OperatingPoint, build_model  # exudyn: time-domain points only
    from ..mbs.simulation import simulate
    from .harmonic import contact_summary

    plan = plan_harmonic(system, freq, modal=modal, max_steps=max_steps)
    h, spp = plan.step, plan.steps_per_period
    period = spp * h
    settle_s = (plan.settle_s if start is None else
                continued_settle_time(modal, freq, periods=settle_periods, step=h))
    settle = math.ceil(settle_s / period - 1e-9)
    n_settle, n_window = settle * spp, window_periods * spp
    exc = HarmonicTE(frequencies_hz=(freq,), amplitudes_m=(amplitude,))
    model = build_model(design, excitation=exc, form=form,
                        operating=OperatingPoint(load_torque=load_torque))
    resp = simulate(model, step=h, end_time=(n_settle + n_window) * h,
                    record_from=n_settle * h,
                    initial_state=start if start is not None else resume, progress=progress)
    sl = slice(len(resp.time) - n_window, None)
    c = contact_summary(resp, sl, freq)
    lin = abs(complex(frequency_response(system, [freq], modal=modal).mesh_force_per_te[0]))
    point = SweepPoint(value=float(freq), excitation_hz=float(freq), mean_force=c.mean,
                       rms_ac=c.rms_ac, harmonics=tuple(c.harmonics),
                       contact_loss_fraction=c.contact_loss_fraction,
                       coast_contact_fraction=c.coast_contact_fraction,
                       linear_amplitude=lin * amplitude, continued=start is not None,
                       tension_fraction=(tension_fraction(resp.tooth_force[sl])
                                         if design.mesh.law == "linear" else 0.0))
    return point, resp.final_state, resp.wall_s


def sweep_te_harmonic(design: GearSetDesign, freqs_hz: Sequence[float] | Any, *,
                      amplitude: float, load_torque: float, direction: str = "both",
                      settle_periods: int = SETTLE_PERIODS,
                      window_periods: int = WINDOW_PERIODS, form: str = "auto",
                      max_steps: int = DEFAULT_MAX_STEPS,
                      progress: Progress | None = None) -> ContinuationSweep:
    """Sweep a harmonic TE over ``freqs_hz`` on the preloaded standing driveline.

    The first point of each branch starts from the static preloaded state and settles as
    long as :func:`~hypoid_exu.planning.plan_harmonic` plans; every later point starts
    from the previous point's end state and settles until the mode nearest the excitation
    has decayed to 1 % (:func:`continued_settle_time`).

    Parameters
    ----------
    design : GearSetDesign
        The design; ``[mesh] law = "contact"`` lets the teeth separate (the linear law
        gives one branch, the FRF).
    freqs_hz : array_like
        Increasing TE frequencies [Hz] > 0.
    amplitude : float
        TE amplitude [m] > 0.
    load_torque : float
        Preload on the load [N m] >= 0 (it presses the drive flanks; a coast preload is
        refused: the linear reference is the drive flank's).
    direction : str
        "up", "down" or "both" (up first, then down from the top).
    settle_periods, window_periods : int
        Excitation periods a continued point settles at least (until the mode nearest the
        excitation has decayed to 1 %, :func:`continued_settle_time`), and of each
        analysis window.
    form : str
        Mesh user-function form ("auto", "symbolic", "python").
    max_steps : int
        Largest admissible number of steps of one point.
    progress : callable, optional
        Fraction of the points done (:mod:`hypoid_exu.progress`).

    Returns
    -------
    ContinuationSweep
    """
    f = _grid(freqs_hz, "TE frequencies", "Hz")
    if not (isinstance(amplitude, (int, float)) and math.isfinite(amplitude) and amplitude > 0):
        raise DesignError(f"TE amplitude = {amplitude!r}: expected a finite number > 0 [m]")
    if isinstance(load_torque, bool) or not isinstance(load_torque, (int, float)) or not (
            math.isfinite(load_torque)):
        raise DesignError(f"load torque = {load_torque!r}: expected a finite number [N m]")
    if load_torque < 0.0:
        raise DesignError(f"load torque = {load_torque!r}: a coast preload is not supported"
                          " by the sweeps (their linear reference, and so the jumps and"
                          " Wang & Lim's prediction, are the drive flank's); expected a"
                          " torque >= 0 [N m]")
    for name, n in (("settle_periods", settle_periods), ("window_periods", window_periods)):
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise DesignError(f"{name}={n!r}: expected a whole number >= 1 [periods]")
    check_run(design, load_torque=load_torque, amplitude=amplitude)
    from ..mesh.laws import from_design

    from_design(design)
    system = build_linear_system(design)
    modal = modal_analysis(system)
    order = _orders(direction, f)
    total = sum(len(v) for _, v in order)
    branches, wall, done = [], 0.0, 0
    clock = _SweepClock(progress, total, len(order))
    for name, values in order:
        points: list[SweepPoint] = []
        start = None
        for fr in values:
            kw: dict[str, Any] = dict(amplitude=float(amplitude),
                                      load_torque=float(load_torque), form=form,
                                      settle_periods=settle_periods,
                                      window_periods=window_periods, max_steps=max_steps)
            bar = clock.part(done)
            point, state, w = _harmonic_point(design, system, modal, float(fr), start=start,
                                              progress=span(bar, 0.0, 0.5), **kw)
            wall += w
            if points and ((point.contact_loss_fraction > 0.0)
                           != (points[-1].contact_loss_fraction > 0.0)):
                # it jumped: settle from there as long as from the static state
                point, state, w = _harmonic_point(design, system, modal, float(fr),
                                                  start=None, resume=state,
                                                  progress=span(bar, 0.5, 1.0), **kw)
                point = replace(point, continued=True)
                wall += w
            points.append(point)
            clock.point_done(first=start is None)
            start = state
            done += 1
        branches.append(SweepBranch(direction=name, points=tuple(points)))
    jumps = tuple(j for b in branches for j in find_jumps(b))
    return ContinuationSweep(design_name=design.name, variable="te_harmonic",
                             branches=tuple(branches), jumps=jumps,
                             load_torque=float(load_torque), amplitude=float(amplitude),
                             law=design.mesh.law, wall_s=wall)


class _SweepClock:
    """The progress of a sweep's points and its estimated duration: a branch's first
    point settles from the static state and takes several times longer than a continued
    one, so the estimate waits for one of each (a few per cent of the sweep) and is then
    n_branches·t_first + (n − n_branches)·t_continued [s]."""

    def __init__(self, progress: Progress | None, total: int, branches: int) -> None:
        self.progress, self.total, self.branches = progress, total, branches
        self.start = time.monotonic()
        self.first_s: float | None = None
        self.continued_s: float | None = None
        self.told = False

    def part(self, done: int) -> Progress | None:
        """The share of point ``done`` (its own estimate is not the sweep's)."""
        part = span(self.progress, done / self.total, (done + 1) / self.total)
        if part is None:
            return None
        return lambda x: part(x)  # a plain callable: no stage or estimate of its own

    def point_done(self, *, first: bool) -> None:
        now = time.monotonic()
        took, self.start = now - self.start, now
        if first and self.first_s is None:
            self.first_s = took
        elif not first and self.continued_s is None:
            self.continued_s = took
        if not self.told and self.first_s is not None and (self.continued_s is not None
                                                             or self.total == self.branches):
            self.told = True
            rest = (self.total - self.branches) * (self.continued_s or 0.0)
            estimate(self.progress, self.branches * self.first_s + rest)


def _speed_linear_amplitude(design: GearSetDesign, run: SpinningRun,
                            system: LinearSystem | None) -> float:
    """|F_δ/ε|(f_m)·ε₁ at the run's speed (gyroscopic FRF), NaN without a TE harmonic."""
    m = design.mesh
    if system is None or 1 not in m.te_orders or run.load_torque < 0.0:
        return math.nan  # no harmonic to predict from, or the coast flank's (no reference)
    eps1 = float(m.te_amplitudes[m.te_orders.index(1)])
    frf = frequency_response(system, [run.mesh_frequency_hz], pinion_speed=run.pinion_speed)
    return abs(complex(frf.mesh_force_per_te[0])) * eps1


def sweep_speed(design: GearSetDesign, rpm: Sequence[float] | Any, *,
                load_torque: float | None = None, direction: str = "both",
                settle_periods: int = SPEED_SETTLE_PERIODS,
                window_periods: int = SPEED_WINDOW_PERIODS, first_settle_s: float | None = None,
                max_steps: int = DEFAULT_MAX_STEPS,
                progress: Progress | None = None) -> ContinuationSweep:
    """Sweep the spinning driveline over pinion speeds ``rpm`` with continuation.

    Each point is a :func:`~hypoid_exu.studies.spinning.run_spinning` (speed governor on);
    the first of each branch starts from the quasi-static state and settles
    ``first_settle_s`` (default: the modal decay), every later one continues the previous
    (``continue_from``) and settles until the mode nearest the mesh frequency has decayed
    to 1 %.

    Parameters
    ----------
    design : GearSetDesign
        The design, with its TE (``[mesh] source = "tca"``, or ``te_orders``).
    rpm : array_like
        Increasing pinion speeds [rpm] > 0.
    load_torque : float, optional
        Load torque [N m]; default ``[load] mean_torque_Nm``.
    direction : str
        "up", "down" or "both".
    settle_periods, window_periods : int
        Mesh periods a continued point settles at least (until the mode nearest the mesh
        frequency has decayed to 1 %), and of each analysis window (>= 2).
    first_settle_s : float, optional
        Settling of each branch's first point [s].
    max_steps : int
        Largest admissible number of steps of one point.
    progress : callable, optional
        Fraction of the points done.

    Returns
    -------
    ContinuationSweep
    """
    from .spinning import run_spinning

    v = _grid(rpm, "pinion speeds", "rpm")
    if isinstance(settle_periods, bool) or not isinstance(settle_periods, int) or \
            settle_periods < 1:
        raise DesignError(f"settle_periods={settle_periods!r}: expected a whole number >= 1"
                          " [mesh periods]")
    torque = design.load.mean_torque if load_torque is None else load_torque
    check_run(design, load_torque=torque)
    system = None
    if 1 in design.mesh.te_orders and design.mesh.law == "linear":
        system = build_linear_system(design, spin_consistent=True)
    order = _orders(direction, v)
    total = sum(len(x) for _, x in order)
    n1, _n2 = tooth_numbers(design, None, None)
    modal = modal_analysis(build_linear_system(design))
    branches, wall, done = [], 0.0, 0
    clock = _SweepClock(progress, total, len(order))
    for name, values in order:
        points: list[SweepPoint] = []
        prev: SpinningRun | None = None
        for r in values:
            settle = first_settle_s
            if prev is not None:
                settle = continued_settle_time(modal, n1 * float(r) / 60.0,
                                               periods=settle_periods)
            run = run_spinning(design, speed_rpm=float(r), load_torque=torque,
                               cycles=window_periods, settle_s=settle, max_steps=max_steps,
                               continue_from=prev,
                               progress=clock.part(done))
            points.append(SweepPoint(
                value=float(r), excitation_hz=run.mesh_frequency_hz,
                mean_force=run.tooth_force_mean, rms_ac=run.mesh_force_rms_ac,
                harmonics=tuple(run.mesh_force_order_amplitudes),
                contact_loss_fraction=run.contact_loss_fraction,
                coast_contact_fraction=run.coast_contact_fraction,
                linear_amplitude=_speed_linear_amplitude(design, run, system),
                continued=prev is not None, tension_fraction=run.tension_fraction))
            wall += run.wall_s
            clock.point_done(first=prev is None)
            done += 1
            prev = run  # its end state starts the next point
        branches.append(SweepBranch(direction=name, points=tuple(points)))
    jumps = tuple(j for b in branches for j in find_jumps(b))
    return ContinuationSweep(design_name=design.name, variable="rpm", branches=tuple(branches),
                             jumps=jumps, load_torque=float(torque), amplitude=None,
                             law=design.mesh.law, wall_s=wall)
