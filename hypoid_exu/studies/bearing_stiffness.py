"""Bearing stiffness against the critical modes: how the modes of Table 4 move when one
body's radial bearing stiffness is scaled.

The paper's supports are one spring per direction (Table 3): ``lateral_stiffness`` [N/m]
holds each body in both radial directions (x, z).  This study multiplies that of the
pinion or of the gear by each scale and follows, with the linear module only (a modal
analysis per scale, milliseconds), the modes that are critical at scale 1 — the five of
largest modal index T_r, modes 2, 4, 8, 12 and 14 of Table 4 for the baseline.  Modes are
followed by their number in ascending order, as Table 4 numbers them: adding stiffness
(a positive semi-definite K) to a system of fixed mass raises no eigenvalue less than
another (Courant-Fischer), so the r-th natural frequency does not fall as the scale
grows.  For each followed mode the study gives the frequency, T_r and the share of its
strain energy in the scaled body's translation supports (Fig. 5's group), which says how
much the mode feels the bearing: d ln f_r / d ln k = ½ × the share of the scaled
springs (first-order perturbation).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.modal import critical_modes, modal_analysis
from ..linear.system import build_linear_system
from ..progress import Progress, report
from ..results import Axes, Result
from .params import StudyParam

__all__ = ["BearingStiffnessCase", "BearingStiffnessStudy", "bearing_stiffness_study",
           "BEARINGS", "DEFAULT_SCALES", "BEARING_STIFFNESS_PARAMS"]

#: the bodies whose radial bearing stiffness can be scaled
BEARINGS = ("pinion", "gear")
#: stiffness scales of the default study [-]: a quarter to four times the design's
DEFAULT_SCALES = (0.25, 0.5, 1.0, 2.0, 4.0)


@dataclass(frozen=True, kw_only=True)
class BearingStiffnessCase:
    """The followed modes at one stiffness scale.

    Parameters
    ----------
    scale : float
        Factor on the bearing's radial stiffness [-].
    radial_stiffness : float
        The scaled radial stiffness [N/m].
    frequencies_hz : numpy.ndarray
        Natural frequencies of the followed modes [Hz] (order of
        :attr:`BearingStiffnessStudy.modes`).
    modal_index : numpy.ndarray
        Their modal index T_r [-].
    bearing_energy : numpy.ndarray
        Their strain-energy share in the scaled body's translation supports [-].
    critical_modes : tuple of int
        The critical class at this scale (largest T_r), 1-based.
    """

    scale: float
    radial_stiffness: float
    frequencies_hz: NDArray[np.float64]
    modal_index: NDArray[np.float64]
    bearing_energy: NDArray[np.float64]
    critical_modes: tuple[int, ...]


@dataclass(frozen=True, kw_only=True)
class BearingStiffnessStudy(Result):
    """A radial bearing stiffness scaled: the followed modes at each scale.

    Parameters
    ----------
    design_name : str
        Name of the design.
    bearing : str
        ``"pinion"`` or ``"gear"``.
    reference_stiffness : float
        The design's radial stiffness of that bearing [N/m] (scale 1).
    modes : tuple of int
        Followed modes: the critical class of the design, 1-based, ascending.
    cases : tuple of BearingStiffnessCase
        One per scale, in the order given.
    """

    design_name: str
    bearing: str
    reference_stiffness: float
    modes: tuple[int, ...]
    cases: tuple[BearingStiffnessCase, ...]

    @property
    def scales(self) -> NDArray[np.float64]:
        """The scales [-]."""
        return np.array([c.scale for c in self.cases])

    def frequency_table(self) -> NDArray[np.float64]:
        """(n_scales, n_modes) natural frequencies of the followed modes [Hz]."""
        return np.array([c.frequencies_hz for c in self.cases])

    def to_dict(self) -> dict[str, Any]:
        """The ``hypoid-exu study bearing-stiffness --json`` object."""
        return {
            "design": self.design_name, "study": "bearing_stiffness",
            "bearing": self.bearing,
            "reference_radial_stiffness_N_per_m": self.reference_stiffness,
            "modes": list(self.modes),
            "cases": [{"scale": c.scale, "radial_stiffness_N_per_m": c.radial_stiffness,
                       "frequencies_hz": c.frequencies_hz.tolist(),
                       "modal_index": c.modal_index.tolist(),
                       "bearing_energy": c.bearing_energy.tolist(),
                       "critical_modes": list(c.critical_modes)} for c in self.cases],
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """The followed modes' frequencies against the stiffness scale."""
        from ..plotting.results import plot_bearing_stiffness

        return plot_bearing_stiffness(self, ax=ax)


def _scales(scales: Sequence[float]) -> list[float]:
    out = [float(s) for s in scales]
    if not out or any(not (math.isfinite(s) and s > 0.0) for s in out):
        raise DesignError(f"scales={list(scales)!r}: expected finite factors > 0 [-]")
    if len(set(out)) != len(out):
        raise DesignError(f"scales={list(scales)!r}: a factor is given twice")
    return out


def bearing_stiffness_study(design: GearSetDesign, *, bearing: str = "pinion",
                            scales: Sequence[float] = DEFAULT_SCALES,
                            progress: Progress | None = None) -> BearingStiffnessStudy:
    """Scale one body's radial bearing stiffness and follow the critical modes.

    Parameters
    ----------
    design : GearSetDesign
        The design (its ``[pinion]`` or ``[gear]`` ``lateral_stiffness_N_per_m`` is
        scaled).
    bearing : str
        ``"pinion"`` or ``"gear"``.
    scales : sequence of float
        Factors on the radial stiffness [-], each > 0, each once.
    progress : callable, optional
        Called with the share of the scales done (:mod:`hypoid_exu.progress`).

    Returns
    -------
    BearingStiffnessStudy
    """
    if bearing not in BEARINGS:
        raise DesignError(f"bearing={bearing!r}: expected one of {', '.join(BEARINGS)}")
    factors = _scales(scales)
    body = getattr(design, bearing)
    group = f"{bearing}_translation"  # its supports' strain-energy group (Fig. 5)
    modes = critical_modes(modal_analysis(build_linear_system(design)))
    order = np.array(modes) - 1
    cases = []
    for i, s in enumerate(factors):
        report(progress, i / len(factors))
        k = body.lateral_stiffness * s
        scaled = replace(design, **{bearing: replace(body, lateral_stiffness=k)})
        modal = modal_analysis(build_linear_system(scaled))
        g = modal.energy_groups.index(group)
        cases.append(BearingStiffnessCase(
            scale=s, radial_stiffness=k, frequencies_hz=modal.frequencies_hz[order],
            modal_index=modal.modal_index[order],
            bearing_energy=modal.strain_energy[order, g],
            critical_modes=critical_modes(modal)))
    report(progress, 1.0)
    return BearingStiffnessStudy(design_name=design.name, bearing=bearing,
                                 reference_stiffness=body.lateral_stiffness, modes=modes,
                                 cases=tuple(cases))


#: the parameters of the study (the study registry, :mod:`.registry`)
BEARING_STIFFNESS_PARAMS = (
    StudyParam(name="bearing", flag="--bearing", unit="", default="pinion", kind="choice",
               choices=BEARINGS, help="the body whose radial bearing stiffness is scaled"),
    StudyParam(name="scales", flag="--scales", unit="", default=DEFAULT_SCALES, kind="list",
               low=0.0, metavar="S,S,...", help="factors on its radial stiffness [-]"),
)
