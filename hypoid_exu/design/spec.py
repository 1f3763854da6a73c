"""Design dataclasses: the validated, SI-unit form of a design file.

The complete design, :class:`GearSetDesign`, is defined here; its tables live in modules
of their own and are re-exported from here: the key declarations (:mod:`.file_key`), the
mesh (:mod:`.mesh_spec`), the bodies, drive line and damping (:mod:`.dynamics`), the blank
(:mod:`.blank`), the machine settings (:mod:`.machine_settings`), the assembly errors
(:mod:`.assembly`) and the tooth geometry of a design (:mod:`.geometry_design`).

Units inside: m, kg, rad, N/m, N m/rad, s.  The keys are listed in docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import DesignError
from .assembly import AssemblySpec
from .blank import PINION_HANDS, GearSetBlank, PinionHand
from .dynamics import DAMPING_MODELS, BodySpec, DampingModel, DampingSpec, EngineSpec, LoadSpec
from .file_key import FileKey, file_keys
from .file_key import _Spec as _Spec  # the base of every table, for code that lists them
from .geometry_design import OPTIONAL_TABLES, GeometryDesign
from .machine_settings import (
    GearMachineSettings,
    PinionCoastMachineSettings,
    PinionMachineSettings,
)
from .mesh_spec import (
    BLANK_RULES,
    MESH_LAWS,
    MESH_SIDES,
    MESH_SOURCES,
    STIFFNESS_SOURCES,
    BlankRule,
    MeshLaw,
    MeshSide,
    MeshSource,
    MeshSpec,
    StiffnessSource,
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
