"""Speed and frequency ranges and plain numbers of the speed-study flags, checked before
anything is loaded or created."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError

__all__ = ["parse_span", "parse_grid", "parse_number", "parse_orders", "MAX_POINTS"]

#: most points a swept range may hold
MAX_POINTS = 2000


def _floats(flag: str, text: str, parts: int, form: str, unit: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(":")]
    except ValueError:
        values = []
    if len(values) != parts or not all(math.isfinite(v) for v in values):
        raise DesignError(f"{flag} {text!r}: expected {form} in {unit}")
    return values


def parse_span(flag: str, text: str, unit: str, example: str) -> tuple[float, float]:
    """``"A:B"`` -> (A, B), two different values > 0 (B < A runs downwards)."""
    a, b = _floats(flag, text, 2, f"A:B (e.g. {example})", unit)
    if a <= 0.0 or b <= 0.0 or a == b:
        raise DesignError(f"{flag} {text!r}: expected two different values > 0 [{unit}]")
    return a, b


def parse_grid(flag: str, text: str, unit: str, example: str) -> NDArray[np.float64]:
    """``"A:B:STEP"`` -> A, A+STEP, ... up to B (included when on the grid), A < B."""
    a, b, step = _floats(flag, text, 3, f"A:B:STEP (e.g. {example})", unit)
    if not (0.0 < a < b and step > 0.0):
        raise DesignError(f"{flag} {text!r}: expected 0 < A < B and STEP > 0 [{unit}]; the"
                          " direction is set with --direction")
    n = int(math.floor((b - a) / step + 1e-9)) + 1
    if n < 2:
        raise DesignError(f"{flag} {text!r}: STEP {step:g} leaves one point; expected at"
                          " least two")
    if n > MAX_POINTS:
        raise DesignError(f"{flag} {text!r}: {n} points, expected at most {MAX_POINTS}")
    return np.asarray(a + step * np.arange(n), dtype=np.float64)


def parse_number(flag: str, text: str | None, *, unit: str, low: float | None = None,
                 strict: bool = True) -> float | None:
    """A finite number (None when the flag is absent), optionally above ``low``."""
    if text is None:
        return None
    bound = "" if low is None else f" {'>' if strict else '>='} {low:g}"
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or (low is not None and (value <= low if strict
                                                          else value < low)):
        raise DesignError(f"{flag} {text!r}: expected a finite number{bound} [{unit}]")
    return value


def parse_orders(flag: str, text: str) -> tuple[int, ...]:
    """``"1,2,3"`` -> (1, 2, 3): whole mesh orders >= 1, each once."""
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        values = []
    if not values or any(not (math.isfinite(v) and v >= 1 and v == int(v)) for v in values) \
            or len(set(values)) != len(values):
        raise DesignError(f"{flag} {text!r}: expected whole mesh orders >= 1, comma-separated"
                          " (e.g. 1,2,3)")
    return tuple(int(v) for v in values)
