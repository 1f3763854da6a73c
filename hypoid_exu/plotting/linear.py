"""Figures of the linear module: FRF curves (Figs 6-8, 9, 13), mode shapes (Fig. 4) and
modal strain energy bars (Fig. 5).  matplotlib is imported here only, with Agg."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .figure import finish_and_save, pyplot, save_figure

__all__ = ["plot_frf_curves", "plot_strain_energy", "plot_mode_shapes"]

_GROUP_SHORT = ("p-trans", "g-trans", "p-tors", "g-tors", "p-bend", "g-bend", "mesh")






def plot_frf_curves(freq_hz: NDArray[np.float64], curves: Mapping[str, NDArray], *,
                    title: str, ylabel: str, path: Path, logy: bool = True,
                    markers: Sequence[float] = ()) -> None:
    """Magnitude of each complex curve over frequency [Hz]; dashed lines at ``markers``."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    styles = ("-", "--", "-.", ":")
    any_positive = False
    for i, (label, y) in enumerate(curves.items()):
        mag = np.abs(y)
        if logy and not np.any(mag > 0):
            ax.plot([], [], styles[i % len(styles)], label=f"{label} (identically 0)")
            continue
        any_positive = True
        ax.plot(freq_hz, mag, styles[i % len(styles)], lw=1.2, label=label)
    for f in markers:
        ax.axvline(f, color="0.8", lw=0.8, zorder=0)
    if logy and any_positive:
        ax.set_yscale("log")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(ylabel)
    wrapped = "\n".join(textwrap.fill(line, 95) for line in title.split("\n"))
    finish_and_save(fig, ax, title=wrapped, path=path, fontsize=9)


def plot_strain_energy(modal, modes: Sequence[int], path: Path,
                       paper_freq: Mapping[int, float] | None = None) -> None:
    """Fig. 5: modal strain-energy fractions of the 7 groups for the given mode numbers."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(modes), figsize=(2.6 * len(modes), 3.2), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, r in zip(axes, modes, strict=True):
        e = modal.strain_energy[r - 1]
        ax.bar(np.arange(1, 8), e, color="tab:blue")
        ax.set_xticks(np.arange(1, 8))
        ax.set_xticklabels([str(i) for i in range(1, 8)])
        ref = f" (paper {paper_freq[r]:.1f})" if paper_freq and r in paper_freq else ""
        ax.set_title(f"mode {r}: {modal.frequencies_hz[r - 1]:.1f} Hz{ref}", fontsize=8)
        ax.set_ylim(0, 1)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_ylabel("strain energy fraction")
    fig.text(0.5, 0.01, "groups: " + ", ".join(f"{i + 1} {g}" for i, g in
                                              enumerate(_GROUP_SHORT)), ha="center", fontsize=7)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    save_figure(fig, path)


def plot_mode_shapes(system, modal, modes: Sequence[int], path: Path) -> None:
    """Fig. 4 style: pinion and gear axes and the mesh line, original (solid) and
    deflected (dashed), for each mode; displacements scaled for visibility.

    ``system`` must be in physical coordinates.
    """
    plt = pyplot()
    mv = system.mesh
    fig = plt.figure(figsize=(3.2 * len(modes), 3.4))
    half = 0.04  # [m] drawn half-length of each body's axis
    for k, r in enumerate(modes):
        ax = fig.add_subplot(1, len(modes), k + 1, projection="3d")
        phi = modal.modes[:, r - 1]
        bodies = ((mv.pinion_centroid_f, mv.pinion_frame, phi[1:7]),
                  (mv.gear_centroid_f, mv.gear_frame, phi[8:14]))
        # scale: largest point displacement drawn as 15 mm
        disp: list[float] = []
        for _c, _lam, q in bodies:
            for s in (-half, half):
                p_local = np.array([0.0, s, 0.0])
                disp.append(float(np.linalg.norm(q[:3] + np.cross(q[3:], p_local))))
        scale = 0.015 / max(max(disp), 1e-30)
        spokes = (mv.r1, mv.r2)  # centroid -> mesh point, rigid with the body
        for (c, lam, q), spoke, color in zip(bodies, spokes, ("tab:red", "tab:blue"),
                                             strict=True):
            for seg in ((np.array([0.0, -half, 0.0]), np.array([0.0, half, 0.0])),
                        (np.zeros(3), spoke)):
                pts0 = np.array([c + lam @ pl for pl in seg]) * 1e3
                pts1 = np.array([c + lam @ (pl + scale * (q[:3] + np.cross(q[3:], pl)))
                                 for pl in seg]) * 1e3
                ax.plot(*pts0.T, "-", color=color, lw=2)
                ax.plot(*pts1.T, "--", color=color, lw=1.5)
        p = mv.mesh_point.position * 1e3
        n = mv.mesh_point.normal * 20.0
        ax.plot(*np.array([p - n, p + n]).T, "-", color="0.3", lw=1)
        ax.set_title(f"mode {r}: {modal.frequencies_hz[r - 1]:.1f} Hz\n"
                     f"pinion red, gear blue; dashed deflected", fontsize=8)
        ax.set_box_aspect((1, 1.6, 0.6))
        ax.set_xlabel("x_f [mm]", fontsize=7)
        ax.set_ylabel("y_f [mm]", fontsize=7)
        ax.set_zlabel("z_f [mm]", fontsize=7)
        ax.tick_params(labelsize=6)
    fig.tight_layout()
    save_figure(fig, path)
