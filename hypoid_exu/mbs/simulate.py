"""Time integration of a built model and conversion of its sensors to the 14 paper DOFs.

The run has two phases: the transient phase [0, record_from) integrates without
storing sensor data; the recording phase [record_from, end_time] stores every step
(``writePeriod = step``).  The second phase restarts from the end state of the first
(coordinates and velocities copied to the initial configuration, ``startTime`` moved),
which keeps memory bounded for long settling times.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import exudyn as exu
import numpy as np
from numpy.typing import NDArray

from ..errors import SimulationError
from .frames import LOCAL_FROM_PAPER
from .model import ExudynModel

__all__ = ["TimeResponse", "simulate", "solver_settings", "SOLVERS"]

SOLVERS = ("generalized_alpha", "rk44")


@dataclass(frozen=True, kw_only=True)
class TimeResponse:
    """Recorded time histories of one run, in the paper's coordinates (physical, SI).

    Arrays are (n_samples,) or (n_rows, n_samples).  ``coordinates`` rows follow
    ``hypoid_exu.linear.DOF_LABELS``.  Bearing forces are the forces of the supports on
    the body in the body frame S_l (x, y, z) [N], as ``FRFResult.bearing_force_per_te``.
    """

    time: NDArray[np.float64]  # [s]
    coordinates: NDArray[np.float64]  # q (14, n) [m, rad]
    velocities: NDArray[np.float64]  # q̇ (14, n)
    te: NDArray[np.float64]  # ε [m]
    te_rate: NDArray[np.float64]  # ε̇ [m/s]
    mesh_force: NDArray[np.float64]  # F_δ [N]
    dte: NDArray[np.float64]  # δ_d = vᵀq [m]
    pinion_bearing_force: NDArray[np.float64]  # (3, n) [N] in S_1
    gear_bearing_force: NDArray[np.float64]  # (3, n) [N] in S_2
    pinion_displacement: NDArray[np.float64]  # (3, n) [m] centroid, in S_1
    gear_displacement: NDArray[np.float64]  # (3, n) [m] in S_2
    step: float  # [s]
    steps: int  # total steps, both phases
    record_from: float  # [s]
    wall_s: float  # [s] solver wall time, both phases
    connector: str
    solver: str

    def to_columns(self) -> dict[str, NDArray[np.float64]]:
        """Named columns for CSV output (SI units in the names)."""
        cols = {"time_s": self.time, "te_m": self.te, "mesh_force_N": self.mesh_force,
                "dte_m": self.dte}
        for i, c in enumerate("xyz"):
            cols[f"pinion_bearing_force_{c}_N"] = self.pinion_bearing_force[i]
        for i, c in enumerate("xyz"):
            cols[f"gear_bearing_force_{c}_N"] = self.gear_bearing_force[i]
        return cols


def solver_settings(*, step: float, start: float, end: float, write_period: float,
                    solver: str = "generalized_alpha", spectral_radius: float = 1.0,
                    verbose: bool = False) -> Any:
    """Quiet Exudyn settings (exudyn-notes.md §10): no files, no statistics."""
    if solver not in SOLVERS:
        raise SimulationError(f"solver={solver!r}: expected one of {', '.join(SOLVERS)}")
    s = exu.SimulationSettings()
    ti = s.timeIntegration
    ti.startTime = start
    ti.endTime = end
    ti.numberOfSteps = max(1, int(round((end - start) / step)))
    ti.verboseMode = 1 if verbose else 0
    if solver == "generalized_alpha":
        ti.generalizedAlpha.spectralRadius = spectral_radius
        ti.generalizedAlpha.computeInitialAccelerations = True
        ti.newton.useModifiedNewton = True
    s.solution.file.write = False
    s.solution.sensors.writePeriod = write_period
    s.show.statistics = False
    s.show.computationTime = False
    s.show.globalTimers = False
    return s


def _solve(model: ExudynModel, settings: Any, solver: str) -> None:
    kind = (exu.DynamicSolverType.GeneralizedAlpha if solver == "generalized_alpha"
            else exu.DynamicSolverType.RK44)
    try:
        ok = model.mbs.SolveDynamic(settings, solverType=kind)
    except exu.ExudynError as exc:
        raise SimulationError(f"Exudyn time integration failed: {exc}") from None
    if ok is False:
        raise SimulationError("Exudyn time integration did not converge")


def simulate(model: ExudynModel, *, step: float, end_time: float, record_from: float = 0.0,
             solver: str = "generalized_alpha", spectral_radius: float = 1.0,
             write_every: int = 1, verbose: bool = False) -> TimeResponse:
    """Integrate ``model`` from rest over [0, end_time] with fixed ``step`` [s].

    Sensors are recorded every ``write_every`` steps on [record_from, end_time]
    (record_from is rounded to a whole number of steps).  Exudyn's console output is off
    unless ``verbose``.
    """
    if not (isinstance(write_every, int) and write_every >= 1):
        raise SimulationError(f"simulate: {write_every=}, expected a whole number >= 1")
    if not (math.isfinite(step) and step > 0.0):
        raise SimulationError(f"simulate: {step=}, expected > 0 [s]")
    if not (math.isfinite(end_time) and end_time > step):
        raise SimulationError(f"simulate: {end_time=}, expected > step = {step} [s]")
    if model.handles.sensors is None:
        raise SimulationError("simulate: the model was built with sensors=False")
    n_settle = int(round(record_from / step))
    t_rec = n_settle * step
    n_rec = int(round((end_time - t_rec) / step))
    if n_rec < 2:
        raise SimulationError(f"simulate: recording window [{t_rec}, {end_time}] s holds < 2"
                              " steps")
    mbs = model.mbs
    previous = exu.config.printToConsole
    exu.config.printToConsole = bool(verbose)  # also silences C++ warnings (notes §10)
    wall = 0.0
    try:
        if n_settle > 0:
            s1 = solver_settings(step=step, start=0.0, end=t_rec, write_period=10.0 * t_rec,
                                 solver=solver, spectral_radius=spectral_radius,
                                 verbose=verbose)
            t0 = time.perf_counter()
            _solve(model, s1, solver)
            wall += time.perf_counter() - t0
            sd = mbs.systemData
            cur, ini = exu.ConfigurationType.Current, exu.ConfigurationType.Initial
            sd.SetODE2Coordinates(sd.GetODE2Coordinates(configuration=cur), configuration=ini)
            sd.SetODE2Coordinates_t(sd.GetODE2Coordinates_t(configuration=cur),
                                    configuration=ini)
        s2 = solver_settings(step=step, start=t_rec, end=t_rec + n_rec * step,
                             write_period=write_every * step, solver=solver,
                             spectral_radius=spectral_radius, verbose=verbose)
        t0 = time.perf_counter()
        _solve(model, s2, solver)
        wall += time.perf_counter() - t0
    finally:
        exu.config.printToConsole = previous
    return _collect(model, step=step, steps=n_settle + n_rec, record_from=t_rec, wall=wall,
                    solver=solver)


def _collect(model: ExudynModel, *, step: float, steps: int, record_from: float,
             wall: float, solver: str) -> TimeResponse:
    mbs, h = model.mbs, model.handles
    sh = h.sensors

    def data(sensor):
        return np.asarray(mbs.GetSensorStoredData(sensor))

    pc, _gc = data(sh.pinion_coordinates), data(sh.gear_coordinates)
    t = pc[:, 0]
    n = min(len(t), *(len(data(s)) for s in (sh.gear_coordinates, sh.engine, sh.load)))
    t = t[:n]

    def stack(c_e, c_p, c_l, c_g):
        return np.vstack([data(c_e)[:n, 1], data(c_p)[:n, 1:7].T,
                          data(c_l)[:n, 1], data(c_g)[:n, 1:7].T])

    q_model = stack(sh.engine, sh.pinion_coordinates, sh.load, sh.gear_coordinates)
    v_model = stack(sh.engine_velocity, sh.pinion_velocities, sh.load_velocity,
                    sh.gear_velocities)
    tm = h.paper_from_model
    q, qd = tm @ q_model, tm @ v_model
    mv = h.mesh_vectors
    law = h.mesh.force_law
    exc = h.mesh.excitation
    te = np.asarray(exc.value(t, np), float) * np.ones_like(t)
    te_rate = np.asarray(exc.rate(t, np), float) * np.ones_like(t)
    dte = mv.v @ q
    force = law.force(dte, mv.v @ qd, te, te_rate)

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
        time=t, coordinates=q, velocities=qd, te=te, te_rate=te_rate, mesh_force=force,
        dte=dte,
        pinion_bearing_force=bearing(sh.pinion_bearing_force, mv.pinion_frame),
        gear_bearing_force=bearing(sh.gear_bearing_force, mv.gear_frame),
        pinion_displacement=disp(sh.pinion_displacement, mv.pinion_frame),
        gear_displacement=disp(sh.gear_displacement, mv.gear_frame),
        step=step, steps=steps, record_from=record_from, wall_s=wall,
        connector=model.connector, solver=solver,
    )
