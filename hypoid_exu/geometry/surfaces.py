"""Both members' tooth surfaces of a design, ready for the TCA (ToothSurfaces).

Builds, from ``[gearset]``, ``[gear_machine]`` and ``[pinion_machine]``:

* the pitch cone (for the pinion apex H1 of reading (ii), T5, and the gear blank);
* the Formate gear flank (convex for drive);
* the generated pinion flank (concave for drive);
* the gear blank limits.

Coast (pinion convex flank) needs pinion settings for the inside blade, which Table 1
does not give; asking for it raises DesignError.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..design.spec import GearSetDesign, PinionMachineSettings
from ..errors import DesignError
from ..units import MM
from .blank import GearBlank, gear_blank
from .gear_surface import FormateGear, formate_gear
from .pinion_surface import GeneratedPinion, complementary_pinion_settings, generated_pinion
from .pitch_cone import PitchCone, pitch_cone_from_design

__all__ = ["ToothSurfaces", "tooth_surfaces", "conjugate_tooth_surfaces"]


@dataclass(frozen=True, kw_only=True)
class ToothSurfaces:
    """The contacting flanks of one side and what the TCA needs around them."""

    side: str  # "drive" | "coast"
    pinion: GeneratedPinion
    gear: FormateGear
    blank: GearBlank | None  # None: no blank limits (self-tests)
    pitch_cone: PitchCone
    pinion_teeth: int
    gear_teeth: int
    offset: float  # E [m]

    @property
    def ratio(self) -> float:
        """N2/N1 [-]."""
        return self.gear_teeth / self.pinion_teeth

    def to_dict(self) -> dict[str, Any]:
        return {
            "side": self.side,
            "pinion": self.pinion.to_dict(),
            "gear": self.gear.to_dict(),
            "blank": None if self.blank is None else self.blank.to_dict(),
            "pinion_teeth": self.pinion_teeth,
            "gear_teeth": self.gear_teeth,
            "offset_mm": self.offset / MM,
        }


def _require(design: GearSetDesign) -> None:
    missing = [name for name in ("gearset", "gear_machine", "pinion_machine")
               if getattr(design, name) is None]
    if missing:
        raise DesignError(
            "TCA: the design has no " + ", ".join(f"[{m}]" for m in missing)
            + " table (the TCA needs [gearset], [gear_machine] and [pinion_machine])"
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

    ``cutter_tilt`` [rad] overrides ``[pinion_machine] cutter_tilt_rad``;
    ``pinion_apex_y`` [m] overrides H1 (default: the pinion pitch apex of the pitch cone,
    reading (ii) of T5); ``pinion_settings`` replaces ``[pinion_machine]``.
    """
    _require(design)
    if side == "coast":
        raise DesignError(
            '[mesh] side = "coast": the TCA needs machine settings for the pinion convex'
            " flank (inside blade), which Table 1 does not give; use source = \"pitch_cone\""
            ' or "explicit" for coast'
        )
    if side != "drive":
        raise DesignError(f"[mesh] side = {side!r}: expected \"drive\" or \"coast\"")
    gs = design.gearset
    assert gs is not None and design.gear_machine is not None
    if gs.pinion_hand != "left":
        raise DesignError(
            f"[gearset] pinion_hand = {gs.pinion_hand!r}: the generator chain (Appendix A,"
            ' upper sign of A8) is implemented for a left-hand pinion only (expected "left")'
        )
    pc = pitch_cone_from_design(design)
    settings = design.pinion_machine if pinion_settings is None else pinion_settings
    assert settings is not None
    apex = pc.pinion_apex_y if pinion_apex_y is None else pinion_apex_y
    return ToothSurfaces(
        side=side,
        pinion=generated_pinion(settings, apex, cutter_tilt=cutter_tilt),
        gear=formate_gear(design.gear_machine, gs.offset, "convex"),
        blank=gear_blank(gs, apex_x=pc.gear_apex_x, pitch_angle=pc.gear_pitch_angle),
        pitch_cone=pc,
        pinion_teeth=gs.pinion_teeth,
        gear_teeth=gs.gear_teeth,
        offset=gs.offset,
    )


def conjugate_tooth_surfaces(design: GearSetDesign) -> ToothSurfaces:
    """The gear of a design with its ideal complementary pinion (§7, conjugate self-test).

    The pinion frame origin is the crossing point (H1 = 0); no blank limits apply.
    """
    if design.gearset is None or design.gear_machine is None:
        raise DesignError("conjugate surfaces: the design needs [gearset] and [gear_machine]")
    gs = design.gearset
    gear = formate_gear(design.gear_machine, gs.offset, "convex")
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
