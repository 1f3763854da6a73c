"""Both members' tooth surfaces of a design, ready for the TCA (ToothSurfaces).

Builds, from ``[gearset]``, ``[gear_machine]`` and ``[pinion_machine]``:

* the pitch cone (for the pinion apex H1, assumption T5 of docs/tca.md, and the gear
  blank);
* the Formate gear flank (convex for drive);
* the generated pinion flank (concave for drive);
* the gear blank limits.

Coast (pinion convex flank) needs pinion settings for the inside blade, which Table 1
does not give; asking for it raises DesignError.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..design.spec import (
    GearMachineSettings,
    GearSetBlank,
    GearSetDesign,
    PinionMachineSettings,
)
from ..errors import DesignError
from ..units import MM
from .blank import GearBlank, gear_blank
from .gear_surface import FormateGear, formate_gear
from .pinion_surface import GeneratedPinion, complementary_pinion_settings, generated_pinion
from .pitch_cone import PitchCone, pitch_cone_from_blank, pitch_cone_from_design
from .tables import _require_tables

__all__ = [
    "TCA_TABLES",
    "ToothSurfaces",
    "conjugate_tooth_surfaces",
    "tooth_surfaces",
    "tooth_surfaces_from_tables",
]

#: the design tables the TCA reads
TCA_TABLES = ("gearset", "gear_machine", "pinion_machine")


@dataclass(frozen=True, kw_only=True)
class ToothSurfaces:
    """The contacting flanks of one side and what the TCA needs around them.

    ``side`` "drive" or "coast"; ``blank`` None means no blank limits (self-tests);
    ``offset`` is the hypoid offset E [m].
    """

    side: str
    pinion: GeneratedPinion
    gear: FormateGear
    blank: GearBlank | None
    pitch_cone: PitchCone
    pinion_teeth: int
    gear_teeth: int
    offset: float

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
) -> ToothSurfaces:
    """Tooth surfaces for the TCA from the three design tables it reads.

    Parameters
    ----------
    gearset : GearSetBlank
        The ``[gearset]`` blank data.
    gear_machine : GearMachineSettings
        The ``[gear_machine]`` settings.
    pinion_machine : PinionMachineSettings
        The ``[pinion_machine]`` settings (concave flank).
    side : {"drive"}
        Flank pair; "coast" raises DesignError (Table 1 has no convex-pinion settings).
    cutter_tilt : float, optional
        Overrides ``[pinion_machine] cutter_tilt_rad`` [rad].
    pinion_apex_y : float, optional
        Overrides H1 [m] (default: the pinion pitch apex of the pitch cone).

    Returns
    -------
    ToothSurfaces
        Pinion and gear flanks, gear blank and pitch cone (lengths [m]).
    """
    if side == "coast":
        raise DesignError(
            '[mesh] side = "coast": the TCA needs machine settings for the pinion convex'
            " flank (inside blade), which Table 1 does not give; use source = \"pitch_cone\""
            ' or "explicit" for coast'
        )
    if side != "drive":
        raise DesignError(f"[mesh] side = {side!r}: expected \"drive\" or \"coast\"")
    if gearset.pinion_hand != "left":
        raise DesignError(
            f"[gearset] pinion_hand = {gearset.pinion_hand!r}: the generator chain (Appendix"
            ' A, upper sign of A8) is implemented for a left-hand pinion only (expected "left")'
        )
    pc = pitch_cone_from_blank(gearset, gear_machine.nominal_radius)
    apex = pc.pinion_apex_y if pinion_apex_y is None else pinion_apex_y
    return ToothSurfaces(
        side=side,
        pinion=generated_pinion(pinion_machine, apex, cutter_tilt=cutter_tilt),
        gear=formate_gear(gear_machine, gearset.offset, "convex"),
        blank=gear_blank(gearset, apex_x=pc.gear_apex_x, pitch_angle=pc.gear_pitch_angle),
        pitch_cone=pc,
        pinion_teeth=gearset.pinion_teeth,
        gear_teeth=gearset.gear_teeth,
        offset=gearset.offset,
    )


def tooth_surfaces(
    design: GearSetDesign,
    *,
    side: str = "drive",
    cutter_tilt: float | None = None,
    pinion_apex_y: float | None = None,
    pinion_settings: PinionMachineSettings | None = None,
) -> ToothSurfaces:
    """Tooth surfaces of a design for the TCA.

    Parameters
    ----------
    design : GearSetDesign
        Needs ``[gearset]``, ``[gear_machine]`` and ``[pinion_machine]``.
    side : {"drive"}
        Flank pair; "coast" raises DesignError (Table 1 has no convex-pinion settings).
    cutter_tilt : float, optional
        Overrides ``[pinion_machine] cutter_tilt_rad`` [rad].
    pinion_apex_y : float, optional
        Overrides H1 [m] (default: the pinion pitch apex of the pitch cone, assumption
        T5 of docs/tca.md).
    pinion_settings : PinionMachineSettings, optional
        Replaces ``[pinion_machine]``.

    Returns
    -------
    ToothSurfaces
        Pinion and gear flanks, gear blank and pitch cone (lengths [m]).
    """
    _require_tables(design, TCA_TABLES, user="TCA")
    gearset, gear_machine = design.gearset, design.gear_machine
    settings = design.pinion_machine if pinion_settings is None else pinion_settings
    assert gearset is not None and gear_machine is not None and settings is not None
    return tooth_surfaces_from_tables(gearset, gear_machine, settings, side=side,
                                      cutter_tilt=cutter_tilt, pinion_apex_y=pinion_apex_y)


def conjugate_tooth_surfaces(design: GearSetDesign) -> ToothSurfaces:
    """The gear of a design with its ideal complementary pinion (conjugate self-test).

    The pinion frame origin is the crossing point (H1 = 0); no blank limits apply.

    Parameters
    ----------
    design : GearSetDesign
        Needs ``[gearset]`` and ``[gear_machine]``.

    Returns
    -------
    ToothSurfaces
        The convex gear flank and the conjugate pinion flank, ``blank`` None.
    """
    _require_tables(design, ("gearset", "gear_machine"), user="conjugate surfaces")
    gs, gear_machine = design.gearset, design.gear_machine
    assert gs is not None and gear_machine is not None  # checked above
    gear = formate_gear(gear_machine, gs.offset, "convex")
    settings = complementary_pinion_settings(gear, gs.ratio)
    return ToothSurfaces(
        side="drive",
        pinion=generated_pinion(settings, 0.0),
        gear=gear,
        blank=None,
        pitch_cone=pitch_cone_from_design(design),
        pinion_teeth=gs.pinion_teeth,
        gear_teeth=gs.gear_teeth,
        offset=gs.offset,
    )
