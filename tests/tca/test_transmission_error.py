"""Single-pair TE, transfer points and the unloaded envelope, on a closed-form parabola."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypoid_exu.errors import ContactError
from hypoid_exu.tca import SinglePairTE, te_envelope, transfer_point

PITCH = 2 * math.pi / 10
CURVATURE = 2.0e-4  # e_0 = −c φ² [rad], about the size of the baseline's TE


def _parabola(lo: float, hi: float, n: int = 31) -> SinglePairTE:
    roll = np.linspace(lo, hi, n)
    return SinglePairTE(roll=roll, te=-CURVATURE * roll**2, slope=-2 * CURVATURE * roll)


# -- invalid input ------------------------------------------------------------------------
def test_rolls_must_increase():
    with pytest.raises(ContactError, match="increasing"):
        SinglePairTE(roll=np.array([0.0, 0.0]), te=np.zeros(2), slope=np.zeros(2))


def test_a_range_shorter_than_a_pitch_has_no_transfer():
    with pytest.raises(ContactError, match="shorter than one pitch"):
        transfer_point(_parabola(-0.4 * PITCH, 0.4 * PITCH), PITCH, +1)


def test_a_gap_between_the_pairs_is_an_error():
    e0 = _parabola(-0.45 * PITCH, 0.45 * PITCH)
    with pytest.raises(ContactError, match="no tooth pair in contact"):
        te_envelope(e0, PITCH, np.linspace(-0.5 * PITCH, 0.5 * PITCH, 11))


# -- closed form --------------------------------------------------------------------------
def test_parabola_hands_over_half_a_pitch_from_the_apex():
    """For e_0 = −cφ², e_0(φ) = e_0(φ − p) at φ = p/2; a cubic Hermite spline is exact
    for a parabola, so only the root finder's 1e-14 tolerance remains."""
    e0 = _parabola(-0.8 * PITCH, 0.8 * PITCH)
    assert transfer_point(e0, PITCH, +1) == pytest.approx(0.5 * PITCH, abs=1e-13)
    assert transfer_point(e0, PITCH, -1) == pytest.approx(-0.5 * PITCH, abs=1e-13)
    roll = np.linspace(-1.5 * PITCH, 1.5 * PITCH, 13)  # includes ±p/2 and ±3p/2
    env, curves = te_envelope(e0, PITCH, roll)
    assert curves.shape == (7, roll.size)
    # peak-to-peak of the envelope = c (p/2)² (1e-15 rad: spline round-off)
    assert env.max() - env.min() == pytest.approx(CURVATURE * (0.5 * PITCH) ** 2, abs=1e-15)
    assert np.all(np.isneginf(curves[0]))  # pair −3 never reaches this range
