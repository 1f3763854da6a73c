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

# (validator, admissible values, (bad value, expectation in the message))
CASES = {
    "positive": (v.positive, [1e-300, 1, 2.5, np.float64(3.0)],
                 [(0.0, "a finite number > 0"), (-1, "a finite number > 0"),
                  (math.nan, "a finite number"), (math.inf, "a finite number"),
                  ("1", "a number"), (True, "a number"), (None, "a number")]),
    "nonnegative": (v.nonnegative, [0.0, 0, 4.48e-6],
                    [(-1e-12, "a finite number >= 0"), (-math.inf, "a finite number")]),
    "finite": (v.finite, [-1e300, 0, 31.75, np.int64(-3)],
               [(math.nan, "a finite number"), ([1.0], "a number")]),
    "fraction": (v.fraction, [0.0, 0.02, 0.999],
                 [(1.0, "a number in [0, 1)"), (-0.01, "a number in [0, 1)")]),
    "angle": (v.angle, [0.0, -6.28, 1.2834],
              [(2 * math.pi, "an angle in radians, |value| < 2*pi"),
               (-7.0, "an angle in radians, |value| < 2*pi")]),
    "spiral_angle_deg": (v.spiral_angle_deg, [0.0, 46.0, 89.99],
                         [(90.0, "a spiral angle in degrees in [0, 90)"),
                          (-1.0, "a spiral angle in degrees in [0, 90)")]),
    "whole_number": (v.whole_number, [1, 43, np.int32(10)],
                     [(0, "a whole number >= 1"), (10.0, "a whole number >= 1"),
                      (True, "a whole number >= 1"), ("10", "a whole number >= 1")]),
    "vec3": (v.vec3, [[0, 0, 0], (1.0, -2.0, 3.5), np.array([1.0, 2.0, 3.0])],
             [([1.0, 2.0], "a list of 3 numbers"), ([1.0, "a", 2.0], "a list of 3 numbers"),
              (np.zeros((3, 1)), "a list of 3 numbers"), (5.0, "a list of 3 numbers"),
              ([1.0, math.nan, 2.0], "3 finite numbers")]),
    "unit_vec3": (v.unit_vec3, [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0009], [-0.1797, -0.7448, -0.6426]],
                  [([0.0, 0.0, 1.0011],
                    "a unit vector (|n| within 0.001 of 1), got |n| = 1.001100"),
                   ([1.0, 1.0, 0.0], "a unit vector (|n| within 0.001 of 1), got |n| = 1.414214"),
                   ([0.0, 1.0], "a list of 3 numbers")]),
    "choice": (v.choice(["drive", "coast"]), ["drive", "coast"],
               [("both", 'one of "drive", "coast"'), ("Drive", 'one of "drive", "coast"'),
                (1, 'one of "drive", "coast"')]),
    "text": (v.text, ["", "Cheng & Lim"], [(5, "a string"), (None, "a string")]),
    "nonempty_text": (v.nonempty_text, ["x"], [("", "a non-empty string"),
                                               (["x"], "a non-empty string")]),
}


@pytest.mark.parametrize("kind", sorted(CASES))
def test_admissible_values_pass(kind):
    check, good, _ = CASES[kind]
    for value in good:
        assert check(LABEL, value) is None, value


@pytest.mark.parametrize("kind", sorted(CASES))
def test_bad_value_message_names_label_value_and_expectation(kind):
    check, _, bad = CASES[kind]
    for value, expected in bad:
        with pytest.raises(DesignError) as info:
            check(LABEL, value)
        assert str(info.value) == f"{LABEL} = {value!r}: expected {expected}"


@pytest.mark.parametrize("kind", sorted(CASES))
def test_expected_phrase_is_plain_words(kind):
    """``expected`` (used for missing keys) is the phrase a range failure shows."""
    check, _, bad = CASES[kind]
    assert check.expected in {e for _, e in bad} or kind == "unit_vec3"
    # no internal names of kinds ("int_positive", "choice:left|right")
    assert not re.search(r"[a-z]_[a-z]|choice:", check.expected), check.expected


def test_validator_is_a_plain_callable_of_label_and_value():
    assert isinstance(v.positive, v.Validator)
    assert v.choice(("a", "b")) == v.Choice(("a", "b"))
    assert v.unit_vec3.expected == "a unit vector of 3 numbers"
    assert v.UNIT_TOL == 1e-3
