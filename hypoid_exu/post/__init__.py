"""Post-processing of time histories: spectra, FRF comparison, FRF estimation (the run
planning before them is :mod:`hypoid_exu.planning`).

numpy/scipy only (no exudyn, no matplotlib) and nothing downstream (no files: writing
lives in :mod:`hypoid_exu.report.time_domain_outputs`).
"""

from .compare import OUTPUTS, HarmonicComparison, OutputComparison, compare_harmonic
from .spectrum import Spectrum, amplitude_spectrum, harmonic_phasor, steady_residual

__all__ = [
    "OUTPUTS",
    "HarmonicComparison",
    "OutputComparison",
    "Spectrum",
    "amplitude_spectrum",
    "compare_harmonic",
    "harmonic_phasor",
    "steady_residual",
]
