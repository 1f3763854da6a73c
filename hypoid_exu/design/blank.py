"""The blank data of a gear set (Table 1 of Cheng & Lim 2001), table ``[gearset]``.

Units inside: m, rad.  The keys are listed in docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

from ..units import DEG, MM
from .file_key import _key, _Spec
from .validators import angle, choice, finite, positive, spiral_angle_deg, whole_number

__all__ = ["GearSetBlank", "PinionHand", "PINION_HANDS"]

PinionHand = Literal["left", "right"]

PINION_HANDS: tuple[str, ...] = get_args(PinionHand)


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
