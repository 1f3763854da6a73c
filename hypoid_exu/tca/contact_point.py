"""The contact at one pinion roll angle, and a solved contact with its path tangent.

:class:`ContactPoint` is the result of one contact solve (SI units, S_f and the member
frames); :class:`SolvedContact` adds what a continuation along the path of contact needs
(the scaled solution and its tangent dx/dφ1′, docs/tca.md steps 3–4).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.blank import BlankCheck, GearBlank, OffTooth, OffToothReason
from ..units import DEG, MM

__all__ = ["ContactPoint", "SolvedContact"]


@dataclass(frozen=True, kw_only=True)
class ContactPoint:
    """The contact at one pinion roll angle (SI; S_f unless the name says otherwise).

    ``normal`` is the Table-2-sign line of action (outward from the pinion flank, −n_f1).
    The arrays are read-only (TCA results are cached and shared).
    """

    pinion_roll: float  # φ1′ [rad]
    gear_roll: float  # φ2′ [rad]
    parameters: NDArray[np.float64]  # (u1 [m], θ1 [rad], φc [rad], u2 [m], θ2 [rad])
    point: NDArray[np.float64]  # [m], S_f
    normal: NDArray[np.float64]  # [-], S_f, Table-2 sign
    point_pinion: NDArray[np.float64]  # [m], pinion frame S_1 (turns with the pinion)
    normal_pinion: NDArray[np.float64]  # [-], S_1, Table-2 sign
    point_gear: NDArray[np.float64]  # [m], gear frame S_2 (turns with the gear)
    normal_gear: NDArray[np.float64]  # [-], S_2, Table-2 sign
    ratio: float  # instantaneous dφ1′/dφ2′ [-] (N2/N1 for conjugate flanks)
    normal_relative_velocity: float  # n·v12 per unit pinion rate [m/rad]; 0 = meshing eq.
    normals_dot: float  # n_f1·n_f2 [-], +1 at a tangency
    blank: BlankCheck | None
    success: bool
    message: str
    n_iter: int
    residual: float  # max |F| [mm, rad] at the solution

    @property
    def off_tooth(self) -> OffTooth | None:
        """Why the contact lies off the flanks (blade tips, blank), or None if on them."""
        u1, u2 = self.parameters[0], self.parameters[3]
        if u1 < 0.0:
            return OffTooth(reason=OffToothReason.PINION_ROOT,
                            detail=f"beyond the pinion cutter tip, u1 = {u1 / MM:.3f} mm < 0")
        if u2 < 0.0:
            return OffTooth(reason=OffToothReason.GEAR_ROOT,
                            detail=f"beyond the gear cutter tip, u2 = {u2 / MM:.3f} mm < 0")
        return None if self.blank is None else self.blank.off_tooth

    @property
    def on_tooth(self) -> bool:
        """True if the contact lies on both flanks: u1 >= 0, u2 >= 0 and the blank."""
        return self.off_tooth is None

    def on_tooth_margin(self, blank: GearBlank | None) -> float:
        """Signed distance [m] to the nearest limit of the flanks, >= 0 on the tooth.

        The smallest of the blade parameters u1, u2 and the blank margin
        (:meth:`GearBlank.margin`, left out if ``blank`` is None); its sign agrees with
        :attr:`on_tooth`, and it varies continuously along a path of contact.

        Parameters
        ----------
        blank : GearBlank or None
            The blank the contact was checked against.

        Returns
        -------
        float
            The margin [m].
        """
        u1, u2 = float(self.parameters[0]), float(self.parameters[3])
        margin = min(u1, u2)
        return margin if blank is None else min(margin, blank.margin(self.point))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, deg)."""
        u1, th1, phic, u2, th2 = (float(v) for v in self.parameters)
        return {
            "pinion_roll_deg": self.pinion_roll / DEG,
            "gear_roll_deg": self.gear_roll / DEG,
            "u1_mm": u1 / MM, "theta1_deg": th1 / DEG, "cradle_deg": phic / DEG,
            "u2_mm": u2 / MM, "theta2_deg": th2 / DEG,
            "point_mm": [float(v) / MM for v in self.point],
            "normal": [float(v) for v in self.normal],
            "point_pinion_mm": [float(v) / MM for v in self.point_pinion],
            "normal_pinion": [float(v) for v in self.normal_pinion],
            "point_gear_mm": [float(v) / MM for v in self.point_gear],
            "normal_gear": [float(v) for v in self.normal_gear],
            "ratio": self.ratio,
            "normal_relative_velocity_m_per_rad": self.normal_relative_velocity,
            "normals_dot": self.normals_dot,
            "blank": None if self.blank is None else self.blank.to_dict(),
            "success": self.success, "message": self.message, "n_iter": self.n_iter,
            "residual": self.residual,
        }


@dataclass(frozen=True, kw_only=True)
class SolvedContact:
    """A finished contact with what a continuation needs (scaled units: mm, rad).

    ``contact`` is the ContactPoint (SI); ``x`` the scaled solution (u1 [mm], θ1, φc,
    u2 [mm], θ2, φ2′); ``tangent`` dx/dφ1′ at x; ``n_evaluations`` the residual
    evaluations of its corrector solve.
    """

    contact: ContactPoint
    x: NDArray[np.float64]
    tangent: NDArray[np.float64]
    n_evaluations: int

    @property
    def roll(self) -> float:
        """Pinion roll φ1′ [rad]."""
        return self.contact.pinion_roll
