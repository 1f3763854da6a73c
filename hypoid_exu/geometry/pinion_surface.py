"""The generated left-hand pinion (cradle-type generator, tilted head).

Chain (Appendix A, as corrected in docs/tca.md):

    r_1(u1, θ1, φc) = M_w1p(R_a φc) · M_pn · M_nm1 · M_m1c(φc) · M_cb · M_bt1 · r_t1(u1, θ1)

and the pinion tooth surface is the envelope {r_1 : f(u1, θ1, φc) = 0} with the
equation of meshing of the generation f = n_1 · ∂r_1/∂φc.  u1 [m] runs along the
blade from its tip (pinion root); θ1 [rad] is the cutter angle; φc [rad] the cradle
angle from the basic position.  n_1 points into pinion material.

Each pinion flank has its own settings and blade (a pinion is cut one flank at a time):
the **concave** flank (drive) by the outside blade, whose cone radius grows along the
blade, r_P + u1 sin α_P; the **convex** flank (coast) by the inside blade, whose radius
shrinks, r_P − u1 sin α_P.  The inside-blade normal into the pinion points toward the
cutter axis, the outside-blade normal away from it: the mirror of the gear's
convex/concave pair in :mod:`.gear_surface`.

In S_f (pinion axis +y_f) the pinion frame S_1 is turned by φ1′ about −y_f and its
origin sits at (0, H1, 0), H1 = the pinion pitch apex (assumption T5 of docs/tca.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import PinionMachineSettings
from ..errors import DesignError
from ..units import MM
from .arrays import read_only
from .frames import P_AT, rot_x, rot_y, rot_z
from .gear_surface import GEAR_FLANKS, FormateGear

__all__ = ["PINION_FLANKS", "GeneratedPinion", "generated_pinion",
           "complementary_pinion_settings", "mating_pinion_flank"]

#: pinion flanks: concave (outside blade, drive) and convex (inside blade, coast)
PINION_FLANKS = ("concave", "convex")


@dataclass(frozen=True, kw_only=True)
class GeneratedPinion:
    """One flank of a generated pinion, ready for evaluation.

    ``flank`` "concave" (outside blade, drive) or "convex" (inside blade, coast);
    ``cutter_rotation``/``cutter_translation``: S_t1 -> cradle frame at φc = 0
    (M_cb·M_bt1) [-], [m]; ``machine_rotation``/``machine_translation``: cradle -> S_1
    at φ1 = 0 (M_pn·M_nm1) [-], [m]; ``ratio_of_roll`` R_a [-] (φ1 = R_a φc);
    ``point_radius`` r_P [m]; ``blade_angle`` α_P [rad]; ``apex_y`` H1 [m].  The
    rotations are float arrays of shape (3, 3), the translations of shape (3,)
    (:func:`generated_pinion` makes them read-only).
    """

    flank: str
    cutter_rotation: NDArray[np.float64]
    cutter_translation: NDArray[np.float64]
    machine_rotation: NDArray[np.float64]
    machine_translation: NDArray[np.float64]
    ratio_of_roll: float
    point_radius: float
    blade_angle: float
    apex_y: float

    def __post_init__(self) -> None:
        if self.flank not in PINION_FLANKS:
            raise DesignError(f"GeneratedPinion: flank={self.flank!r}, expected one of"
                              f" {PINION_FLANKS}")
        for name, shape in (("cutter_rotation", (3, 3)), ("cutter_translation", (3,)),
                            ("machine_rotation", (3, 3)), ("machine_translation", (3,))):
            value = getattr(self, name)
            if not (isinstance(value, np.ndarray) and value.shape == shape
                    and value.dtype == np.float64):
                raise DesignError(f"GeneratedPinion: {name}={value!r}, expected a float"
                                  f" array of shape {shape}")

    @property
    def blade_sign(self) -> float:
        """+1 outside blade (concave flank, radius grows along u1), −1 inside blade."""
        return 1.0 if self.flank == "concave" else -1.0

    def cutter_point(self, u1: float, theta1: float) -> tuple[NDArray, NDArray]:
        """Point [m] and unit normal (into the pinion) on the blade cone, cutter frame.

        Outside blade: A5, and A6 as corrected in docs/tca.md, n = (cos α_P cos θ1,
        cos α_P sin θ1, sin α_P), the normalised ∂r/∂u × ∂r/∂θ.  Inside blade: radius
        r_P − u1 sin α_P and n = (−cos α_P cos θ1, −cos α_P sin θ1, sin α_P), toward the
        cutter axis (the pinion tooth lies inside the blade).
        """
        sa, ca = math.sin(self.blade_angle), math.cos(self.blade_angle)
        c, s = math.cos(theta1), math.sin(theta1)
        k = self.blade_sign
        rho = self.point_radius + k * u1 * sa
        return np.array([rho * c, rho * s, -u1 * ca]), np.array([k * ca * c, k * ca * s, sa])

    def _machine(self, u1: float, theta1: float, phic: float):
        rt, nt = self.cutter_point(u1, theta1)
        rz = rot_z(-phic)  # M_m1c (A9)
        pm = rz @ (self.cutter_rotation @ rt + self.cutter_translation)
        nm = rz @ (self.cutter_rotation @ nt)
        q = self.machine_rotation @ pm + self.machine_translation
        m = self.machine_rotation @ nm
        return pm, nm, q, m

    def point(self, u1: float, theta1: float, phic: float) -> tuple[NDArray, NDArray]:
        """Point [m] and unit normal in the pinion frame S_1 (pinion turned by R_a φc)."""
        _, _, q, m = self._machine(u1, theta1, phic)
        rx = rot_x(self.ratio_of_roll * phic)  # M_w1p (A12a)
        return rx @ q, rx @ m

    def meshing(self, u1: float, theta1: float, phic: float) -> float:
        """Generation meshing function f = n_1·∂r_1/∂φc [m]; zero on the pinion surface."""
        pm, nm, q, m = self._machine(u1, theta1, phic)
        # ∂r/∂φc = R_a e_x × q + B(−e_z × p_m); dotted with m = B n_m:
        return float(self.ratio_of_roll * (q[1] * m[2] - q[2] * m[1])
                     - (pm[0] * nm[1] - pm[1] * nm[0]))

    def point_fixed(self, u1: float, theta1: float, phic: float, phi1: float
                    ) -> tuple[NDArray, NDArray]:
        """Point [m] and unit normal in S_f, pinion turned by φ1′ [rad] about −y_f."""
        _, _, q, m = self._machine(u1, theta1, phic)
        rot = rot_y(self.ratio_of_roll * phic - phi1) @ P_AT
        return rot @ q + np.array([0.0, self.apex_y, 0.0]), rot @ m

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, rad)."""
        return {
            "flank": self.flank,
            "ratio_of_roll": self.ratio_of_roll,
            "point_radius_mm": self.point_radius / MM,
            "blade_angle_rad": self.blade_angle,
            "apex_y_mm": self.apex_y / MM,
        }


def generated_pinion(settings: PinionMachineSettings, apex_y: float, *,
                     cutter_tilt: float | None = None, flank: str = "concave"
                     ) -> GeneratedPinion:
    """Build one pinion flank from its machine settings.

    Parameters
    ----------
    settings : PinionMachineSettings
        The settings of that flank (lengths [m], angles [rad]): ``[pinion_machine]``
        for the concave flank; the convex flank has its own.
    apex_y : float
        H1 [m]: y_f of the S_1 origin, the pinion pitch apex (assumption T5 of
        docs/tca.md).
    cutter_tilt : float, optional
        Overrides ``settings.cutter_tilt`` [rad] (not in Table 1, calibrated:
        assumption T4 of docs/tca.md).
    flank : {"concave", "convex"}
        Which flank: the outside blade cuts the concave flank (drive), the inside blade
        the convex flank (coast).

    Returns
    -------
    GeneratedPinion
        The flank's generator chain (read-only arrays).
    """
    if flank not in PINION_FLANKS:
        raise DesignError(f"generated_pinion: flank={flank!r}, expected one of {PINION_FLANKS}")
    tilt = settings.cutter_tilt if cutter_tilt is None else cutter_tilt
    ci, si = math.cos(tilt), math.sin(tilt)
    m_bt1 = np.array([[ci, 0.0, si], [0.0, 1.0, 0.0], [-si, 0.0, ci]])  # A7: head tilt
    j, q_ang, s_r = settings.basic_swivel_angle, settings.basic_cradle_angle, \
        settings.radial_setting
    m_cb = rot_z(0.5 * math.pi + j - q_ang)  # A8, left hand (upper sign): swivel and cradle
    cutter_translation = np.array([s_r * math.cos(q_ang), -s_r * math.sin(q_ang), 0.0])
    g = settings.machine_root_angle
    cg, sg = math.cos(g), math.sin(g)
    # A11: the machine root angle turns the pinion axis (T6, docs/tca.md)
    m_pn = np.array([[cg, 0.0, sg], [0.0, 1.0, 0.0], [-sg, 0.0, cg]])
    # A10 and A11 as corrected in docs/tca.md: blank offset and sliding base in M_nm1, the
    # machine centre to back X_P along the pinion axis only (T5, docs/tca.md)
    machine_translation = m_pn @ np.array([0.0, settings.blank_offset, -settings.sliding_base]) \
        + np.array([settings.machine_center_to_back, 0.0, 0.0])
    return GeneratedPinion(
        flank=flank,
        cutter_rotation=read_only(m_cb @ m_bt1),
        cutter_translation=read_only(cutter_translation),
        machine_rotation=read_only(m_pn),
        machine_translation=read_only(machine_translation),
        ratio_of_roll=settings.ratio_of_roll,
        point_radius=settings.point_radius,
        blade_angle=settings.blade_angle,
        apex_y=apex_y,
    )


def mating_pinion_flank(gear_flank: str) -> str:
    """The pinion flank that meshes with a gear flank of the same slot.

    Parameters
    ----------
    gear_flank : {"convex", "concave"}
        The gear flank.

    Returns
    -------
    str
        "concave" for the convex gear flank (drive), "convex" for the concave one (coast).
    """
    if gear_flank not in GEAR_FLANKS:
        raise DesignError(f"mating_pinion_flank: gear_flank={gear_flank!r}, expected one of"
                          f" {GEAR_FLANKS}")
    return "concave" if gear_flank == "convex" else "convex"


def complementary_pinion_settings(gear: FormateGear, ratio: float, *,
                                  blade_shift: float = 0.0) -> PinionMachineSettings:
    """Ideal complementary ("Formate-mate") pinion settings of a gear flank.

    The cradle axis is the gear axis (γ_m1 = 0, E_m = E, X_P = 0, with H1 = 0), the
    generating surface is the gear cutter cone itself (α = α_G, axis reversed) and
    R_a = N2/N1 = ``ratio``.  A pinion cut so is conjugate to the gear: line contact
    and zero transmission error.  The convex gear flank (inside blade) gives the
    settings of the concave pinion flank (outside blade), the concave gear flank
    (outside blade) those of the convex pinion flank (inside blade): build the pinion
    with ``generated_pinion(..., flank=mating_pinion_flank(gear.flank))``.

    The blade of the reversed cone runs the other way: on the generating cone the
    pinion blade parameter is u1 = ``blade_shift`` − u2.  With ``blade_shift`` = 0 the
    pinion cutter tip lies in the gear cutter's tip plane, so every point of the gear
    flank (u2 > 0) has u1 < 0, "below the pinion root"; a shift of about the gear whole
    depth along the blade puts the pinion cutter tip at the pinion root and u1 >= 0 on
    the working flank.  The cone, hence the pinion surface, is the same for any shift.

    Parameters
    ----------
    gear : FormateGear
        A gear flank (convex or concave).
    ratio : float
        N2/N1 [-], the ratio of roll R_a of the generator.
    blade_shift : float
        Position of the pinion cutter tip on the gear blade, u2 [m] from the gear cutter
        tip toward the gear tooth tip.

    Returns
    -------
    PinionMachineSettings
        The settings (lengths [m], angles [rad]) that generate the conjugate pinion flank.
    """
    if not math.isfinite(blade_shift):
        raise DesignError(f"complementary_pinion_settings: {blade_shift=} must be finite [m]")
    sa, ca = math.sin(gear.blade_angle), math.cos(gear.blade_angle)
    # the gear cone at u2 = blade_shift: radius and centre of that section, in S_2
    k = 1.0 if gear.flank == "convex" else -1.0  # inside blade: the radius shrinks
    radius = gear.point_radius - k * blade_shift * sa
    if radius <= 0.0:
        raise DesignError(
            f"complementary_pinion_settings: {blade_shift=} m gives a pinion cutter point"
            f" radius {radius / MM:.4g} mm, expected > 0"
        )
    tip = gear.translation + gear.rotation @ np.array([0.0, 0.0, -blade_shift * ca])
    # S_2 -> cradle frame at φc = 0: diag(1, −1, −1), shifted by X_B along z
    w = np.diag([1.0, -1.0, -1.0])
    centre = w @ tip
    axis = -(w @ gear.rotation[:, 2])  # pinion cutter axis = reversed gear cutter axis
    sliding_base = -centre[2]
    radial = math.hypot(centre[0], centre[1])
    cradle = math.atan2(-centre[1], centre[0])
    tilt = math.acos(max(-1.0, min(1.0, axis[2])))
    swivel = math.atan2(axis[1], axis[0]) - 0.5 * math.pi + cradle
    swivel = math.remainder(swivel, 2.0 * math.pi)
    return PinionMachineSettings(
        blade_angle=gear.blade_angle,
        machine_root_angle=0.0,
        machine_center_to_back=0.0,
        point_radius=radius,
        basic_swivel_angle=swivel,
        radial_setting=radial,
        basic_cradle_angle=cradle,
        blank_offset=gear.offset,
        sliding_base=sliding_base,
        ratio_of_roll=ratio,
        cutter_tilt=tilt,
    )
