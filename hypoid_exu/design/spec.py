"""Design dataclasses: the validated, SI-unit form of a design file.

Every field that is a design-file key carries a :class:`FileKey` in its metadata: the
TOML key (with the unit in its name), the validator of its admissible values
(:mod:`.validators`) and the factor from the file's unit to SI.  ``__post_init__`` runs
each field's validator once, on the value converted back to the file's units, so a bad
value is reported with its design-file key whether it came from a file (the reader
converts to SI and constructs) or from Python (direct construction,
``dataclasses.replace``).

Units inside: m, kg, rad, N/m, N m/rad, s.  The keys are listed in docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import MISSING, Field, dataclass, field, fields
from typing import Any, ClassVar, Literal, get_args

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..units import DEG, MM, UM
from .validators import (
    Number,
    NumberList,
    Validator,
    Vector3,
    WholeNumber,
    angle,
    assembly_error_deg,
    assembly_error_mm,
    choice,
    contact_exponent,
    finite,
    finite_list,
    fraction,
    is_number,
    nonempty_text,
    nonnegative,
    positive,
    spiral_angle_deg,
    text,
    unit_vec3,
    vec3,
    whole_number,
    whole_number_list,
)

__all__ = [
    "MeshSpec",
    "BodySpec",
    "EngineSpec",
    "LoadSpec",
    "DampingSpec",
    "GearSetBlank",
    "GearMachineSettings",
    "PinionMachineSettings",
    "PinionCoastMachineSettings",
    "AssemblySpec",
    "GeometryDesign",
    "GearSetDesign",
    "FileKey",
    "file_keys",
    "MeshSource",
    "MeshSide",
    "MeshLaw",
    "BlankRule",
    "StiffnessSource",
    "MESH_LAWS",
    "STIFFNESS_SOURCES",
    "BLANK_RULES",
    "DampingModel",
    "PinionHand",
    "MESH_SOURCES",
    "MESH_SIDES",
    "DAMPING_MODELS",
    "PINION_HANDS",
    "OPTIONAL_TABLES",
]

MeshSource = Literal["explicit", "tca", "pitch_cone"]
MeshSide = Literal["drive", "coast"]
DampingModel = Literal["stiffness_proportional", "modal"]
PinionHand = Literal["left", "right"]
MeshLaw = Literal["linear", "contact", "hertz"]  # one entry each in mesh/laws.py
#: what a pair does past the tooth blank: "strict" carries no load there (edge contact is
#: not modelled); "extend" lets the flank surfaces continue (what the unloaded TCA assumes)
BlankRule = Literal["strict", "extend"]
StiffnessSource = Literal["given", "ltca"]

MESH_SOURCES: tuple[str, ...] = get_args(MeshSource)
MESH_SIDES: tuple[str, ...] = get_args(MeshSide)
DAMPING_MODELS: tuple[str, ...] = get_args(DampingModel)
PINION_HANDS: tuple[str, ...] = get_args(PinionHand)
MESH_LAWS: tuple[str, ...] = get_args(MeshLaw)
BLANK_RULES: tuple[str, ...] = get_args(BlankRule)
STIFFNESS_SOURCES: tuple[str, ...] = get_args(StiffnessSource)

#: the tables a dynamics-only design may leave out (TCA and pitch-cone inputs)
OPTIONAL_TABLES = ("gearset", "gear_machine", "pinion_machine")
#: optional tables that only some commands use
_REQUIRABLE_TABLES = (*OPTIONAL_TABLES, "pinion_machine_coast")


def _as_typed(x: float) -> float:
    """``x_file * factor / factor`` may differ from ``x_file`` in the last bit; 15
    significant digits give back the number as it was typed in the file."""
    return float(f"{x:.15g}")


@dataclass(frozen=True)
class FileKey:
    """How one dataclass field is written in the design file.

    Parameters
    ----------
    name : str
        The TOML key; a dimensional key carries its unit in its name (``face_width_mm``).
    check : Validator
        Admissible values, in the file's units.
    factor : float
        SI value = file value * ``factor`` (``MM``, ``DEG``, or 1).
    file_unit : str
        Unit of the value in the file, for messages (``"mm"``, ``"-"``).
    """

    name: str
    check: Validator
    factor: float = 1.0
    file_unit: str = "-"

    def to_si(self, value: Any) -> Any:
        """The value of the file in SI (floats for numbers, a list for a vector).

        A value of the wrong kind is returned unchanged: the dataclass's validator
        reports it with the key.
        """
        if isinstance(self.check, Number) and is_number(value):
            return float(value) * self.factor
        if (isinstance(self.check, Vector3) and isinstance(value, (list, tuple))
                and all(is_number(v) for v in value)):
            return [float(v) * self.factor for v in value]
        if (isinstance(self.check, NumberList) and isinstance(value, (list, tuple))
                and all(is_number(v) for v in value)):
            if isinstance(self.check.element, WholeNumber):
                return tuple(value)  # orders stay whole numbers (checked by the validator)
            return tuple(float(v) * self.factor for v in value)
        return value

    def in_file_units(self, value: Any) -> Any:
        """An SI field value in the file's units as typed (what validators and messages
        see): the inverse of :meth:`to_si`; values of the wrong kind are unchanged."""
        if isinstance(self.check, Number) and is_number(value):
            return self._scalar_in_file_units(value)
        if isinstance(self.check, Vector3):
            items = value.tolist() if isinstance(value, np.ndarray) and value.ndim == 1 else value
            if isinstance(items, (list, tuple)) and all(is_number(v) for v in items):
                return [self._scalar_in_file_units(v) for v in items]
        if isinstance(self.check, NumberList) and isinstance(value, (list, tuple)):
            if isinstance(self.check.element, WholeNumber):
                return list(value)
            return [self._scalar_in_file_units(v) if is_number(v) else v for v in value]
        return value

    def _scalar_in_file_units(self, value: int | float | np.integer | np.floating) -> Any:
        if self.factor == 1.0:
            return value
        return _as_typed(float(value) / self.factor)

    def to_file(self, value: Any) -> Any:
        """An SI field value as written to the file (exact division, no rounding)."""
        if isinstance(value, np.ndarray):
            return [float(v) / self.factor for v in value]
        if isinstance(self.check, NumberList):
            if isinstance(self.check.element, WholeNumber):
                return [int(v) for v in value]
            return [float(v) / self.factor for v in value]
        if isinstance(self.check, WholeNumber) and is_number(value):
            return int(value)
        if isinstance(self.check, Number) and is_number(value):
            return float(value) / self.factor
        return value


def _key(toml: str, check: Validator, factor: float = 1.0, *, file_unit: str = "-",
         default: Any = MISSING) -> Any:
    """A dataclass field that is the design-file key ``toml`` (optional if ``default``)."""
    return field(default=default, metadata={"key": FileKey(toml, check, factor, file_unit)})


def file_keys(cls: Any) -> dict[str, tuple[Field[Any], FileKey]]:
    """TOML key -> (dataclass field, FileKey) of a spec class, in field order."""
    return {f.metadata["key"].name: (f, f.metadata["key"]) for f in fields(cls)
            if "key" in f.metadata}


class _Spec:
    """Shared behaviour of the section dataclasses: validation and the file form."""

    __dataclass_fields__: ClassVar[dict[str, Field[Any]]]
    #: the design-file table, used in messages
    _section: ClassVar[str] = ""

    @property
    def _where(self) -> str:
        return self._section

    def __post_init__(self) -> None:
        self._check_fields()

    def _check_fields(self) -> None:
        """Run each key's validator once; ``None`` (an absent optional key) is skipped."""
        for f, key in file_keys(self).values():
            value = getattr(self, f.name)
            if value is None and f.default is None:
                continue
            key.check(f"[{self._where}] {key.name}", key.in_file_units(value), key.file_unit)

    def to_dict(self) -> dict[str, Any]:
        """Design-file form: TOML keys and units of the file."""
        return {key.name: key.to_file(getattr(self, f.name))
                for f, key in file_keys(self).values()}


def _frozen_vector(value: Any) -> NDArray[np.float64]:
    """A read-only float copy: a frozen design cannot share a caller's mutable array."""
    arr = np.array(value, dtype=float)
    arr.setflags(write=False)
    return arr


def _unit(value: Any) -> NDArray[np.float64]:
    """``value`` scaled to length 1, read-only; a vector already of unit length to
    rounding is kept bit for bit, so that a design written and read back compares equal."""
    n = np.array(value, dtype=float)
    norm = float(np.linalg.norm(n))
    unit = n if abs(norm - 1.0) <= 4e-16 else n / norm
    unit.setflags(write=False)
    return unit


@dataclass(frozen=True, kw_only=True)
class MeshSpec(_Spec):
    """Effective mesh, table ``[mesh]``.

    Attributes
    ----------
    source : {"explicit", "tca", "pitch_cone"}
        Where the mesh point and normal come from (``source``); with ``"tca"`` and
        ``"pitch_cone"`` a later stage computes them.
    stiffness : float
        Mesh stiffness K_m [N/m] (``stiffness_N_per_m``).
    stiffness_source : {"given", "ltca"}
        Where the linear module's mesh stiffness comes from (``stiffness_source``,
        default ``"given"``): ``stiffness`` on the one effective point (the paper's
        K_m hᵀh), or the loaded tooth contact analysis at ``[load] mean_torque_Nm``: the
        cycle-mean sum over the contact cells (eq. 30a); needs ``source = "tca"``.
    point : ndarray, shape (3,), or None
        Effective mesh point P in S_f [m] (``point_mm``); read-only; required for
        ``source = "explicit"``.
    normal : ndarray, shape (3,), or None
        Unit line of action n in S_f [-] (``normal``); read-only, scaled to length 1
        (a value within 1e-3 of unit length is admitted); required for
        ``source = "explicit"``.
    side : {"drive", "coast"}
        Flank pair in contact (``side``).
    law : {"linear", "contact", "hertz"}
        Mesh force law of the time-domain model (``law``, default ``"linear"``): the
        paper's two-sided spring on one effective mesh, or one-sided contact per tooth
        pair and flank, with a power-law spring or Hertzian (docs/nonlinear.md;
        ``hypoid_exu.mesh.laws`` is the registry).
    backlash : float
        Normal backlash B_n [m] (``backlash_um``, default 0), >= 0; contact law only.
    pair_stiffness : float or None
        Stiffness of one tooth pair [N/m] (``pair_stiffness_N_per_m``); None: calibrated
        so that the cycle-mean mesh stiffness at ``[load] mean_torque_Nm`` equals
        ``stiffness``.
    contact_exponent : float
        Exponent e of the contact law F = k_p c^e (``contact_exponent``, default 1), in
        [1, 3].
    blank_rule : {"strict", "extend"}
        Whether a loaded pair carries load past the tooth blank (``blank_rule``, default
        ``"strict"``: no, edge contact is not modelled; ``"extend"``: the flanks continue).
    te_orders : tuple of int
        Mesh orders k >= 1 of a TE given for designs without a TCA table (``te_orders``).
    te_amplitudes : tuple of float
        Their amplitudes along the normal [m] (``te_amplitudes_um``, in µm in the file).
    te_phases : tuple of float
        Their phases [rad] (``te_phases_deg``, in deg in the file; default 0).
    """

    _section = "mesh"
    source: MeshSource = _key("source", choice(MESH_SOURCES), default="explicit")
    stiffness: float = _key("stiffness_N_per_m", positive, file_unit="N/m")
    stiffness_source: StiffnessSource = _key("stiffness_source", choice(STIFFNESS_SOURCES),
                                             default="given")
    point: NDArray[np.float64] | None = _key("point_mm", vec3, MM, file_unit="mm",
                                             default=None)
    normal: NDArray[np.float64] | None = _key("normal", unit_vec3, default=None)
    side: MeshSide = _key("side", choice(MESH_SIDES), default="drive")
    law: MeshLaw = _key("law", choice(MESH_LAWS), default="linear")
    backlash: float = _key("backlash_um", nonnegative, UM, file_unit="um", default=0.0)
    pair_stiffness: float | None = _key("pair_stiffness_N_per_m", positive, file_unit="N/m",
                                        default=None)
    contact_exponent: float = _key("contact_exponent", contact_exponent, default=1.0)
    blank_rule: BlankRule = _key("blank_rule", choice(BLANK_RULES), default="strict")
    te_orders: tuple[int, ...] = _key("te_orders", whole_number_list, default=())
    te_amplitudes: tuple[float, ...] = _key("te_amplitudes_um", finite_list, UM,
                                            file_unit="um", default=())
    te_phases: tuple[float, ...] = _key("te_phases_deg", finite_list, DEG, file_unit="deg",
                                        default=())

    #: keys beyond the paper's mesh (the loaded contact, the time-domain extension),
    #: written only when they differ from the default
    _NONLINEAR_KEYS: ClassVar[tuple[str, ...]] = (
        "stiffness_source", "law", "backlash_um", "pair_stiffness_N_per_m",
        "contact_exponent", "blank_rule", "te_orders", "te_amplitudes_um", "te_phases_deg")

    def __post_init__(self) -> None:
        if self.source == "explicit":
            for name, key in (("point", "point_mm"), ("normal", "normal")):
                if getattr(self, name) is None:
                    raise DesignError(
                        f'[mesh] {key}: missing, required when source = "explicit"')
        self._check_fields()
        self._check_te_lists()
        if self.stiffness_source == "ltca" and self.source != "tca":
            raise DesignError(f'[mesh] stiffness_source = "ltca": needs source = "tca" (the'
                              f" loaded contact is computed from the machine settings), got"
                              f' source = "{self.source}"')
        # Declared fields set once, after validation: `dataclasses.replace` and direct
        # construction hand in any array-like; the frozen, hashable spec must own a
        # read-only float copy, and n is stored at unit length.
        if self.point is not None:
            object.__setattr__(self, "point", _frozen_vector(self.point))
        if self.normal is not None:
            object.__setattr__(self, "normal", _unit(self.normal))

    def _check_te_lists(self) -> None:
        n = len(self.te_orders)
        if n and self.source == "tca":
            raise DesignError('[mesh] te_orders: given with source = "tca", whose TE comes from'
                              " the tooth contact analysis; remove te_orders (and"
                              " te_amplitudes_um, te_phases_deg) or choose source ="
                              ' "explicit" or "pitch_cone"')
        if len(self.te_amplitudes) != n:
            um = [_as_typed(a / UM) for a in self.te_amplitudes]
            raise DesignError(f"[mesh] te_amplitudes_um = {um!r}: expected one amplitude per"
                              f" mesh order in te_orders ({n})")
        if self.te_phases and len(self.te_phases) != n:
            raise DesignError(f"[mesh] te_phases_deg: {len(self.te_phases)} phases, expected"
                              f" one per mesh order in te_orders ({n}) or none")

    @property
    def te_phases_or_zero(self) -> tuple[float, ...]:
        """The TE phases [rad], zeros when none are given."""
        return self.te_phases if self.te_phases else (0.0,) * len(self.te_orders)

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        defaults = {key.name: key.to_file(f.default) for f, key in file_keys(self).values()
                    if key.name in self._NONLINEAR_KEYS}
        for name in self._NONLINEAR_KEYS:
            if out[name] is None or out[name] == defaults[name]:
                del out[name]
        return out

    def _compared(self) -> tuple[Any, ...]:
        """Every declared field, arrays as tuples: equality and hash by value (a new
        field is compared without being listed here)."""
        def value(a: Any) -> Any:
            return tuple(float(x) for x in a) if isinstance(a, np.ndarray) else a

        return tuple(value(getattr(self, f.name)) for f in fields(self) if f.compare)

    def __eq__(self, other: object) -> bool:  # arrays compare by value
        return isinstance(other, MeshSpec) and self._compared() == other._compared()

    def __hash__(self) -> int:
        return hash(self._compared())


@dataclass(frozen=True, kw_only=True)
class BodySpec(_Spec):
    """A gear body with its bearing supports and shaft, table ``[pinion]`` or ``[gear]``.

    Attributes
    ----------
    role : str
        Which body, ``"pinion"`` or ``"gear"``, used in messages (not a design-file key,
        not compared).
    mass : float
        Body mass [kg] (``mass_kg``).
    polar_inertia : float
        Moment of inertia about the body's own axis [kg m^2] (``polar_inertia_kg_m2``).
    transverse_inertia : float
        Moment of inertia about each radial axis [kg m^2] (``transverse_inertia_kg_m2``).
    centroid_axial_offset : float
        Centroid from the foot of P on the body axis, + away from the crossing point [m]
        (``centroid_axial_offset_mm``, default 0).
    axial_stiffness : float
        Bearing support along the axis [N/m] (``axial_stiffness_N_per_m``).
    lateral_stiffness : float
        Bearing support in both radial directions [N/m] (``lateral_stiffness_N_per_m``).
    bending_stiffness : float
        Shaft-bearing tilt stiffness about both radial axes [N m/rad]
        (``bending_stiffness_Nm_per_rad``).
    shaft_torsional_stiffness : float
        Engine-pinion or gear-load shaft [N m/rad]
        (``shaft_torsional_stiffness_Nm_per_rad``).
    """

    role: str = field(default="body", compare=False)
    mass: float = _key("mass_kg", positive, file_unit="kg")
    polar_inertia: float = _key("polar_inertia_kg_m2", positive, file_unit="kg m^2")
    transverse_inertia: float = _key("transverse_inertia_kg_m2", positive,
                                     file_unit="kg m^2")
    centroid_axial_offset: float = _key("centroid_axial_offset_mm", finite, MM,
                                        file_unit="mm", default=0.0)
    axial_stiffness: float = _key("axial_stiffness_N_per_m", positive, file_unit="N/m")
    lateral_stiffness: float = _key("lateral_stiffness_N_per_m", positive, file_unit="N/m")
    bending_stiffness: float = _key("bending_stiffness_Nm_per_rad", positive,
                                    file_unit="N m/rad")
    shaft_torsional_stiffness: float = _key("shaft_torsional_stiffness_Nm_per_rad", positive,
                                            file_unit="N m/rad")

    @property
    def _where(self) -> str:
        return self.role


@dataclass(frozen=True, kw_only=True)
class EngineSpec(_Spec):
    """Driving inertia (engine side of the pinion shaft), table ``[engine]``.

    Attributes
    ----------
    inertia : float
        Engine inertia [kg m^2] (``inertia_kg_m2``).
    """

    _section = "engine"
    inertia: float = _key("inertia_kg_m2", positive, file_unit="kg m^2")


@dataclass(frozen=True, kw_only=True)
class LoadSpec(_Spec):
    """Driven inertia (load side of the gear shaft) and mean torque, table ``[load]``.

    Attributes
    ----------
    inertia : float
        Load inertia [kg m^2] (``inertia_kg_m2``).
    mean_torque : float
        Mean load torque [N m] (``mean_torque_Nm``, default 0), >= 0.
    """

    _section = "load"
    inertia: float = _key("inertia_kg_m2", positive, file_unit="kg m^2")
    mean_torque: float = _key("mean_torque_Nm", nonnegative, file_unit="N m", default=0.0)


@dataclass(frozen=True, kw_only=True)
class DampingSpec(_Spec):
    """Damping model, table ``[damping]``.

    Attributes
    ----------
    model : {"stiffness_proportional", "modal"}
        ``c = beta * k`` on every spring, or one modal damping ratio (``model``).
    beta : float
        Stiffness-proportional factor beta [s] (``beta_s``, default 0), >= 0.
    ratio : float
        Modal damping ratio xi of every elastic mode [-] (``ratio``, default 0), in [0, 1).
    """

    _section = "damping"
    model: DampingModel = _key("model", choice(DAMPING_MODELS),
                               default="stiffness_proportional")
    beta: float = _key("beta_s", nonnegative, file_unit="s", default=0.0)
    ratio: float = _key("ratio", fraction, default=0.0)


@dataclass(frozen=True, kw_only=True)
class GearSetBlank(_Spec):
    """Blank data of Table 1, table ``[gearset]``.

    Attributes
    ----------
    pinion_teeth, gear_teeth : int
        Tooth numbers N1, N2 [-] (``pinion_teeth``, ``gear_teeth``), >= 1.
    face_width : float
        Gear face width [m] (``face_width_mm``).
    offset : float
        Hypoid offset E [m] (``offset_mm``); the gear axis is at (0, 0, +E) in S_f.
    mean_cone_distance : float
        Gear mean cone distance [m] (``mean_cone_distance_mm``).
    gear_face_angle, gear_root_angle : float
        Gear face and root cone angles [rad] (``gear_face_angle_rad``,
        ``gear_root_angle_rad``).
    gear_addendum, gear_dedendum : float
        Gear addendum and dedendum [m] (``gear_addendum_mm``, ``gear_dedendum_mm``).
    pinion_hand : {"left", "right"}
        Hand of spiral of the pinion (``pinion_hand``, default ``"left"``).
    pinion_mean_spiral_angle : float
        Pinion mean spiral angle beta1 [rad] (``pinion_mean_spiral_angle_deg``, in deg in
        the file, default 46 deg), in the open range
        :data:`~.validators.SPIRAL_ANGLE_RANGE_DEG`, (0, 80) deg.
    """

    _section = "gearset"
    pinion_teeth: int = _key("pinion_teeth", whole_number)
    gear_teeth: int = _key("gear_teeth", whole_number)
    face_width: float = _key("face_width_mm", positive, MM, file_unit="mm")
    offset: float = _key("offset_mm", finite, MM, file_unit="mm")
    mean_cone_distance: float = _key("mean_cone_distance_mm", positive, MM, file_unit="mm")
    gear_face_angle: float = _key("gear_face_angle_rad", angle, file_unit="rad")
    gear_root_angle: float = _key("gear_root_angle_rad", angle, file_unit="rad")
    gear_addendum: float = _key("gear_addendum_mm", positive, MM, file_unit="mm")
    gear_dedendum: float = _key("gear_dedendum_mm", positive, MM, file_unit="mm")
    pinion_hand: PinionHand = _key("pinion_hand", choice(PINION_HANDS), default="left")
    pinion_mean_spiral_angle: float = _key("pinion_mean_spiral_angle_deg", spiral_angle_deg,
                                           DEG, file_unit="deg", default=46.0 * DEG)

    @property
    def ratio(self) -> float:
        """Gear ratio N2/N1 [-]."""
        return self.gear_teeth / self.pinion_teeth


@dataclass(frozen=True, kw_only=True)
class GearMachineSettings(_Spec):
    """Formate gear machine and cutter settings of Table 1, table ``[gear_machine]``.

    Attributes
    ----------
    machine_root_angle : float
        Machine root angle [rad] (``machine_root_angle_rad``).
    machine_center_to_back : float
        Machine center to back [m] (``machine_center_to_back_mm``).
    horizontal_setting, vertical_setting : float
        Cutter center horizontal and vertical settings [m] (``horizontal_setting_mm``,
        ``vertical_setting_mm``).
    blade_angle : float
        Cutter blade angle [rad] (``blade_angle_rad``).
    nominal_radius : float
        Cutter nominal radius [m] (``nominal_radius_mm``).
    point_width : float
        Cutter point width [m] (``point_width_mm``).
    """

    _section = "gear_machine"
    machine_root_angle: float = _key("machine_root_angle_rad", angle, file_unit="rad")
    machine_center_to_back: float = _key("machine_center_to_back_mm", finite, MM,
                                         file_unit="mm")
    horizontal_setting: float = _key("horizontal_setting_mm", finite, MM, file_unit="mm")
    vertical_setting: float = _key("vertical_setting_mm", finite, MM, file_unit="mm")
    blade_angle: float = _key("blade_angle_rad", angle, file_unit="rad")
    nominal_radius: float = _key("nominal_radius_mm", positive, MM, file_unit="mm")
    point_width: float = _key("point_width_mm", positive, MM, file_unit="mm")


@dataclass(frozen=True, kw_only=True)
class PinionMachineSettings(_Spec):
    """Generated pinion machine and cutter settings of Table 1, table ``[pinion_machine]``.

    Attributes
    ----------
    blade_angle : float
        Cutter blade angle [rad] (``blade_angle_rad``).
    machine_root_angle : float
        Machine root angle [rad] (``machine_root_angle_rad``).
    machine_center_to_back : float
        Machine center to back [m] (``machine_center_to_back_mm``).
    point_radius : float
        Cutter point radius [m] (``point_radius_mm``).
    basic_swivel_angle : float
        Basic swivel angle [rad] (``basic_swivel_angle_rad``).
    radial_setting : float
        Radial setting [m] (``radial_setting_mm``).
    basic_cradle_angle : float
        Basic cradle angle [rad] (``basic_cradle_angle_rad``).
    blank_offset : float
        Blank offset [m] (``blank_offset_mm``).
    sliding_base : float
        Sliding base [m] (``sliding_base_mm``).
    ratio_of_roll : float
        Ratio of roll [-] (``ratio_of_roll``).
    cutter_tilt : float
        Cutter tilt [rad] (``cutter_tilt_rad``, default 0; not in Table 1).
    """

    _section = "pinion_machine"
    blade_angle: float = _key("blade_angle_rad", angle, file_unit="rad")
    machine_root_angle: float = _key("machine_root_angle_rad", angle, file_unit="rad")
    machine_center_to_back: float = _key("machine_center_to_back_mm", finite, MM,
                                         file_unit="mm")
    point_radius: float = _key("point_radius_mm", positive, MM, file_unit="mm")
    basic_swivel_angle: float = _key("basic_swivel_angle_rad", angle, file_unit="rad")
    radial_setting: float = _key("radial_setting_mm", positive, MM, file_unit="mm")
    basic_cradle_angle: float = _key("basic_cradle_angle_rad", angle, file_unit="rad")
    blank_offset: float = _key("blank_offset_mm", finite, MM, file_unit="mm")
    sliding_base: float = _key("sliding_base_mm", finite, MM, file_unit="mm")
    ratio_of_roll: float = _key("ratio_of_roll", positive)
    cutter_tilt: float = _key("cutter_tilt_rad", angle, file_unit="rad", default=0.0)


@dataclass(frozen=True, kw_only=True)
class PinionCoastMachineSettings(PinionMachineSettings):
    """Settings of the pinion convex (coast) flank, table ``[pinion_machine_coast]``.

    The keys of ``[pinion_machine]``; optional.  Without them the coast flank is the
    exact conjugate of the gear's concave flank (docs/nonlinear.md).
    """

    _section = "pinion_machine_coast"


@dataclass(frozen=True, kw_only=True)
class AssemblySpec(_Spec):
    """Assembly (mounting) errors, table ``[assembly]``; every key optional, default 0.

    In S_f (docs/tca.md, "Assembly errors"); positive ΔP and ΔG move a member out of
    mesh, as in Gleason's V-H practice.

    Attributes
    ----------
    offset_error : float
        ΔE [m] (``offset_error_mm``): the gear axis at z_f = E + ΔE.
    pinion_axial_error : float
        ΔP [m] (``pinion_axial_error_mm``): the pinion moved along its axis, +y_f (away
        from the crossing point, out of mesh).
    gear_axial_error : float
        ΔG [m] (``gear_axial_error_mm``): the gear moved along its axis, out of mesh
        (−x_f, toward the gear's back).
    shaft_angle_error : float
        ΔΣ [rad] (``shaft_angle_error_deg``): the gear axis turned about +z_f through
        the gear crossing point.
    """

    _section = "assembly"
    offset_error: float = _key("offset_error_mm", assembly_error_mm, MM, file_unit="mm",
                               default=0.0)
    pinion_axial_error: float = _key("pinion_axial_error_mm", assembly_error_mm, MM,
                                     file_unit="mm", default=0.0)
    gear_axial_error: float = _key("gear_axial_error_mm", assembly_error_mm, MM,
                                   file_unit="mm", default=0.0)
    shaft_angle_error: float = _key("shaft_angle_error_deg", assembly_error_deg, DEG,
                                    file_unit="deg", default=0.0)

    @property
    def is_zero(self) -> bool:
        """True if every error is 0 (the nominal assembly, bit for bit)."""
        return (self.offset_error == 0.0 and self.pinion_axial_error == 0.0
                and self.gear_axial_error == 0.0 and self.shaft_angle_error == 0.0)

    def nonzero_keys(self) -> list[str]:
        """The design-file keys of the errors that are not 0, with their values."""
        return [f"{key.name} = {key.in_file_units(getattr(self, f.name))!r}"
                for f, key in file_keys(self).values() if getattr(self, f.name) != 0.0]


def _listing(items: list[str]) -> str:
    """``"a"``, ``"a and b"``, ``"a, b and c"``."""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


@dataclass(frozen=True, kw_only=True)
class GeometryDesign:
    """The tooth geometry of a design: what the pitch cone and the TCA read.

    A design file with only ``name``, ``[gearset]`` and ``[gear_machine]`` (and
    ``[pinion_machine]`` for the TCA) is read as this by
    :func:`~hypoid_exu.design.load_geometry`; a complete design (:class:`GearSetDesign`)
    is one too.

    Attributes
    ----------
    name : str
        Design name, non-empty (shown in reports and JSON ``design``).
    source : str
        Where the data come from (may be empty).
    gearset : GearSetBlank or None
        Blank data ``[gearset]``; None for a dynamics-only design.
    gear_machine : GearMachineSettings or None
        Gear machine settings ``[gear_machine]``.
    pinion_machine : PinionMachineSettings or None
        Pinion machine settings ``[pinion_machine]``.
    pinion_machine_coast : PinionCoastMachineSettings or None
        Pinion convex-flank settings ``[pinion_machine_coast]`` (coast flank).
    mesh : MeshSpec or None
        Effective mesh ``[mesh]``; only its ``side`` matters here (None: drive).
    assembly : AssemblySpec or None
        Assembly errors ``[assembly]`` (None: none).
    """

    name: str
    source: str = ""
    gearset: GearSetBlank | None = None
    gear_machine: GearMachineSettings | None = None
    pinion_machine: PinionMachineSettings | None = None
    pinion_machine_coast: PinionCoastMachineSettings | None = None
    mesh: MeshSpec | None = None
    assembly: AssemblySpec | None = None

    def __post_init__(self) -> None:
        nonempty_text("name", self.name)
        text("source", self.source)

    @property
    def side(self) -> MeshSide:
        """Flank pair of the design, ``[mesh] side`` (``"drive"`` without a mesh)."""
        return "drive" if self.mesh is None else self.mesh.side

    def require_tables(self, *names: str, purpose: str = "TCA") -> None:
        """Raise DesignError unless the design has each of the optional tables ``names``.

        Parameters
        ----------
        *names : str
            Tables out of ``"gearset"``, ``"gear_machine"``, ``"pinion_machine"``,
            ``"pinion_machine_coast"``.
        purpose : str
            What needs them, e.g. ``"TCA"``; it starts the message:
            ``TCA: the design has no [pinion_machine] table (the TCA needs [gearset],
            [gear_machine] and [pinion_machine])``.

        Raises
        ------
        DesignError
            One of the tables is absent (None).
        ValueError
            ``names`` is empty or names no optional table.
        """
        unknown = [n for n in names if n not in _REQUIRABLE_TABLES]
        if not names or unknown:
            raise ValueError(f"require_tables: {names=}, expected names out of"
                             f" {_REQUIRABLE_TABLES}")
        missing = [n for n in names if getattr(self, n) is None]
        if missing:
            raise DesignError(
                f"{purpose}: the design has no " + ", ".join(f"[{m}]" for m in missing)
                + f" table (the {purpose} needs {_listing([f'[{n}]' for n in names])})"
            )


@dataclass(frozen=True, kw_only=True)
class GearSetDesign(GeometryDesign):
    """A complete design: mesh, bodies, drive-line inertias, damping and (optionally) the
    blank data and machine settings that the TCA and pitch-cone stages need.

    Attributes
    ----------
    name : str
        Design name, non-empty (shown in reports and JSON ``design``).
    source : str
        Where the data come from (may be empty).
    mesh : MeshSpec
        Effective mesh ``[mesh]``.
    pinion, gear : BodySpec
        The gear bodies ``[pinion]``, ``[gear]``.
    engine : EngineSpec
        Driving inertia ``[engine]``.
    load : LoadSpec
        Driven inertia and mean torque ``[load]``.
    damping : DampingSpec
        Damping model ``[damping]``.
    gearset : GearSetBlank or None
        Blank data ``[gearset]``; None for a dynamics-only design.
    gear_machine : GearMachineSettings or None
        Gear machine settings ``[gear_machine]``.
    pinion_machine : PinionMachineSettings or None
        Pinion machine settings ``[pinion_machine]``.
    pinion_machine_coast : PinionCoastMachineSettings or None
        Pinion convex-flank settings ``[pinion_machine_coast]`` (coast flank).
    assembly : AssemblySpec or None
        Assembly errors ``[assembly]`` (None: none).
    offset : float
        Hypoid offset E [m] (``[gearset] offset_mm``); the gear axis is at (0, 0, +E) in
        S_f.  Equal to ``gearset.offset`` when a full ``[gearset]`` is given.
    """

    mesh: MeshSpec
    pinion: BodySpec
    gear: BodySpec
    engine: EngineSpec
    load: LoadSpec
    damping: DampingSpec = field(default_factory=DampingSpec)
    offset: float

    def __post_init__(self) -> None:
        super().__post_init__()
        self._check_offset()
        self._check_tables_for_mesh_source()
        if self.mesh.stiffness_source == "ltca" and not self.load.mean_torque > 0.0:
            raise DesignError(f'[mesh] stiffness_source = "ltca": needs [load] mean_torque_Nm'
                              f" > 0 (the torque of the loaded contact), got"
                              f" {self.load.mean_torque:g}")

    @property
    def side(self) -> MeshSide:
        """Flank pair of the design, ``[mesh] side``."""
        return self.mesh.side

    def _check_offset(self) -> None:
        if self.gearset is None:
            key = file_keys(GearSetBlank)["offset_mm"][1]
            key.check("[gearset] offset_mm", key.in_file_units(self.offset), key.file_unit)
        elif self.offset != self.gearset.offset:
            raise DesignError(f"offset = {self.offset!r} [m]: expected the [gearset] offset_mm"
                              f" in m ({self.gearset.offset!r}), the offset is given once")

    def _check_tables_for_mesh_source(self) -> None:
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
