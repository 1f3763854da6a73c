"""Both members' tooth surfaces of a design, ready for the TCA (ToothSurfaces).

Builds, from ``[gearset]``, ``[gear_machine]`` and ``[pinion_machine]``:

* the pitch cone (for the pinion apex H1, assumption T5 of docs/tca.md, and the gear
  blank);
* the Formate gear flank (convex for drive, concave for coast);
* the generated pinion flank (concave for drive, convex for coast);
* the gear blank limits.

The two flanks of a side are those of one gear slot (``SIDE_FLANKS``).  Coast needs
pinion settings for the convex flank (inside blade), which Table 1 does not give: they
are passed as ``pinion_settings``; without them, asking for coast raises DesignError.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ..design.spec import (
    AssemblySpec,
    GearMachineSettings,
    GearSetBlank,
    GeometryDesign,
    PinionMachineSettings,
)
from ..errors import DesignError
from ..units import MM
from .assembly import MemberPlacement, member_placement
from .blank import GearBlank, gear_blank
from .cone_geometry import PitchCone
from .gear_surface import FormateGear, formate_gear
from .pinion_surface import (
    GeneratedPinion,
    complementary_pinion_settings,
    generated_pinion,
    mating_pinion_flank,
)
from .pitch_point import pitch_cone_from_blank, pitch_cone_from_design
from .tables import _require_tables

__all__ = [
    "SIDES",
    "SIDE_FLANKS",
    "TCA_TABLES",
    "ToothSurfaces",
    "conjugate_tooth_surfaces",
    "pinion_settings_of_side",
    "tooth_surfaces",
    "tooth_surfaces_from_tables",
]

#: the design tables the TCA reads
TCA_TABLES = ("gearset", "gear_machine", "pinion_machine")

#: the flank pairs of the TCA
SIDES = ("drive", "coast")

#: (pinion flank, gear flank) of each side, in one gear slot: drive = outside blade of
#: the pinion cutter against the inside blades of the gear cutter, coast the other pair
SIDE_FLANKS = {"drive": ("concave", "convex"), "coast": ("convex", "concave")}


def _check_side(side: str) -> None:
    if side not in SIDES:
        raise DesignError(f"[mesh] side = {side!r}: expected \"drive\" or \"coast\"")


@dataclass(frozen=True, kw_only=True)
class ToothSurfaces:
    """The contacting flanks of one side and what the TCA needs around them.

    ``side`` "drive" (pinion concave against gear convex) or "coast" (pinion convex
    against gear concave); ``blank`` None means no blank limits (self-tests); ``offset``
    is the z_f of the gear axis [m], E + ΔE; ``placement`` the other assembly errors
    (None: the nominal assembly; ΔP is already in the pinion's ``apex_y``).
    """

    side: str
    pinion: GeneratedPinion
    gear: FormateGear
    blank: GearBlank | None
    pitch_cone: PitchCone
    pinion_teeth: int
    gear_teeth: int
    offset: float
    placement: MemberPlacement | None = None

    def __post_init__(self) -> None:
        _check_side(self.side)
        flanks = (self.pinion.flank, self.gear.flank)
        if flanks != SIDE_FLANKS[self.side]:
            raise DesignError(
                f"ToothSurfaces: side={self.side!r} meshes the flanks (pinion, gear) ="
                f" {SIDE_FLANKS[self.side]}, got {flanks}"
            )

    @property
    def ratio(self) -> float:
        """N2/N1 [-]."""
        return self.gear_teeth / self.pinion_teeth

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, rad)."""
        return {
            "side": self.side,
            "pinion": self.pinion.to_dict(),
            "gear": self.gear.to_dict(),
            "blank": None if self.blank is None else self.blank.to_dict(),
            "pinion_teeth": self.pinion_teeth,
            "gear_teeth": self.gear_teeth,
            "offset_mm": self.offset / MM,
        }


def tooth_surfaces_from_tables(
    gearset: GearSetBlank,
    gear_machine: GearMachineSettings,
    pinion_machine: PinionMachineSettings,
    *,
    side: str = "drive",
    cutter_tilt: float | None = None,
    pinion_apex_y: float | None = None,
    assembly: AssemblySpec | None = None,
) -> ToothSurfaces:
    """Tooth surfaces for the TCA from the three design tables it reads.

    Parameters
    ----------
    gearset : GearSetBlank
        The ``[gearset]`` blank data.
    gear_machine : GearMachineSettings
        The ``[gear_machine]`` settings.
    pinion_machine : PinionMachineSettings
        The settings of the pinion flank of ``side``: ``[pinion_machine]`` (concave
        flank) for drive, the convex-flank settings for coast.
    side : {"drive", "coast"}
        Flank pair: drive = pinion concave / gear convex, coast = pinion convex / gear
        concave (the outside blade of the same gear slot).
    cutter_tilt : float, optional
        Overrides the ``cutter_tilt`` of ``pinion_machine`` [rad].
    pinion_apex_y : float, optional
        Overrides H1 [m] (default: the pinion pitch apex of the pitch cone).
    assembly : AssemblySpec, optional
        Assembly errors (:mod:`.assembly`): ΔP shifts the pinion frame, ΔE the gear
        axis, ΔG and ΔΣ go to ``placement``; None or all 0 gives the nominal assembly.

    Returns
    -------
    ToothSurfaces
        Pinion and gear flanks, gear blank and pitch cone (lengths [m]).
    """
    _check_side(side)
    pinion_flank, gear_flank = SIDE_FLANKS[side]
    if gearset.pinion_hand != "left":
        raise DesignError(
            f"[gearset] pinion_hand = {gearset.pinion_hand!r}: the generator chain (Appendix"
            ' A, upper sign of A8) is implemented for a left-hand pinion only (expected "left")'
        )
    pc = pitch_cone_from_blank(gearset, gear_machine.nominal_radius)
    apex = pc.pinion_apex_y if pinion_apex_y is None else pinion_apex_y
    blank = gear_blank(gearset, apex_x=pc.gear_apex_x, pitch_angle=pc.gear_pitch_angle)
    offset = gearset.offset
    placement = member_placement(assembly, gearset.offset)
    if placement is not None:  # the nominal assembly stays exactly as it was
        apex, offset = apex + placement.pinion_shift, placement.offset
        blank = replace(blank, placement=placement)
    return ToothSurfaces(
        side=side,
        pinion=generated_pinion(pinion_machine, apex, cutter_tilt=cutter_tilt,
                                flank=pinion_flank),
        gear=formate_gear(gear_machine, offset, gear_flank),
        blank=blank,
        pitch_cone=pc,
        pinion_teeth=gearset.pinion_teeth,
        gear_teeth=gearset.gear_teeth,
        offset=offset,
        placement=placement,
    )


def tooth_surfaces(
    design: GeometryDesign,
    *,
    side: str = "drive",
    cutter_tilt: float | None = None,
    pinion_apex_y: float | None = None,
    pinion_settings: PinionMachineSettings | None = None,
) -> ToothSurfaces:
    """Tooth surfaces of a design for the TCA.

    Parameters
    ----------
    design : GeometryDesign
        Needs ``[gearset]``, ``[gear_machine]`` and, for drive without
        ``pinion_settings``, ``[pinion_machine]``.
    side : {"drive", "coast"}
        Flank pair (drive = pinion concave / gear convex, coast = pinion convex / gear
        concave).
    cutter_tilt : float, optional
        Overrides the cutter tilt of the pinion settings [rad].
    pinion_apex_y : float, optional
        Overrides H1 [m] (default: the pinion pitch apex of the pitch cone, assumption
        T5 of docs/tca.md).
    pinion_settings : PinionMachineSettings, optional
        The settings of the pinion flank of ``side``.  For drive it replaces
        ``[pinion_machine]``; coast needs it (the convex-flank settings, inside blade),
        since the design has no table for them.

    Returns
    -------
    ToothSurfaces
        Pinion and gear flanks, gear blank and pitch cone (lengths [m]).

    Raises
    ------
    DesignError
        If a table is missing, the side is unknown, or coast has no pinion settings.
    """
    _check_side(side)
    # coast reads its pinion settings from the caller, drive from [pinion_machine]
    _require_tables(design, TCA_TABLES if side == "drive" else TCA_TABLES[:2], user="TCA")
    gearset, gear_machine = design.gearset, design.gear_machine
    settings = pinion_settings_of_side(design, side, pinion_settings)
    assert gearset is not None and gear_machine is not None
    return tooth_surfaces_from_tables(gearset, gear_machine, settings, side=side,
                                      cutter_tilt=cutter_tilt, pinion_apex_y=pinion_apex_y,
                                      assembly=design.assembly)


def pinion_settings_of_side(design: GeometryDesign, side: str,
                            pinion_settings: PinionMachineSettings | None = None
                            ) -> PinionMachineSettings:
    """The pinion machine settings of one side of a design.

    Parameters
    ----------
    design : GeometryDesign
        The design.
    side : {"drive", "coast"}
        Flank pair.
    pinion_settings : PinionMachineSettings, optional
        Explicit settings of that side's pinion flank; returned as given.

    Returns
    -------
    PinionMachineSettings
        ``pinion_settings`` if given, else ``[pinion_machine]`` for drive and
        ``[pinion_machine_coast]`` for coast.

    Raises
    ------
    DesignError
        If the side is unknown, or coast has no settings (the design has no table for
        the convex flank) or drive has no ``[pinion_machine]``.
    """
    _check_side(side)
    if pinion_settings is not None:
        return pinion_settings
    if side == "coast":
        if design.pinion_machine_coast is not None:
            return design.pinion_machine_coast
        raise DesignError(
            '[mesh] side = "coast": the TCA needs machine settings for the pinion convex'
            " flank (inside blade), which Table 1 does not give: add a"
            " [pinion_machine_coast] table (or pass them as pinion_settings), or use"
            ' source = "pitch_cone" or "explicit" for coast'
        )
    if design.pinion_machine is None:
        _require_tables(design, TCA_TABLES, user="TCA")
    assert design.pinion_machine is not None
    return design.pinion_machine


def conjugate_tooth_surfaces(design: GeometryDesign, *, side: str = "drive",
                             blade_shift: float = 0.0) -> ToothSurfaces:
    """The gear of a design with its ideal complementary pinion (conjugate self-test).

    The pinion frame origin is the crossing point (H1 = 0); no blank limits apply.

    Parameters
    ----------
    design : GeometryDesign
        Needs ``[gearset]`` and ``[gear_machine]``.
    side : {"drive", "coast"}
        Drive: the convex gear flank and its concave mate; coast: the concave gear
        flank and its convex mate.
    blade_shift : float
        Where the pinion cutter tip sits on the gear blade [m]
        (:func:`~.pinion_surface.complementary_pinion_settings`); the surfaces do not
        depend on it, only the pinion blade parameter u1 does.

    Returns
    -------
    ToothSurfaces
        The gear flank and the conjugate pinion flank, ``blank`` None.
    """
    _check_side(side)
    _require_tables(design, ("gearset", "gear_machine"), user="conjugate surfaces")
    gs, gear_machine = design.gearset, design.gear_machine
    assert gs is not None and gear_machine is not None  # checked above
    gear = formate_gear(gear_machine, gs.offset, SIDE_FLANKS[side][1])
    settings = complementary_pinion_settings(gear, gs.ratio, blade_shift=blade_shift)
    return ToothSurfaces(
        side=side,
        pinion=generated_pinion(settings, 0.0, flank=mating_pinion_flank(gear.flank)),
        gear=gear,
        blank=None,
        pitch_cone=pitch_cone_from_design(design),
        pinion_teeth=gs.pinion_teeth,
        gear_teeth=gs.gear_teeth,
        offset=gs.offset,
    )
