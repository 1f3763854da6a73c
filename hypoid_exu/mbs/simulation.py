"""Time integration of a built model and conversion of its sensors to the 14 paper DOFs.

The run has two phases: the transient phase [0, record_from) integrates without
storing sensor data; the recording phase [record_from, end_time] stores every step
(``writePeriod = step``).  The second phase restarts from the end state of the first
(coordinates and velocities copied to the initial configuration, ``startTime`` moved),
which keeps memory bounded for long settling times.

Solver settings (:func:`solver_settings`): a fixed step (``adaptiveStep = False``: Exudyn
must never shrink the step silently, the coherent FFT and the reported step count rely on
it) and modified Newton on the constant Jacobian of this linear(ised) model.  Newton stops
at a relative residual reduction of 1e-8 (1e-6 for the spinning mesh:
:func:`newton_relative_tolerance`) or at an absolute residual below
:func:`newton_absolute_tolerance`, set a factor 100 above the round-off floor of the
residual (eps·K·|x_ref|: forces from stiffnesses K acting on coordinates measured from
reference positions |x_ref|).  Exudyn's default 1e-10 N is below that floor for this
model (≈1e-8 N), so at low excitation frequencies, where the per-step residual is tiny,
Newton stalled at a relative error just above 1e-8 and the step was cut.  A step that
still fails raises :class:`SimulationError` with the time and the excitation.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import exudyn as exu
import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from ..mesh.design_kernel import steps_over_edges
from ..mesh.kernel import EDGE_RELIEF_ROLL, SpinningMeshKernel
from ..progress import Progress, report
from ..response.time_response import TimeResponse
from .frames import LOCAL_FROM_PAPER
from .model import ExudynModel, SensorHandles

__all__ = ["TimeResponse", "simulate", "solver_settings", "newton_absolute_tolerance",
           "newton_relative_tolerance", "SPINNING_RELATIVE_TOLERANCE",
           "admissible_step", "SPINNING_MAX_STEP", "STEPS_PER_EDGE",
           "SOLVERS", "DEFAULT_NEWTON_ABSOLUTE_TOLERANCE", "NEWTON_RELATIVE_TOLERANCE"]

SOLVERS = ("generalized_alpha", "rk44")
NEWTON_RELATIVE_TOLERANCE = 1e-8  # residual reduction per step (Exudyn's default)
#: residual reduction per step of spinning runs: the residual left is 1e-6 of the step's
#: initial residual (the force change over a step, tens of N in a contact run), far below
#: the trapezoidal rule's own error; 2.2 instead of 3.0 Newton iterations per step
SPINNING_RELATIVE_TOLERANCE = 1e-6
#: absolute Newton tolerance [N] when no model is at hand (e.g. benchmarks): 100× the
#: round-off floor for stiffnesses ≤ 1e9 N/m at ≤ 0.5 m from the origin
DEFAULT_NEWTON_ABSOLUTE_TOLERANCE = 1e-5
_ROUND_OFF_FACTOR = 100.0  # absolute tolerance / round-off floor of the residual


def newton_absolute_tolerance(model: ExudynModel) -> float:
    """Absolute Newton tolerance [N] of a model: 100 × eps × max K × max |x_ref|.

    K runs over the mesh and bearing translational stiffnesses [N/m], |x_ref| over the
    body reference positions and the mesh point [m]: the residual of a force K·(x_ref + u)
    − K·x_ref cannot be evaluated better than ≈ eps·K·|x_ref|.

    Parameters
    ----------
    model : ExudynModel
        A built model.

    Returns
    -------
    float
        The tolerance [N].
    """
    d, mv = model.design, model.handles.mesh_vectors
    k_max = max(d.mesh.stiffness, d.pinion.lateral_stiffness, d.pinion.axial_stiffness,
                d.gear.lateral_stiffness, d.gear.axial_stiffness)
    x_ref = max(float(np.linalg.norm(mv.pinion_centroid_f)),
                float(np.linalg.norm(mv.gear_centroid_f)),
                float(np.linalg.norm(mv.mesh_point.position)), 1e-3)
    return _ROUND_OFF_FACTOR * float(np.finfo(float).eps) * k_max * x_ref


def newton_relative_tolerance(model: ExudynModel) -> float:
    """Newton's relative tolerance of a model: :data:`SPINNING_RELATIVE_TOLERANCE` for the
    spinning mesh, :data:`NEWTON_RELATIVE_TOLERANCE` for the fixed mesh (whose harmonic
    runs are compared with the FRF to 1e-3)."""
    if isinstance(model.kernel, SpinningMeshKernel):
        return SPINNING_RELATIVE_TOLERANCE
    return NEWTON_RELATIVE_TOLERANCE


def solver_settings(*, step: float, start: float, end: float, write_period: float,
                    solver: str = "generalized_alpha", spectral_radius: float = 1.0,
                    absolute_tolerance: float = DEFAULT_NEWTON_ABSOLUTE_TOLERANCE,
                    relative_tolerance: float = NEWTON_RELATIVE_TOLERANCE,
                    verbose: bool = False) -> Any:
    """Quiet Exudyn settings: no files, no statistics, no timers; a fixed step.

    Parameters
    ----------
    step : float
        Fixed time step [s].
    start, end : float
        Start and end time [s].
    write_period : float
        Sensor write period [s].
    solver : str
        One of :data:`SOLVERS`.
    spectral_radius : float
        ρ∞ of generalized-α [-] (1: the trapezoidal rule, no numerical damping).
    absolute_tolerance : float
        Newton's absolute residual tolerance [N] (see the module docstring;
        :func:`simulate` passes :func:`newton_absolute_tolerance` of its model).
    relative_tolerance : float
        Newton's residual reduction per step (:func:`newton_relative_tolerance`).
    verbose : bool
        Exudyn's own solver output.

    Returns
    -------
    exudyn.SimulationSettings
    """
    if solver not in SOLVERS:
        raise SimulationError(f"solver={solver!r}: expected one of {', '.join(SOLVERS)}")
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.startTime = start
    ti.endTime = end
    ti.numberOfSteps = max(1, int(round((end - start) / step)))
    ti.adaptiveStep = False  # never shrink the step silently (coherent FFT, step count)
    ti.verboseMode = 1 if verbose else 0
    if solver == "generalized_alpha":
        ti.generalizedAlpha.spectralRadius = spectral_radius
        ti.generalizedAlpha.computeInitialAccelerations = True
        ti.newton.useModifiedNewton = True
        ti.newton.relativeTolerance = relative_tolerance
        ti.newton.absoluteTolerance = absolute_tolerance
    s.solution.file.write = False
    s.solution.sensors.writePeriod = write_period
    s.show.statistics = False
    s.show.computationTime = False
    s.show.globalTimers = False
    return s


def _describe(model: ExudynModel) -> str:
    op = model.handles.operating
    if model.kinematics == "spinning":
        return (f"spinning run at {op.pinion_speed * 30.0 / math.pi:g} rpm,"
                f" {op.load_torque:g} N m")
    if model.excitation is None:
        return "run without TE"
    freqs = model.excitation.frequencies_hz
    if not freqs:
        return f"{type(model.excitation).__name__} excitation"
    if len(freqs) <= 3:
        return "TE at " + ", ".join(f"{f:g}" for f in freqs) + " Hz"
    return f"TE of {len(freqs)} lines {min(freqs):g}-{max(freqs):g} Hz"


@contextmanager
def _interrupt_watch() -> Iterator[list[bool]]:
    """Record a Ctrl-C that arrives while Exudyn integrates.

    A KeyboardInterrupt raised inside a user function ends ``SolveDynamic`` as a solver
    failure (or as a SystemError); the flag lets the caller report the interruption as
    such instead of as a Newton failure.
    """
    hit = [False]
    if threading.current_thread() is not threading.main_thread():
        yield hit
        return
    previous = signal.getsignal(signal.SIGINT)

    def handler(signum: int, frame: Any) -> None:
        hit[0] = True
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    try:
        yield hit
    finally:
        signal.signal(signal.SIGINT, previous)


def _solve(model: ExudynModel, settings: Any, solver: str) -> None:
    kind = (exu.DynamicSolverType.GeneralizedAlpha if solver == "generalized_alpha"
            else exu.DynamicSolverType.RK44)
    with _interrupt_watch() as interrupted:
        try:
            ok = model.mbs.SolveDynamic(settings, solverType=kind)
            failed = ok is False
        except (exu.ExudynError, RuntimeError, SystemError):  # "SolveDynamic terminated"
            failed = True
    if interrupted[0]:
        raise KeyboardInterrupt
    if failed:
        ti = settings.timeIntegration
        h = (ti.endTime - ti.startTime) / ti.numberOfSteps
        t = model.mbs.systemData.GetTime(exu.ConfigurationType.Current)
        limit = admissible_step(model)
        step_note = ("" if limit is None else
                     f"; the admissible step of this mesh is {limit:.3g} s"
                     + (f", and {h:.3g} s is above it" if h > limit * (1.0 + 1e-9) else ""))
        raise SimulationError(
            f"{_describe(model)}: Exudyn time integration failed at t = {t:.6g} s (fixed"
            f" step {h:.3g} s, {solver}; Newton did not reach the relative tolerance"
            f" {ti.newton.relativeTolerance:g} or the absolute one"
            f" {ti.newton.absoluteTolerance:.2g} N); mesh there: {_mesh_state(model)}"
            f"{step_note}; rerun with verbose=True")


#: largest step of a spinning run [s]: resolves the highest elastic mode (3.1 kHz of the
#: Cheng-Lim driveline at ω·h = 0.2) and the third mesh order
SPINNING_MAX_STEP = 1e-5
#: steps over the edge relief's roll, within which a pair at a flank edge takes its load
STEPS_PER_EDGE = 4


def admissible_step(model: ExudynModel) -> float | None:
    """Largest time step [s] of the implicit integrator for a spinning model, None for the
    fixed mesh (the harmonic planner chooses its step from the excitation).

    :data:`SPINNING_MAX_STEP`, and with the contact law on a table with flank edges also
    a quarter of the time the pinion takes to roll through the 0.5° edge relief
    (1.04e-5 s at 2000 rpm): a pair that takes or sheds its load at an edge does so
    within that roll.  Generalized-α with a larger step can fail to converge at an
    engagement ("SolveDynamic terminated"); RK44 at the same step costs more than
    generalized-α (docs/exudyn.md), so the implicit integrator stays the default.
    """
    kernel = model.kernel
    if not isinstance(kernel, SpinningMeshKernel):
        return None
    h = SPINNING_MAX_STEP
    omega = abs(model.handles.operating.pinion_speed)
    if steps_over_edges(kernel.table, kernel.law) and omega > 0.0:
        h = min(h, EDGE_RELIEF_ROLL / (STEPS_PER_EDGE * omega))
    return h


def _mesh_state(model: ExudynModel) -> str:
    """The pairs in contact, the largest approach and the net tooth force at the current
    state, in words (for a failure message)."""
    sd = model.mbs.systemData
    cur = exu.ConfigurationType.Current
    idx = model.model_coordinate_indices()[np.r_[1:7, 8:14]]
    q = np.asarray(sd.GetODE2Coordinates(configuration=cur), float)[idx]
    qd = np.asarray(sd.GetODE2Coordinates_t(configuration=cur), float)[idx]
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(qd))):
        return "non-finite coordinates"
    t = float(sd.GetTime(cur))
    rows = model.kernel.states(q, qd, np.array([t]))
    on = rows.in_contact[:, 0]
    names = [f"{f} {j:+d}" for (f, j), o in zip(model.kernel.rows, on, strict=True) if o]
    return (f"{len(names)} pair(s) in contact ({', '.join(names) or 'none'}), largest"
            f" approach {rows.approach[:, 0].max() * 1e6:.4g} um, net tooth force"
            f" {float(rows.total_force()[0]):.5g} N")


def simulate(model: ExudynModel, *, step: float | None = None, end_time: float,
             record_from: float = 0.0,
             solver: str = "generalized_alpha", spectral_radius: float = 1.0,
             write_every: int = 1, verbose: bool = False,
             initial_state: tuple[Any, Any] | None = None,
             progress: Progress | None = None) -> TimeResponse:
    """Integrate ``model`` over [0, end_time] with fixed ``step`` [s].

    The run starts from the model's initial state (the quasi-static loaded state with every
    body at its spin speed, :func:`~hypoid_exu.mbs.model.quasi_static_state`), or from
    ``initial_state`` (e.g. the ``final_state`` of a previous run: a continuation).  Sensors
    are recorded every ``write_every`` steps on [record_from, end_time]
    (record_from is rounded to a whole number of steps).  Exudyn's console output is off
    unless ``verbose``.

    Parameters
    ----------
    model : ExudynModel
        A model built with sensors.
    step : float, optional
        Fixed time step [s]; default (spinning models) :func:`admissible_step`.  The
        fixed mesh needs it given (the harmonic planner chooses it from the excitation).
    end_time : float
        End of the run [s].
    record_from : float
        Start of the recording [s].
    solver : str
        One of :data:`SOLVERS`.
    spectral_radius : float
        ρ∞ of generalized-α [-].
    write_every : int
        Record every ``write_every``-th step.
    verbose : bool
        Exudyn's own solver output.
    initial_state : tuple of array_like, optional
        (q₀, q̇₀) of the 14 model coordinates [m, rad], [m/s, rad/s]; default the model's.
    progress : callable, optional
        Called with the fraction of the run done (:mod:`hypoid_exu.progress`), from
        Exudyn's pre-step hook about 200 times per run (which costs 1-2 µs per step).

    Returns
    -------
    TimeResponse
        The recorded histories in the paper's coordinates (SI).
    """
    if not (isinstance(write_every, int) and write_every >= 1):
        raise SimulationError(f"simulate: {write_every=}, expected a whole number >= 1")
    if step is None:
        step = admissible_step(model)
        if step is None:
            raise SimulationError("simulate: step= is needed for the fixed mesh (its step"
                                  " follows the excitation: hypoid_exu.planning)")
    if not (math.isfinite(step) and step > 0.0):
        raise SimulationError(f"simulate: {step=}, expected > 0 [s]")
    if not (math.isfinite(end_time) and end_time > step):
        raise SimulationError(f"simulate: {end_time=}, expected > step = {step} [s]")
    if model.handles.sensors is None:
        raise SimulationError("simulate: the model was built with sensors=False")
    abs_tol = newton_absolute_tolerance(model)
    rel_tol = newton_relative_tolerance(model)
    n_settle = int(round(record_from / step))
    t_rec = n_settle * step
    n_rec = int(round((end_time - t_rec) / step))
    if n_rec < 2:
        raise SimulationError(f"simulate: recording window [{t_rec}, {end_time}] s holds < 2"
                              " steps")
    mbs = model.mbs
    _set_initial_state(model, initial_state)
    previous = exu.config.printToConsole
    exu.config.printToConsole = bool(verbose)  # also silences C++ warnings (docs/exudyn.md)
    wall = 0.0
    restore = (_watch_progress(model, progress, end_time=end_time, steps=n_settle + n_rec)
               if progress is not None else None)
    try:
        if n_settle > 0:
            s1 = solver_settings(step=step, start=0.0, end=t_rec, write_period=10.0 * t_rec,
                                 solver=solver, spectral_radius=spectral_radius,
                                 absolute_tolerance=abs_tol, relative_tolerance=rel_tol,
                                 verbose=verbose)
            t0 = time.perf_counter()
            _solve(model, s1, solver)
            wall += time.perf_counter() - t0
            sd = mbs.systemData
            cur, ini = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
            sd.SetODE2Coordinates(sd.GetODE2Coordinates(configuration=cur), configuration=ini)
            sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=cur),
                                    configuration=ini)
        # sensors are written when t passes the last write time + writePeriod; a period a
        # little below write_every·h keeps time round-off (and its accumulation over the
        # writes) from skipping a sample: the first write is at t_rec, then every
        # write_every-th step
        n_writes = n_rec // write_every + 1
        slack = min(0.25, max(1e-7, 0.25 / n_writes))
        s2 = solver_settings(step=step, start=t_rec, end=t_rec + n_rec * step,
                             write_period=(write_every - slack) * step, solver=solver,
                             spectral_radius=spectral_radius, absolute_tolerance=abs_tol,
                             relative_tolerance=rel_tol, verbose=verbose)
        t0 = time.perf_counter()
        _solve(model, s2, solver)
        wall += time.perf_counter() - t0
        idx = model.model_coordinate_indices()
        sd, cur = mbs.systemData, exu.ConfigurationType.Current
        final = (np.asarray(sd.GetODE2Coordinates(configuration=cur), float)[idx],
                 np.asarray(sd.GetODE2Coordinates_t(configuration=cur), float)[idx])
    finally:
        exu.config.printToConsole = previous
        if restore is not None:
            mbs.SetPreStepUserFunction(restore)
    report(progress, 1.0)
    return _collect(model, model.handles.sensors, step=step, steps=n_settle + n_rec,
                    record_from=t_rec, wall=wall, solver=solver,
                    write_period=write_every * step, final_state=final)


def _watch_progress(model: ExudynModel, progress: Progress, *, end_time: float,
                    steps: int) -> Any:
    """Run ``progress`` with t/end_time every ``steps``/200 steps, after the system's own
    pre-step function (the speed governor's, a user's); return that function (0 for none)
    to restore after the run."""
    mbs = model.mbs
    existing = mbs.GetPreStepUserFunction()
    previous = existing.get("function") if isinstance(existing, dict) else None
    every = max(1, steps // 200)
    count = [0]

    def pre_step(mbs: Any, t: float) -> bool:
        ok = bool(previous(mbs, t)) if previous is not None else True
        count[0] += 1
        if count[0] % every == 0:
            progress(min(1.0, t / end_time))
        return ok

    mbs.SetPreStepUserFunction(pre_step)
    return previous if previous is not None else 0


def _set_initial_state(model: ExudynModel, state: tuple[Any, Any] | None = None) -> None:
    if model.handles.governor is not None:
        model.handles.governor.reset()
    sd = model.mbs.systemData
    ini = exu.ConfigurationType.Initial
    q0, v0 = model.initial_state if state is None else state
    q0, v0 = np.asarray(q0, float), np.asarray(v0, float)
    if q0.shape != (14,) or v0.shape != (14,) or not (np.all(np.isfinite(q0))
                                                      and np.all(np.isfinite(v0))):
        raise SimulationError(f"simulate: initial_state of shapes {q0.shape} and {v0.shape},"
                              " expected two finite vectors of the 14 model coordinates")
    idx = model.model_coordinate_indices()
    q = np.asarray(sd.GetODE2Coordinates(configuration=ini), float).copy()
    v = np.asarray(sd.GetODE2Coordinates_t(configuration=ini), float).copy()
    q[idx], v[idx] = q0, v0
    sd.SetODE2Coordinates(q, configuration=ini)
    sd.SetODE2Coordinates_t(v, configuration=ini)


def _collect(model: ExudynModel, sh: SensorHandles, *, step: float, steps: int,
             record_from: float, wall: float, solver: str, write_period: float,
             final_state: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
             ) -> TimeResponse:
    mbs, h = model.mbs, model.handles

    def data(sensor):
        return np.asarray(mbs.GetSensorStoredData(sensor))

    pc, _gc = data(sh.pinion_coordinates), data(sh.gear_coordinates)
    t = pc[:, 0]
    n = min(len(t), *(len(data(s)) for s in (sh.gear_coordinates, sh.engine, sh.load)))
    t = t[:n]
    dt = np.diff(t)
    if dt.size and np.max(np.abs(dt - write_period)) > 1e-6 * write_period:
        raise SimulationError(
            f"{_describe(model)}: recorded samples are {dt.min():.6g}-{dt.max():.6g} s apart,"
            f" expected {write_period:.6g} s (the integrator changed the step)")

    def stack(c_e, c_p, c_l, c_g):
        return np.vstack([data(c_e)[:n, 1], data(c_p)[:n, 1:7].T,
                          data(c_l)[:n, 1], data(c_g)[:n, 1:7].T])

    q_model = stack(sh.engine, sh.pinion_coordinates, sh.load, sh.gear_coordinates)
    v_model = stack(sh.engine_velocity, sh.pinion_velocities, sh.load_velocity,
                    sh.gear_velocities)
    if not (np.all(np.isfinite(q_model)) and np.all(np.isfinite(v_model))):
        bad = int(np.argmax(~np.all(np.isfinite(q_model) & np.isfinite(v_model), axis=0)))
        raise SimulationError(f"{_describe(model)}: the time integration diverged at"
                              f" t = {t[bad]:.6g} s (non-finite coordinates)")
    tm = h.paper_from_model
    q, qd = tm @ q_model, tm @ v_model
    mv = h.mesh_vectors
    exc = h.mesh.excitation
    if exc is None:
        te = te_rate = np.zeros_like(t)
    else:
        te = np.asarray(exc.value(t, np), float) * np.ones_like(t)
        te_rate = np.asarray(exc.rate(t, np), float) * np.ones_like(t)
    dte = mv.v @ q
    kernel = model.kernel
    nodes = np.r_[1:7, 8:14]
    rows = kernel.states(q_model[nodes], v_model[nodes], t)
    mesh_force = -rows.total_force()  # F_δ: the net tooth force (compression) is −F_δ
    bc = h.body_coordinates
    phi1 = bc["pinion"].spin_sign * (q_model[6] + bc["pinion"].spin_mixing @ q_model[4:6])
    phi2 = bc["gear"].spin_sign * (q_model[13] + bc["gear"].spin_mixing @ q_model[11:13])
    speed_ratio = (kernel.speed_ratio if isinstance(kernel, SpinningMeshKernel)
                   else mv.lever_arm1 / mv.lever_arm2)

    def bearing(sensor, frame):
        # ForceLocal of the RBSD (joint axes x', y', z' = Z_l, X_l, Y_l) is the force the
        # connector transmits from the ground marker to the body (f = K Δ + D Δ̇); the
        # support acts on the body with the opposite sign.  Paper components: P f_local.
        f_local = data(sensor)[:n, 1:4].T
        return -(LOCAL_FROM_PAPER @ f_local)

    def disp(sensor, frame):
        return frame.T @ _q_t() @ data(sensor)[:n, 1:4].T

    def _q_t():
        from .frames import GLOBAL_FROM_SF

        return GLOBAL_FROM_SF.T

    return TimeResponse(
        time=t, coordinates=q, velocities=qd, te=te, te_rate=te_rate, mesh_force=mesh_force,
        dte=dte,
        pinion_bearing_force=bearing(sh.pinion_bearing_force, mv.pinion_frame),
        gear_bearing_force=bearing(sh.gear_bearing_force, mv.gear_frame),
        pinion_displacement=disp(sh.pinion_displacement, mv.pinion_frame),
        gear_displacement=disp(sh.gear_displacement, mv.gear_frame),
        step=step, steps=steps, record_from=record_from, wall_s=wall,
        form=model.form, solver=solver, mesh_rows=rows, pinion_roll=phi1,
        gear_roll=phi2, kinematics=model.kinematics, model_coordinates=q_model,
        speed_ratio=float(speed_ratio), final_state=final_state,
        form_reason=model.handles.mesh.form_reason,
    )
