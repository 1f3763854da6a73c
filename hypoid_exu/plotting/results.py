"""One picture per result on one axes: the figures behind every result's ``plot(ax=None)``.

Each function takes the result and an optional matplotlib axes (a new figure when None),
draws the result's main curve on it and returns the axes; the multi-panel figures of the
report are in the other modules of this package.  Forces are F_δ, tension positive, where
the sign shows (docs/conventions.md, "The sign of the mesh force").
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..units import UM
from .figure import new_figure

if TYPE_CHECKING:  # the types only; the time-domain studies import exudyn
    from ..linear.frf import FRFResult
    from ..linear.modal import ModalResult
    from ..linear.speed import SpeedModalResult
    from ..ltca.result import LTCAResult
    from ..mbs.linearization import LinearizedModel
    from ..post.frf_estimate import FRFEstimate
    from ..post.orders import OrderSpectrum
    from ..post.spectrum import Spectrum
    from ..response.time_response import TimeResponse
    from ..studies.assembly_sensitivity import AssemblySensitivity
    from ..studies.bearing_stiffness import BearingStiffnessStudy
    from ..studies.broadband import BroadbandRun
    from ..studies.campbell_diagram import CampbellResult
    from ..studies.continuation import ContinuationSweep
    from ..studies.frf_figures import FRFStudy
    from ..studies.harmonic import HarmonicStudy
    from ..studies.hb_sweep import HBSweep
    from ..studies.load_backlash import LoadBacklashStudy
    from ..studies.parametric import SweepResult
    from ..studies.runup import RunUp
    from ..studies.spinning import SpinningRun
    from ..tca.pattern import ContactPattern
    from ..tca.result import TCAResult

__all__ = ["plot_modal", "plot_frf", "plot_speed_modal", "plot_tca", "plot_pattern",
           "plot_ltca", "plot_time_response", "plot_spinning", "plot_harmonic_study",
           "plot_broadband", "plot_campbell_result", "plot_parametric_sweep",
           "plot_bearing_stiffness",
           "plot_frf_study", "plot_continuation", "plot_hb_sweep", "plot_runup",
           "plot_assembly_sensitivity", "plot_load_backlash_study", "plot_spectrum",
           "plot_order_spectrum", "plot_frf_estimate_result", "plot_linearized"]


def _axes(ax: Any, size: tuple[float, float] = (7.5, 4.2)) -> Any:
    if ax is None:
        _, ax = new_figure(size)
    return ax


def _finish(ax: Any, xlabel: str, ylabel: str, title: str, *, legend: bool = False) -> Any:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.3)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    return ax


def plot_modal(result: ModalResult, ax: Any = None) -> Any:
    """Modal index T_r of every elastic mode at its natural frequency (Table 4)."""
    ax = _axes(ax)
    f = result.frequencies_hz[result.n_rigid:]
    t = result.modal_index[result.n_rigid:]
    ax.vlines(f, 0.0, t, lw=2.0)
    ax.plot(f, t, "o", ms=4)
    for r, (fr, tr) in enumerate(zip(f, t, strict=True), start=result.n_rigid + 1):
        ax.annotate(str(r), (fr, tr), textcoords="offset points", xytext=(0, 4),
                    ha="center", fontsize=7)
    ax.set_xscale("log")
    return _finish(ax, "natural frequency [Hz]", "modal index $T_r$ [-]",
                   f"Modes of {result.design_name or 'the design'}")


def plot_frf(result: FRFResult, ax: Any = None) -> Any:
    """|F_δ| per µm of TE over frequency (Figs 9 and 13)."""
    ax = _axes(ax)
    ax.semilogy(result.freq_hz, np.abs(result.mesh_force_per_te) * UM)
    speed = (f" at {result.pinion_speed * 30.0 / np.pi:.6g} rpm" if result.pinion_speed
             else "")
    return _finish(ax, "frequency [Hz]", "$|F_\\delta|$ per µm TE [N]",
                   f"Dynamic mesh force per unit TE{speed}")


def plot_speed_modal(result: SpeedModalResult, ax: Any = None) -> Any:
    """Natural frequencies at speed, forward and backward whirl apart."""
    ax = _axes(ax)
    lam = result.eigenvalues
    f = np.abs(lam.imag) / (2.0 * np.pi)
    for direction, marker in (("forward", "^"), ("backward", "v"), ("", "o")):
        pick = [i for i, d in enumerate(result.whirl_direction)
                if d == direction or (not direction and d not in ("forward", "backward"))]
        if pick:
            ax.plot(np.array(pick) + 1, f[pick], marker, ls="none",
                    label=direction or "no whirl")
    return _finish(ax, "mode", "natural frequency [Hz]",
                   f"Modes at {result.pinion_speed * 30.0 / np.pi:.6g} rpm", legend=True)


def plot_tca(result: TCAResult, ax: Any = None) -> Any:
    """The TE envelope and each pair's curve (Fig. 2)."""
    from .tca import plot_te

    return plot_te(result, ax=ax)


def plot_pattern(result: ContactPattern, ax: Any = None) -> Any:
    """The paint-marked contact pattern on the gear tooth."""
    from .pattern import plot_contact_pattern

    return plot_contact_pattern(result, ax=ax)


def plot_ltca(result: LTCAResult, ax: Any = None) -> Any:
    """The loaded TE over one mesh cycle."""
    from .ltca import plot_loaded_te

    return plot_loaded_te([result], ax=ax)


def plot_time_response(result: TimeResponse, ax: Any = None) -> Any:
    """The mesh force F_δ (tension positive) over the recorded time."""
    ax = _axes(ax)
    ax.plot(result.time * 1e3, result.mesh_force, lw=1.0)
    return _finish(ax, "time [ms]", "mesh force $F_\\delta$ [N]",
                   f"Time response ({result.kinematics} mesh, {result.steps} steps)")


def plot_spinning(result: SpinningRun, ax: Any = None) -> Any:
    """Amplitudes of the mesh force at the mesh orders of the window."""
    ax = _axes(ax)
    orders = np.arange(1, len(result.mesh_force_orders) + 1)
    ax.bar(orders, result.mesh_force_orders, width=0.6)
    ax.set_xticks(orders)
    return _finish(ax, "mesh order [-]", "mesh force amplitude [N]",
                   f"{result.design_name} at {result.pinion_speed_rpm:g} rpm,"
                   f" {result.load_torque:g} N m")


def plot_harmonic_study(result: HarmonicStudy, ax: Any = None) -> Any:
    """|F_δ| of each harmonic run against the linear FRF at its frequency."""
    ax = _axes(ax)
    f = [r.comparison.freq_hz for r in result.runs]
    ax.semilogy(f, [r.comparison.mesh_force.amplitude for r in result.runs], "o",
                label="Exudyn")
    ax.semilogy(f, [r.comparison.mesh_force.amplitude_frf for r in result.runs], "x",
                label="linear FRF")
    return _finish(ax, "TE frequency [Hz]", "$|F_\\delta|$ [N]",
                   f"Harmonic TE of {result.amplitude_m / UM:g} µm, law {result.law}",
                   legend=True)


def plot_broadband(result: BroadbandRun, ax: Any = None) -> Any:
    """The H1 estimate of F_δ/ε from the broadband run over the modal FRF."""
    ax = plot_frf_estimate_result(result.estimate, ax)
    ax.semilogy(result.estimate.freq_hz, np.abs(result.reference) * UM, "--", lw=1.0,
                label="modal FRF")
    ax.legend(fontsize=8)
    return ax


def plot_campbell_result(result: CampbellResult, ax: Any = None) -> Any:
    """Natural frequencies against pinion speed and the mesh-order lines."""
    ax = _axes(ax)
    freq = result.frequencies_hz
    ax.plot(result.speed_rpm, freq, color="0.4", lw=0.8)
    for k in result.orders:
        ax.plot(result.speed_rpm, k * result.pinion_teeth * result.speed_rpm / 60.0, "--",
                lw=0.8, label=f"mesh order {k}")
    for cs in result.critical_speeds:
        ax.plot(cs.speed_rpm, cs.frequency_hz, "o", color="C3", ms=5)
    ax.set_ylim(0.0, 1.05 * float(np.max(freq)))
    return _finish(ax, "pinion speed [rpm]", "natural frequency [Hz]",
                   f"Campbell diagram of {result.design_name}", legend=True)


def plot_parametric_sweep(result: SweepResult, ax: Any = None) -> Any:
    """|F_δ| per µm TE of every case of a parametric study (Figs 9 and 13)."""
    ax = _axes(ax)
    for case in result.cases:
        ax.semilogy(result.freq_hz, np.abs(case.mesh_force_per_te) * UM, label=case.label)
    return _finish(ax, "frequency [Hz]", "$|F_\\delta|$ per µm TE [N]",
                   f"Parametric study {result.name}", legend=True)


def plot_bearing_stiffness(result: BearingStiffnessStudy, ax: Any = None) -> Any:
    """Natural frequency of every followed mode against the bearing's stiffness scale."""
    ax = _axes(ax)
    table = result.frequency_table()
    for j, mode in enumerate(result.modes):
        ax.semilogx(result.scales, table[:, j], "o-", label=f"mode {mode}")
    return _finish(ax, f"{result.bearing} radial bearing stiffness / design's [-]",
                   "natural frequency [Hz]",
                   f"Critical modes against the {result.bearing} bearing stiffness", legend=True)


def plot_frf_study(result: FRFStudy, ax: Any = None) -> Any:
    """The mesh-force curves of the paper's FRF figure set."""
    from ..studies.frf_figures import MESH_FORCE_SET

    ax = _axes(ax)
    curves = result.sets[MESH_FORCE_SET]
    for label, curve in curves.curves.items():
        ax.semilogy(curves.freq_hz, np.abs(curve) * UM, label=label)
    return _finish(ax, "frequency [Hz]", curves.ylabel, curves.title, legend=True)


def plot_continuation(result: ContinuationSweep, ax: Any = None) -> Any:
    """AC RMS of the mesh force along the up and down branches of a continuation sweep."""
    ax = _axes(ax)
    for branch in result.branches:
        ax.plot([p.value for p in branch.points], [p.rms_ac for p in branch.points], ".-",
                label=f"sweep {branch.direction}")
    x = "TE frequency [Hz]" if result.variable == "te_harmonic" else "pinion speed [rpm]"
    return _finish(ax, x, "mesh force AC RMS [N]",
                   f"{result.design_name}: {result.law} law, {result.load_torque:g} N m",
                   legend=True)


def plot_hb_sweep(result: HBSweep, ax: Any = None) -> Any:
    """The harmonic-balance curve (stable solid, unstable dotted) over the stepped sweep."""
    ax = plot_continuation(result.sweep, ax)
    pts = result.curve.points
    f = np.array([p.solution.freq_hz for p in pts])
    rms = np.array([p.solution.rms_ac for p in pts])
    stable = np.array([p.floquet.stable for p in pts])
    ax.plot(f, np.where(stable, rms, np.nan), "-", color="k", lw=1.2, label="HB stable")
    ax.plot(f, np.where(stable, np.nan, rms), ":", color="k", lw=1.2, label="HB unstable")
    ax.legend(fontsize=8)
    return ax


def plot_runup(result: RunUp, ax: Any = None) -> Any:
    """Mesh-order amplitudes of the mesh force against the speed of each block."""
    ax = _axes(ax)
    for i, k in enumerate(result.orders):
        ax.semilogy(result.block_rpm, result.mesh_force_orders[i], label=f"order {k}")
    return _finish(ax, "pinion speed [rpm]", "mesh force amplitude [N]",
                   f"Run-up {result.rpm_start:g}-{result.rpm_end:g} rpm of"
                   f" {result.design_name}", legend=True)


def plot_assembly_sensitivity(result: AssemblySensitivity, ax: Any = None) -> Any:
    """Shift of the pattern centroid per unit of each assembly error."""
    ax = _axes(ax)
    keys = [r.key for r in result.rows]
    base = np.asarray(result.base_centroid, float)
    shift = np.array([(np.asarray(r.centroid, float) - base) / r.step for r in result.rows])
    y = np.arange(len(keys))
    ax.barh(y - 0.2, shift[:, 0], height=0.4, label="along the face")
    ax.barh(y + 0.2, shift[:, 1], height=0.4, label="along the depth")
    ax.set_yticks(y, keys)
    return _finish(ax, "centroid shift per unit of the error [% per unit]", "",
                   f"Assembly sensitivity of {result.design_name} ({result.side})",
                   legend=True)


def plot_load_backlash_study(result: LoadBacklashStudy, ax: Any = None) -> Any:
    """The predicted first contact loss over the load for each backlash."""
    ax = _axes(ax)
    for b in sorted({c.backlash for c in result.cells}):
        cells = sorted((c for c in result.cells if c.backlash == b),
                       key=lambda c: c.load_torque)
        ax.plot([c.load_torque for c in cells],
                [np.nan if c.predicted_first_loss_hz is None else c.predicted_first_loss_hz
                 for c in cells], "o-", label=f"backlash {b / UM:g} µm")
    return _finish(ax, "load torque [N m]", "predicted first contact loss [Hz]",
                   f"Load and backlash of {result.design_name}", legend=True)


def plot_spectrum(result: Spectrum, ax: Any = None) -> Any:
    """Single-sided amplitude spectrum."""
    ax = _axes(ax)
    ax.semilogy(result.freq_hz, np.abs(result.phasor))
    return _finish(ax, "frequency [Hz]", "amplitude", f"Spectrum ({result.window} window)")


def plot_order_spectrum(result: OrderSpectrum, ax: Any = None) -> Any:
    """Amplitude spectrum over mesh orders."""
    ax = _axes(ax)
    ax.semilogy(result.orders[1:], result.amplitude[1:])
    return _finish(ax, "mesh order [-]", "amplitude",
                   f"Order spectrum over {result.cycles} mesh cycles")


def plot_frf_estimate_result(result: FRFEstimate, ax: Any = None) -> Any:
    """|H1| of the estimate (F_δ/ε per µm for a mesh-force estimate) over frequency."""
    ax = _axes(ax)
    ax.semilogy(result.freq_hz, np.abs(result.h1) * UM, label="H1 estimate")
    return _finish(ax, "frequency [Hz]", "|H1| per µm TE [N]",
                   f"FRF estimate from {result.n_segments} segments", legend=True)



def plot_linearized(result: LinearizedModel, ax: Any = None) -> Any:
    """Eigenfrequencies of Exudyn's linearization, undamped and damped, per mode."""
    ax = _axes(ax)
    modes = np.arange(1, result.frequencies_hz.size + 1)
    ax.plot(modes, result.frequencies_hz, "o", label="undamped (M, K)")
    ax.plot(np.arange(1, result.eigenvalues.size + 1), result.damped_frequencies_hz, "x",
            label="with D" + (" (at speed)" if result.at_speed else ""))
    return _finish(ax, "mode", "frequency [Hz]", "Exudyn linearization", legend=True)
