"""Benchmark of the mesh connector forms against Exudyn's built-in reference, same process.

What is compared (implicit generalized-α, ρ∞ = 1, modified Newton, fixed step h = 1e-5 s,
20000 steps, Newton absolute tolerance 1e-5 N and the relative tolerance that
``simulate`` uses for the model (1e-8 fixed mesh, 1e-6 spinning), no sensors, no files; only
``mbs.SolveDynamic`` is timed, on a fresh model each time; best of 5 rounds, each round
running every form once, so that a burst of load on the machine hits all forms alike):

(a) ``symbolic``: the paper's linear fixed mesh (preset ``cheng-lim-2001``) as an
    ``ObjectGenericODE2`` with the constant matrices K_m bbᵀ, C_m bbᵀ and the TE ε(t)
    as ``LoadCoordinate`` loads with symbolic (C++) user functions; harmonic TE 1 µm at
    800 Hz, standing driveline;
(b) ``python``: the same mesh with the TE as one Python ``forceUserFunction``;
(c) ``builtin``: Exudyn's ``ObjectConnectorRigidBodySpringDamper`` emulating the same
    linear mesh (joint x = n, offset = −ε set in a preStep function;
    benchmarks/reference_connector.py): the speed reference;
(s) ``spinning_linear``: the spinning mesh of preset ``cheng-lim-2001-tca`` as shipped
    (``law = "linear"``: the one effective mesh on its one-row table, with the TCA's TE in
    mesh orders), at 2000 rpm under the design load from its quasi-static loaded state;
(g) ``geometric``: the spinning mesh that follows the teeth (the same preset with
    ``[mesh] law = "contact"``: tooth-pair paths from the TCA, one-sided contact per pair
    and flank, calibrated pair stiffness), same operating point.

(s) and (g) run Python force and Jacobian user functions around the compiled pair loop
of the mesh kernel (hypoid_exu/mesh/compiled.py; the geometric mesh has no symbolic form
in exudyn 1.13.6: docs/exudyn.md).  (a)-(c) are the same linear model, so their ratios
measure the connector alone; (s) and (g) are other models on the same bodies, bearings
and shafts, so their ratios are the cost of the spinning mesh (user functions, more
Newton iterations per step, Jacobian updates) against the cheapest linear one.  Newton
iterations per step, Jacobian evaluations and Python user-function calls per step
(force, Jacobian and pre-step functions, counted in a separate untimed run of the same
length) are reported for each form.

Last line: JSON with "ratio" = steps/s (a) / steps/s (c), "python_ratio" = (b) / (c),
"spinning_linear_ratio" = (s) / (c), "geometric_ratio" = (g) / (c), the steps/s, Newton
counts and user-function calls per step of each form.

Run: python benchmarks/bench_mesh_connector.py [--steps N] [--repeats R] [--speed-rpm RPM]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from typing import Any

import exudyn as exu
import numpy as np
from reference_connector import build_reference_model

from hypoid_exu.design import load_preset
from hypoid_exu.mbs import ExudynModel, OperatingPoint, build_model
from hypoid_exu.mbs.simulation import newton_relative_tolerance, solver_settings
from hypoid_exu.mesh.excitation import HarmonicTE
from hypoid_exu.mesh.mesh_of_design import design_mesh

STEP = 1e-5  # [s]
GEOMETRIC_PRESET = "cheng-lim-2001-tca"
#: the geometric run must still turn at the tooth ratio at its end (a diverged or locked
#: run is not timed): |ω₂/ω₁ − N₁/N₂| / (N₁/N₂) below this; the mesh-frequency vibration
#: moves the instantaneous ratio by about 1 %
RATIO_CHECK = 0.05


@dataclasses.dataclass(frozen=True, kw_only=True)
class Timing:
    """Best of the rounds of one connector form."""

    steps_per_s: float  # [1/s]
    newton_iterations_per_step: float  # [-]
    jacobians: int  # Jacobian evaluations in the timed run [-]


def _solve(model: ExudynModel, *, steps: int) -> tuple[float, float, int]:
    """(wall time [s], Newton iterations per step, Jacobians) of one quiet run from the
    model's initial configuration."""
    s = solver_settings(step=STEP, start=0.0, end=STEP * steps, write_period=1e3,
                        relative_tolerance=newton_relative_tolerance(model))
    previous = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        t0 = time.perf_counter()
        ok = model.mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.GeneralizedAlpha,
                                    storeSolver=True)
        wall = time.perf_counter() - t0
    finally:
        exu.config.printToConsole = previous
    if ok is False:
        raise RuntimeError(f"{model.form} connector: SolveDynamic failed")
    it = model.mbs.sys["dynamicSolver"].it
    return wall, it.newtonStepsCount / steps, int(it.newtonJacobiCount)


def _best(runs: list[tuple[float, float, int]], steps: int) -> Timing:
    wall, iters, jac = min(runs)
    return Timing(steps_per_s=steps / wall, newton_iterations_per_step=iters, jacobians=jac)


def linear_model(design: Any, form: str) -> ExudynModel:
    """(a)-(c): the linear fixed mesh under a 1 µm TE at 800 Hz, standing driveline."""
    exc = HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,))
    if form == "builtin":
        return build_reference_model(design, excitation=exc, sensors=False)
    return build_model(design, excitation=exc, form=form, sensors=False)


def run_linear(design: Any, form: str, *, steps: int) -> tuple[float, float, int]:
    """Timing of (a)-(c)."""
    return _solve(linear_model(design, form), steps=steps)


def user_function_calls(model: ExudynModel, *, steps: int) -> float:
    """Python user-function calls per step (the mesh object's force and Jacobian
    functions, the pre-step function) in a run of ``steps``, with counting wrappers."""
    mbs, count = model.mbs, [0]

    def counting(function: Any) -> Any:
        def wrapper(*args: Any) -> Any:
            count[0] += 1
            return function(*args)
        return wrapper

    obj = model.handles.mesh.object_number
    data = mbs.GetObject(obj)
    for name in ("forceUserFunction", "jacobianUserFunction"):
        uf = data.get(name)
        if isinstance(uf, dict) and uf.get("type") == "Python":
            mbs.SetObjectParameter(obj, name, counting(uf["function"]))
    pre = mbs.GetPreStepUserFunction()
    if isinstance(pre, dict) and pre.get("type") == "Python":
        mbs.SetPreStepUserFunction(counting(pre["function"]))
    _solve(model, steps=steps)
    return count[0] / steps


def _set_initial_state(model: ExudynModel) -> None:
    """Start from the model's quasi-static loaded state at its spin speeds."""
    sd = model.mbs.systemData
    ini = exu.ConfigurationType.Initial
    q0, v0 = model.initial_state
    idx = model.model_coordinate_indices()
    q = np.array(sd.GetODE2Coordinates(configuration=ini), float)
    v = np.array(sd.GetODE2Coordinates_t(configuration=ini), float)
    q[idx], v[idx] = q0, v0
    sd.SetODE2Coordinates(q, configuration=ini)
    sd.SetODE2Coordinates_t(v, configuration=ini)


def _check_turning(model: ExudynModel) -> None:
    idx = model.model_coordinate_indices()
    v = np.asarray(model.mbs.systemData.GetODE2Coordinates_t(), float)[idx]
    ratio = model.kernel.speed_ratio  # N₁/N₂
    if not (np.all(np.isfinite(v)) and v[6] != 0.0
            and abs(abs(v[13] / v[6]) - ratio) <= RATIO_CHECK * ratio):
        raise RuntimeError(f"geometric connector: at the end the speed ratio is"
                           f" {abs(v[6] / v[13]) if v[13] else math.inf:.4g}, expected"
                           f" {1.0 / ratio:.4g}; the run is not timed")


@dataclasses.dataclass(frozen=True, kw_only=True)
class GeometricCase:
    """(g), (s): the spinning mesh of the TCA preset at a speed and the design load."""

    design: Any
    mesh: Any  # DesignMesh: TCA table and calibrated law, built once (not timed)
    speed_rpm: float  # [rpm]
    operating: OperatingPoint

    @classmethod
    def at(cls, speed_rpm: float, law: str = "contact") -> GeometricCase:
        design = load_preset(GEOMETRIC_PRESET)
        design = dataclasses.replace(design,
                                     mesh=dataclasses.replace(design.mesh, law=law))
        torque = design.load.mean_torque
        operating = OperatingPoint(pinion_speed=speed_rpm * math.pi / 30.0,
                                   load_torque=torque)
        return cls(design=design, mesh=design_mesh(design, load_torque=torque),
                   speed_rpm=speed_rpm, operating=operating)

    def model(self) -> ExudynModel:
        return build_model(self.design, kinematics="spinning", operating=self.operating,
                           mesh=self.mesh, sensors=False)

    def started(self) -> ExudynModel:
        """The model at its quasi-static loaded state and spin speeds."""
        model = self.model()
        _set_initial_state(model)
        return model

    def run(self, *, steps: int) -> tuple[float, float, int]:
        model = self.started()
        timing = _solve(model, steps=steps)
        _check_turning(model)
        return timing

    def info(self) -> dict[str, Any]:
        model = self.model()
        rpm = self.speed_rpm
        return {"design": self.design.name, "law": self.design.mesh.law,
                "connector": model.form,
                "speed_rpm": rpm, "load_torque_Nm": self.operating.load_torque,
                "mesh_frequency_hz": self.mesh.table.pinion_teeth * rpm / 60.0,
                "pair_stiffness_N_per_m": self.mesh.pair_stiffness,
                "rows": [f"{f}{j:+d}" for f, j in model.kernel.rows]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--speed-rpm", type=float, default=2000.0,
                    help="pinion speed of the geometric run [rpm] (default 2000)")
    args = ap.parse_args(argv)
    design = load_preset("cheng-lim-2001")
    spinning = {"spinning_linear": GeometricCase.at(args.speed_rpm, law="linear"),
                "geometric": GeometricCase.at(args.speed_rpm)}
    kinds = ("symbolic", "python", "builtin", "spinning_linear", "geometric")
    runs: dict[str, list[tuple[float, float, int]]] = {k: [] for k in kinds}
    for _ in range(args.repeats):  # rounds: every form once per round
        for kind in kinds:
            runs[kind].append(spinning[kind].run(steps=args.steps) if kind in spinning
                              else run_linear(design, kind, steps=args.steps))
    timings = {k: _best(runs[k], args.steps) for k in kinds}
    calls = {k: user_function_calls(spinning[k].started() if k in spinning
                                    else linear_model(design, k), steps=args.steps)
             for k in kinds}
    for label, tm in timings.items():
        print(f"{label:15s} {tm.steps_per_s:10.0f} steps/s  ({1e6 / tm.steps_per_s:7.2f}"
              f" us/step, {tm.newton_iterations_per_step:.2f} Newton it/step,"
              f" {tm.jacobians} Jacobians, {calls[label]:.2f} Python calls/step)")
    ref = timings["builtin"].steps_per_s
    print(json.dumps({
        "ratio": timings["symbolic"].steps_per_s / ref,
        "python_ratio": timings["python"].steps_per_s / ref,
        "spinning_linear_ratio": timings["spinning_linear"].steps_per_s / ref,
        "geometric_ratio": timings["geometric"].steps_per_s / ref,
        "steps_per_s": {k: t.steps_per_s for k, t in timings.items()},
        "newton_iterations_per_step": {k: t.newton_iterations_per_step
                                       for k, t in timings.items()},
        "jacobians": {k: t.jacobians for k, t in timings.items()},
        "user_function_calls_per_step": calls,
        "geometric": spinning["geometric"].info(),
        "spinning_linear": spinning["spinning_linear"].info(),
        "steps": args.steps, "step_s": STEP, "exudyn": exu.__version__}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
