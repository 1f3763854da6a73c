"""Conjugate self-test: the gear with its ideal complementary pinion has zero TE."""

from __future__ import annotations

import math

import pytest

from hypoid_exu.tca import conjugate_self_test
from hypoid_exu.units import DEG, MM


def test_conjugate_pair_advances_one_gear_pitch_per_pinion_pitch(design):
    """Two contact solves one pinion pitch apart (roll ±18° of the conjugate pair, no TE
    and no transfer construction involved) differ by exactly one gear pitch 2π/N2."""
    chk = conjugate_self_test(design, span=36.0 * DEG, samples=3)
    assert chk.roll[-1] - chk.roll[0] == pytest.approx(2 * math.pi / 10, abs=1e-15)
    gear_advance = 2 * math.pi / 43 + (chk.te[-1] - chk.te[0])
    assert gear_advance == pytest.approx(2 * math.pi / 43, abs=1e-12)  # solver precision


def test_conjugate_pinion_gives_zero_te(design):
    chk = conjugate_self_test(design)
    # solver precision: 1e-12 rad = 2e-7 arcsec (LM to 1e-15 on a rank-5 system)
    assert chk.max_abs_te < 1e-12
    assert chk.max_residual < 1e-10
    other = conjugate_self_test(design, u2_offset=-2.0 * MM)  # another point of the line
    assert other.max_abs_te < 1e-12


def test_conjugate_coast_pinion_gives_zero_te(design):
    """Coast: the concave gear flank and its ideal convex mate (inside blade)."""
    chk = conjugate_self_test(design, side="coast")
    # solver precision, as for drive: measured 5e-16 rad
    assert chk.max_abs_te < 1e-12
    assert chk.max_residual < 1e-10
    # the cold start lands on the tooth near the pitch point (u2 ≈ 10.4 of 0..13.6 mm)
    assert 5.0 < chk.u2 / MM < 13.0
    other = conjugate_self_test(design, side="coast", u2_offset=-2.0 * MM)
    assert other.max_abs_te < 1e-12
    pitch = conjugate_self_test(design, side="coast", span=36.0 * DEG, samples=3)
    assert 2 * math.pi / 43 + (pitch.te[-1] - pitch.te[0]) == pytest.approx(
        2 * math.pi / 43, abs=1e-12)
