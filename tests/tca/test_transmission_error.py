"""Single-pair TE, transfer points and the unloaded envelope, on a closed-form parabola."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypoid_exu.errors import ContactError
from hypoid_exu.tca import SinglePairTE, strict_envelope, te_envelope, transfer_point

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


def test_unknown_side_is_rejected():
    e0 = _parabola(-0.8 * PITCH, 0.8 * PITCH)
    with pytest.raises(ValueError, match="side='both'"):
        te_envelope(e0, PITCH, np.zeros(3), side="both")
    with pytest.raises(ValueError, match="side='both'"):
        strict_envelope(e0, PITCH, [(-0.5 * PITCH, 0.5 * PITCH)], np.zeros(3), side="both")


def test_on_tooth_intervals_must_lie_in_the_solved_range():
    e0 = _parabola(-0.8 * PITCH, 0.8 * PITCH)
    with pytest.raises(ValueError, match="on-tooth interval"):
        strict_envelope(e0, PITCH, [(-0.9 * PITCH, 0.5 * PITCH)], np.zeros(3))
    with pytest.raises(ValueError, match="on-tooth interval"):
        strict_envelope(e0, PITCH, [(0.5 * PITCH, -0.5 * PITCH)], np.zeros(3))


# -- closed form: coast ---------------------------------------------------------------------
def test_coast_envelope_is_the_lowest_pair():
    """Coast: the convex flanks hold the gear back, the TE is min_k e_k; for e_0 = +cφ²
    (eased-off coast flanks) the p-p is again c (p/2)² and absent pairs are +inf."""
    roll = np.linspace(-0.8 * PITCH, 0.8 * PITCH, 31)
    e0 = SinglePairTE(roll=roll, te=CURVATURE * roll**2, slope=2 * CURVATURE * roll)
    assert transfer_point(e0, PITCH, +1) == pytest.approx(0.5 * PITCH, abs=1e-13)
    grid = np.linspace(-1.5 * PITCH, 1.5 * PITCH, 13)
    env, curves = te_envelope(e0, PITCH, grid, side="coast")
    assert env.min() == pytest.approx(0.0, abs=1e-18)
    # 1e-15 rad: spline round-off, as for drive
    assert env.max() - env.min() == pytest.approx(CURVATURE * (0.5 * PITCH) ** 2, abs=1e-15)
    assert np.all(np.isposinf(curves[0]))


# -- closed form: the blank rule ------------------------------------------------------------
def _grid() -> np.ndarray:
    return np.linspace(-1.5 * PITCH, 1.5 * PITCH, 3 * 72 + 1)


def test_strict_envelope_on_the_whole_range_is_the_extended_one():
    e0 = _parabola(-0.8 * PITCH, 0.8 * PITCH)
    strict = strict_envelope(e0, PITCH, [(-0.8 * PITCH, 0.8 * PITCH)], _grid())
    env, _ = te_envelope(e0, PITCH, strict.roll)
    np.testing.assert_allclose(strict.te, env, rtol=0, atol=1e-18)
    assert strict.gaps == ()
    assert strict.peak_to_peak == pytest.approx(CURVATURE * (0.5 * PITCH) ** 2, abs=1e-15)


def test_a_pair_entering_late_deepens_the_dip():
    """Pair 0 on the tooth from −0.3p only: before that the previous pair carries on,
    down to e_0(0.7p) = −c(0.7p)², then the TE jumps up to e_0(−0.3p) = −c(0.3p)²."""
    e0 = _parabola(-0.8 * PITCH, 0.8 * PITCH)
    strict = strict_envelope(e0, PITCH, [(-0.3 * PITCH, 0.8 * PITCH)], _grid())
    assert strict.gaps == ()
    assert strict.peak_to_peak == pytest.approx(CURVATURE * (0.7 * PITCH) ** 2, abs=1e-15)
    # the jump: the entry roll appears twice, the TE before and after it (1e-15 rad)
    k = np.flatnonzero(np.abs(strict.roll + 0.3 * PITCH) < 1e-12)
    assert k.size == 2
    assert strict.te[k[0]] == pytest.approx(-CURVATURE * (0.7 * PITCH) ** 2, abs=1e-15)
    assert strict.te[k[1]] == pytest.approx(-CURVATURE * (0.3 * PITCH) ** 2, abs=1e-15)
    assert np.all(np.diff(strict.roll) >= 0.0)


def test_a_gap_in_contact_has_no_peak_to_peak():
    """On the tooth for 0.8 pitch only: no pair touches between −0.5p and −0.3p."""
    e0 = _parabola(-0.8 * PITCH, 0.8 * PITCH)
    strict = strict_envelope(e0, PITCH, [(-0.3 * PITCH, 0.5 * PITCH)], _grid())
    assert strict.peak_to_peak is None
    assert len(strict.gaps) == 1
    np.testing.assert_allclose(strict.gaps[0], (-0.5 * PITCH, -0.3 * PITCH), rtol=0,
                               atol=1e-15)
    gap = (strict.roll > -0.5 * PITCH + 1e-9) & (strict.roll < -0.3 * PITCH - 1e-9)
    assert gap.any() and np.all(np.isnan(strict.te[gap]))
    assert np.all(np.isfinite(strict.te[np.abs(strict.roll) < 0.25 * PITCH]))


def test_strict_coast_envelope_rises_where_a_pair_enters_late():
    """The coast mirror of the late entry: e_0 = +cφ², the TE rises to +c(0.7p)²."""
    roll = np.linspace(-0.8 * PITCH, 0.8 * PITCH, 31)
    e0 = SinglePairTE(roll=roll, te=CURVATURE * roll**2, slope=2 * CURVATURE * roll)
    strict = strict_envelope(e0, PITCH, [(-0.3 * PITCH, 0.8 * PITCH)], _grid(), side="coast")
    assert strict.peak_to_peak == pytest.approx(CURVATURE * (0.7 * PITCH) ** 2, abs=1e-15)
    assert np.nanmax(strict.te) == pytest.approx(CURVATURE * (0.7 * PITCH) ** 2, abs=1e-15)
