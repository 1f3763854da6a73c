"""Validators of design values: each kind admits its range and reports a bad value as one
line ``{label} = {value!r}: expected {what}``."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from hypoid_exu.design import validators as v
from hypoid_exu.errors import DesignError

LABEL = "[table] some_key"

# (validator, admissible values, bad values): a bad value of the right kind is
# (value, expectation) and reported with its value; one of the wrong kind altogether is
# (value, expectation, its kind in words) and reported by its kind
CASES = {
    "positive": (v.positive, [1e-300, 1, 2.5, np.float64(3.0)],
                 [(0.0, "a finite number > 0"), (-1, "a finite number > 0"),
                  (math.nan, "a finite number"), (math.inf, "a finite number"),
                  ("1", "a number", 'the text "1"'), (True, "a number", "true"),
                  (None, "a number", "nothing")]),
    "nonnegative": (v.nonnegative, [0.0, 0, 4.48e-6],
                    [(-1e-12, "a finite number >= 0"), (-math.inf, "a finite number")]),
    "finite": (v.finite, [-1e300, 0, 31.75, np.int64(-3)],
               [(math.nan, "a finite number"), ([1.0], "a number", "a list [1.0]")]),
    "fraction": (v.fraction, [0.0, 0.02, 0.999],
                 [(1.0, "a number >= 0 and < 1"), (-0.01, "a number >= 0 and < 1")]),
    "angle": (v.angle, [0.0, -6.28, 1.2834],
              [(2 * math.pi, "an angle in radians between -2π and 2π"),
               (-7.0, "an angle in radians between -2π and 2π")]),
    "spiral_angle_deg": (v.spiral_angle_deg, [0.01, 46.0, 79.99],
                         [(80.0, "a spiral angle in degrees, > 0 and < 80"),
                          (0.0, "a spiral angle in degrees, > 0 and < 80"),
                          (-1.0, "a spiral angle in degrees, > 0 and < 80")]),
    "whole_number": (v.whole_number, [1, 43, np.int32(10)],
                     [(0, "a positive whole number"), (10.0, "a positive whole number"),
                      (True, "a positive whole number", "true"),
                      ("10", "a positive whole number", 'the text "10"')]),
    "vec3": (v.vec3, [[0, 0, 0], (1.0, -2.0, 3.5), np.array([1.0, 2.0, 3.0])],
             [([1.0, 2.0], "a list of 3 numbers"), ([1.0, "a", 2.0], "a list of 3 numbers"),
              (np.zeros((3, 1)), "a list of 3 numbers"),
              (5.0, "a list of 3 numbers", "the number 5.0"),
              ([1.0, math.nan, 2.0], "3 finite numbers")]),
    "unit_vec3": (v.unit_vec3, [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0009], [-0.1797, -0.7448, -0.6426]],
                  [([0.0, 0.0, 1.0011],
                    "a unit vector (length 1 within 0.001), got length 1.001100"),
                   ([1.0, 1.0, 0.0], "a unit vector (length 1 within 0.001), got length 1.414214"),
                   ([0.0, 1.0], "a list of 3 numbers")]),
    "choice": (v.choice(["drive", "coast"]), ["drive", "coast"],
               [("both", 'one of "drive", "coast"'), ("Drive", 'one of "drive", "coast"'),
                (1, 'one of "drive", "coast"', "the number 1")]),
    "text": (v.text, ["", "Cheng & Lim"], [(5, "a string", "the number 5"),
                                           (None, "a string", "nothing")]),
    "nonempty_text": (v.nonempty_text, ["x"], [("", "a non-empty string"),
                                               (["x"], "a non-empty string", "a list ['x']")]),
}


@pytest.mark.parametrize("kind", sorted(CASES))
def test_admissible_values_pass(kind):
    check, good, _ = CASES[kind]
    for value in good:
        assert check(LABEL, value) is None, value


@pytest.mark.parametrize("kind", sorted(CASES))
def test_bad_value_message_names_label_value_and_expectation(kind):
    check, _, bad = CASES[kind]
    for value, expected, *got in bad:
        with pytest.raises(DesignError) as info:
            check(LABEL, value)
        if got:  # the wrong kind: named by its kind, not shown as a Python value
            assert str(info.value) == f"{LABEL}: expected {expected}, got {got[0]}"
        else:
            assert str(info.value) == f"{LABEL} = {value!r}: expected {expected}"


def test_wrong_kind_names_the_unit_of_the_key():
    """A boolean is not a number: TOML's true is named as written, with the key's unit."""
    with pytest.raises(DesignError) as info:
        v.positive("[pinion] mass_kg", True, "kg")
    assert str(info.value) == "[pinion] mass_kg: expected a number [kg], got true"
    with pytest.raises(DesignError) as info:
        v.whole_number("[gearset] pinion_teeth", False, "-")  # no unit for a count
    assert str(info.value) == "[gearset] pinion_teeth: expected a positive whole number, got false"


def test_one_spiral_angle_range():
    """The design file, the pitch cone and the spiral-angle study share one open range."""
    assert v.SPIRAL_ANGLE_RANGE_DEG == (0.0, 80.0)
    assert v.SPIRAL_ANGLE_EXPECTED == "a spiral angle in degrees, > 0 and < 80"
    assert [v.in_spiral_angle_range(b) for b in (0.0, 1e-9, 79.999, 80.0)] == [
        False, True, True, False]


@pytest.mark.parametrize("kind", sorted(CASES))
def test_expected_phrase_is_plain_words(kind):
    """``expected`` (used for missing keys) is the phrase a range failure shows."""
    check, _, bad = CASES[kind]
    assert check.expected in {e for _, e, *_ in bad} or kind == "unit_vec3"
    # no internal names of kinds ("int_positive", "choice:left|right")
    assert not re.search(r"[a-z]_[a-z]|choice:", check.expected), check.expected


def test_validator_is_a_plain_callable_of_label_and_value():
    assert isinstance(v.positive, v.Validator)
    assert v.choice(("a", "b")) == v.Choice(("a", "b"))
    assert v.unit_vec3.expected == "a unit vector of 3 numbers"
    assert v.UNIT_TOL == 1e-3
