"""Parametric studies of the paper: pinion spiral angle (Figs 9-12) and drive vs coast
(Fig. 13), each a set of linear-model runs on mesh points that the design implies.

* Spiral angle: the paper re-derives the mesh for β₁ = 41°, 46°, 51°; machine settings
  exist only for 46°, so every angle uses the pitch-cone mesh point and normal with the
  mean cone distance and the cutter radius fixed (assumption T12, docs/tca.md).
* Drive vs coast: the coast flank's TCA needs the convex-pinion settings, which Table 1
  does not give.  With ``[mesh] source = "pitch_cone"`` the coast normal is the pitch
  cone's; otherwise the drive normal mirrored about the pitch plane at the same point
  (assumption A9) — an approximation, labelled as such in every output.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.frf import frequency_response, transfer_matrices
from ..linear.modal import modal_analysis
from ..linear.system import build_linear_system
from ..mesh.resolve import resolve_mesh_point
from ..mesh.vectors import MeshPoint, mirrored_coast_normal

__all__ = ["SweepCase", "SweepResult", "spiral_angle_study", "drive_coast_study"]

_N_CRITICAL = 5  # the critical class of Table 4: the five modes with the largest T_r


@dataclass(frozen=True, kw_only=True)
class SweepCase:
    """One run of a study: its mesh, critical modes and the curves of Figs 9-13."""

    label: str
    mesh_point: MeshPoint  # S_f [m], unit normal
    critical_modes: tuple[int, ...]  # 1-based mode numbers, ascending
    critical_freq_hz: NDArray[np.float64]
    critical_modal_index: NDArray[np.float64]
    mesh_force_per_um: NDArray[np.complex128]  # F_δ per µm TE [N] (Figs 9, 13)
    pinion_axial_bearing_force_per_um: NDArray[np.complex128]  # [N] per µm TE (Fig. 10)
    g1_x_wy: NDArray[np.complex128]  # G(1)_{x-wy}/K_m, R-scaled if possible (Fig. 11)
    g1_y_wy: NDArray[np.complex128]  # G(1)_{y-wy}/K_m, R-scaled if possible (Fig. 12, C25)


@dataclass(frozen=True, kw_only=True)
class SweepResult:
    """A study: the cases over a common frequency grid, and what was approximated."""

    name: str
    freq_hz: NDArray[np.float64]
    cases: tuple[SweepCase, ...]
    note: str

    def to_dict(self) -> dict:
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
                "mesh_force_peak_N_per_um": float(np.abs(c.mesh_force_per_um).max()),
            } for c in self.cases],
        }


def _case(design: GearSetDesign, label: str, mesh_point: MeshPoint,
          freq_hz: NDArray[np.float64]) -> SweepCase:
    scaled = build_linear_system(design, mesh_point=mesh_point)
    if scaled.can_scale:
        scaled = scaled.scaled()  # G/K_m as in the paper; F_δ and F_b do not depend on it
    modal = modal_analysis(scaled)
    order = np.sort(np.argsort(modal.modal_index)[::-1][:_N_CRITICAL])
    frf = frequency_response(scaled, freq_hz, modal=modal)
    tm = transfer_matrices(scaled, freq_hz, h=frf.compliance)
    km = scaled.mesh_stiffness
    return SweepCase(
        label=label,
        mesh_point=mesh_point,
        critical_modes=tuple(int(i) + 1 for i in order),
        critical_freq_hz=modal.frequencies_hz[order],
        critical_modal_index=modal.modal_index[order],
        mesh_force_per_um=frf.mesh_force_per_te * 1e-6,
        # translations are not scaled, so the y1 row is a force [N] per metre of TE
        pinion_axial_bearing_force_per_um=frf.bearing_force_per_te[2] * 1e-6,
        g1_x_wy=tm.component("g", 1, "x", "wy") / km,
        g1_y_wy=tm.component("g", 1, "y", "wy") / km,
    )


def spiral_angle_study(design: GearSetDesign, freq_hz, *,
                       angles_deg=(41.0, 46.0, 51.0)) -> SweepResult:
    """Figs 9-12: the pitch-cone mesh at each pinion mean spiral angle β₁ [deg]."""
    from ..geometry.pitch_cone import pitch_cone_from_design
    from ..units import DEG

    freq = np.asarray(freq_hz, dtype=float)
    cases = []
    for beta in angles_deg:
        if not 0.0 < beta < 90.0:
            raise DesignError(f"spiral angle = {beta!r}: expected degrees in (0, 90)")
        pc = pitch_cone_from_design(design, pinion_spiral_angle=beta * DEG)
        mp = MeshPoint.from_values(pc.point, pc.normal(design.mesh.side))
        cases.append(_case(design, f"beta1 = {beta:g} deg", mp, freq))
    return SweepResult(name="spiral_angle", freq_hz=freq, cases=tuple(cases),
                       note="pitch-cone mesh point and normal at every angle (T12); mean"
                            " cone distance and cutter radius fixed")


def drive_coast_study(design: GearSetDesign, freq_hz) -> SweepResult:
    """Fig. 13: the drive mesh of the design and its coast counterpart."""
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
    cases = (_case(design, "drive", drive, freq), _case(design, "coast", coast, freq))
    return SweepResult(name="drive_coast", freq_hz=freq, cases=cases, note=note)
