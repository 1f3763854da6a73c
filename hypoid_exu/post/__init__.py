"""Post-processing of time histories: spectra, FRF comparison, FRF estimation, planning.

numpy/scipy only (no exudyn, no matplotlib).
"""

from .compare import OUTPUTS, HarmonicComparison, OutputComparison, compare_harmonic
from .planning import HarmonicPlan, plan_harmonic, settling_time
from .spectrum import Spectrum, amplitude_spectrum, harmonic_phasor, steady_residual

__all__ = [
    "OUTPUTS",
    "HarmonicComparison",
    "HarmonicPlan",
    "OutputComparison",
    "Spectrum",
    "amplitude_spectrum",
    "compare_harmonic",
    "harmonic_phasor",
    "plan_harmonic",
    "settling_time",
    "steady_residual",
]
