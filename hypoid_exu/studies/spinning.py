"""Operating runs: the driveline spinning at a pinion speed under a load torque.

The Exudyn model with the spinning mesh (:mod:`hypoid_exu.mesh.kernel`) starts from the
quasi-static loaded state with every body at its spin speed, settles, and is recorded over
a whole number of mesh periods.  The outputs (:class:`SpinningRun`, docs/nonlinear.md):

* mean speed ratio Ω₁/Ω₂ and the drift of the gear against its kinematic position, from
  least-squares slopes of the rolls over the window (robust to the mesh-frequency
  vibration, which the end points would see);
* mean and AC RMS of the total mesh force, its amplitudes at mesh orders 1–3 (order
  tracking: the force resampled over the pinion roll, :mod:`hypoid_exu.post.orders` —
  under constant torques the driveline slows as its vibration dissipates power, so the
  mesh frequency of the window is measured, not assumed);
* the loaded TE: the gear lead d = φ₂′ − (N₁/N₂)φ₁′ about its mean, peak-to-peak [arcsec]
  and along the mean point's normal [µm];
* contact-loss fraction (no flank in contact), coast-contact fraction, mean number of
  pairs in contact, the fraction of the window with a pair loaded past its blank edge;
* the torque balance: mean Σ F·λ₂ over the load torque.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.modal import modal_analysis
from ..linear.system import build_linear_system
from ..mbs.governor import GovernorState, SpeedGovernor
from ..mbs.model import OperatingPoint, build_model
from ..mbs.simulation import SPINNING_MAX_STEP, STEPS_PER_EDGE, TimeResponse, simulate
from ..mesh.design_kernel import steps_over_edges
from ..mesh.kernel import EDGE_RELIEF_ROLL, SpinningMeshKernel
from ..mesh.mesh_of_design import DesignMesh, design_mesh, tooth_numbers
from ..planning import (
    DEFAULT_MAX_STEPS,
    STEPS_PER_SECOND_PYTHON,
    check_run_length,
    decay_settling_time,
)
from ..post.orders import order_spectrum
from ..post.tension import tension_fraction, tension_note
from ..progress import Progress, estimate, stage
from ..results import Axes, Result
from ..units import ARCSEC, UM
from .prechecks import check_run

__all__ = ["SpinningRun", "run_spinning", "largest_step", "DEFAULT_CYCLES", "MAX_STEP"]

DEFAULT_CYCLES = 100  # mesh periods in the analysis window (ratio to 1e-6, drift)
#: [s] the spinning model's own step bound (resolves the 3.1 kHz mode and order 3)
MAX_STEP = SPINNING_MAX_STEP
_SETTLE_TOL = 0.02  # free transients decayed to this fraction before the window
_MIN_SETTLE_CYCLES = 20
ORDERS = (1, 2, 3)
#: mesh orders of the reported order spectrum (the largest line is often above 3: a tooth
#: pass rings the elastic modes at their own orders)
SPECTRUM_ORDERS = 12
#: the analysed orders need a few samples per period each
MIN_STEPS_PER_MESH_PERIOD = 8
#: the default speed control: hold the asked speed like a test rig's drive motor
HOLD_SPEED = SpeedGovernor()


@dataclass(frozen=True, kw_only=True)
class SpinningRun(Result):
    """Results of one operating run (SI inside; ``to_dict`` gives the JSON keys).

    Attributes
    ----------
    design_name : str
        The design.
    pinion_speed : float
        Ω₁ asked for, the start speed [rad/s].
    pinion_speed_mean : float
        Mean Ω₁ over the window [rad/s] (lower than the start when vibration dissipates
        power under constant torques).
    load_torque : float
        T_L [N m].
    mesh_frequency_hz : float
        f_m = N₁·Ω₁/2π over the window (mean speed) [Hz].
    mean_speed_ratio : float
        Ω₁/Ω₂ over the window [-] (N₂/N₁ for a driveline that does not slip a tooth).
    tooth_drift_pitches : float
        Change of the gear lead over the window in gear pitches [-].
    tooth_force_mean : float
        Mean of the total normal tooth force, compression positive (−F_δ) [N].
    mesh_force_rms_ac : float
        AC RMS of the mesh force [N].
    mesh_force_order_amplitudes : tuple of float
        Amplitudes at mesh orders 1, 2, 3 [N] (order tracking over the pinion roll).
    mesh_force_orders : tuple of float
        Amplitudes at mesh orders 1 to :data:`SPECTRUM_ORDERS` [N] (fewer when the step
        does not resolve them).
    mesh_order_power_fraction : float
        Share of the AC power of the force on whole mesh orders [-] (1 for a response
        that repeats every mesh cycle).
    governor_torque : float
        Mean engine-torque correction of the speed governor over the window [N m] (times
        Ω₁: the power the driveline dissipates); NaN with constant torques.
    loaded_te_pp : float
        Peak-to-peak of the gear lead over the window [rad].
    loaded_te_pp_normal : float
        The same along the mean point's normal, × |λ₂| [m].
    contact_loss_fraction, coast_contact_fraction : float
        Fractions of the window with no flank in contact / a coast flank in contact [-].
    pairs_in_contact_mean : float
        Mean number of pairs in contact [-].
    edge_loaded_fraction : float
        Fraction of the window with a pair compressed past its blank edge [-].
    torque_balance : float
        Mean Σ F·λ₂ over T_L [-] (1 in steady state); NaN at zero load.
    pair_stiffness : float or None
        k_p of the contact law [N/m].
    law : str
        Force law of the design.
    tension_fraction : float
        Share of the window with the linear law's mesh force below zero [-]
        (:mod:`hypoid_exu.post.tension`; 0 for the contact law, which never pulls).
    mesh : DesignMesh
        Table and law used.
    step, settle_s, window_s, wall_s : float
        Time step, settling and window lengths, solver wall time [s].
    steps : int
        Steps integrated.
    response : TimeResponse
        The recorded window.
    """

    design_name: str
    pinion_speed: float
    pinion_speed_mean: float
    load_torque: float
    mesh_frequency_hz: float
    mean_speed_ratio: float
    tooth_drift_pitches: float
    tooth_force_mean: float
    mesh_force_rms_ac: float
    mesh_force_order_amplitudes: tuple[float, ...]
    mesh_force_orders: tuple[float, ...]
    mesh_order_power_fraction: float
    governor_torque: float
    loaded_te_pp: float
    loaded_te_pp_normal: float
    contact_loss_fraction: float
    coast_contact_fraction: float
    pairs_in_contact_mean: float
    edge_loaded_fraction: float
    torque_balance: float
    pair_stiffness: float | None
    law: str
    tension_fraction: float = 0.0
    mesh: DesignMesh = field(repr=False)
    step: float
    steps: int
    settle_s: float
    window_s: float
    wall_s: float
    response: TimeResponse = field(repr=False)

    @property
    def pinion_speed_rpm(self) -> float:
        """Ω₁ [rpm] (to 12 digits: the speed asked for, without the rad/s round trip)."""
        return float(f"{self.pinion_speed * 30.0 / math.pi:.12g}")

    @property
    def notes(self) -> list[str]:
        """The mesh table's notes, and the tension of a linear mesh if any."""
        tension = tension_note(self.tension_fraction)
        return list(self.mesh.notes) + ([tension] if tension else [])

    def to_dict(self) -> dict[str, Any]:
        """The ``simulate --speed-rpm --json`` object (docs/design-file.md)."""
        t = self.mesh.table
        return {
            "mode": "spinning",
            "design": self.design_name,
            "pinion_speed_rpm": self.pinion_speed_rpm,
            "pinion_speed_rpm_mean": self.pinion_speed_mean * 30.0 / math.pi,
            "load_torque_Nm": self.load_torque,
            "mesh_frequency_hz": self.mesh_frequency_hz,
            "kinematic_ratio": t.gear_teeth / t.pinion_teeth,
            "mean_speed_ratio": self.mean_speed_ratio,
            "tooth_drift_pitches": self.tooth_drift_pitches,
            "mesh_force_mean_N": self.tooth_force_mean,
            "mesh_force_rms_ac_N": self.mesh_force_rms_ac,
            "mesh_force_order_amplitudes_N": list(self.mesh_force_order_amplitudes),
            "mesh_force_orders_N": list(self.mesh_force_orders),
            "largest_mesh_order": 1 + int(np.argmax(self.mesh_force_orders)),
            "mesh_order_power_fraction": self.mesh_order_power_fraction,
            "speed_control": "governor" if math.isfinite(self.governor_torque)
            else "constant torques",
            "governor_torque_Nm": (self.governor_torque if math.isfinite(self.governor_torque)
                                   else None),
            "dissipated_power_W": (self.governor_torque * self.pinion_speed_mean
                                   if math.isfinite(self.governor_torque) else None),
            "loaded_te_pp_arcsec": self.loaded_te_pp / ARCSEC,
            "loaded_te_pp_um": self.loaded_te_pp_normal / UM,
            "contact_loss_fraction": self.contact_loss_fraction,
            "coast_contact_fraction": self.coast_contact_fraction,
            "pairs_in_contact_mean": self.pairs_in_contact_mean,
            "edge_loaded_fraction": self.edge_loaded_fraction,
            "torque_balance": None if math.isnan(self.torque_balance) else self.torque_balance,
            "pair_stiffness_N_per_m": self.pair_stiffness,
            "law": self.law,
            "mesh_table": t.to_dict(),
            "formulation": ("spinning mesh: " + ("the loaded teeth as one effective contact"
                                                 if t.source == "ltca" else
                                                 "tooth-pair paths from the mesh table")
                            + ", spins exact, translations and tilts to first order"),
            "tension_fraction": self.tension_fraction,
            "notes": self.notes,
            "step_s": self.step,
            "steps": self.steps,
            "settle_s": self.settle_s,
            "window_s": self.window_s,
            "wall_s": self.wall_s,
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """Mesh-order amplitudes of the window."""
        from ..plotting.results import plot_spinning

        return plot_spinning(self, ax=ax)


def _slope(t: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    tc = t - t.mean()
    return float(tc @ (y - y.mean()) / (tc @ tc))


def _check_speed(speed_rpm: float) -> float:
    if not (isinstance(speed_rpm, (int, float)) and not isinstance(speed_rpm, bool)
            and math.isfinite(speed_rpm) and speed_rpm > 0.0):
        raise DesignError(f"speed_rpm={speed_rpm!r}: expected a finite pinion speed > 0 [rpm]")
    return float(speed_rpm) * math.pi / 30.0


def largest_step(n1: int, omega: float, *, step: float | None, edges: bool) -> float:
    """The largest time step [s] at pinion speed ``omega`` [rad/s]: ``step`` if given and
    fine enough, else the default.

    The default is :data:`MAX_STEP`, and with flank edges (``edges``: the contact law on
    a table whose pairs engage or leave at an edge) also a quarter of the time the pinion
    rolls through the edge relief, within which a pair takes its load (at 6000 rpm
    3.5 µs).  A given step must resolve that too, and give at least
    :data:`MIN_STEPS_PER_MESH_PERIOD` steps per mesh period.
    """
    period = 2.0 * math.pi / (n1 * omega)
    if step is None:
        h_max = MAX_STEP
        if edges:
            h_max = min(h_max, EDGE_RELIEF_ROLL / (STEPS_PER_EDGE * omega))
    else:
        h_max = step
    if isinstance(h_max, bool) or not isinstance(h_max, (int, float)) or not (
            math.isfinite(h_max) and h_max > 0.0):
        raise DesignError(f"step={step!r}: expected a finite number > 0 [s]")
    edge_step = EDGE_RELIEF_ROLL / (STEPS_PER_EDGE * omega)
    if step is not None and edges and h_max > edge_step * (1.0 + 1e-9):
        raise DesignError(
            f"step={h_max:.3g} s: with the contact law on a table with flank edges a pair"
            f" takes its load within the 0.5° edge relief, {EDGE_RELIEF_ROLL / omega:.3g} s"
            f" at {omega * 30.0 / math.pi:.6g} rpm, which {STEPS_PER_EDGE} steps must"
            f" resolve; expected step <= {edge_step:.3g} s")
    if step is not None and max(1, math.ceil(period / h_max)) < MIN_STEPS_PER_MESH_PERIOD:
        raise DesignError(
            f"step={h_max:.3g} s: a mesh period at {omega * 30.0 / math.pi:.6g} rpm lasts"
            f" {period:.3g} s and needs at least {MIN_STEPS_PER_MESH_PERIOD} steps (mesh order"
            f" {max(ORDERS)} and its neighbours); expected step <="
            f" {period / MIN_STEPS_PER_MESH_PERIOD:.3g} s")
    return float(h_max)


def _refuse_speed(omega: float, h: float, per_period: int, period: float, settle_s: float,
                  steps: int, max_steps: int, cycles: int) -> None:
    """A run too long because its speed shortens the step (the step rule of
    :func:`largest_step`: steps per mesh period, or per edge-relief roll, both ∝ 1/Ω₁) is
    refused naming the speed, with the fastest speed that fits ``max_steps``."""
    rpm = omega * 30.0 / math.pi
    room = max_steps - per_period * cycles  # the window's steps do not depend on the speed
    fits = rpm * room / max(steps - per_period * cycles, 1) if room > 0 else 0.0
    raise DesignError(
        f"speed_rpm={rpm:g}: the step rule gives steps of {h:.3g} s at this speed"
        f" ({per_period} per mesh period of {period:.3g} s, at most {MAX_STEP:g} s), so the"
        f" {settle_s:.3g} s the driveline's vibration needs to settle take {steps:.3g} steps,"
        f" more than max_steps={max_steps:.3g}; expected a pinion speed up to about"
        f" {fits:.3g} rpm for this run length")


def _plan(design: GearSetDesign, n1: int, omega: float, *, step: float | None,
          settle_s: float | None, cycles: int, max_steps: int,
          edges: bool) -> tuple[float, int, int]:
    """(step, settle steps, window steps), whole steps per mesh period
    (:func:`largest_step`)."""
    if not (isinstance(cycles, int) and not isinstance(cycles, bool) and cycles >= 2):
        raise DesignError(f"cycles={cycles!r}: expected a whole number >= 2 [mesh periods]")
    period = 2.0 * math.pi / (n1 * omega)
    h_max = largest_step(n1, omega, step=step, edges=edges)
    per_period = max(1, math.ceil(period / h_max))
    if step is None:
        per_period = max(per_period, MIN_STEPS_PER_MESH_PERIOD)
    h = period / per_period
    if settle_s is None:
        modal = modal_analysis(build_linear_system(design))
        settle_s = max(decay_settling_time(modal, step=h, transient_tol=_SETTLE_TOL),
                       _MIN_SETTLE_CYCLES * period)
    elif not (math.isfinite(settle_s) and settle_s >= 0.0):
        raise DesignError(f"settle_s={settle_s!r}: expected a finite number >= 0 [s]")
    n_settle = per_period * math.ceil(settle_s / period)
    n_window = per_period * cycles
    if step is None and h < MAX_STEP * (1.0 - 1e-9) and n_settle + n_window > max_steps:
        _refuse_speed(omega, h, per_period, period, settle_s, n_settle + n_window, max_steps,
                      cycles)
    check_run_length(n_settle + n_window, what="spinning run", max_steps=max_steps,
                     hint="shorten settle_s= or cycles=, or raise max_steps=",
                     steps_per_second=STEPS_PER_SECOND_PYTHON)
    return h, n_settle, n_window


def run_spinning(design: GearSetDesign, *, speed_rpm: float,
                 load_torque: float | None = None, cycles: int = DEFAULT_CYCLES,
                 settle_s: float | None = None, step: float | None = None,
                 max_steps: int = DEFAULT_MAX_STEPS, mesh: DesignMesh | None = None,
                 pinion_teeth: int | None = None, gear_teeth: int | None = None,
                 governor: SpeedGovernor | None = HOLD_SPEED,
                 continue_from: SpinningRun | None = None,
                 verbose: bool = False, progress: Progress | None = None) -> SpinningRun:
    """Spin the driveline of ``design`` at ``speed_rpm`` under ``load_torque``.

    Parameters
    ----------
    design : GearSetDesign
        The design (``[mesh] law`` and its keys choose the force law).
    speed_rpm : float
        Pinion speed [rpm] > 0.
    load_torque : float, optional
        Load torque [N m] (default ``[load] mean_torque_Nm``); negative loads the coast
        flanks.
    cycles : int
        Mesh periods in the analysis window.
    settle_s : float, optional
        Settling time before the window [s]; default: the free transients of every
        elastic mode decay to 2 % (modal damping of the linear model), at least 20 mesh
        periods.
    step : float, optional
        Largest time step [s]; rounded down to a whole number of steps per mesh period,
        at least :data:`MIN_STEPS_PER_MESH_PERIOD`.  Default 1e-5 s, and for the contact law
        on a table with flank edges also a quarter of the time the pinion takes to roll
        through the edge relief (0.5°), so that a pair that takes or sheds its load at
        an edge is followed (3.5 µs at 6000 rpm).
    max_steps : int
        Refuse runs longer than this before they start.
    mesh : DesignMesh, optional
        Mesh table and law (default :func:`~hypoid_exu.mesh.mesh_of_design.design_mesh`).
    pinion_teeth, gear_teeth : int, optional
        Tooth numbers of a design without ``[gearset]``.
    governor : SpeedGovernor or None
        Hold the mean speed at ``speed_rpm`` with a slow PI correction of the engine torque,
        as a test rig does (default); None keeps the torques constant, and the driveline
        then slows down by the power its vibration dissipates.
    continue_from : SpinningRun, optional
        Start from the end of this run (a continuation, e.g. the previous point of a speed
        sweep) instead of the quasi-static state: its coordinates and velocities, the rigid
        spin moved to ``speed_rpm`` and the governor's torque carried over, so the run
        stays on the branch the previous one settled on.  It must be a run of the same
        design and mesh.
    verbose : bool
        Exudyn's solver output.
    progress : callable, optional
        Called with the fraction of the integration done (:mod:`hypoid_exu.progress`).

    Returns
    -------
    SpinningRun
    """
    omega = _check_speed(speed_rpm)
    torque = design.load.mean_torque if load_torque is None else load_torque
    if isinstance(torque, bool) or not isinstance(torque, (int, float)) or not math.isfinite(
            torque):
        raise DesignError(f"load_torque={torque!r}: expected a finite number [N m]")
    check_run(design, load_torque=torque)
    n1, n2 = tooth_numbers(design, pinion_teeth, gear_teeth)
    if mesh is None and design.mesh.stiffness_source == "ltca":  # minutes, once per design
        from ..mesh.loaded_table import loaded_mesh_table

        stage(progress, "loaded tooth contact")
        loaded_mesh_table(design, torque=torque, progress=progress)
        stage(progress, "Exudyn run")
    dm = mesh if mesh is not None else design_mesh(design, pinion_teeth=n1, gear_teeth=n2,
                                                  load_torque=torque)
    h, n_settle, n_window = _plan(design, n1, omega, step=step, settle_s=settle_s,
                                  cycles=cycles, max_steps=max_steps,
                                  edges=steps_over_edges(dm.table, dm.law))
    model = build_model(design, kinematics="spinning", mesh=dm,
                        operating=OperatingPoint(pinion_speed=omega, load_torque=torque,
                                                 governor=governor))
    start = None
    if continue_from is not None:
        start = _continued_state(model, continue_from, omega)
    estimate(progress, (n_settle + n_window) / STEPS_PER_SECOND_PYTHON)
    resp = simulate(model, step=h, end_time=(n_settle + n_window) * h,
                    record_from=n_settle * h, verbose=verbose, initial_state=start,
                    progress=progress)
    kernel = model.kernel
    assert isinstance(kernel, SpinningMeshKernel)
    return _analyse(design, dm, resp, omega=omega, torque=torque, n1=n1, n2=n2,
                    window=n_window, cycles=cycles, lever_arm=kernel.reference_lever_arm2,
                    settle_s=n_settle * h, governor=model.handles.governor)


def _continued_state(model: Any, previous: SpinningRun, omega: float
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The end state of ``previous`` with its rigid spin moved to ``omega``."""
    final = previous.response.final_state
    if final is None:
        raise DesignError("continue_from: the run has no final state to continue from")
    q, v = final
    v_spin = model.initial_state[1]  # the rigid spin at omega (elastic velocities zero)
    v = v + v_spin * (1.0 - previous.pinion_speed / omega)
    gov = model.handles.governor
    if gov is not None and math.isfinite(previous.governor_torque):
        gov.initial_correction = previous.governor_torque
    return q, v


def _analyse(design: GearSetDesign, dm: DesignMesh, resp: TimeResponse, *, omega: float,
             torque: float, n1: int, n2: int, window: int, cycles: int, lever_arm: float,
             settle_s: float, governor: GovernorState | None) -> SpinningRun:
    sl = slice(len(resp.time) - window, None)
    t = resp.time[sl]
    correction = governor.mean_correction(float(t[0])) if governor is not None else math.nan
    phi1, phi2 = resp.pinion_roll[sl], resp.gear_roll[sl]
    om1, om2 = _slope(t, phi1), _slope(t, phi2)
    lead = phi2 - (n1 / n2) * phi1
    span = float(t[-1] - t[0])
    force = resp.tooth_force[sl]
    spec = order_spectrum(phi1, force, period=2.0 * math.pi / n1)
    orders = tuple(spec.at(k) for k in ORDERS)
    resolved = (spec.amplitude.size - 1) // spec.cycles
    spectrum = tuple(spec.at(k) for k in range(1, min(SPECTRUM_ORDERS, resolved) + 1))
    power = spec.amplitude[1:] ** 2
    on_orders = float(power[spec.cycles - 1::spec.cycles].sum() / power.sum()) if power.sum() \
        else 1.0
    rows = resp.mesh_rows
    on = rows.in_contact[:, sl]
    coast = np.array([f == "coast" for f in rows.flank])[:, None]
    torque_gear = rows.torque_on_gear()[sl]
    return SpinningRun(
        design_name=design.name, pinion_speed=omega, pinion_speed_mean=om1,
        load_torque=float(torque),
        mesh_frequency_hz=n1 * om1 / (2.0 * math.pi), mean_speed_ratio=om1 / om2,
        tooth_drift_pitches=_slope(t, lead) * span / (2.0 * math.pi / n2),
        tooth_force_mean=float(force.mean()), mesh_force_rms_ac=float(force.std()),
        mesh_force_order_amplitudes=orders, mesh_force_orders=spectrum,
        mesh_order_power_fraction=on_orders,
        governor_torque=correction,
        loaded_te_pp=float(np.ptp(lead)), loaded_te_pp_normal=float(np.ptp(lead)) * abs(lever_arm),
        contact_loss_fraction=float(np.mean(~on.any(axis=0))),
        coast_contact_fraction=float(np.mean((on & coast).any(axis=0))),
        pairs_in_contact_mean=float(on.sum(axis=0).mean()),
        edge_loaded_fraction=float(np.mean(rows.edge_loaded[:, sl].any(axis=0))),
        torque_balance=float(torque_gear.mean() / torque) if torque != 0.0 else math.nan,
        pair_stiffness=dm.pair_stiffness, law=design.mesh.law, mesh=dm, step=resp.step,
        tension_fraction=tension_fraction(force) if dm.law.two_sided else 0.0,
        steps=resp.steps, settle_s=settle_s, window_s=span + resp.step, wall_s=resp.wall_s,
        response=resp)
