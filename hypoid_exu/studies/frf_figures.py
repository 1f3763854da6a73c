"""The transfer-function sets of the paper's Figs 6-8 plus F_δ and the pinion axial
bearing force, as labelled complex curves ready to tabulate or plot.

Normalisation as in the paper: R-scaled coordinates (eq. 19), G and G_b divided by K_m
(dimensionless), R dimensionless; F_δ and the bearing force per µm of TE [N/µm].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..linear.frf import frequency_response, transfer_matrices
from ..linear.modal import modal_analysis
from ..linear.system import LinearSystem, build_linear_system

__all__ = ["FigureCurves", "FIGURE_SETS", "paper_frf_curves"]

#: figure key -> (title, y label, [(matrix, body, out, in, source)])
FIGURE_SETS: dict[str, tuple[str, str, list[tuple[str, int, str, str, int]]]] = {
    "fig6_G1_per_torsional_te": (
        "Fig. 6: mesh-related pinion load per unit torsional TE, G(1)/K_m",
        "|G(1)| / K_m [-]",
        [("g", 1, "x", "wy", 1), ("g", 1, "y", "wy", 1), ("g", 1, "wx", "wy", 1),
         ("g", 1, "wy", "wy", 1)],
    ),
    "fig7a_R11_x": ("Fig. 7a: R(11), lateral mesh force on the pinion", "|R(11)| [-]",
                    [("r", 1, "x", "x", 1), ("r", 1, "x", "wx", 1), ("r", 1, "x", "wy", 1)]),
    "fig7b_R11_y": ("Fig. 7b: R(11), axial mesh force on the pinion", "|R(11)| [-]",
                    [("r", 1, "y", "y", 1), ("r", 1, "y", "wx", 1), ("r", 1, "y", "wy", 1)]),
    "fig7c_R11_z": ("Fig. 7c: R(11), vertical mesh force on the pinion", "|R(11)| [-]",
                    [("r", 1, "z", "z", 1), ("r", 1, "z", "wx", 1), ("r", 1, "z", "wy", 1)]),
    "fig8a_R11_wx": ("Fig. 8a: R(11), mesh moment about x on the pinion", "|R(11)| [-]",
                     [("r", 1, "wx", "wx", 1), ("r", 1, "wx", "wy", 1), ("r", 1, "wx", "wz", 1)]),
    "fig8b_R11_wy": ("Fig. 8b: R(11), mesh torque on the pinion", "|R(11)| [-]",
                     [("r", 1, "wy", "wx", 1), ("r", 1, "wy", "wy", 1), ("r", 1, "wy", "wz", 1)]),
    "fig8c_R11_wz": ("Fig. 8c: R(11), mesh moment about z on the pinion", "|R(11)| [-]",
                     [("r", 1, "wz", "wx", 1), ("r", 1, "wz", "wy", 1), ("r", 1, "wz", "wz", 1)]),
    "pinion_axial_bearing_force": (
        "Pinion axial bearing force G_b(1)_{y-wy}/K_m per unit torsional TE",
        "|G_b(1)| / K_m [-]",
        [("gb", 1, "y", "wy", 1)],
    ),
}


@dataclass(frozen=True, kw_only=True)
class FigureCurves:
    """Labelled complex curves of one figure over ``freq_hz``."""

    key: str
    title: str
    ylabel: str
    freq_hz: NDArray[np.float64]
    curves: dict[str, NDArray[np.complex128]]


def _label(name: str, body: int, out: str, inp: str, source: int) -> str:
    sym = {"g": f"G({body})", "gb": f"Gb({body})", "r": f"R({body}{source})",
           "rb": f"Rb({body}{source})"}[name]
    return f"{sym}_{out}-{inp}"


def paper_frf_curves(design: GearSetDesign, freq_hz: NDArray[np.float64], *,
                     system: LinearSystem | None = None) -> dict[str, FigureCurves]:
    """All figure sets of :data:`FIGURE_SETS` plus ``mesh_force_per_um_te`` [N/µm].

    The G and R sets are in the paper's R-scaled coordinates when the design allows it;
    when a rotational radius is ~0 (e.g. a spiral-bevel mesh point in an axis plane) they
    are given in physical coordinates and the titles say so.
    """
    system = system if system is not None else build_linear_system(design)
    system = system.physical()
    coords = "R-scaled"
    if system.can_scale:
        system = system.scaled()
    else:
        coords = "physical coordinates (a rotational radius is 0, no R-scaling)"
    modal = modal_analysis(system)
    frf = frequency_response(system, freq_hz, modal=modal)
    tm = transfer_matrices(system, freq_hz, h=frf.compliance)
    km = system.mesh_stiffness
    out: dict[str, FigureCurves] = {}
    for key, (title, ylabel, comps) in FIGURE_SETS.items():
        curves = {}
        for comp in comps:
            y = tm.component(*comp)
            curves[_label(*comp)] = y / km if comp[0] in ("g", "gb") else y
        out[key] = FigureCurves(key=key, title=f"{title} [{coords}]", ylabel=ylabel,
                                freq_hz=tm.freq_hz, curves=curves)
    phys = frequency_response(system.physical(), freq_hz, modal=modal_analysis(system.physical()))
    out["mesh_force_per_um_te"] = FigureCurves(
        key="mesh_force_per_um_te",
        title="Dynamic mesh force along the line of action per µm TE (eq. 31)",
        ylabel="|F_delta| per µm TE [N]",
        freq_hz=frf.freq_hz,
        curves={"F_delta": frf.mesh_force_per_te * 1e-6,
                "pinion axial bearing force F_b,y1": phys.bearing_force_per_te[2] * 1e-6},
    )
    return out
