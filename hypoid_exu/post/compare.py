"""Time domain vs linear FRF: amplitude and phase of the compared outputs at one line.

The transfer ratio of each output is its phasor over the TE phasor, both taken from
the same coherent window, so the comparison does not depend on the time origin or on
the sine/cosine convention; it is compared with the linear module's FRF per unit ε.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..linear.frf import FRFResult
from .spectrum import harmonic_phasor, steady_residual

__all__ = ["OUTPUTS", "OutputComparison", "HarmonicComparison", "compare_harmonic"]

#: compared outputs: name -> unit
OUTPUTS: dict[str, str] = {
    "mesh_force": "N", "dte": "m", "pinion_bearing_x": "N", "pinion_bearing_y": "N",
    "pinion_bearing_z": "N",
}


@dataclass(frozen=True, kw_only=True)
class OutputComparison:
    """One output at one line: time domain against the linear FRF.

    Parameters
    ----------
    name : str
        Output name (:data:`OUTPUTS`).
    unit : str
        Its unit ("N" or "m").
    amplitude : float
        Amplitude in the time domain [unit].
    amplitude_frf : float
        Linear FRF × |ε| [unit].
    relative_error : float
        |A_td|/|A_frf| − 1 [-].
    phase_error_deg : float
        arg(H_td / H_frf) [deg], in (−180, 180].
    transfer, transfer_frf : complex
        H_td = X/ε from the time data and the FRF's value [unit/m].
    """

    name: str
    unit: str
    amplitude: float
    amplitude_frf: float
    relative_error: float
    phase_error_deg: float
    transfer: complex
    transfer_frf: complex

    def to_dict(self) -> dict[str, Any]:
        """JSON form: name, unit, amplitudes and errors."""
        return {"name": self.name, "unit": self.unit, "amplitude": self.amplitude,
                "amplitude_frf": self.amplitude_frf, "relative_error": self.relative_error,
                "phase_error_deg": self.phase_error_deg}


@dataclass(frozen=True, kw_only=True)
class HarmonicComparison:
    """All compared outputs at one excitation line.

    Parameters
    ----------
    freq_hz : float
        Excitation frequency [Hz].
    te_amplitude : float
        |ε| from the window [m].
    outputs : dict of str to OutputComparison
        Per output of :data:`OUTPUTS`.
    steady_residual : float
        Of F_δ, :func:`~hypoid_exu.post.spectrum.steady_residual` [-].
    window_s : float
        Length of the analysis window [s].
    extra : dict
        Further JSON entries.
    """

    freq_hz: float
    te_amplitude: float
    outputs: dict[str, OutputComparison]
    steady_residual: float
    window_s: float
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def mesh_force(self) -> OutputComparison:
        """The F_δ comparison."""
        return self.outputs["mesh_force"]

    def passes(self, *, amplitude_tol: float = 0.01, phase_tol_deg: float = 2.0,
               names: tuple[str, ...] = ("mesh_force",)) -> bool:
        """True when every output in ``names`` is within ``amplitude_tol`` [-] and
        ``phase_tol_deg`` [deg] of the FRF."""
        return all(abs(self.outputs[n].relative_error) <= amplitude_tol
                   and abs(self.outputs[n].phase_error_deg) <= phase_tol_deg for n in names)

    def to_dict(self) -> dict[str, Any]:
        """The per-frequency object of ``simulate --json`` (docs/design-file.md) plus details."""
        mf = self.mesh_force
        return {
            "freq_hz": self.freq_hz,
            "mesh_force_amplitude_N": mf.amplitude,
            "mesh_force_amplitude_frf_N": mf.amplitude_frf,
            "relative_error": mf.relative_error,
            "phase_error_deg": mf.phase_error_deg,
            "te_amplitude_m": self.te_amplitude,
            "steady_residual": self.steady_residual,
            "window_s": self.window_s,
            "outputs": {k: v.to_dict() for k, v in self.outputs.items()},
            **self.extra,
        }


def compare_harmonic(*, time: NDArray[np.float64], te: NDArray[np.float64],
                     signals: dict[str, NDArray[np.float64]], frf: FRFResult,
                     freq_hz: float, frf_index: int = 0) -> HarmonicComparison:
    """Compare ``signals`` (names of :data:`OUTPUTS`) with ``frf`` at ``freq_hz``.

    Parameters
    ----------
    time : numpy.ndarray
        Sample times [s], spanning a whole number of periods (coherent window).
    te : numpy.ndarray
        ε at those times [m].
    signals : dict of str to numpy.ndarray
        Outputs by name of :data:`OUTPUTS` [N or m].
    frf : FRFResult
        The linear FRF per unit TE.
    freq_hz : float
        Excitation frequency [Hz].
    frf_index : int
        Index of ``freq_hz`` in ``frf.freq_hz``.

    Returns
    -------
    HarmonicComparison
    """
    e = harmonic_phasor(time, te, freq_hz)
    ref = {
        "mesh_force": frf.mesh_force_per_te[frf_index],
        "dte": frf.dte_per_te[frf_index],
        "pinion_bearing_x": frf.bearing_force_per_te[1, frf_index],
        "pinion_bearing_y": frf.bearing_force_per_te[2, frf_index],
        "pinion_bearing_z": frf.bearing_force_per_te[3, frf_index],
    }
    out = {}
    for name, x in signals.items():
        h_td = complex(harmonic_phasor(time, x, freq_hz) / e)
        h_ref = complex(ref[name])
        ratio = h_td / h_ref
        out[name] = OutputComparison(
            name=name, unit=OUTPUTS[name], amplitude=float(abs(h_td) * abs(e)),
            amplitude_frf=float(abs(h_ref) * abs(e)), relative_error=abs(ratio) - 1.0,
            phase_error_deg=math.degrees(math.atan2(ratio.imag, ratio.real)),
            transfer=h_td, transfer_frf=h_ref)
    res = steady_residual(time, signals["mesh_force"], freq_hz)
    return HarmonicComparison(freq_hz=freq_hz, te_amplitude=float(abs(e)), outputs=out,
                              steady_residual=res, window_s=float(len(time) * (time[1] - time[0])))
