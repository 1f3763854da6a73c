"""Run length: the wall time of a number of solver steps and the refusal, before any
integration, of a run longer than its step budget."""

from __future__ import annotations

import math

import numpy as np

from ..errors import DesignError, SimulationError

__all__ = ["check_run_length", "run_time_estimate", "check_max_steps", "DEFAULT_MAX_STEPS",
           "STEPS_PER_SECOND", "STEPS_PER_SECOND_PYTHON"]

#: per run: ≈ 1 min of solver time at STEPS_PER_SECOND, ≈ 8 min at STEPS_PER_SECOND_PYTHON
DEFAULT_MAX_STEPS = 5_000_000
#: order of the measured solver speed (GA, modified Newton, sensors on; docs/exudyn.md) for
#: the run-time estimate in messages [steps/s]: the linear fixed mesh with the symbolic
#: connector (measured 9.6e4; with the Python TE function 6e4)
STEPS_PER_SECOND = 1e5
#: the same for the Python mesh user functions of the nonlinear meshes [steps/s]: the
#: contact law on the fixed mesh (measured 2.2e4), the spinning mesh (2.6e4 linear law,
#: 1.0e4-1.4e4 contact law on the TCA table)
STEPS_PER_SECOND_PYTHON = 1e4


def _rough_time(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.0f} h"
    return f"{seconds / 86400:.0f} days"


def check_max_steps(max_steps: int) -> None:
    if not (isinstance(max_steps, (int, np.integer)) and not isinstance(max_steps, bool)
            and max_steps >= 1):
        raise DesignError(f"{max_steps=}: expected a whole number >= 1 [steps]")


def run_time_estimate(steps: float, steps_per_second: float | None = None) -> str:
    """The rough wall time of ``steps`` solver steps, for messages.

    Parameters
    ----------
    steps : float
        Number of steps.
    steps_per_second : float, optional
        The solver speed of the run's connector [steps/s]; without it the range from
        :data:`STEPS_PER_SECOND` (symbolic linear mesh) to
        :data:`STEPS_PER_SECOND_PYTHON` (Python mesh user functions).

    Returns
    -------
    str
        E.g. ``"≈ 13 s at ~1e+04 steps/s"`` or ``"≈ 1 s to 13 s: ~1e+05 steps/s for the
        symbolic linear mesh, ~1e+04 for the Python mesh connector"``.
    """
    if steps_per_second is not None:
        if not (isinstance(steps_per_second, (int, float)) and math.isfinite(steps_per_second)
                and steps_per_second > 0):
            raise DesignError(f"{steps_per_second=}: expected a finite number > 0 [steps/s]")
        return f"≈ {_rough_time(steps / steps_per_second)} at ~{steps_per_second:.0e} steps/s"
    fast, slow = STEPS_PER_SECOND, STEPS_PER_SECOND_PYTHON
    return (f"≈ {_rough_time(steps / fast)} to {_rough_time(steps / slow)}: ~{fast:.0e}"
            f" steps/s for the symbolic linear mesh, ~{slow:.0e} for the Python mesh"
            " connector")


def check_run_length(steps: float, *, what: str, max_steps: int = DEFAULT_MAX_STEPS,
                     hint: str = "", steps_per_second: float | None = None) -> None:
    """Raise a one-line SimulationError when a planned run exceeds ``max_steps``.

    Parameters
    ----------
    steps : float
        Planned number of steps.
    what : str
        The run, for the message.
    max_steps : int
        Largest admissible number of steps.
    hint : str
        What to change, appended to the message (parameter names, e.g. ``step=``).
    steps_per_second : float, optional
        Solver speed of the run [steps/s] for the wall-time estimate, e.g.
        :data:`STEPS_PER_SECOND_PYTHON` for a spinning or contact mesh; default: the
        range of the connectors (:func:`run_time_estimate`).
    """
    check_max_steps(max_steps)
    if steps > max_steps:
        raise SimulationError(
            f"{what}: the run needs {steps:.3g} steps"
            f" ({run_time_estimate(steps, steps_per_second)}), more than max_steps ="
            f" {max_steps:.3g}" + (f"; {hint}" if hint else ""))
