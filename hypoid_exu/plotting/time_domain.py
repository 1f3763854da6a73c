"""Figures of the Exudyn time-domain runs: time history, spectrum over the FRF, FRF estimate.

matplotlib is imported lazily with the Agg backend; every figure is written completely
or not at all (:func:`hypoid_exu.plotting.figure.save_figure`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .figure import finish_and_save, pyplot, save_figure

__all__ = ["plot_harmonic_run", "plot_frf_estimate", "plot_eigen_comparison"]


def plot_harmonic_run(*, time: NDArray[np.float64], mesh_force: NDArray[np.float64],
                      te: NDArray[np.float64], spectrum_freq_hz: NDArray[np.float64],
                      spectrum_amplitude: NDArray[np.float64],
                      frf_freq_hz: NDArray[np.float64], frf_amplitude: NDArray[np.float64],
                      freq_hz: float, amplitude_td: float, amplitude_frf: float,
                      title: str, path: Path) -> None:
    """Top: F_δ(t) and ε(t) over the analysis window; bottom: spectrum over |FRF|·|ε|."""
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5))
    n_show = min(len(time), int(round(6 / (freq_hz * (time[1] - time[0])))) + 1)
    a1.plot(time[-n_show:] * 1e3, mesh_force[-n_show:], lw=1.2, label="F_δ (Exudyn) [N]")
    a1b = a1.twinx()
    a1b.plot(time[-n_show:] * 1e3, te[-n_show:] * 1e6, "--", color="0.5", lw=1.0,
             label="ε [µm]")
    a1.set_xlabel("time [ms]")
    a1.set_ylabel("F_δ [N]")
    a1b.set_ylabel("ε [µm]")
    a1.set_title(title, fontsize=10)
    a1.grid(True, alpha=0.3)
    a1.legend(loc="upper left", fontsize=8)
    a1b.legend(loc="upper right", fontsize=8)
    a2.semilogy(frf_freq_hz, frf_amplitude, lw=1.0, label="linear FRF |F_δ/ε|·|ε|")
    keep = spectrum_amplitude > 1e-12 * max(spectrum_amplitude.max(), 1e-300)
    a2.semilogy(spectrum_freq_hz[keep], spectrum_amplitude[keep], ".", ms=3, color="C1",
                label="Exudyn spectrum of F_δ")
    a2.plot([freq_hz], [amplitude_frf], "o", mfc="none", color="C0", ms=9)
    a2.plot([freq_hz], [amplitude_td], "x", color="C3", ms=9,
            label=f"{freq_hz:g} Hz: {amplitude_td:.4g} N vs {amplitude_frf:.4g} N")
    a2.set_xlim(frf_freq_hz[0], frf_freq_hz[-1])
    a2.set_ylim(max(1e-6 * amplitude_frf, frf_amplitude.min() * 0.5),
                max(frf_amplitude.max(), amplitude_td) * 2)
    a2.set_xlabel("frequency [Hz]")
    a2.set_ylabel("|F_δ| [N]")
    a2.grid(True, which="both", alpha=0.3)
    a2.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def plot_frf_estimate(*, freq_hz: NDArray[np.float64], estimate: NDArray[np.complex128],
                      reference: NDArray[np.complex128], peaks_hz: Sequence[float],
                      title: str, path: Path) -> None:
    """|H1| from the time data over the modal FRF, F_δ per µm TE [N/µm]."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.semilogy(freq_hz, np.abs(reference) * 1e-6, lw=1.4, label="modal FRF (linear module)")
    ax.semilogy(freq_hz, np.abs(estimate) * 1e-6, "--", lw=1.0,
                label="H1 from Exudyn time data (scipy csd/welch)")
    for f in peaks_hz:
        ax.axvline(f, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|F_δ| per µm TE [N/µm]")
    finish_and_save(fig, ax, title=title, path=path)


def plot_eigen_comparison(*, linear_hz: NDArray[np.float64], exudyn_hz: NDArray[np.float64],
                          title: str, path: Path) -> None:
    """Relative deviation of Exudyn's eigenfrequencies from the linear module's (elastic)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    modes = np.arange(2, len(linear_hz) + 1)
    rel = np.abs(exudyn_hz[1:] / linear_hz[1:] - 1.0)
    ax.semilogy(modes, np.maximum(rel, 1e-17), "o-")
    ax.axhline(1e-6, color="C3", ls="--", lw=1, label="tolerance 1e-6")
    ax.set_xlabel("mode")
    ax.set_ylabel("|f_Exudyn / f_linear − 1|")
    finish_and_save(fig, ax, title=title, path=path)
