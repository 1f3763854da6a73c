"""Parametric studies of the paper: pinion spiral angle (Figs 9-12) and drive vs coast
(Fig. 13), each a set of linear-model runs on mesh points that the design implies.

* Spiral angle: the paper re-derives the mesh for β₁ = 41°, 46°, 51°; machine settings
  exist only for 46°, so every angle uses the pitch-cone mesh point and normal with the
  mean cone distance and the cutter radius fixed (assumption T12, docs/tca.md).
* Drive vs coast: the coast flank's TCA needs the convex-pinion settings, which Table 1
  does not give.  With ``[mesh] source = "pitch_cone"`` the coast normal is the pitch
  cone's; otherwise the drive normal mirrored about the pitch plane at the same point
  (assumption A9) — an approximation, labelled as such in every output.

Each mesh is one case of :mod:`.runner` (:func:`parametric_case`): in this process by default,
or on a pool of processes or a cluster, with an optional case cache.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..design.validators import (
    SPIRAL_ANGLE_EXPECTED,
    SPIRAL_ANGLE_RANGE_DEG,
    in_spiral_angle_range,
)
from ..errors import DesignError
from ..linear.frf import frequency_response, transfer_matrices
from ..linear.modal import critical_modes, modal_analysis
from ..linear.system import build_linear_system
from ..mesh.resolve import resolve_mesh_point
from ..mesh.vectors import MeshPoint, mirrored_coast_normal
from ..progress import Progress
from ..results import Axes, Result
from ..units import UM
from .frf_figures import frequency_grid
from .params import StudyParam
from .runner import Case, CasePool, run_cases

__all__ = ["SweepCase", "SweepResult", "spiral_angle_study", "drive_coast_study",
           "parametric_case", "DEFAULT_ANGLES_DEG", "DEFAULT_GRID", "CASE_VERSION",
           "SPIRAL_ANGLE_PARAMS", "DRIVE_COAST_PARAMS", "frequency_inputs"]

#: pinion mean spiral angles of Figs 9-12 [deg]
DEFAULT_ANGLES_DEG = (41.0, 46.0, 51.0)
#: version of the SweepCase result format in the case cache (:class:`~.runner.Case`)
CASE_VERSION = "1"
#: compute time of a case [s] and its share per frequency [s] (measured 0.07 s at 3981
#: frequencies on one core): a default pool does not start for a few cases
_CASE_S, _CASE_S_PER_FREQ = 0.01, 2e-5


@dataclass(frozen=True, kw_only=True)
class SweepCase:
    """One run of a study: its mesh, critical modes and the curves of Figs 9-13.

    Parameters
    ----------
    label : str
        Name of the case.
    mesh_point : MeshPoint
        Mesh point [m] and unit normal in S_f.
    critical_modes : tuple of int
        1-based mode numbers of the critical class, ascending.
    critical_freq_hz : numpy.ndarray
        Their natural frequencies [Hz].
    critical_modal_index : numpy.ndarray
        Their modal indices T_r [-].
    mesh_force_per_te : numpy.ndarray
        F_δ/ε over the study's frequencies [N/m] (Figs 9, 13).
    pinion_axial_bearing_force_per_te : numpy.ndarray
        Pinion axial bearing force F_b,y1/ε [N/m] (Fig. 10).
    g1_x_wy, g1_y_wy : numpy.ndarray
        G(1)_{x-wy}/K_m and G(1)_{y-wy}/K_m [-], R-scaled if possible (Figs 11, 12; C25).
    pinion_spiral_angle : float or None
        Pinion mean spiral angle β₁ of the case [rad]; None where it is not the swept
        parameter (drive vs coast).
    """

    label: str
    mesh_point: MeshPoint
    critical_modes: tuple[int, ...]
    critical_freq_hz: NDArray[np.float64]
    critical_modal_index: NDArray[np.float64]
    mesh_force_per_te: NDArray[np.complex128]
    pinion_axial_bearing_force_per_te: NDArray[np.complex128]
    g1_x_wy: NDArray[np.complex128]
    g1_y_wy: NDArray[np.complex128]
    pinion_spiral_angle: float | None = None


@dataclass(frozen=True, kw_only=True)
class SweepResult(Result):
    """A study: the cases over a common frequency grid, and what was approximated.

    Parameters
    ----------
    name : str
        "spiral_angle" or "drive_coast".
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    cases : tuple of SweepCase
        The runs.
    note : str
        What was approximated (shown with every output).
    """

    name: str
    freq_hz: NDArray[np.float64]
    cases: tuple[SweepCase, ...]
    note: str

    def to_dict(self) -> dict[str, Any]:
        """The ``study --json`` object; the F_δ peak per µm TE, as the paper plots it."""
        return {
            "study": self.name,
            "note": self.note,
            "cases": [{
                "label": c.label,
                "mesh_point_mm": (c.mesh_point.position * 1e3).tolist(),
                "mesh_normal": c.mesh_point.normal.tolist(),
                "critical_modes": list(c.critical_modes),
                "critical_freq_hz": c.critical_freq_hz.tolist(),
                "critical_modal_index": c.critical_modal_index.tolist(),
                "mesh_force_peak_N_per_um": float(np.abs(c.mesh_force_per_te * UM).max()),
            } for c in self.cases],
        }

    def trends(self) -> tuple[Any, ...]:
        """The paper's claims on this study checked on its numbers: a tuple of
        :class:`~hypoid_exu.studies.trends.Trend` (:func:`~hypoid_exu.studies.trends.
        parametric_trends`)."""
        from .trends import parametric_trends

        return parametric_trends(self)

    def plot(self, ax: Axes | None = None) -> Axes:
        """|F_δ| per µm TE of every case."""
        from ..plotting.results import plot_parametric_sweep

        return plot_parametric_sweep(self, ax=ax)


def parametric_case(design: GearSetDesign, label: str, mesh_point: MeshPoint,
               freq_hz: NDArray[np.float64], *, pinion_spiral_angle: float | None = None
               ) -> SweepCase:
    """One case of a study: the linear model of ``design`` on ``mesh_point``.

    Parameters
    ----------
    design : GearSetDesign
        The design (its own mesh point is replaced by ``mesh_point``).
    label : str
        Name of the case.
    mesh_point : MeshPoint
        Mesh point [m] and unit normal in S_f.
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    pinion_spiral_angle : float, optional
        The pinion mean spiral angle of the case [rad] (spiral-angle study).

    Returns
    -------
    SweepCase
    """
    scaled = build_linear_system(design, mesh_point=mesh_point)
    if scaled.can_scale:
        scaled = scaled.scaled()  # G/K_m as in the paper; F_δ and F_b do not depend on it
    modal = modal_analysis(scaled)
    modes = critical_modes(modal)
    order = np.array(modes) - 1
    frf = frequency_response(scaled, freq_hz, modal=modal)
    tm = transfer_matrices(scaled, freq_hz, h=frf.compliance)
    km = scaled.mesh_stiffness
    return SweepCase(
        label=label,
        mesh_point=mesh_point,
        critical_modes=modes,
        critical_freq_hz=modal.frequencies_hz[order],
        critical_modal_index=modal.modal_index[order],
        mesh_force_per_te=frf.mesh_force_per_te,
        # translations are not scaled, so the y1 row is a force [N] per metre of TE
        pinion_axial_bearing_force_per_te=frf.bearing_force_per_te[2],
        g1_x_wy=tm.component("g", 1, "x", "wy") / km,
        g1_y_wy=tm.component("g", 1, "y", "wy") / km,
        pinion_spiral_angle=pinion_spiral_angle,
    )


def _run(design: GearSetDesign, meshes: Sequence[tuple[str, MeshPoint, float | None]],
         freq: NDArray[np.float64], *, scheduler: str | CasePool | None,
         cache_dir: str | Path | None, progress: Progress | None) -> tuple[SweepCase, ...]:
    """:func:`parametric_case` of each (label, mesh point, spiral angle or None), through
    :func:`~.runner.run_cases`."""
    estimate = _CASE_S + _CASE_S_PER_FREQ * freq.size
    cases = [Case(parametric_case, {"design": design, "label": label, "mesh_point": mp,
                               "freq_hz": freq, "pinion_spiral_angle": beta}, label=label,
                  version=CASE_VERSION, estimate_s=estimate) for label, mp, beta in meshes]
    return tuple(run_cases(cases, scheduler=scheduler, cache_dir=cache_dir,
                           progress=progress))


def spiral_angle_study(design: GearSetDesign, freq_hz: Any, *,
                       angles_deg: Sequence[float] = DEFAULT_ANGLES_DEG,
                       scheduler: str | CasePool | None = "serial",
                       cache_dir: str | Path | None = None,
                       progress: Progress | None = None) -> SweepResult:
    """Figs 9-12: the pitch-cone mesh at each pinion mean spiral angle β₁.

    Parameters
    ----------
    design : GearSetDesign
        The design (blank data for the pitch cone).
    freq_hz : array_like
        Frequencies [Hz].
    angles_deg : sequence of float
        Pinion mean spiral angles β₁ [deg], each in the open range
        :data:`~hypoid_exu.design.validators.SPIRAL_ANGLE_RANGE_DEG`, (0, 80).
    scheduler : str, CasePool or None
        Where the cases (one per angle) run, as for :func:`~.runner.run_cases`; default
        this process (a case takes a fraction of a second).
    cache_dir : str or Path, optional
        Folder of the case cache (:func:`~.runner.run_cases`); None: no cache.
    progress : callable, optional
        Called with the share of the cases done (:mod:`hypoid_exu.progress`).

    Returns
    -------
    SweepResult
    """
    from ..geometry.pitch_point import pitch_cone_from_design
    from ..units import DEG

    freq = np.asarray(freq_hz, dtype=float)
    meshes: list[tuple[str, MeshPoint, float | None]] = []
    for beta in angles_deg:
        if not in_spiral_angle_range(beta):
            raise DesignError(f"spiral angle {beta!r} (of angles_deg): expected"
                              f" {SPIRAL_ANGLE_EXPECTED}")
        pc = pitch_cone_from_design(design, pinion_spiral_angle=beta * DEG)
        mp = MeshPoint.from_values(pc.point, pc.normal(design.mesh.side))
        meshes.append((f"beta1 = {beta:g} deg", mp, beta * DEG))
    cases = _run(design, meshes, freq, scheduler=scheduler, cache_dir=cache_dir,
                 progress=progress)
    return SweepResult(name="spiral_angle", freq_hz=freq, cases=cases,
                       note="pitch-cone mesh point and normal at every angle (T12); mean"
                            " cone distance and cutter radius fixed")


def drive_coast_study(design: GearSetDesign, freq_hz: Any, *,
                      scheduler: str | CasePool | None = "serial",
                      cache_dir: str | Path | None = None,
                      progress: Progress | None = None) -> SweepResult:
    """Fig. 13: the drive mesh of the design and its coast counterpart.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    freq_hz : array_like
        Frequencies [Hz].
    scheduler, cache_dir, progress
        As for :func:`spiral_angle_study`.

    Returns
    -------
    SweepResult
    """
    freq = np.asarray(freq_hz, dtype=float)
    if design.mesh.source == "pitch_cone":
        drive = resolve_mesh_point(replace(design, mesh=replace(design.mesh, side="drive")))
        coast = resolve_mesh_point(replace(design, mesh=replace(design.mesh, side="coast")))
        note = "coast: the pitch cone's coast-flank normal"
    else:
        given = resolve_mesh_point(design)
        other = MeshPoint.from_values(given.position,
                                      mirrored_coast_normal(given.position, given.normal,
                                                            design.offset))
        if design.mesh.side == "drive":
            drive, coast = given, other
            note = ("coast: APPROXIMATION - drive normal mirrored about the pitch plane at"
                    " the same point (A9); the convex-pinion settings are not in Table 1")
        else:
            drive, coast = other, given
            note = ("drive: APPROXIMATION - the design's coast normal mirrored about the"
                    " pitch plane at the same point (A9)")
    cases = _run(design, [("drive", drive, None), ("coast", coast, None)], freq,
                 scheduler=scheduler, cache_dir=cache_dir, progress=progress)
    return SweepResult(name="drive_coast", freq_hz=freq, cases=cases, note=note)


def _check_angles(flag: str, text: str, angles: Sequence[float]) -> None:
    """Every angle of ``--angles`` in the spiral-angle range, named in the flag's words."""
    outside = [f"{a:g}" for a in angles if not in_spiral_angle_range(a)]
    if outside:
        verb = "is" if len(outside) == 1 else "are"
        raise DesignError(f"{flag} {text}: {' and '.join(outside)} {verb} outside the"
                          f" range, expected each {SPIRAL_ANGLE_EXPECTED}")


#: the frequency grid of Figs 9-13 (the ``frf`` command's): fmin, fmax [Hz], points
DEFAULT_GRID = (20.0, 4000.0, 3981)
_GRID_PARAMS = (
    StudyParam(name="fmin", flag="--fmin", unit="Hz", default=DEFAULT_GRID[0],
               help="lowest frequency [Hz]"),
    StudyParam(name="fmax", flag="--fmax", unit="Hz", default=DEFAULT_GRID[1],
               help="highest frequency [Hz]"),
    StudyParam(name="points", flag="--points", unit="", default=DEFAULT_GRID[2], kind="int",
               help="number of frequencies"),
)
#: the parameters of the spiral-angle study (the study registry, :mod:`.registry`)
SPIRAL_ANGLE_PARAMS = (
    StudyParam(name="angles_deg", flag="--angles", unit="deg", default=DEFAULT_ANGLES_DEG,
               kind="list", metavar="DEG,DEG,...", check=_check_angles,
               help=f"pinion mean spiral angles [deg], each > {SPIRAL_ANGLE_RANGE_DEG[0]:g}"
                    f" and < {SPIRAL_ANGLE_RANGE_DEG[1]:g} (a leading minus is read as part"
                    " of the value)"),
    *_GRID_PARAMS,
)
#: the parameters of the drive/coast study
DRIVE_COAST_PARAMS = _GRID_PARAMS


def frequency_inputs(values: Mapping[str, Any]) -> dict[str, Any]:
    """The studies' keywords from their parameters: ``fmin``, ``fmax``, ``points`` become
    the frequency grid ``freq_hz`` [Hz] (:func:`~.frf_figures.frequency_grid`)."""
    rest = {k: v for k, v in values.items() if k not in ("fmin", "fmax", "points")}
    return {"freq_hz": frequency_grid(values["fmin"], values["fmax"], values["points"]),
            **rest}
