"""Harmonic TE runs in the time domain compared with the linear FRF (one run per line).

Each frequency is its own run from rest: the step, settling time and coherent window
come from :func:`hypoid_exu.post.planning.plan_harmonic` (modal damping based), the
steady state is analysed by :func:`hypoid_exu.post.compare.compare_harmonic`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..design.spec import GearSetDesign
from ..errors import DesignError, SimulationError
from ..linear.frf import frequency_response
from ..linear.modal import modal_analysis
from ..linear.system import LinearSystem, build_linear_system
from ..mesh.excitation import HarmonicTE
from ..post.compare import HarmonicComparison, compare_harmonic
from ..post.planning import (
    DEFAULT_MAX_STEPS,
    DEFAULT_STEP_TOL,
    DEFAULT_TRANSIENT_TOL,
    HarmonicPlan,
    plan_harmonic,
)
from .model import build_model, mesh_force_law
from .simulate import TimeResponse, newton_absolute_tolerance, simulate

__all__ = ["HarmonicRun", "HarmonicStudy", "run_harmonic", "run_harmonic_study",
           "STEADY_TOL"]

STEADY_TOL = 0.01  # RMS residual of F_δ beyond its line / amplitude: above = not steady


@dataclass(frozen=True, kw_only=True)
class HarmonicRun:
    plan: HarmonicPlan
    comparison: HarmonicComparison
    response: TimeResponse

    def to_dict(self) -> dict[str, Any]:
        return {**self.comparison.to_dict(), "steps": self.response.steps,
                "step_s": self.response.step, "wall_s": self.response.wall_s,
                "settle_s": self.plan.settle_s, "notes": list(self.plan.notes)}


@dataclass(frozen=True, kw_only=True)
class HarmonicStudy:
    design_name: str
    amplitude_m: float
    connector: str
    runs: tuple[HarmonicRun, ...]

    def max_errors(self, name: str = "mesh_force") -> tuple[float, float]:
        """(max |relative error|, max |phase error| [deg]) of one output over the runs."""
        errs = [r.comparison.outputs[name] for r in self.runs]
        return (max(abs(e.relative_error) for e in errs),
                max(abs(e.phase_error_deg) for e in errs))

    def to_dict(self) -> dict[str, Any]:
        return {
            "design": self.design_name,
            "te_amplitude_um": self.amplitude_m * 1e6,
            "connector": self.connector,
            "solver": "generalized_alpha (rho_inf = 1)",
            "results": [r.to_dict() for r in self.runs],
            "steps": int(sum(r.response.steps for r in self.runs)),
            "wall_s": float(sum(r.response.wall_s for r in self.runs)),
        }


def _check_amplitude(amplitude: float) -> None:
    if not (isinstance(amplitude, (int, float)) and math.isfinite(amplitude)
            and amplitude > 0):
        raise DesignError(f"TE amplitude = {amplitude!r}: expected a finite number > 0 [m]")


def run_harmonic(design: GearSetDesign, freq_hz: float, *, amplitude: float,
                 connector: str = "auto", step: float | None = None,
                 duration: float | None = None, step_tol: float = DEFAULT_STEP_TOL,
                 transient_tol: float = DEFAULT_TRANSIENT_TOL,
                 max_steps: int = DEFAULT_MAX_STEPS,
                 system: LinearSystem | None = None, check_steady: bool = True,
                 verbose: bool = False) -> HarmonicRun:
    """One harmonic TE run ε = amplitude·sin(2πft) [m] and its FRF comparison.

    The plan (:func:`hypoid_exu.post.planning.plan_harmonic`) refuses runs longer than
    ``max_steps`` steps before the model is built.
    """
    _check_amplitude(amplitude)
    mesh_force_law(design)  # refuses modal damping with a clear message
    system = system or build_linear_system(design)
    modal = modal_analysis(system)
    plan = plan_harmonic(system, freq_hz, step=step, duration=duration, step_tol=step_tol,
                         transient_tol=transient_tol, max_steps=max_steps, modal=modal)
    exc = HarmonicTE(frequencies_hz=(freq_hz,), amplitudes_m=(amplitude,))
    model = build_model(design, excitation=exc, connector=connector)
    resp = simulate(model, step=plan.step, end_time=plan.duration_s,
                    record_from=plan.settle_s, verbose=verbose)
    n = plan.window_periods * plan.steps_per_period
    sl = slice(len(resp.time) - n, None)
    if len(resp.time) < n:
        raise SimulationError(f"{freq_hz:g} Hz: recorded {len(resp.time)} samples, expected"
                              f" >= {n}")
    signals = {"mesh_force": resp.mesh_force[sl], "dte": resp.dte[sl]}
    for i, c in enumerate("xyz"):
        signals[f"pinion_bearing_{c}"] = resp.pinion_bearing_force[i, sl]
    frf = frequency_response(system, [freq_hz], modal=modal)
    comp = compare_harmonic(time=resp.time[sl], te=resp.te[sl], signals=signals, frf=frf,
                            freq_hz=freq_hz)
    if check_steady and comp.steady_residual > STEADY_TOL:
        resolution = newton_absolute_tolerance(model) / 100.0  # ≈ eps·K·|x_ref| [N]
        amp = comp.mesh_force.amplitude
        why = (f"; |F_δ| = {amp:.3g} N is close to the solver's force resolution"
               f" ≈ {resolution:.2g} N: use a larger TE amplitude or a higher frequency"
               if amp < 100 * resolution else "; increase the duration")
        raise SimulationError(
            f"{freq_hz:g} Hz: the response is not steady in the analysis window (residual"
            f" {comp.steady_residual:.3g} > {STEADY_TOL}){why}")
    return HarmonicRun(plan=plan, comparison=comp, response=resp)


def run_harmonic_study(design: GearSetDesign, freqs_hz: Any, *, amplitude: float,
                       connector: str = "auto", step: float | None = None,
                       duration: float | None = None, step_tol: float = DEFAULT_STEP_TOL,
                       transient_tol: float = DEFAULT_TRANSIENT_TOL,
                       max_steps: int = DEFAULT_MAX_STEPS,
                       verbose: bool = False) -> HarmonicStudy:
    """:func:`run_harmonic` for each frequency (validated up front, before any run).

    ``max_steps`` caps the steps of each run (a plan above it is refused before any run).
    """
    _check_amplitude(amplitude)
    f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise DesignError(f"TE harmonic frequencies = {freqs_hz!r}: expected numbers > 0 [Hz]")
    mesh_force_law(design)
    system = build_linear_system(design)
    modal = modal_analysis(system)
    for fi in f:  # bad step/duration are reported before any time is spent
        plan_harmonic(system, float(fi), step=step, duration=duration, step_tol=step_tol,
                      transient_tol=transient_tol, max_steps=max_steps, modal=modal)
    runs = tuple(run_harmonic(design, float(fi), amplitude=amplitude, connector=connector,
                              step=step, duration=duration, step_tol=step_tol,
                              transient_tol=transient_tol, max_steps=max_steps,
                              system=system, verbose=verbose)
                 for fi in f)
    return HarmonicStudy(design_name=design.name, amplitude_m=amplitude,
                         connector=runs[0].response.connector, runs=runs)
