"""The Formate (non-generated) gear: its tooth flanks are the cutter cones.

A spread-blade face-mill cutter cuts both sides of a slot at once: the inside blades
(point radius R_n − W/2) cut the **convex** flank (drive side), the outside blades
(R_n + W/2) the **concave** flank (coast side).  Because the gear is not generated, each
flank is the cutter cone itself, placed by the gear machine settings (assumptions T3,
T7–T9 of docs/tca.md):

    r_2(u2, θ2) = M_2m2 · M_m2t2 · r_t2(u2, θ2),   n_2 = L_2m2 · n_t2(θ2)

u2 [m] runs along the blade from the cutter tip (gear root) toward the gear tip; θ2
[rad] is the cutter angle.  n_2 points out of the gear material (into the pinion).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearMachineSettings
from ..errors import DesignError
from ..units import MM
from .arrays import read_only
from .frames import gear_to_fixed

__all__ = ["GEAR_FLANKS", "FormateGear", "formate_gear"]

#: gear flanks: convex (inside blade, drive) and concave (outside blade, coast)
GEAR_FLANKS = ("convex", "concave")


@dataclass(frozen=True, kw_only=True)
class FormateGear:
    """One flank of a Formate gear as a cone in the gear frame S_2.

    ``rotation``/``translation``: cutter frame S_t2 -> S_2 [-], [m] (float arrays of
    shape (3, 3) and (3,); :func:`formate_gear` makes them read-only); ``point_radius``
    [m] cutter point radius of the blade; ``blade_angle`` [rad]; ``offset`` E [m] puts
    the gear axis at (0, 0, E) in S_f.
    """

    flank: str
    rotation: NDArray[np.float64]
    translation: NDArray[np.float64]
    point_radius: float
    blade_angle: float
    offset: float

    def __post_init__(self) -> None:
        if self.flank not in GEAR_FLANKS:
            raise DesignError(f"FormateGear: flank={self.flank!r}, expected one of {GEAR_FLANKS}")
        for name, shape in (("rotation", (3, 3)), ("translation", (3,))):
            value = getattr(self, name)
            if not (isinstance(value, np.ndarray) and value.shape == shape
                    and value.dtype == np.float64):
                raise DesignError(f"FormateGear: {name}={value!r}, expected a float array of"
                                  f" shape {shape}")

    @property
    def _sign(self) -> float:
        """+1 inside blade (radius shrinks along u2), −1 outside blade."""
        return 1.0 if self.flank == "convex" else -1.0

    def cutter_point(self, u2: float, theta2: float) -> tuple[NDArray, NDArray]:
        """Point [m] and unit normal (out of the gear) in the cutter frame S_t2.

        A18 as corrected in docs/tca.md: the inside-blade cone's normal has the z
        component −sin α_G.
        """
        sa, ca = math.sin(self.blade_angle), math.cos(self.blade_angle)
        c, s = math.cos(theta2), math.sin(theta2)
        k = self._sign
        rho = self.point_radius - k * u2 * sa
        r = np.array([rho * c, rho * s, -u2 * ca])
        n = k * np.array([ca * c, ca * s, -k * sa])
        return r, n

    def point(self, u2: float, theta2: float) -> tuple[NDArray, NDArray]:
        """Point [m] and unit normal in the gear frame S_2."""
        r, n = self.cutter_point(u2, theta2)
        return self.rotation @ r + self.translation, self.rotation @ n

    def point_fixed(self, u2: float, theta2: float, phi2: float) -> tuple[NDArray, NDArray]:
        """Point [m] and unit normal in S_f with the gear turned by φ2′ [rad] about −x_f."""
        r, n = self.point(u2, theta2)
        rot = gear_to_fixed(phi2)
        return rot @ r + np.array([0.0, 0.0, self.offset]), rot @ n

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, rad)."""
        return {
            "flank": self.flank,
            "point_radius_mm": self.point_radius / MM,
            "blade_angle_rad": self.blade_angle,
            "rotation": self.rotation.tolist(),
            "translation_mm": [float(v) / MM for v in self.translation],
        }


def formate_gear(settings: GearMachineSettings, offset: float, flank: str = "convex"
                 ) -> FormateGear:
    """Build one gear flank from the ``[gear_machine]`` settings.

    The cutter centre is at (+H, +V, 0) of the machine frame, in the cutter tip plane
    (right-hand gear, assumption T9 of docs/tca.md), the machine centre X_G beyond the
    gear crossing point on the apex side (T7); the convex flank is cut by the inside
    blades, r = R_n − W/2, the concave flank by the outside blades, r = R_n + W/2 (T8).

    Parameters
    ----------
    settings : GearMachineSettings
        The ``[gear_machine]`` table (lengths [m], angles [rad]).
    offset : float
        Hypoid offset E [m].
    flank : {"convex", "concave"}
        Which flank.

    Returns
    -------
    FormateGear
        The flank as a cone in the gear frame S_2 (read-only arrays).
    """
    if flank not in GEAR_FLANKS:
        raise DesignError(f"formate_gear: flank={flank!r}, expected one of {GEAR_FLANKS}")
    g = settings.machine_root_angle
    sg, cg = math.sin(g), math.cos(g)
    # L_2m2: the gear axis makes the machine root angle with the cutter tip plane (A20 as
    # corrected in docs/tca.md)
    rot = np.array([[sg, 0.0, -cg], [0.0, 1.0, 0.0], [cg, 0.0, sg]])
    # cutter centre in the tip plane (A19 as corrected in docs/tca.md)
    trans_m2 = np.array([settings.horizontal_setting, settings.vertical_setting, 0.0])
    translation = rot @ trans_m2 + np.array([0.0, 0.0, -settings.machine_center_to_back])
    half = 0.5 * settings.point_width
    radius = settings.nominal_radius - half if flank == "convex" else settings.nominal_radius + half
    if radius <= 0.0:
        raise DesignError(
            f"[gear_machine] point_width_mm = {settings.point_width / MM}: the inside-blade"
            f" radius R_n - W/2 = {radius / MM:.4g} mm must be > 0"
        )
    return FormateGear(flank=flank, rotation=read_only(rot), translation=read_only(translation),
                       point_radius=radius, blade_angle=settings.blade_angle, offset=offset)
