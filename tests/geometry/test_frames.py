"""Elementary rotations and the member frames of the TCA."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypoid_exu.geometry.frames import P_AT, gear_to_fixed, pinion_to_fixed, rot_x, rot_y, rot_z


@pytest.mark.parametrize("rot, axis", [(rot_x, 0), (rot_y, 1), (rot_z, 2)])
def test_right_handed_quarter_turns(rot, axis):
    """A quarter turn about axis k takes e_(k+1) to e_(k+2) (right hand); 1e-16: cos(π/2)."""
    e = np.eye(3)
    np.testing.assert_allclose(rot(0.5 * math.pi) @ e[(axis + 1) % 3], e[(axis + 2) % 3],
                               rtol=0, atol=1e-16)
    np.testing.assert_array_equal(rot(0.3) @ e[axis], e[axis])


@pytest.mark.parametrize("angle", [-1.2, 0.0, 0.4])
def test_member_frames_are_rotations(angle):
    for m in (pinion_to_fixed(angle), gear_to_fixed(angle), P_AT):
        np.testing.assert_allclose(m.T @ m, np.eye(3), rtol=0, atol=1e-15)
        assert np.linalg.det(m) == pytest.approx(1.0, abs=1e-15)


def test_drive_senses():
    """Pinion turns about −y_f, gear about −x_f: the spin axes stay fixed."""
    np.testing.assert_allclose(pinion_to_fixed(0.7) @ (pinion_to_fixed(0.0).T @ [0, 1, 0]),
                               [0, 1, 0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(gear_to_fixed(0.7) @ (gear_to_fixed(0.0).T @ [1, 0, 0]),
                               [1, 0, 0], rtol=0, atol=1e-15)
    # a small positive roll moves +z_f toward −x_f (about −y_f) for the pinion
    assert (pinion_to_fixed(0.1) @ (pinion_to_fixed(0.0).T @ [0, 0, 1]))[0] < 0.0
