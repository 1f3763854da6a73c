"""Run planning from the linear model, before any run: time step, settling time, analysis
window, run length (a stage of its own, after linear and before the studies that run).

* **Step.** GA with ρ∞ = 1 is the trapezoidal rule, whose steady-state response to a
  harmonic force at ω equals the exact FRF at the warped frequency
  ω̃ = (2/h) tan(ωh/2), a relative shift Δ ≈ (ωh)²/12.  The resulting error of an output
  H is ≈ Δ·|d ln H / d ln ω| (amplitude and phase together), so the step is chosen from
  the local log-slope of the linear FRF of the compared outputs: (ωh)²/12 ≤ tol / slope.
  Near a lightly damped resonance the slope is ≈ 1/ξ_r, so the step follows the modal
  damping there.  The step is rounded down to a whole number of steps per period of the
  highest frequency (coherent sampling).
* **Settling.** From rest, every elastic mode r carries a free transient of modal
  amplitude ≤ |η̂_r| max(1, ω/ω_r) (it cancels the steady state's displacement and
  velocity at t = 0).  The settling time is the first t at which the summed transient
  contribution to each compared output is below ``transient_tol`` times that output's
  steady amplitude.  The transient decays as the *integrator* damps it, not as the
  continuous system does: the trapezoidal rule maps each modal pole s_r to
  z_r = (1 + s_r h/2)/(1 − s_r h/2), i.e. a decay rate σ̃_r(h) = −ln|z_r|/h
  (:func:`discrete_decay_rate`), which tends to ξ_r ω_r for ω_r h → 0 but to only
  ≈ 4ξ_r/(ω_r h²) for ω_r h ≫ 1 (an unresolved mode is hardly damped: at
  5 Hz with h = 3.45 ms the 3121 Hz mode loses 0.26 % per step).  Unresolved modes are
  still exact in the steady state (the warp acts on the excitation frequency only), so
  the step is not forced down to 1/ω_max; instead the planner tries the accuracy step
  and successive halvings down to ω_max h ≤ 1/2 and keeps the one with the fewest
  total steps (settling with σ̃_r(h) plus the window).
* **Run length.** A plan whose steps exceed ``max_steps`` (default
  :data:`DEFAULT_MAX_STEPS`) is refused before any integration, with the estimated
  steps and wall time and what to change.  The wall time depends on the mesh connector:
  about :data:`STEPS_PER_SECOND` steps/s for the linear fixed mesh with the symbolic
  connector, down to about :data:`STEPS_PER_SECOND_PYTHON` for the Python user functions
  of the spinning and contact meshes (docs/exudyn.md, benchmarks); a caller that knows
  its connector passes its rate, otherwise the message gives the range.

The package holds one job per module: :mod:`.settling` (step accuracy and the decay of the
transient), :mod:`.budget` (run length and wall time), :mod:`.harmonic` (a harmonic run)
and :mod:`.broadband` (a multi-sine run).
"""

from .broadband import BroadbandPlan, plan_broadband
from .budget import (
    DEFAULT_MAX_STEPS,
    STEPS_PER_SECOND,
    STEPS_PER_SECOND_PYTHON,
    check_run_length,
    run_time_estimate,
)
from .harmonic import HarmonicPlan, plan_harmonic
from .settling import (
    DEFAULT_STEP_TOL,
    DEFAULT_TRANSIENT_TOL,
    MIN_STEPS_PER_EXCITATION_PERIOD,
    decay_settling_time,
    discrete_decay_rate,
    output_log_slope,
    settling_time,
)

__all__ = ["HarmonicPlan", "BroadbandPlan", "plan_harmonic", "plan_broadband",
           "output_log_slope", "settling_time", "decay_settling_time", "discrete_decay_rate",
           "check_run_length", "DEFAULT_STEP_TOL", "DEFAULT_TRANSIENT_TOL",
           "DEFAULT_MAX_STEPS", "STEPS_PER_SECOND", "STEPS_PER_SECOND_PYTHON",
           "run_time_estimate", "MIN_STEPS_PER_EXCITATION_PERIOD"]
