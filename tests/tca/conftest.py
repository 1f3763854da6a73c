"""Fixtures of the TCA tests: the TCA preset and its (cached) TCA, and coast settings.

Table 1 has no settings for the pinion convex (coast) flank.  The coast tests use the
ideal complementary pinion of the gear concave flank (exact conjugate: zero TE) and an
eased-off version of it built here (:func:`eased_off_coast_settings`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.optimize import brentq, root

from hypoid_exu.design import load_preset
from hypoid_exu.design.spec import GearSetDesign, PinionMachineSettings
from hypoid_exu.geometry.frames import P_AT
from hypoid_exu.geometry.gear_surface import formate_gear
from hypoid_exu.geometry.pinion_surface import complementary_pinion_settings, generated_pinion
from hypoid_exu.geometry.pitch_point import pitch_cone_from_design
from hypoid_exu.tca import run_tca
from hypoid_exu.units import MM

#: the pinion cutter tip on the gear blade, u2 = 15 mm: about the gear whole depth, so
#: the pinion blade parameter u1 = 15 mm − u2 is >= 0 on the working flank
BLADE_SHIFT = 15.0 * MM
#: cradle axis moved along the blank offset, the cutter kept in place [m]
CRADLE_SHIFT = 3.0 * MM
#: cutter moved toward the pitch point along its radius, point radius reduced alike [m]
CROWN = 3.0 * MM


def _pitch_point_gear_roll(design: GearSetDesign, pitch_point: NDArray[np.float64]) -> float:
    """Gear roll φ2′ [rad] at which the gear concave flank passes through the point."""
    gs, gm = design.gearset, design.gear_machine
    assert gs is not None and gm is not None
    gear = formate_gear(gm, gs.offset, "concave")
    guess = -math.atan2(pitch_point[2] - gs.offset, pitch_point[1])

    def eq(y: NDArray[np.float64]) -> NDArray[np.float64]:
        return gear.point_fixed(y[0], y[1], y[2])[0] - pitch_point

    sol = root(eq, [10.0 * MM, -1.0, guess], method="hybr", options={"xtol": 1e-14})
    assert sol.success, sol.message
    return float(sol.x[2])


def eased_off_coast_settings(design: GearSetDesign, *, cradle_shift: float = CRADLE_SHIFT,
                             crown: float = CROWN) -> PinionMachineSettings:
    """Convex-flank pinion settings a small step away from the gear's conjugate mate.

    Neither a ratio-of-roll change nor a radial change alone localizes the conjugate
    pair's contact: with the cradle on the gear axis the pinion stays conjugate to the
    gear at the new ratio (line contact, linear TE), and a shifted cutter only offsets
    the flank by an amount constant along the blade.  So, from the ideal settings of the
    concave gear flank (``complementary_pinion_settings``, pinion tip at BLADE_SHIFT):

    1. the cradle is turned so that the pitch point P is generated at φc = 0 (basic
       cradle angle + the gear roll of P); the pinion surface does not change;
    2. the cradle axis is moved by ``cradle_shift`` along the blank offset with the
       cutter kept in place (blank offset, radial, cradle and swivel angle), a modified
       generation;
    3. the cutter is moved by ``crown`` toward P along its radius and its point radius
       reduced by the same amount, so the cone still passes through P with the same
       normal: a lengthwise curvature change;
    4. the ratio of roll is re-solved so that P is still generated (f = 0 at P).

    The generation of P is unchanged to first order, the flanks ease off around it.
    The settings are for the design's pinion frame (H1 = the pinion pitch apex).

    Parameters
    ----------
    design : GearSetDesign
        Needs ``[gearset]`` and ``[gear_machine]``.
    cradle_shift : float
        Cradle axis shift [m].
    crown : float
        Cutter shift toward P [m].

    Returns
    -------
    PinionMachineSettings
        Settings of the pinion convex flank (lengths [m], angles [rad]).
    """
    gs, gm = design.gearset, design.gear_machine
    assert gs is not None and gm is not None
    pc = pitch_cone_from_design(design)
    gear = formate_gear(gm, gs.offset, "concave")
    s = complementary_pinion_settings(gear, gs.ratio, blade_shift=BLADE_SHIFT)
    s = replace(s, basic_cradle_angle=s.basic_cradle_angle
                + _pitch_point_gear_roll(design, pc.point))  # step 1
    pin = generated_pinion(s, 0.0, flank="convex")
    # P on the cutter at φc = 0 (the pinion at roll 0, H1 = 0), on the generated flank
    cradle = pin.machine_rotation.T @ (P_AT.T @ pc.point - pin.machine_translation)
    local = pin.cutter_rotation.T @ (cradle - pin.cutter_translation)
    u1 = -local[2] / math.cos(pin.blade_angle)
    t0 = math.atan2(local[1], local[0])
    th1 = brentq(lambda t: pin.meshing(u1, t, 0.0), t0 - 0.2, t0 + 0.2, xtol=1e-15)
    radial = pin.cutter_rotation @ np.array([math.cos(th1), math.sin(th1), 0.0])
    q = s.basic_cradle_angle
    centre = np.array([s.radial_setting * math.cos(q), -s.radial_setting * math.sin(q), 0.0])
    centre = centre - np.array([0.0, cradle_shift, 0.0]) + crown * radial  # steps 2, 3
    q_new = math.atan2(-centre[1], centre[0])
    s = replace(s, radial_setting=math.hypot(centre[0], centre[1]), basic_cradle_angle=q_new,
                basic_swivel_angle=s.basic_swivel_angle + (q_new - q),
                blank_offset=s.blank_offset + cradle_shift,
                sliding_base=s.sliding_base - float(centre[2]),
                point_radius=s.point_radius - crown)

    def meshing(ratio: float) -> float:
        return generated_pinion(replace(s, ratio_of_roll=ratio), 0.0,
                                flank="convex").meshing(u1, th1, 0.0)

    f1, f2 = meshing(1.0), meshing(2.0)  # f is affine in the ratio of roll
    s = replace(s, ratio_of_roll=1.0 - f1 / (f2 - f1))  # step 4
    # the same pinion in the design's frame: H1 along the pinion axis is X_P (γ_m1 = 0)
    return replace(s, machine_center_to_back=s.machine_center_to_back - pc.pinion_apex_y)


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


@pytest.fixture(scope="module")
def result(design):
    return run_tca(design)


@pytest.fixture(scope="module")
def coast_settings(design):
    return eased_off_coast_settings(design)


@pytest.fixture(scope="module")
def coast(design, coast_settings):
    return run_tca(design, side="coast", pinion_settings=coast_settings)
