"""Figures of the Exudyn time-domain runs: time history, spectrum over the FRF, FRF estimate,
the spinning run (mesh force, loaded TE, mesh-order spectrum).

matplotlib is imported lazily with the Agg backend; every figure is written completely
or not at all (:func:`hypoid_exu.plotting.figure.save_figure`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .figure import finish_and_save, legend_outside, new_figure, save_figure, wrap_title

__all__ = ["plot_harmonic_run", "plot_frf_estimate", "plot_eigen_comparison",
           "plot_spinning_run"]

_ARCSEC = 3600.0 * 180.0 / np.pi  # arcsec per rad


def plot_harmonic_run(*, time: NDArray[np.float64], tooth_force: NDArray[np.float64],
                      te: NDArray[np.float64], spectrum_freq_hz: NDArray[np.float64],
                      spectrum_amplitude: NDArray[np.float64],
                      frf_freq_hz: NDArray[np.float64], frf_amplitude: NDArray[np.float64],
                      freq_hz: float, amplitude_td: float, amplitude_frf: float,
                      title: str, path: Path) -> None:
    """Top: the tooth force F(t) = −F_δ(t) (compression positive) and ε(t) over the
    analysis window; bottom: its spectrum over |FRF|·|ε| (|F| = |F_δ|)."""
    fig, (a1, a2) = new_figure((9.0, 7.0), nrows=2)
    n_show = min(len(time), int(round(6 / (freq_hz * (time[1] - time[0])))) + 1)
    a1.plot(time[-n_show:] * 1e3, tooth_force[-n_show:], lw=1.2,
            label="$F = -F_\\delta$ (Exudyn) [N]")
    a1b = a1.twinx()
    a1b.plot(time[-n_show:] * 1e3, te[-n_show:] * 1e6, "--", color="0.5", lw=1.0,
             label="$\\varepsilon$ [µm]")
    a1.set_xlabel("time [ms]")
    a1.set_ylabel("tooth force F, compression + [N]")
    a1b.set_ylabel("$\\varepsilon$ [µm]")
    a1.set_title(wrap_title(title), fontsize=10)
    a1.grid(True, alpha=0.3)
    legend_outside(fig, [a1, a1b], where="upper")
    a2.semilogy(frf_freq_hz, frf_amplitude, lw=1.0,
                label="linear FRF $|F_\\delta/\\varepsilon|\\cdot|\\varepsilon|$")
    keep = spectrum_amplitude > 1e-12 * max(spectrum_amplitude.max(), 1e-300)
    a2.semilogy(spectrum_freq_hz[keep], spectrum_amplitude[keep], ".", ms=3, color="C1",
                label="Exudyn spectrum of $F_\\delta$")
    a2.plot([freq_hz], [amplitude_frf], "o", mfc="none", color="C0", ms=9)
    a2.plot([freq_hz], [amplitude_td], "x", color="C3", ms=9,
            label=f"{freq_hz:g} Hz: {amplitude_td:.4g} N vs {amplitude_frf:.4g} N")
    a2.set_xlim(frf_freq_hz[0], frf_freq_hz[-1])
    a2.set_ylim(max(1e-6 * amplitude_frf, frf_amplitude.min() * 0.5),
                max(frf_amplitude.max(), amplitude_td) * 2)
    a2.set_xlabel("frequency [Hz]")
    a2.set_ylabel("$|F_\\delta|$ [N]")
    a2.grid(True, which="both", alpha=0.3)
    legend_outside(fig, a2, where="below")
    save_figure(fig, path)


def plot_frf_estimate(*, freq_hz: NDArray[np.float64], estimate: NDArray[np.complex128],
                      reference: NDArray[np.complex128], peaks_hz: Sequence[float],
                      title: str, path: Path) -> None:
    """|H1| from the time data over the modal FRF, F_δ per µm TE [N/µm]."""
    fig, ax = new_figure((10.0, 4.6))
    ax.semilogy(freq_hz, np.abs(reference) * 1e-6, lw=1.4, label="modal FRF (linear module)")
    ax.semilogy(freq_hz, np.abs(estimate) * 1e-6, "--", lw=1.0,
                label="H1 from Exudyn time data (scipy csd/welch)")
    for f in peaks_hz:
        ax.axvline(f, color="0.8", lw=0.8, zorder=0)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("$|F_\\delta|$ per µm TE [N/µm]")
    finish_and_save(fig, ax, title=title, path=path)


def plot_eigen_comparison(*, linear_hz: NDArray[np.float64], exudyn_hz: NDArray[np.float64],
                          title: str, path: Path) -> None:
    """Relative deviation of Exudyn's eigenfrequencies from the linear module's (elastic)."""
    fig, ax = new_figure((8.5, 3.6))
    modes = np.arange(2, len(linear_hz) + 1)
    rel = np.abs(exudyn_hz[1:] / linear_hz[1:] - 1.0)
    ax.semilogy(modes, np.maximum(rel, 1e-17), "o-")
    ax.axhline(1e-6, color="C3", ls="--", lw=1, label="tolerance 1e-6")
    ax.set_xlabel("mode")
    ax.set_ylabel("$|f_\\mathrm{Exudyn}/f_\\mathrm{linear} - 1|$ [-]")
    finish_and_save(fig, ax, title=title, path=path)


def plot_spinning_run(*, time: NDArray[np.float64], tooth_force: NDArray[np.float64],
                      pair_forces: Mapping[str, NDArray[np.float64]],
                      pinion_roll: NDArray[np.float64], gear_lead: NDArray[np.float64],
                      mesh_frequency_hz: float, spectrum_order: NDArray[np.float64],
                      spectrum_amplitude: NDArray[np.float64],
                      order_amplitudes: Sequence[float], title: str, path: Path,
                      periods_shown: int = 4, max_order: float = 12.0) -> None:
    """Spinning run: tooth forces over a few mesh periods, loaded TE, mesh-order spectrum.

    Top: the total normal tooth force and the force of every pair and flank that carries
    load (above 0.1 % of the total) over the last ``periods_shown`` mesh periods of the
    window; middle: the loaded TE (gear lead about its mean over the window) against the
    pinion roll over the same periods; bottom: the amplitude spectrum of the mesh force
    over the window in mesh orders, with the run's amplitudes at orders 1-3 marked.

    Parameters
    ----------
    time : numpy.ndarray
        Sample times of the analysis window [s], uniform.
    tooth_force : numpy.ndarray
        Total normal tooth force [N], compression positive.
    pair_forces : mapping of str to numpy.ndarray
        Label (e.g. ``"drive pair -1"``) -> force of that pair and flank [N].
    pinion_roll : numpy.ndarray
        Pinion roll φ₁′ [rad].
    gear_lead : numpy.ndarray
        Gear lead d = φ₂′ − (N₁/N₂)φ₁′ [rad].
    mesh_frequency_hz : float
        f_m [Hz].
    spectrum_order : numpy.ndarray
        Mesh orders of the spectrum (per tooth pass of the pinion roll) [-].
    spectrum_amplitude : numpy.ndarray
        Amplitudes of the mesh force at those frequencies [N].
    order_amplitudes : sequence of float
        The run's amplitudes at mesh orders 1, 2, 3, ... [N].
    title : str
        Figure title.
    path : pathlib.Path
        PNG file, written completely or not at all.

    Other Parameters
    ----------------
    periods_shown : int
        Mesh periods shown in the top and middle panels.
    max_order : float
        Right end of the spectrum axis [mesh orders].
    """
    fig, (a1, a2, a3) = new_figure((10.0, 9.0), nrows=3)
    h = float(time[1] - time[0])
    n_show = min(len(time), int(round(periods_shown / (mesh_frequency_hz * h))) + 1)
    shown = slice(len(time) - n_show, None)
    t_ms = (time[shown] - time[shown][0]) * 1e3
    a1.plot(t_ms, tooth_force[shown] * 1e-3, color="k", lw=1.4, label="total")
    # pairs that carry load in the shown span (more than 0.1 % of the largest total)
    floor_force = 1e-3 * max(float(np.max(np.abs(tooth_force[shown]))), 1e-300)
    for label, force in pair_forces.items():
        if np.max(np.abs(force[shown])) > floor_force:
            a1.plot(t_ms, force[shown] * 1e-3, lw=1.0, label=label)
    a1.set_xlabel(f"time from t = {time[shown][0]:.4g} s [ms]")
    a1.set_ylabel("normal tooth force [kN]")
    a1.set_title(wrap_title(title), fontsize=10)
    a1.grid(True, alpha=0.3)
    legend_outside(fig, a1, where="upper")
    te = (gear_lead - gear_lead.mean()) * _ARCSEC
    roll_deg = np.degrees(pinion_roll[shown] - pinion_roll[shown][0])
    a2.plot(roll_deg, te[shown], lw=1.2, color="C0")
    a2.set_xlabel("pinion roll from the first shown sample [deg]")
    a2.set_ylabel("loaded TE (gear lead) [arcsec]")
    a2.set_title(f"loaded TE, {np.ptp(te):.4g} arcsec peak-to-peak over the window",
                 fontsize=9)
    a2.grid(True, alpha=0.3)
    keep = (spectrum_order > 0) & (spectrum_order <= max_order)
    amp = spectrum_amplitude[keep]
    floor = max(float(amp.max()) if amp.size else 0.0, 1e-300) * 1e-9
    a3.semilogy(spectrum_order[keep], np.maximum(amp, floor), lw=0.8, color="C0",
                label="spectrum of the mesh force")
    ks = np.arange(1, len(order_amplitudes) + 1)
    a3.plot(ks, np.maximum(np.asarray(order_amplitudes, float), floor), "o", mfc="none",
            color="C3", ms=8, label="orders " + ", ".join(
                f"{k}: {a:.3g} N" for k, a in zip(ks, order_amplitudes, strict=True)))
    a3.set_xlim(0.0, max_order)
    a3.set_xlabel(f"mesh order (per tooth pass over the pinion roll; {mesh_frequency_hz:.4g} Hz"
                  " at the mean speed)")
    a3.set_ylabel("|F| [N]")
    a3.grid(True, which="both", alpha=0.3)
    legend_outside(fig, a3, where="below")
    save_figure(fig, path)
