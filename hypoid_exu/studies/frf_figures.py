"""The transfer-function sets of the paper's Figs 6-8 plus F_δ and the pinion axial
bearing force, as labelled complex curves ready to tabulate or plot, and their peaks.

Normalisation as in the paper: R-scaled coordinates (eq. 19), G and G_b divided by K_m
(dimensionless), R dimensionless; F_δ and the bearing force per unit TE [N/m] (the
report shows them per µm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.frf import frequency_response, transfer_matrices
from ..linear.modal import modal_analysis
from ..linear.system import LinearSystem, build_linear_system
from ..post.peaks import refine_peaks
from ..results import Axes, Result
from ..units import UM

__all__ = ["FigureCurves", "FIGURE_SETS", "MESH_FORCE_SET", "MAX_POINTS", "FRFStudy",
           "frequency_grid", "frf_study", "grid_notes", "paper_frf_curves"]

MAX_POINTS = 50_000  #: frequencies per grid; ~30 kB of working memory each
#: key of the figure set with F_δ and the pinion axial bearing force per unit TE [N/m]
MESH_FORCE_SET = "mesh_force_per_te"
#: label of the pinion axial bearing force curve in :data:`MESH_FORCE_SET`
AXIAL_BEARING_CURVE = "pinion axial bearing force F_b,y1"


def frequency_grid(fmin: float, fmax: float, points: int) -> NDArray[np.float64]:
    """A validated linear frequency grid.

    Parameters
    ----------
    fmin, fmax : float
        First and last frequency [Hz], 0 < fmin < fmax.
    points : int
        Number of frequencies, 2 to :data:`MAX_POINTS`.

    Returns
    -------
    numpy.ndarray
        ``points`` frequencies [Hz].
    """
    if not (math.isfinite(fmin) and math.isfinite(fmax) and 0 < fmin < fmax):
        raise DesignError(f"fmin={fmin} fmax={fmax}: expected 0 < fmin < fmax [Hz]")
    if not 2 <= points <= MAX_POINTS:
        raise DesignError(f"points={points}: expected 2 to {MAX_POINTS} (memory grows as"
                          " 14x14 complex matrices per frequency)")
    return np.linspace(fmin, fmax, points)

#: figure key -> (title, y label, [(matrix, body, out, in, source)]); plain words and
#: mathtext, the figure number is added where the figure is drawn
_R11_LOAD = "per external load fluctuation on the pinion, $|R^{(11)}|$"
FIGURE_SETS: dict[str, tuple[str, str, list[tuple[str, int, str, str, int]]]] = {
    "fig6_G1_per_torsional_te": (
        "Mesh-related pinion load per unit torsional TE, $|G^{(1)}|/K_m$",
        "$|G^{(1)}|/K_m$ [-]",
        [("g", 1, "x", "wy", 1), ("g", 1, "y", "wy", 1), ("g", 1, "wx", "wy", 1),
         ("g", 1, "wy", "wy", 1)],
    ),
    "fig7a_R11_x": (f"Lateral (x) mesh force on the pinion {_R11_LOAD}", "$|R^{(11)}|$ [-]",
                    [("r", 1, "x", "x", 1), ("r", 1, "x", "wx", 1), ("r", 1, "x", "wy", 1)]),
    "fig7b_R11_y": (f"Axial (y) mesh force on the pinion {_R11_LOAD}", "$|R^{(11)}|$ [-]",
                    [("r", 1, "y", "y", 1), ("r", 1, "y", "wx", 1), ("r", 1, "y", "wy", 1)]),
    "fig7c_R11_z": (f"Vertical (z) mesh force on the pinion {_R11_LOAD}", "$|R^{(11)}|$ [-]",
                    [("r", 1, "z", "z", 1), ("r", 1, "z", "wx", 1), ("r", 1, "z", "wy", 1)]),
    "fig8a_R11_wx": (f"Mesh moment about x on the pinion {_R11_LOAD}", "$|R^{(11)}|$ [-]",
                     [("r", 1, "wx", "wx", 1), ("r", 1, "wx", "wy", 1), ("r", 1, "wx", "wz", 1)]),
    "fig8b_R11_wy": (f"Mesh torque (about y) on the pinion {_R11_LOAD}", "$|R^{(11)}|$ [-]",
                     [("r", 1, "wy", "wx", 1), ("r", 1, "wy", "wy", 1), ("r", 1, "wy", "wz", 1)]),
    "fig8c_R11_wz": (f"Mesh moment about z on the pinion {_R11_LOAD}", "$|R^{(11)}|$ [-]",
                     [("r", 1, "wz", "wx", 1), ("r", 1, "wz", "wy", 1), ("r", 1, "wz", "wz", 1)]),
    "pinion_axial_bearing_force": (
        "Pinion axial bearing load per unit torsional TE, $|G^{(1)}_{b,y\\text{-}w_y}|/K_m$",
        "$|G^{(1)}_b|/K_m$ [-]",
        [("gb", 1, "y", "wy", 1)],
    ),
}


@dataclass(frozen=True, kw_only=True)
class FigureCurves:
    """Labelled complex curves of one figure.

    Parameters
    ----------
    key : str
        Figure key (file stem of its table and picture).
    title, ylabel : str
        Figure title and y-axis label.
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    curves : dict of str to numpy.ndarray
        Complex curves over ``freq_hz``; [-] for G/K_m and R, [N/m] for forces per TE.
        The keys name the table columns (``G(1)_x-wy``).
    legend : tuple of str
        The curves' names for a legend, in order (mathtext, ``$G^{(1)}_{x\\text{-}w_y}$``);
        empty: the keys of ``curves``.
    """

    key: str
    title: str
    ylabel: str
    freq_hz: NDArray[np.float64]
    curves: dict[str, NDArray[np.complex128]]
    legend: tuple[str, ...] = ()


def _label(name: str, body: int, out: str, inp: str, source: int) -> str:
    sym = {"g": f"G({body})", "gb": f"Gb({body})", "r": f"R({body}{source})",
           "rb": f"Rb({body}{source})"}[name]
    return f"{sym}_{out}-{inp}"


def _coordinate(name: str) -> str:
    """Mathtext of a coordinate name: ``wx`` -> ``w_x``."""
    return f"w_{name[1]}" if name.startswith("w") else name


def _math_label(name: str, body: int, out: str, inp: str, source: int) -> str:
    """Legend text of one transfer function, as the paper writes it: $G^{(1)}_{x-w_y}$."""
    sub = f"{_coordinate(out)}\\text{{-}}{_coordinate(inp)}"
    sym = {"g": (f"G^{{({body})}}", ""), "gb": (f"G^{{({body})}}", "b,"),
           "r": (f"R^{{({body}{source})}}", ""), "rb": (f"R^{{({body}{source})}}", "b,")}[name]
    return f"${sym[0]}_{{{sym[1]}{sub}}}$"


def paper_frf_curves(design: GearSetDesign, freq_hz: NDArray[np.float64], *,
                     system: LinearSystem | None = None) -> dict[str, FigureCurves]:
    """All figure sets of :data:`FIGURE_SETS` plus :data:`MESH_FORCE_SET` [N/m].

    The G and R sets are in the paper's R-scaled coordinates when the design allows it;
    when a rotational radius is ~0 (e.g. a spiral-bevel mesh point in an axis plane) they
    are given in physical coordinates and the titles say so.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    freq_hz : array_like
        Frequencies [Hz].
    system : LinearSystem, optional
        The design's linear system (either coordinates), if already built.

    Returns
    -------
    dict of str to FigureCurves
        Keyed by figure (:data:`FIGURE_SETS` keys and :data:`MESH_FORCE_SET`).
    """
    return _figure_sets(design, freq_hz, system=system)[0]


def _figure_sets(design: GearSetDesign, freq_hz: NDArray[np.float64], *,
                 system: LinearSystem | None = None
                 ) -> tuple[dict[str, FigureCurves], Any]:
    """The figure sets and the modal result of the physical system."""
    phys = (system if system is not None else build_linear_system(design)).physical()
    phys_modal = modal_analysis(phys)
    coords = "scaled coordinates of eq. 19"
    if phys.can_scale:
        shown = phys.scaled()
    else:
        shown = phys
        coords = "physical coordinates (a rotational radius is 0, no scaling)"
    modal = modal_analysis(shown) if shown is not phys else phys_modal
    frf = frequency_response(shown, freq_hz, modal=modal)
    tm = transfer_matrices(shown, freq_hz, h=frf.compliance)
    km = shown.mesh_stiffness
    out: dict[str, FigureCurves] = {}
    for key, (title, ylabel, comps) in FIGURE_SETS.items():
        curves = {}
        for comp in comps:
            y = tm.component(*comp)
            curves[_label(*comp)] = y / km if comp[0] in ("g", "gb") else y
        out[key] = FigureCurves(key=key, title=f"{title}, {coords}", ylabel=ylabel,
                                freq_hz=tm.freq_hz, curves=curves,
                                legend=tuple(_math_label(*comp) for comp in comps))
    # forces per unit TE do not depend on the coordinates; the bearing force row of the
    # physical system is a force [N/m of TE]
    bearing = frequency_response(phys, freq_hz, modal=phys_modal).bearing_force_per_te[2]
    out[MESH_FORCE_SET] = FigureCurves(
        key=MESH_FORCE_SET,
        title="Dynamic mesh force along the line of action per unit TE (eq. 31)",
        ylabel="$|F_\\delta|$ per unit TE [N/m]",
        freq_hz=frf.freq_hz,
        curves={"F_delta": frf.mesh_force_per_te, AXIAL_BEARING_CURVE: bearing},
        legend=("dynamic mesh force $F_\\delta$", "pinion axial bearing force $F_{b,y1}$"),
    )
    return out, phys_modal


@dataclass(frozen=True, kw_only=True)
class FRFStudy(Result):
    """The figure sets of Figs 6-8 and the resonance peaks of F_δ and F_b,y1.

    Parameters
    ----------
    design_name : str
        Name of the design.
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    sets : dict of str to FigureCurves
        As :func:`paper_frf_curves`.
    natural_frequencies_hz : numpy.ndarray
        Natural frequencies of the design [Hz] (rigid mode first).
    mesh_force_peaks_hz : numpy.ndarray
        Frequencies of the local maxima of |F_δ/ε| [Hz], refined to 1e-7 of the frequency
        between the grid's samples (:func:`hypoid_exu.post.peaks.refine_peaks`).
    mesh_force_peaks_per_te : numpy.ndarray
        |F_δ/ε| at those maxima [N/m].
    pinion_axial_bearing_force_peaks_hz : numpy.ndarray
        Frequencies of the local maxima of |F_b,y1/ε| [Hz], refined likewise.
    pinion_axial_bearing_force_peaks_per_te : numpy.ndarray
        |F_b,y1/ε| at those maxima [N/m].
    notes : tuple of str
        Why the peaks may be incomplete (:func:`grid_notes`): a grid coarser than the
        resonances, or no peak in the band.
    """

    design_name: str
    freq_hz: NDArray[np.float64]
    sets: dict[str, FigureCurves]
    natural_frequencies_hz: NDArray[np.float64]
    mesh_force_peaks_hz: NDArray[np.float64]
    mesh_force_peaks_per_te: NDArray[np.float64]
    pinion_axial_bearing_force_peaks_hz: NDArray[np.float64]
    pinion_axial_bearing_force_peaks_per_te: NDArray[np.float64]
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """The ``frf --json`` summary; forces per µm TE, as the paper plots them [N/µm]."""
        return {
            "design": self.design_name,
            "mesh_force_peaks_hz": [float(f) for f in self.mesh_force_peaks_hz],
            "mesh_force_peaks_N_per_um": [float(a * UM) for a in self.mesh_force_peaks_per_te],
            "pinion_axial_bearing_force_peaks_hz": [
                float(f) for f in self.pinion_axial_bearing_force_peaks_hz],
            "pinion_axial_bearing_force_peaks_N_per_um": [
                float(a * UM) for a in self.pinion_axial_bearing_force_peaks_per_te],
            "natural_frequencies_hz": [float(f) for f in self.natural_frequencies_hz],
            "notes": list(self.notes),
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """The mesh-force curves of the figure set."""
        from ..plotting.results import plot_frf_study

        return plot_frf_study(self, ax=ax)


def grid_notes(freq_hz: NDArray[np.float64], frequencies_hz: NDArray[np.float64],
               damping_ratio: NDArray[np.float64], peaks_hz: NDArray[np.float64]
               ) -> tuple[str, ...]:
    """Notes on a frequency grid too coarse for the resonances it should show.

    The half-power bandwidth of mode r is 2 ζ_r f_r [Hz]; a grid whose step exceeds
    the narrowest one in the band samples past the tops of the resonances, and the
    peak refinement (which starts from the grid and the natural frequencies) may then
    miss them.

    Parameters
    ----------
    freq_hz : numpy.ndarray
        The linear grid [Hz].
    frequencies_hz, damping_ratio : numpy.ndarray
        Natural frequencies [Hz] and damping ratios [-], rigid mode first.
    peaks_hz : numpy.ndarray
        The peaks found [Hz].

    Returns
    -------
    tuple of str
        One line each: the grid coarser than the narrowest half-power bandwidth of the
        modes in the band; no peak found although modes lie in the band.
    """
    f = np.asarray(freq_hz, float)
    fr, zeta = np.asarray(frequencies_hz, float), np.asarray(damping_ratio, float)
    modes = [r for r in range(1, fr.size) if f[0] <= fr[r] <= f[-1]]  # elastic, in band
    notes = []
    if modes and f.size > 1:
        step = float(f[1] - f[0])
        widths = {r: 2.0 * float(zeta[r]) * float(fr[r]) for r in modes}
        r = min(widths, key=lambda k: widths[k])
        if step > widths[r]:
            notes.append(
                f"the grid step {step:.3g} Hz is wider than the narrowest half-power bandwidth"
                f" of the modes in the band, {widths[r]:.3g} Hz (mode {r + 1} at"
                f" {fr[r]:.1f} Hz): the curves pass below the resonance tops and peaks may be"
                " missing; use more points or a narrower band")
    if modes and np.asarray(peaks_hz).size == 0:
        notes.append(f"no F_delta peak found between {f[0]:g} and {f[-1]:g} Hz, though"
                     f" {len(modes)} natural frequencies lie in the band")
    return tuple(notes)


def frf_study(design: GearSetDesign, freq_hz: NDArray[np.float64], *,
              simple_mesh: bool = False) -> FRFStudy:
    """Figure sets of Figs 6-8, F_δ and F_b,y1 per unit TE, and their peaks.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    freq_hz : array_like
        Frequencies [Hz] (e.g. :func:`frequency_grid`).
    simple_mesh : bool
        Use the earlier simple mesh model's normal (0, 0, ∓1) at the same point.

    Returns
    -------
    FRFStudy
    """
    freq = np.asarray(freq_hz, dtype=float)
    system = build_linear_system(design, simple_mesh=simple_mesh)
    sets, modal = _figure_sets(design, freq, system=system)
    curves = sets[MESH_FORCE_SET].curves
    fd = np.abs(curves["F_delta"])
    fb = np.abs(curves[AXIAL_BEARING_CURVE])
    phys = system.physical()

    def mesh_force(f: float) -> float:
        return float(abs(frequency_response(phys, [f], modal=modal).mesh_force_per_te[0]))

    def bearing_force(f: float) -> float:
        return float(abs(frequency_response(phys, [f], modal=modal).bearing_force_per_te[2][0]))

    natural = modal.frequencies_hz[1:]
    peaks_hz, peaks = refine_peaks(mesh_force, freq, fd, candidates_hz=natural)
    peaks_b_hz, peaks_b = refine_peaks(bearing_force, freq, fb, candidates_hz=natural)
    return FRFStudy(design_name=design.name, freq_hz=freq, sets=sets,
                    natural_frequencies_hz=modal.frequencies_hz,
                    mesh_force_peaks_hz=peaks_hz, mesh_force_peaks_per_te=peaks,
                    pinion_axial_bearing_force_peaks_hz=peaks_b_hz,
                    pinion_axial_bearing_force_peaks_per_te=peaks_b,
                    notes=grid_notes(freq, modal.frequencies_hz, modal.damping_ratio,
                                     peaks_hz))
