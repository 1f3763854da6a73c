"""V-H check: what each assembly error does to the contact and to the critical modes.

For each error of ``[assembly]`` (ΔE, ΔP, ΔG, ΔΣ; docs/tca.md, "Assembly errors") the
design is run at ± one small step around its own errors and every quantity is
differenced centrally, then given per unit error (0.01 mm, 0.01 deg):

* the contact pattern's centroid (toe -> heel and root -> top, % of the tooth) and the
  direction of the path of contact on the projection (:mod:`hypoid_exu.tca.pattern`);
* the unloaded TE peak-to-peak (extended flanks, and under the blank rule), and the
  contact ratio: pair 0's on-tooth roll range over one pitch;
* the backlash: the gear's free rotation between its drive and coast contacts, pinion
  held.  The drive part is exact (the TCA's gear roll at the nominal mean pinion roll);
  the coast part is the rigid-body separation at the coast contact to first order (the
  coast TCA where ``[pinion_machine_coast]`` is given, else the pitch-cone coast point
  and normal); given in arcsec of gear rotation and in µm along the drive normal;
* the TCA mean point and normal that the dynamics use, and through them the natural
  frequencies of the critical modes of the linear model (the Table 4 class: the five
  largest modal indices T_r of the nominal design, :func:`~hypoid_exu.linear.critical_modes`);
  only for a complete design (with bodies).

Steps: 0.025 mm for the lengths and 0.01 deg for the shaft angle (the contact moves
~2 mm per step: large against the gap grid's 1 mm along the long axis, small against
the tooth).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import AssemblySpec, GearSetDesign, GeometryDesign
from ..errors import DesignError
from ..geometry.assembly import member_placement
from ..geometry.mesh_point import MeshPoint
from ..geometry.pitch_point import pitch_cone_from_design
from ..progress import Progress, report, span
from ..results import Axes, Result
from ..tca.api import run_tca
from ..tca.pattern import PAINT_THICKNESS, ContactPattern, contact_pattern
from ..tca.result import TCAResult
from ..units import ARCSEC, DEG, MM, UM

__all__ = ["ERRORS", "AssemblySensitivity", "SensitivityRow", "assembly_sensitivity"]

#: (AssemblySpec field, design-file key, step [SI], unit of the "per" value [SI], unit)
ERRORS: tuple[tuple[str, str, float, float, str], ...] = (
    ("offset_error", "offset_error_mm", 0.025 * MM, 0.01 * MM, "0.01 mm"),
    ("pinion_axial_error", "pinion_axial_error_mm", 0.025 * MM, 0.01 * MM, "0.01 mm"),
    ("gear_axial_error", "gear_axial_error_mm", 0.025 * MM, 0.01 * MM, "0.01 mm"),
    ("shaft_angle_error", "shaft_angle_error_deg", 0.01 * DEG, 0.01 * DEG, "0.01 deg"),
)


@dataclass(frozen=True, kw_only=True)
class _State:
    """What one run at one set of errors gives (SI)."""

    tca: TCAResult
    pattern: ContactPattern
    backlash: float  # gear rotation from the nominal state [rad], + = more backlash
    critical_hz: NDArray[np.float64] | None


@dataclass(frozen=True, kw_only=True)
class SensitivityRow:
    """Changes per unit error (``per``, e.g. 0.01 mm) of one assembly error.

    Attributes
    ----------
    key : str
        Design-file key of the error.
    step : float
        Finite-difference step, ± around the design's value [m or rad].
    per : str
        The unit error the values are given for ("0.01 mm", "0.01 deg").
    centroid : tuple of float
        Shift of the pattern centroid (toe -> heel, root -> top) [%].
    bias : float
        Change of the path direction on the projection [rad].
    te_peak_to_peak, te_peak_to_peak_strict : float or None
        Change of the unloaded TE p-p, extended flanks / blank rule [rad].
    contact_ratio : float
        Change of pair 0's on-tooth roll range per pitch [-].
    backlash : float
        Change of the backlash as gear rotation [rad]; ``backlash_normal`` the same
        along the drive normal [m].
    mesh_point : ndarray, shape (3,)
        Change of the TCA mean point [m].
    normal_angle : float
        Angle the TCA mean normal turns by [rad].
    critical_hz : ndarray or None
        Change of each critical mode's natural frequency [Hz] (None without bodies).
    """

    key: str
    step: float
    per: str
    centroid: tuple[float, float]
    bias: float
    te_peak_to_peak: float
    te_peak_to_peak_strict: float | None
    contact_ratio: float
    backlash: float
    backlash_normal: float
    mesh_point: NDArray[np.float64]
    normal_angle: float
    critical_hz: NDArray[np.float64] | None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (per ``per``: %, deg, arcsec, µm, mm, Hz)."""
        return {
            "key": self.key, "per": self.per, "step": self.step,
            "centroid_toe_heel_percent": self.centroid[0],
            "centroid_root_top_percent": self.centroid[1],
            "path_direction_deg": self.bias / DEG,
            "te_peak_to_peak_arcsec": self.te_peak_to_peak / ARCSEC,
            "te_peak_to_peak_strict_arcsec": (None if self.te_peak_to_peak_strict is None
                                              else self.te_peak_to_peak_strict / ARCSEC),
            "contact_ratio": self.contact_ratio,
            "backlash_arcsec": self.backlash / ARCSEC,
            "backlash_normal_um": self.backlash_normal / UM,
            "mesh_point_mm": [float(v) / MM for v in self.mesh_point],
            "mesh_normal_angle_deg": self.normal_angle / DEG,
            "critical_mode_hz": (None if self.critical_hz is None
                                 else [float(v) for v in self.critical_hz]),
        }


@dataclass(frozen=True, kw_only=True)
class AssemblySensitivity(Result):
    """The V-H table: one :class:`SensitivityRow` per assembly error, and the base.

    Attributes
    ----------
    design_name, side : str
        The design and flank pair.
    paint : float
        Paint layer of the patterns [m].
    rows : tuple of SensitivityRow
        ΔE, ΔP, ΔG, ΔΣ in this order (those asked for).
    base_centroid : tuple of float
        Pattern centroid of the design as given [%].
    base_contact_ratio : float
        Pair 0's on-tooth range per pitch [-].
    critical_modes : tuple of int
        1-based numbers of the critical modes (empty without bodies).
    base_critical_hz : ndarray or None
        Their natural frequencies [Hz].
    """

    design_name: str
    side: str
    paint: float
    rows: tuple[SensitivityRow, ...]
    base_centroid: tuple[float, float]
    base_contact_ratio: float
    critical_modes: tuple[int, ...]
    base_critical_hz: NDArray[np.float64] | None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "design": self.design_name, "side": self.side, "paint_um": self.paint / UM,
            "method": "central differences at ± step around the design's errors",
            "base": {
                "centroid_toe_heel_percent": self.base_centroid[0],
                "centroid_root_top_percent": self.base_centroid[1],
                "contact_ratio": self.base_contact_ratio,
                "critical_modes": list(self.critical_modes),
                "critical_mode_hz": (None if self.base_critical_hz is None
                                     else [float(v) for v in self.base_critical_hz]),
            },
            "rows": [r.to_dict() for r in self.rows],
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """Pattern centroid shift per unit of each error."""
        from ..plotting.results import plot_assembly_sensitivity

        return plot_assembly_sensitivity(self, ax=ax)


def _contact_ratio(res: TCAResult) -> float:
    """Pair 0's on-tooth roll range through the mean position over one pitch [-]."""
    span_ = next(((lo, hi) for lo, hi in res.on_tooth_intervals if lo <= 0.0 <= hi), (0.0, 0.0))
    return (span_[1] - span_[0]) / res.pitch


def _gear_roll_at(res: TCAResult, pinion_roll: float) -> float:
    """Pair 0's gear roll [rad] at an absolute pinion roll (linear on the march: the
    error is ~1e-8 rad on the 0.5 deg steps)."""
    rolls = res.marched_roll + res.mean_pinion_roll
    return float(np.interp(pinion_roll, rolls, [c.gear_roll for c in res.marched]))


def _lever(point: NDArray[np.float64], normal: NDArray[np.float64], axis: NDArray[np.float64],
           origin: NDArray[np.float64]) -> float:
    """|n · (a2 × (r − c2))| [m/rad]."""
    return abs(float(normal @ np.cross(axis, point - origin)))


def _coast_separation(design: GeometryDesign, nominal_offset: float,
                      errors: AssemblySpec) -> float:
    """First-order opening of the coast flanks [m] under the errors, at the coast contact,
    divided by its gear lever: a gear rotation [rad]."""
    if design.pinion_machine_coast is not None:
        c = run_tca(replace(design, assembly=None), side="coast").mean
        point, normal = np.array(c.point), np.array(c.normal)
    else:
        pc = pitch_cone_from_design(design)
        point, normal = np.array(pc.point), np.array(pc.normal("coast"))
    place = member_placement(errors, nominal_offset)
    origin = np.array([0.0, 0.0, nominal_offset])
    lever = _lever(point, normal, np.array([1.0, 0.0, 0.0]), origin)
    if place is None:
        return 0.0
    moved_gear = point + (place.gear_origin - origin)
    if place.gear_turn is not None:
        moved_gear = place.gear_turn @ (point - origin) + place.gear_origin
    d_gear = moved_gear - point
    d_pinion = np.array([0.0, place.pinion_shift, 0.0])
    return float(normal @ (d_gear - d_pinion)) / lever


def _critical_hz(design: GearSetDesign, res: TCAResult, modes: tuple[int, ...]
                 ) -> NDArray[np.float64]:
    from ..linear import build_linear_system, modal_analysis

    point = MeshPoint.from_values(res.mean.point, res.mean.normal)
    modal = modal_analysis(build_linear_system(design, mesh_point=point))
    return np.array([modal.omega[m - 1] / (2.0 * math.pi) for m in modes])


def _state(design: GeometryDesign, nominal: TCAResult, paint: float, side: str,
           modes: tuple[int, ...], progress: Progress | None) -> _State:
    res = run_tca(design, side=side)
    pattern = contact_pattern(design, paint=paint, side=side, progress=progress)
    gs = design.gearset
    assert gs is not None  # the TCA ran
    errors = design.assembly or AssemblySpec()
    # drive flank: the gear roll of the contact at the nominal mean pinion roll (a gear
    # that lags opens the drive flank), plus the coast flank to first order
    drive = -(_gear_roll_at(res, nominal.mean_pinion_roll) - nominal.mean_gear_roll)
    coast = _coast_separation(design, gs.offset, errors)
    critical = (_critical_hz(design, res, modes) if isinstance(design, GearSetDesign)
                and modes else None)
    return _State(tca=res, pattern=pattern, backlash=drive + coast, critical_hz=critical)


def _row(field: str, key: str, step: float, per: float, unit: str, plus: _State,
         minus: _State, lever: float) -> SensitivityRow:
    scale = per / (2.0 * step)

    def diff(a: float, b: float) -> float:
        return (a - b) * scale

    strict = None
    if plus.tca.te_peak_to_peak_strict is not None and \
            minus.tca.te_peak_to_peak_strict is not None:
        strict = diff(plus.tca.te_peak_to_peak_strict, minus.tca.te_peak_to_peak_strict)
    n_plus, n_minus = plus.tca.mean.normal, minus.tca.mean.normal
    angle = math.atan2(float(np.linalg.norm(np.cross(n_plus, n_minus))),
                       float(n_plus @ n_minus)) * scale
    backlash = diff(plus.backlash, minus.backlash)
    critical = None
    if plus.critical_hz is not None and minus.critical_hz is not None:
        critical = (plus.critical_hz - minus.critical_hz) * scale
    return SensitivityRow(
        key=key, step=step, per=unit,
        centroid=(diff(plus.pattern.centroid[0], minus.pattern.centroid[0]),
                  diff(plus.pattern.centroid[1], minus.pattern.centroid[1])),
        bias=diff(plus.pattern.bias, minus.pattern.bias),
        te_peak_to_peak=diff(plus.tca.te_peak_to_peak, minus.tca.te_peak_to_peak),
        te_peak_to_peak_strict=strict,
        contact_ratio=diff(_contact_ratio(plus.tca), _contact_ratio(minus.tca)),
        backlash=backlash, backlash_normal=backlash * lever,
        mesh_point=(plus.tca.mean.point - minus.tca.mean.point) * scale,
        normal_angle=angle, critical_hz=critical)


def assembly_sensitivity(design: GeometryDesign, *, paint: float = PAINT_THICKNESS,
                         side: str | None = None, keys: tuple[str, ...] | None = None,
                         progress: Progress | None = None) -> AssemblySensitivity:
    """The V-H table of a design: per unit error, what each assembly error changes.

    Parameters
    ----------
    design : GeometryDesign
        As for :func:`~hypoid_exu.tca.run_tca`; its own ``[assembly]`` errors are the
        point the differences are taken around.  The critical modes need a complete
        :class:`GearSetDesign`.
    paint : float
        Paint layer of the patterns [m].
    side : {"drive", "coast"}, optional
        Flank pair, default ``[mesh] side``.
    keys : tuple of str, optional
        Design-file keys of the errors to difference (default all four, in the order of
        :data:`ERRORS`).
    progress : callable, optional
        Called with the fraction done (two TCA and pattern runs per error).

    Returns
    -------
    AssemblySensitivity
        One row per error (ΔE, ΔP, ΔG, ΔΣ).

    Raises
    ------
    ContactError, ConvergenceError
        If a step pushes the contact off the tooth (the message names the key).
    """
    known = [e[1] for e in ERRORS]
    chosen = [e for e in ERRORS if keys is None or e[1] in keys]
    unknown = [k for k in keys or () if k not in known]
    if unknown or not chosen:
        raise DesignError(f"assembly_sensitivity: keys={keys!r}, expected some of {known}")
    side = design.side if side is None else side
    nominal = run_tca(design, side=side)
    base_pattern = contact_pattern(design, paint=paint, side=side,
                                   progress=span(progress, 0.0, 0.1))
    modes: tuple[int, ...] = ()
    base_hz = None
    if isinstance(design, GearSetDesign):
        from ..linear import build_linear_system, critical_modes, modal_analysis

        point = MeshPoint.from_values(nominal.mean.point, nominal.mean.normal)
        modes = critical_modes(modal_analysis(build_linear_system(design, mesh_point=point)))
        base_hz = _critical_hz(design, nominal, modes)
    lever = _lever(nominal.mean.point, nominal.mean.normal, np.array([1.0, 0.0, 0.0]),
                   np.array([0.0, 0.0, design.gearset.offset if design.gearset else 0.0]))
    own = design.assembly or AssemblySpec()
    rows = []
    runs = 2 * len(chosen)
    for i, (field, key, step, per, unit) in enumerate(chosen):
        states = []
        for j, sign in enumerate((1.0, -1.0)):
            errors = replace(own, **{field: getattr(own, field) + sign * step})
            k = 2 * i + j
            part = span(progress, 0.1 + 0.9 * k / runs, 0.1 + 0.9 * (k + 1) / runs)
            states.append(_state(replace(design, assembly=errors), nominal, paint, side,
                                 modes, part))
        rows.append(_row(field, key, step, per, unit, states[0], states[1], lever))
    report(progress, 1.0)
    return AssemblySensitivity(
        design_name=design.name, side=side, paint=paint, rows=tuple(rows),
        base_centroid=base_pattern.centroid, base_contact_ratio=_contact_ratio(nominal),
        critical_modes=modes, base_critical_hz=base_hz)
