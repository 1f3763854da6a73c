"""Design dataclasses: the validated, SI-unit form of a design file.

Every field carries metadata naming its TOML key (with the unit in the key name), the
factor from that unit to SI and the admissible range.  One generic validator
(:func:`check_field`) serves both the TOML reader and direct construction from Python, so
a bad value is reported the same way whichever door it came through.

Units inside: m, kg, rad, N/m, N·m/rad, s.  See ``docs/design-file.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..units import DEG, MM

__all__ = [
    "MeshSpec",
    "BodySpec",
    "EngineSpec",
    "LoadSpec",
    "DampingSpec",
    "GearSetBlank",
    "GearMachineSettings",
    "PinionMachineSettings",
    "GearSetDesign",
    "check_field",
    "MESH_SOURCES",
    "MESH_SIDES",
    "DAMPING_MODELS",
]

MESH_SOURCES = ("explicit", "tca", "pitch_cone")
MESH_SIDES = ("drive", "coast")
DAMPING_MODELS = ("stiffness_proportional", "modal")
HANDS = ("left", "right")

_UNIT_TOL = 1e-3  # |n| may differ from 1 by this much (design-file.md)


def _f(toml: str, kind: str, factor: float = 1.0, *, default: Any = None, unit: str = "-",
       optional: bool = False):
    """Field with its TOML key, kind of check, unit factor and optional default.

    ``optional=True``: the field may be absent (default None).
    """
    meta = {"toml": toml, "kind": kind, "factor": factor, "unit": unit}
    if optional:
        return field(default=None, metadata={**meta, "has_default": True})
    if default is None:
        return field(metadata=meta)
    if isinstance(default, (list, np.ndarray)):
        return field(default_factory=lambda: np.array(default, float), metadata=meta)
    return field(default=default, metadata={**meta, "has_default": True})


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, bool
    )


def check_field(where: str, key: str, kind: str, value: Any) -> Any:
    """Validate one value; return it normalised (float, int, array) or raise DesignError.

    ``where`` and ``key`` name the place in the message, e.g. ``[pinion] mass_kg``.
    """
    label = f"[{where}] {key}" if where else key

    def fail(expected: str) -> DesignError:
        return DesignError(f"{label} = {value!r}: expected {expected}")

    if kind in ("str",):
        if not isinstance(value, str) or not value:
            raise fail("a non-empty string")
        return value
    if kind.startswith("choice:"):
        options = kind.split(":", 1)[1].split("|")
        if value not in options:
            raise fail("one of " + ", ".join(f'"{o}"' for o in options))
        return value
    if kind == "int_positive":
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise fail("a whole number >= 1")
        return int(value)
    if kind in ("vec3", "unit_vec3"):
        if isinstance(value, np.ndarray):
            seq = list(value.ravel()) if value.shape == (3,) else None
        elif isinstance(value, (list, tuple)):
            seq = list(value)
        else:
            seq = None
        if seq is None or len(seq) != 3 or not all(_is_number(v) for v in seq):
            raise fail("a list of 3 numbers")
        arr = np.array(seq, dtype=float)
        if not np.all(np.isfinite(arr)):
            raise fail("3 finite numbers")
        if kind == "unit_vec3":
            norm = float(np.linalg.norm(arr))
            if abs(norm - 1.0) > _UNIT_TOL:
                raise DesignError(
                    f"{label} = {seq!r}: expected a unit vector (|n| within {_UNIT_TOL} of 1),"
                    f" got |n| = {norm:.6f}"
                )
        return arr
    # scalar kinds
    if not _is_number(value):
        raise fail("a number")
    x = float(value)
    if not math.isfinite(x):
        raise fail("a finite number")
    if kind == "positive" and not x > 0.0:
        raise fail("a finite number > 0")
    if kind == "nonnegative" and not x >= 0.0:
        raise fail("a finite number >= 0")
    if kind == "fraction" and not (0.0 <= x < 1.0):
        raise fail("a number in [0, 1)")
    if kind == "angle" and not abs(x) < 2.0 * math.pi:
        raise fail("an angle in radians, |value| < 2*pi")
    if kind == "spiral_deg" and not 0.0 <= x < 90.0:
        raise fail("a spiral angle in degrees in [0, 90)")
    return x


class _Validated:
    """Mixin: validate every field from its metadata after construction."""

    _section = ""

    def __post_init__(self) -> None:
        section = getattr(self, "role", self._section)
        for f in fields(self):  # type: ignore[arg-type]
            meta = f.metadata
            if "kind" not in meta:
                continue
            value = getattr(self, f.name)
            kind = meta["kind"]
            factor = meta["factor"]
            if kind == "vec3" and isinstance(value, (np.ndarray, list, tuple)):
                try:
                    shown = [float(v) / factor for v in np.asarray(value, float).ravel()]
                except (TypeError, ValueError):
                    shown = value
                check_field(section, meta["toml"], kind, shown)
                checked = np.array(value, dtype=float)
            elif kind in ("positive", "nonnegative", "finite", "fraction", "angle",
                          "spiral_deg"):
                shown = value / factor if _is_number(value) else value
                check_field(section, meta["toml"], kind, shown)
                checked = float(value)
            else:
                checked = check_field(section, meta["toml"], kind, value)
            if isinstance(checked, np.ndarray):
                checked.setflags(write=False)
            object.__setattr__(self, f.name, checked)

    def to_dict(self) -> dict[str, Any]:
        """Design-file form: TOML keys and units of the file."""
        out: dict[str, Any] = {}
        for f in fields(self):  # type: ignore[arg-type]
            meta = f.metadata
            if "toml" not in meta:
                continue
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                out[meta["toml"]] = [float(v) / meta["factor"] for v in value]
            elif isinstance(value, float):
                out[meta["toml"]] = value / meta["factor"]
            else:
                out[meta["toml"]] = value
        return out


@dataclass(frozen=True, kw_only=True)
class MeshSpec(_Validated):
    """Effective mesh: where it comes from, and (explicit source) point and normal in S_f."""

    _section = "mesh"
    source: str = _f("source", "choice:" + "|".join(MESH_SOURCES), default="explicit")
    stiffness: float = _f("stiffness_N_per_m", "positive", unit="N/m")  # K_m [N/m]
    #: [m] in S_f; required for source = "explicit", ignored otherwise
    point: NDArray[np.float64] | None = _f("point_mm", "vec3", MM, unit="m", optional=True)
    #: [-] unit line of action; required for source = "explicit"
    normal: NDArray[np.float64] | None = _f("normal", "unit_vec3", optional=True)
    side: str = _f("side", "choice:" + "|".join(MESH_SIDES), default="drive")

    def __post_init__(self) -> None:
        if self.source != "explicit" and (self.point is None or self.normal is None):
            # point/normal are produced by the TCA or pitch-cone stage; skip their checks
            for name in ("source", "stiffness", "side"):
                f = next(x for x in fields(self) if x.name == name)
                check_field(self._section, f.metadata["toml"], f.metadata["kind"],
                            getattr(self, name))
            return
        if self.point is None or self.normal is None:
            missing = "point_mm" if self.point is None else "normal"
            raise DesignError(f"[mesh] {missing}: missing, required when source = \"explicit\"")
        super().__post_init__()
        n = np.asarray(self.normal, float)
        norm = float(np.linalg.norm(n))
        # normalise; a vector that is already unit to rounding is kept bit for bit, so
        # that a design written and read back compares equal
        unit = n.copy() if abs(norm - 1.0) <= 4e-16 else n / norm
        unit.setflags(write=False)
        object.__setattr__(self, "normal", unit)

    def _key(self) -> tuple:
        vec = lambda a: None if a is None else tuple(float(x) for x in a)  # noqa: E731
        return (self.source, vec(self.point), vec(self.normal), self.stiffness, self.side)

    def __eq__(self, other: object) -> bool:  # arrays compare by value
        return isinstance(other, MeshSpec) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


@dataclass(frozen=True, kw_only=True)
class BodySpec(_Validated):
    """A gear body (pinion or gear) with its bearing supports and shaft."""

    _section = "body"
    #: which body, used in messages: "pinion" or "gear" (not a design-file key)
    role: str = field(default="body", compare=False)
    mass: float = _f("mass_kg", "positive", unit="kg")
    polar_inertia: float = _f("polar_inertia_kg_m2", "positive", unit="kg m^2")
    transverse_inertia: float = _f("transverse_inertia_kg_m2", "positive", unit="kg m^2")
    centroid_axial_offset: float = _f(
        "centroid_axial_offset_mm", "finite", MM, default=0.0, unit="m"
    )
    axial_stiffness: float = _f("axial_stiffness_N_per_m", "positive", unit="N/m")
    lateral_stiffness: float = _f("lateral_stiffness_N_per_m", "positive", unit="N/m")
    bending_stiffness: float = _f("bending_stiffness_Nm_per_rad", "positive", unit="N m/rad")
    shaft_torsional_stiffness: float = _f(
        "shaft_torsional_stiffness_Nm_per_rad", "positive", unit="N m/rad"
    )


@dataclass(frozen=True, kw_only=True)
class EngineSpec(_Validated):
    """Driving inertia (engine side of the pinion shaft)."""

    _section = "engine"
    inertia: float = _f("inertia_kg_m2", "positive", unit="kg m^2")


@dataclass(frozen=True, kw_only=True)
class LoadSpec(_Validated):
    """Driven inertia (load side of the gear shaft) and the mean transmitted torque."""

    _section = "load"
    inertia: float = _f("inertia_kg_m2", "positive", unit="kg m^2")
    mean_torque: float = _f("mean_torque_Nm", "nonnegative", default=0.0, unit="N m")


@dataclass(frozen=True, kw_only=True)
class DampingSpec(_Validated):
    """Damping model: ``stiffness_proportional`` (c = beta*k) or ``modal`` (constant ratio)."""

    _section = "damping"
    model: str = _f("model", "choice:" + "|".join(DAMPING_MODELS), default="stiffness_proportional")
    beta: float = _f("beta_s", "nonnegative", default=0.0, unit="s")
    ratio: float = _f("ratio", "fraction", default=0.0)


@dataclass(frozen=True, kw_only=True)
class GearSetBlank(_Validated):
    """Table 1 blank data (lengths [m], angles [rad])."""

    _section = "gearset"
    pinion_teeth: int = _f("pinion_teeth", "int_positive")
    gear_teeth: int = _f("gear_teeth", "int_positive")
    face_width: float = _f("face_width_mm", "positive", MM, unit="m")
    offset: float = _f("offset_mm", "finite", MM, unit="m")
    mean_cone_distance: float = _f("mean_cone_distance_mm", "positive", MM, unit="m")
    gear_face_angle: float = _f("gear_face_angle_rad", "angle", unit="rad")
    gear_root_angle: float = _f("gear_root_angle_rad", "angle", unit="rad")
    gear_addendum: float = _f("gear_addendum_mm", "positive", MM, unit="m")
    gear_dedendum: float = _f("gear_dedendum_mm", "positive", MM, unit="m")
    pinion_hand: str = _f("pinion_hand", "choice:left|right", default="left")
    pinion_mean_spiral_angle: float = _f(
        "pinion_mean_spiral_angle_deg", "spiral_deg", DEG, default=46.0 * DEG, unit="rad"
    )

    @property
    def ratio(self) -> float:
        """Gear ratio N2/N1 [-]."""
        return self.gear_teeth / self.pinion_teeth


@dataclass(frozen=True, kw_only=True)
class GearMachineSettings(_Validated):
    """Table 1, Formate gear machine and cutter settings (lengths [m], angles [rad])."""

    _section = "gear_machine"
    machine_root_angle: float = _f("machine_root_angle_rad", "angle", unit="rad")
    machine_center_to_back: float = _f("machine_center_to_back_mm", "finite", MM, unit="m")
    horizontal_setting: float = _f("horizontal_setting_mm", "finite", MM, unit="m")
    vertical_setting: float = _f("vertical_setting_mm", "finite", MM, unit="m")
    blade_angle: float = _f("blade_angle_rad", "angle", unit="rad")
    nominal_radius: float = _f("nominal_radius_mm", "positive", MM, unit="m")
    point_width: float = _f("point_width_mm", "positive", MM, unit="m")


@dataclass(frozen=True, kw_only=True)
class PinionMachineSettings(_Validated):
    """Table 1, generated pinion machine and cutter settings (lengths [m], angles [rad])."""

    _section = "pinion_machine"
    blade_angle: float = _f("blade_angle_rad", "angle", unit="rad")
    machine_root_angle: float = _f("machine_root_angle_rad", "angle", unit="rad")
    machine_center_to_back: float = _f("machine_center_to_back_mm", "finite", MM, unit="m")
    point_radius: float = _f("point_radius_mm", "positive", MM, unit="m")
    basic_swivel_angle: float = _f("basic_swivel_angle_rad", "angle", unit="rad")
    radial_setting: float = _f("radial_setting_mm", "positive", MM, unit="m")
    basic_cradle_angle: float = _f("basic_cradle_angle_rad", "angle", unit="rad")
    blank_offset: float = _f("blank_offset_mm", "finite", MM, unit="m")
    sliding_base: float = _f("sliding_base_mm", "finite", MM, unit="m")
    ratio_of_roll: float = _f("ratio_of_roll", "positive")
    cutter_tilt: float = _f("cutter_tilt_rad", "angle", default=0.0, unit="rad")


@dataclass(frozen=True, kw_only=True)
class GearSetDesign:
    """A complete design: mesh, bodies, drive-line inertias, damping and (optionally) the
    blank data and machine settings that the TCA and pitch-cone stages need."""

    name: str
    source: str = ""
    mesh: MeshSpec
    pinion: BodySpec
    gear: BodySpec
    engine: EngineSpec
    load: LoadSpec
    damping: DampingSpec = field(default_factory=lambda: DampingSpec())
    gearset: GearSetBlank | None = None
    gear_machine: GearMachineSettings | None = None
    pinion_machine: PinionMachineSettings | None = None
    #: offset E [m] used by the dynamics when no [gearset] table is present
    offset: float | None = None

    def __post_init__(self) -> None:
        check_field("", "name", "str", self.name)
        if self.gearset is None and self.offset is None:
            raise DesignError("[gearset] offset_mm: missing, the dynamic model needs the offset E")
        if self.offset is None:
            object.__setattr__(self, "offset", self.gearset.offset)  # type: ignore[union-attr]
        if self.mesh.source == "tca" and (self.gear_machine is None or self.pinion_machine is None
                                          or self.gearset is None):
            raise DesignError(
                '[mesh] source = "tca": needs the [gearset], [gear_machine] and'
                " [pinion_machine] tables"
            )
        if self.mesh.source == "pitch_cone" and (self.gearset is None or self.gear_machine is None):
            raise DesignError(
                '[mesh] source = "pitch_cone": needs the [gearset] table and the gear cutter'
                " radius from [gear_machine]"
            )

    @property
    def offset_m(self) -> float:
        """Hypoid offset E [m] (pinion below the gear axis for E > 0)."""
        return float(self.offset)  # type: ignore[arg-type]
