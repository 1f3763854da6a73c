"""The Campbell diagram: natural frequencies against pinion speed, the mesh-order lines and
the critical speeds where they meet.  matplotlib is imported here only, with Agg."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .figure import figure_title, pyplot, save_figure

__all__ = ["plot_campbell", "TITLE"]

#: the figure's title
TITLE = "Campbell diagram: natural frequencies against pinion speed"
# headroom above the highest natural frequency [-]
_TOP = 1.08
# dash patterns of the order lines, one per order (all dashed, told apart)
_DASHES = ((0, (6, 3)), (0, (9, 3, 2, 3)), (0, (3, 2)), (0, (12, 3, 2, 3, 2, 3)))


#: label positions tried around a marker, in order: (dx, dy) [points], ha, va
_LABEL_SPOTS = ((0, -6, "center", "top"), (0, 6, "center", "bottom"),
                (6, 0, "left", "center"), (-6, 0, "right", "center"),
                (0, -16, "center", "top"), (0, 16, "center", "bottom"),
                (14, -10, "left", "top"), (-14, 10, "right", "bottom"),
                (14, 10, "left", "bottom"), (-14, -10, "right", "top"))


def _label_critical_speeds(fig: Any, ax: Any, speeds: list[Any]) -> None:
    """Label each critical-speed marker with its speed [rpm], each label at the first spot
    of :data:`_LABEL_SPOTS` that overlaps neither a label already placed nor a marker
    (at low speed the critical speeds of several orders and modes crowd together)."""
    renderer = fig.canvas.get_renderer()
    markers = [ax.transData.transform((s.speed_rpm, s.frequency_hz)) for s in speeds]
    r_px = 4.0 * fig.dpi / 72.0  # half the marker's size, 6 points across, and its edge
    taken = [(x - r_px, y - r_px, x + r_px, y + r_px) for x, y in markers]

    def free(box: Any) -> bool:
        return all(box.x1 <= x0 or box.x0 >= x1 or box.y1 <= y0 or box.y0 >= y1
                   for x0, y0, x1, y1 in taken)

    for s in speeds:
        for dx, dy, ha, va in _LABEL_SPOTS:
            text = ax.annotate(f"{s.speed_rpm:.0f}", (s.speed_rpm, s.frequency_hz),
                               xytext=(dx, dy), textcoords="offset points", fontsize=6.5,
                               color="tab:red", ha=ha, va=va, zorder=5,
                               bbox=dict(boxstyle="square,pad=0.1", fc="white", ec="none",
                                         alpha=0.8))
            box = text.get_window_extent(renderer)
            if free(box) or (dx, dy) == _LABEL_SPOTS[-1][:2]:
                taken.append((box.x0, box.y0, box.x1, box.y1))
                break
            text.remove()


def plot_campbell(result: Any, path: Path) -> None:
    """Draw a Campbell diagram and save it as PNG.

    The modes of the critical class are coloured lines, the other elastic modes thin grey
    ones, each mesh order k a dashed line f = k·N₁·rpm/60, and every critical speed a
    marker labelled with its speed [rpm].  The legend sits to the right of the axes.

    Parameters
    ----------
    result : CampbellResult
        Result of :func:`hypoid_exu.studies.campbell_diagram.campbell`.
    path : Path
        PNG file to write.
    """
    plt = pyplot()
    rpm, freq = result.speed_rpm, result.frequencies_hz
    fig, ax = plt.subplots(figsize=(9.5, 5.5))
    critical = sorted(set(result.critical_modes))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    n_rigid = int(np.sum(freq[0] < 1e-6 * max(float(freq[0].max()), 1.0)))
    entries = []  # legend: critical modes, other modes, order lines, critical speeds
    for c, r in enumerate(critical):
        entries += ax.plot(rpm, freq[:, r - 1], "-", lw=1.8, color=colours[c % len(colours)],
                           zorder=2, label=f"mode {r} (critical class)")
    others = [ax.plot(rpm, freq[:, r - 1], "-", lw=0.8, color="0.65", zorder=1,
                      label="other modes")[0]
              for r in range(n_rigid + 1, freq.shape[1] + 1) if r not in critical]
    entries += others[:1]
    for i, k in enumerate(result.orders):
        entries += ax.plot(rpm, result.order_line_hz(k), linestyle=_DASHES[i % len(_DASHES)],
                           lw=1.0, color="0.2",
                           label=f"mesh order {k}: {k}·N₁·rpm/60, N₁ = {result.pinion_teeth}")
    if result.critical_speeds:
        x = [s.speed_rpm for s in result.critical_speeds]
        y = [s.frequency_hz for s in result.critical_speeds]
        entries += ax.plot(x, y, "o", ms=6, mfc="none", mec="tab:red", mew=1.4, zorder=4,
                           label="critical speed, labelled in rpm\n(order line meets a"
                                 " critical mode)")
        speeds = sorted(result.critical_speeds, key=lambda s: s.speed_rpm)
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0.0, _TOP * float(freq.max()))
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title(figure_title("campbell", f"{TITLE}\n{result.design_name}: undamped, with"
                             " the gyroscopic terms"),
                 fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(handles=entries, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0, fontsize=8)
    fig.tight_layout()
    if result.critical_speeds:  # placed in the final layout, where overlaps are known
        _label_critical_speeds(fig, ax, speeds)
    save_figure(fig, path)
