"""Harmonic TE runs in the time domain compared with the linear FRF (one run per line).

Each frequency is its own run from the static (preloaded) state: the step, settling
time and coherent window
come from :func:`hypoid_exu.planning.plan_harmonic` (modal damping based), the
steady state is analysed by :func:`hypoid_exu.post.compare.compare_harmonic`.  Imports
exudyn (through :mod:`hypoid_exu.mbs`).

A load torque preloads the mesh (the engine carries the balancing torque, so the rigid
mode is unloaded) and the run starts from the static solution.  With ``[mesh] law =
"contact"`` the teeth may separate: each result then also gives the mean and AC RMS of
the normal tooth force, the fraction of the window without contact and the amplitudes of
its first three harmonics of the excitation frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError, SimulationError
from ..linear.frf import frequency_response
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem, build_linear_system
from ..mbs.model import OperatingPoint, build_model
from ..mbs.simulation import TimeResponse, newton_absolute_tolerance, simulate
from ..mesh.excitation import HarmonicTE
from ..mesh.laws import from_design
from ..planning import (
    DEFAULT_MAX_STEPS,
    DEFAULT_STEP_TOL,
    DEFAULT_TRANSIENT_TOL,
    HarmonicPlan,
    plan_harmonic,
)
from ..post.compare import HarmonicComparison, compare_harmonic
from ..post.spectrum import harmonic_phasor
from ..post.tension import tension_fraction, tension_note
from ..progress import Progress
from ..results import Axes, Result
from .prechecks import check_run
from .runner import Case, CasePool, run_cases

__all__ = ["ContactSummary", "HarmonicRun", "HarmonicStudy", "contact_summary",
           "harmonic_case", "run_harmonic", "run_harmonic_study", "STEADY_TOL", "CASE_VERSION"]

#: version of the HarmonicRun result format in the case cache (:class:`~.runner.Case`)
CASE_VERSION = "2"
#: compute time of one step of a run [s] (measured 1.3e-5 to 2.3e-5 s, symbolic
#: connector, one core): the runs' estimates for a pool of processes
_STEP_S = 2e-5
STEADY_TOL = 0.01  # RMS residual of F_δ beyond its line / amplitude: above = not steady


@dataclass(frozen=True, kw_only=True)
class HarmonicRun:
    """One harmonic run.

    Parameters
    ----------
    plan : HarmonicPlan
        Step [s], settling time [s] and analysis window of the run.
    comparison : HarmonicComparison
        Amplitudes and phases of the compared outputs against the linear FRF.
    response : TimeResponse
        The recorded time histories (SI).
    """

    plan: HarmonicPlan
    comparison: HarmonicComparison
    response: TimeResponse
    contact: ContactSummary | None = None
    load_torque: float = 0.0
    #: share of the window with the linear law's mesh force below zero (post.tension)
    tension_fraction: float = 0.0

    @property
    def notes(self) -> list[str]:
        """The plan's notes, and the tension of a linear mesh if any."""
        tension = tension_note(self.tension_fraction)
        return list(self.plan.notes) + ([tension] if tension else [])

    def to_dict(self) -> dict[str, Any]:
        """The ``results[]`` entry of ``simulate --json`` (SI values, units in the keys)."""
        out = {**self.comparison.to_dict(), "steps": self.response.steps,
               "step_s": self.response.step, "wall_s": self.response.wall_s,
               "settle_s": self.plan.settle_s, "notes": self.notes,
               "load_torque_Nm": self.load_torque, "tension_fraction": self.tension_fraction}
        if self.contact is not None:
            out.update(self.contact.to_dict())
        return out


@dataclass(frozen=True, kw_only=True)
class ContactSummary:
    """Normal tooth force of a contact-law run over the analysis window.

    Parameters
    ----------
    mean, rms_ac : float
        Mean and AC RMS of the total normal force [N].
    harmonics : tuple of float
        Amplitudes at 1, 2, 3 times the excitation frequency [N].
    contact_loss_fraction, coast_contact_fraction : float
        Fractions of the window with no flank / a coast flank in contact [-].
    """

    mean: float
    rms_ac: float
    harmonics: tuple[float, float, float]
    contact_loss_fraction: float
    coast_contact_fraction: float

    def to_dict(self) -> dict[str, Any]:
        return {"mesh_force_mean_N": self.mean, "mesh_force_rms_ac_N": self.rms_ac,
                "contact_loss_fraction": self.contact_loss_fraction,
                "coast_contact_fraction": self.coast_contact_fraction,
                "harmonics_N": list(self.harmonics)}


def contact_summary(resp: TimeResponse, sl: slice, freq_hz: float) -> ContactSummary:
    """:class:`ContactSummary` of the window ``sl`` of a run at ``freq_hz``.

    Parameters
    ----------
    resp : TimeResponse
        The run.
    sl : slice
        The analysis window: a whole number of periods.
    freq_hz : float
        Excitation frequency [Hz].

    Returns
    -------
    ContactSummary
    """
    t, force = resp.time[sl], resp.tooth_force[sl]
    rows = resp.mesh_rows
    on = rows.in_contact[:, sl]
    coast = np.array([f == "coast" for f in rows.flank])[:, None]
    harm = tuple(float(abs(harmonic_phasor(t, force, k * freq_hz))) for k in (1, 2, 3))
    return ContactSummary(mean=float(force.mean()), rms_ac=float(force.std()),
                          harmonics=(harm[0], harm[1], harm[2]),
                          contact_loss_fraction=float(np.mean(~on.any(axis=0))),
                          coast_contact_fraction=float(np.mean((on & coast).any(axis=0))))


@dataclass(frozen=True, kw_only=True)
class HarmonicStudy(Result):
    """Harmonic runs of one design at several frequencies.

    Parameters
    ----------
    design_name : str
        Name of the design.
    amplitude_m : float
        TE amplitude of every run [m].
    form : str
        Mesh user-function form that was used ("symbolic" or "python").
    runs : tuple of HarmonicRun
        One run per frequency, in the order given.
    """

    design_name: str
    amplitude_m: float
    form: str
    runs: tuple[HarmonicRun, ...]
    load_torque: float = 0.0
    law: str = "linear"

    def max_errors(self, name: str = "mesh_force") -> tuple[float, float]:
        """(max |relative error| [-], max |phase error| [deg]) of one output over the runs."""
        errs = [r.comparison.outputs[name] for r in self.runs]
        return (max(abs(e.relative_error) for e in errs),
                max(abs(e.phase_error_deg) for e in errs))

    def to_dict(self) -> dict[str, Any]:
        """The ``simulate --json`` object (amplitude in µm, as the command line takes it)."""
        return {
            "design": self.design_name,
            "te_amplitude_um": self.amplitude_m * 1e6,
            "connector": self.form,
            "mode": "harmonic",
            "law": self.law,
            "load_torque_Nm": self.load_torque,
            "formulation": ("fixed mesh: the paper's mesh vector v at the mean point,"
                            " c = -(v.q + eps)"),
            "solver": "generalized_alpha (rho_inf = 1)",
            "results": [r.to_dict() for r in self.runs],
            "steps": int(sum(r.response.steps for r in self.runs)),
            "wall_s": float(sum(r.response.wall_s for r in self.runs)),
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """|F_δ| of each run against the linear FRF."""
        from ..plotting.results import plot_harmonic_study

        return plot_harmonic_study(self, ax=ax)


def _check_torque(load_torque: float) -> None:
    if isinstance(load_torque, bool) or not isinstance(load_torque, (int, float)) or not (
            math.isfinite(load_torque)):
        raise DesignError(f"load torque = {load_torque!r}: expected a finite number [N m]")


def _check_amplitude(amplitude: float) -> None:
    if not (isinstance(amplitude, (int, float)) and math.isfinite(amplitude)
            and amplitude > 0):
        raise DesignError(f"TE amplitude = {amplitude!r}: expected a finite number > 0 [m]")


def _window_signals(resp: TimeResponse, n: int) -> tuple[slice, dict[str, NDArray]]:
    """The last ``n`` samples (the analysis window) of every compared output."""
    sl = slice(len(resp.time) - n, None)
    # compared with the FRF of F_δ (eq. 31, tension positive): −(normal tooth force)
    signals = {"mesh_force": resp.mesh_force[sl], "dte": resp.dte[sl]}
    for i, c in enumerate("xyz"):
        signals[f"pinion_bearing_{c}"] = resp.pinion_bearing_force[i, sl]
    return sl, signals


def _not_steady_reason(comp: HarmonicComparison, resolution: float) -> str:
    """Why a window is not steady: the force is near the solver's resolution, or short."""
    amp = comp.mesh_force.amplitude
    if amp < 100 * resolution:
        return (f"; |F_δ| = {amp:.3g} N is close to the solver's force resolution"
                f" ≈ {resolution:.2g} N: use a larger TE amplitude or a higher frequency")
    return "; increase the duration"


def _run_planned(design: GearSetDesign, system: LinearSystem, modal: ModalResult,
                 plan: HarmonicPlan, *, amplitude: float, form: str,
                 check_steady: bool, verbose: bool, load_torque: float = 0.0,
                 progress: Progress | None = None) -> HarmonicRun:
    """Integrate one planned run and compare its steady window with the FRF."""
    freq_hz = plan.freq_hz
    exc = HarmonicTE(frequencies_hz=(freq_hz,), amplitudes_m=(amplitude,))
    model = build_model(design, excitation=exc, form=form,
                        operating=OperatingPoint(load_torque=load_torque))
    resp = simulate(model, step=plan.step, end_time=plan.duration_s,
                    record_from=plan.settle_s, verbose=verbose, progress=progress)
    n = plan.window_periods * plan.steps_per_period
    if len(resp.time) < n:
        raise SimulationError(f"{freq_hz:g} Hz: recorded {len(resp.time)} samples, expected"
                              f" >= {n}")
    sl, signals = _window_signals(resp, n)
    frf = frequency_response(system, [freq_hz], modal=modal)
    comp = compare_harmonic(time=resp.time[sl], te=resp.te[sl], signals=signals, frf=frf,
                            freq_hz=freq_hz)
    contact, tension = None, 0.0
    if model.kernel.law.two_sided:
        tension = tension_fraction(resp.tooth_force[sl])
    else:
        # harmonics of a separating mesh are physics, not an unsettled transient
        contact = contact_summary(resp, sl, freq_hz)
        check_steady = False
    if check_steady and comp.steady_residual > STEADY_TOL:
        resolution = newton_absolute_tolerance(model) / 100.0  # ≈ eps·K·|x_ref| [N]
        raise SimulationError(
            f"{freq_hz:g} Hz: the response is not steady in the analysis window (residual"
            f" {comp.steady_residual:.3g} > {STEADY_TOL})"
            f"{_not_steady_reason(comp, resolution)}")
    return HarmonicRun(plan=plan, comparison=comp, response=resp, contact=contact,
                       load_torque=float(load_torque), tension_fraction=tension)


def run_harmonic(design: GearSetDesign, freq_hz: float, *, amplitude: float,
                 form: str = "auto", step: float | None = None,
                 duration: float | None = None, step_tol: float = DEFAULT_STEP_TOL,
                 transient_tol: float = DEFAULT_TRANSIENT_TOL,
                 max_steps: int = DEFAULT_MAX_STEPS,
                 system: LinearSystem | None = None, check_steady: bool = True,
                 load_torque: float = 0.0, verbose: bool = False,
                 progress: Progress | None = None) -> HarmonicRun:
    """One harmonic TE run ε = amplitude·sin(2πft) and its FRF comparison.

    The plan (:func:`hypoid_exu.planning.plan_harmonic`) refuses runs longer than
    ``max_steps`` steps before the model is built.

    Parameters
    ----------
    design : GearSetDesign
        The design (stiffness-proportional damping).
    freq_hz : float
        Excitation frequency [Hz].
    amplitude : float
        TE amplitude [m].
    form : str
        Mesh user-function form: "symbolic", "python" or "auto".
    step, duration : float, optional
        Time step [s] and simulated time [s]; default from the plan.
    step_tol, transient_tol : float
        Planning tolerances [-] (:func:`~hypoid_exu.planning.plan_harmonic`).
    max_steps : int
        Largest admissible number of steps of the run.
    system : LinearSystem, optional
        The design's linear system (physical coordinates), if already built.
    check_steady : bool
        Raise :class:`SimulationError` if the window is not steady (linear law).
    load_torque : float
        Static preload: torque on the load [N m] (> 0 compresses the drive flanks).
    verbose : bool
        Exudyn's own solver output.
    progress : callable, optional
        Called with the fraction done (:mod:`hypoid_exu.progress`).

    Returns
    -------
    HarmonicRun
    """
    _check_amplitude(amplitude)
    _check_torque(load_torque)
    check_run(design, load_torque=load_torque, amplitude=amplitude)
    from_design(design)  # refuses modal damping with a clear message
    if system is None:
        system = build_linear_system(design)
    modal = modal_analysis(system)
    plan = plan_harmonic(system, freq_hz, step=step, duration=duration, step_tol=step_tol,
                         transient_tol=transient_tol, max_steps=max_steps, modal=modal)
    return _run_planned(design, system, modal, plan, amplitude=amplitude,
                        form=form, check_steady=check_steady, verbose=verbose,
                        load_torque=load_torque, progress=progress)


def harmonic_case(design: GearSetDesign, plan: HarmonicPlan, *, amplitude: float,
                  form: str, load_torque: float, verbose: bool = False,
                  progress: Progress | None = None) -> HarmonicRun:
    """One planned run of :func:`run_harmonic_study`: a case of :mod:`.runner`.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    plan : HarmonicPlan
        Its plan (:func:`hypoid_exu.planning.plan_harmonic`).
    amplitude, connector, load_torque, verbose, progress
        As for :func:`run_harmonic`.

    Returns
    -------
    HarmonicRun
    """
    system = build_linear_system(design)
    return _run_planned(design, system, modal_analysis(system), plan, amplitude=amplitude,
                        form=form, check_steady=True, verbose=verbose,
                        load_torque=load_torque, progress=progress)


def run_harmonic_study(design: GearSetDesign, freqs_hz: Any, *, amplitude: float,
                       form: str = "auto", step: float | None = None,
                       duration: float | None = None, step_tol: float = DEFAULT_STEP_TOL,
                       transient_tol: float = DEFAULT_TRANSIENT_TOL,
                       max_steps: int = DEFAULT_MAX_STEPS, load_torque: float = 0.0,
                       verbose: bool = False, scheduler: str | CasePool | None = "serial",
                       cache_dir: str | Path | None = None,
                       progress: Progress | None = None) -> HarmonicStudy:
    """:func:`run_harmonic` for each frequency, every run planned before the first starts.

    Parameters
    ----------
    design : GearSetDesign
        The design (stiffness-proportional damping).
    freqs_hz : array_like
        Excitation frequencies [Hz], > 0.
    amplitude : float
        TE amplitude of every run [m].
    connector, step, duration, step_tol, transient_tol, verbose
        As for :func:`run_harmonic`.
    max_steps : int
        Largest admissible number of steps of each run (a plan above it is refused
        before any run).
    load_torque : float
        Static preload of every run [N m].
    scheduler : str, CasePool or None
        Where the runs go, one case each (:func:`~.runner.run_cases`, longest first);
        default this process.
    cache_dir : str or Path, optional
        Folder of the case cache (:func:`~.runner.run_cases`); None: no cache.
    progress : callable, optional
        Called with the fraction done over all runs (in this process also inside each
        run).

    Returns
    -------
    HarmonicStudy
    """
    _check_amplitude(amplitude)
    _check_torque(load_torque)
    f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise DesignError(f"TE harmonic frequencies = {freqs_hz!r}: expected numbers > 0 [Hz]")
    check_run(design, load_torque=load_torque, amplitude=amplitude)
    from_design(design)
    system = build_linear_system(design)
    modal = modal_analysis(system)
    # every plan first: a bad step/duration/length is reported before any time is spent
    plans = [plan_harmonic(system, float(fi), step=step, duration=duration,
                           step_tol=step_tol, transient_tol=transient_tol,
                           max_steps=max_steps, modal=modal) for fi in f]
    inputs = {"design": design, "amplitude": float(amplitude), "form": form,
              "load_torque": float(load_torque), "verbose": verbose}
    cases = [Case(harmonic_case, {**inputs, "plan": plan}, label=f"{plan.freq_hz:g} Hz",
                  version=CASE_VERSION, progress_keyword="progress",
                  estimate_s=_STEP_S * plan.steps) for plan in plans]
    # the longest first: a pool of processes then finishes soonest
    order = sorted(range(len(cases)), key=lambda i: -plans[i].steps)
    done = run_cases([cases[i] for i in order], scheduler=scheduler, cache_dir=cache_dir,
                     progress=progress)
    runs = tuple(done[order.index(i)] for i in range(len(cases)))
    return HarmonicStudy(design_name=design.name, amplitude_m=amplitude,
                         form=runs[0].response.form, runs=runs,
                         load_torque=float(load_torque), law=design.mesh.law)
