"""The tooth geometry of a design: the tables the pitch cone and the TCA read."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import DesignError
from .assembly import AssemblySpec
from .blank import GearSetBlank
from .machine_settings import (
    GearMachineSettings,
    PinionCoastMachineSettings,
    PinionMachineSettings,
)
from .mesh_spec import MeshSide, MeshSpec
from .validators import nonempty_text, text

__all__ = ["GeometryDesign", "OPTIONAL_TABLES"]

#: the tables a dynamics-only design may leave out (TCA and pitch-cone inputs)
OPTIONAL_TABLES = ("gearset", "gear_machine", "pinion_machine")
#: optional tables that only some commands use
_REQUIRABLE_TABLES = (*OPTIONAL_TABLES, "pinion_machine_coast")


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
