"""Post-processing of time histories: spectra, FRF comparison, FRF estimation, planning.

numpy/scipy only (no exudyn, no matplotlib) and nothing downstream (no files: writing
lives in :mod:`hypoid_exu.report.time_domain_outputs`).
"""

from .compare import OUTPUTS, HarmonicComparison, OutputComparison, compare_harmonic
from .planning import (
    BroadbandPlan,
    HarmonicPlan,
    discrete_decay_rate,
    plan_broadband,
    plan_harmonic,
    settling_time,
)
from .spectrum import Spectrum, amplitude_spectrum, harmonic_phasor, steady_residual

__all__ = [
    "OUTPUTS",
    "BroadbandPlan",
    "HarmonicComparison",
    "HarmonicPlan",
    "OutputComparison",
    "Spectrum",
    "amplitude_spectrum",
    "compare_harmonic",
    "discrete_decay_rate",
    "harmonic_phasor",
    "plan_broadband",
    "plan_harmonic",
    "settling_time",
    "steady_residual",
]
