"""Broadband TE run: one periodic multi-sine, FRF estimated from the time data.

The multi-sine (Schroeder phases, equal lines on a grid of ``resolution_hz``) is
periodic with T = 1/resolution.  The run waits until every elastic mode has decayed by
``transient_tol`` (ln(1/tol)/min ξ_r ω_r, rounded up to whole periods), then records
``periods`` periods; H1 = P_xy/P_xx (scipy ``csd``/``welch``, one-period boxcar
segments) estimates F_δ/ε, which is compared with the linear module's modal FRF at the
lines nearest the resonance peaks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..design.spec import GearSetDesign
from ..errors import DesignError, SimulationError
from ..linear.frf import frequency_response
from ..linear.modal import modal_analysis
from ..linear.system import build_linear_system
from ..mesh.force_law import multisine_te, sampled_on_grid
from ..post.frf_estimate import FRFEstimate, estimate_frf, peak_comparison
from ..post.planning import DEFAULT_TRANSIENT_TOL, decay_settling_time
from .model import build_model, mesh_force_law
from .simulate import TimeResponse, simulate

__all__ = ["BroadbandRun", "run_broadband", "parse_band", "CRITICAL_MODES"]

#: the five critical modes of Table 4 (1-based mode numbers)
CRITICAL_MODES = (2, 4, 8, 12, 14)
_PEAK_STEP_TOL = 0.02  # allowed warp/ξ_r at each resonance in the band (measured 0.3 % at the
# peaks, acceptance 3 %)
_OVERSAMPLE = 2.5  # recorded samples per period of the highest line, at least


@dataclass(frozen=True, kw_only=True)
class BroadbandRun:
    estimate: FRFEstimate  # H1 of F_δ/ε [N/m]
    reference: np.ndarray  # modal FRF F_δ/ε at estimate.freq_hz [N/m]
    peaks: list[dict[str, float]]
    response: TimeResponse
    band_hz: tuple[float, float]
    resolution_hz: float
    rms_m: float
    settle_s: float

    def max_peak_error(self) -> float:
        return max(abs(p["relative_error"]) for p in self.peaks)

    def to_dict(self) -> dict[str, Any]:
        return {"band_hz": list(self.band_hz), "resolution_hz": self.resolution_hz,
                "te_rms_um": self.rms_m * 1e6, "settle_s": self.settle_s,
                "segments": self.estimate.n_segments, "peaks": self.peaks,
                "max_peak_relative_error": self.max_peak_error(),
                "steps": self.response.steps, "step_s": self.response.step,
                "wall_s": self.response.wall_s, "connector": self.response.connector}


def parse_band(text: str) -> tuple[float, float]:
    """``"50:4000"`` -> (50.0, 4000.0) [Hz]."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise DesignError(f"--te-broadband {text!r}: expected FMIN:FMAX in Hz,"
                          " e.g. 50:4000") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise DesignError(f"--te-broadband {text!r}: expected 0 < FMIN < FMAX [Hz]")
    return lo, hi


def run_broadband(design: GearSetDesign, band_hz: tuple[float, float], *,
                  rms: float = 1e-6, resolution_hz: float = 1.0, periods: int = 2,
                  connector: str = "auto", step: float | None = None,
                  transient_tol: float = DEFAULT_TRANSIENT_TOL,
                  verbose: bool = False) -> BroadbandRun:
    """Multi-sine TE of RMS ``rms`` [m] over ``band_hz``; H1 estimate vs modal FRF."""
    if not (math.isfinite(rms) and rms > 0):
        raise DesignError(f"TE RMS = {rms!r}: expected a finite number > 0 [m]")
    if not (isinstance(periods, int) and periods >= 1):
        raise DesignError(f"{periods=}: expected a whole number >= 1")
    mesh_force_law(design)
    exc = multisine_te(band_hz[0], band_hz[1], resolution_hz=resolution_hz, rms_m=rms)
    system = build_linear_system(design)
    modal = modal_analysis(system)
    f_top = max(exc.frequencies)
    # step: warp (ωh)²/12 ≤ tol·ξ_r at each elastic mode inside the band
    r0 = modal.n_rigid
    w_r, z_r = modal.omega[r0:], modal.damping_ratio[r0:]
    inside = w_r <= 2 * math.pi * band_hz[1] * 1.05
    h_auto = float(np.min(np.sqrt(12 * _PEAK_STEP_TOL * z_r[inside]) / w_r[inside])) \
        if inside.any() else 1.0 / (20 * f_top)
    h_auto = min(h_auto, 1.0 / (20 * f_top))
    period = 1.0 / resolution_hz
    h_try = h_auto if step is None else step
    if h_try > 1.0 / (20 * f_top):
        raise SimulationError(f"step {h_try:.3g} s cannot resolve the {f_top:g} Hz line (need"
                              f" <= {1.0 / (20 * f_top):.3g} s)")
    n_per = math.ceil(period / h_try - 1e-9)
    h = period / n_per
    every = max(1, int(math.floor(1.0 / (2 * _OVERSAMPLE * f_top * h))))
    while n_per % every:
        every -= 1
    settle = math.ceil(decay_settling_time(modal, transient_tol=transient_tol) / period
                       - 1e-9) * period
    # thousands of lines: tabulate one period on the step grid (exact at the step times
    # where GA evaluates the force) and use the Python connector's table look-up
    table = sampled_on_grid(exc, time_step=h, period=period)
    model = build_model(design, excitation=table, connector=connector)
    resp = simulate(model, step=h, end_time=settle + periods * period, record_from=settle,
                    write_every=every, verbose=verbose)
    te = exc.value(resp.time)  # the exact multi-sine at the recorded times
    est = estimate_frf(resp.time, te, resp.mesh_force, segment_s=period,
                       lines_hz=np.asarray(exc.frequencies))
    ref = frequency_response(system, est.freq_hz, modal=modal).mesh_force_per_te
    peaks_hz = modal.frequencies_hz[np.array(CRITICAL_MODES) - 1]
    peaks_hz = peaks_hz[(peaks_hz >= band_hz[0]) & (peaks_hz <= band_hz[1])]
    return BroadbandRun(estimate=est, reference=ref,
                        peaks=peak_comparison(est, ref, peaks_hz), response=resp,
                        band_hz=band_hz, resolution_hz=resolution_hz, rms_m=rms,
                        settle_s=settle)
