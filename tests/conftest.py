"""Shared fixtures: reference data, presets, and the Agg backend for matplotlib."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def linear_ref() -> dict:
    return json.loads((DATA / "linear_reference.json").read_text())


@pytest.fixture(scope="session")
def baseline():
    from hypoid_exu.design import load_preset

    return load_preset("cheng-lim-2001")


@pytest.fixture(scope="session")
def table3():
    from hypoid_exu.design import load_preset

    return load_preset("cheng-lim-2001-table3")


def _shown_texts(fig) -> list:
    """The texts a reader needs whole: titles, axis labels, legends, figure texts (tick
    labels left out: a 3-D axes keeps labels of ticks it does not draw)."""
    texts = list(fig.texts)
    if fig.get_suptitle():
        texts.append(fig._suptitle)
    for a in fig.axes:
        texts += [a.title, a._left_title, a._right_title, a.xaxis.label, a.yaxis.label]
        if a.name == "3d":
            texts.append(a.zaxis.label)
    for leg in list(fig.legends) + [a.get_legend() for a in fig.axes if a.get_legend()]:
        texts += list(leg.get_texts())
    return [t for t in texts if t.get_visible() and t.get_text().strip()]


def _figure_summary(fig, path, *, drawn: bool = False) -> dict:
    """What a reader sees of a figure: title, texts and legends with their extents in
    pixels, axes and their lines.  ``drawn``: the figure was just drawn (saved) at its
    own dpi, so its extents are those of the picture."""
    if not drawn:
        fig.canvas.draw()
    suptitle = fig.get_suptitle()
    title = suptitle or (fig.axes[0].get_title() if fig.axes else "")
    texts = [(t.get_text(), t.get_window_extent()) for t in _shown_texts(fig)]
    legends = list(fig.legends) + [a.get_legend() for a in fig.axes if a.get_legend()]
    fb = fig.bbox
    legend_boxes = [(leg, leg.get_window_extent()) for leg in legends]
    return {
        "path": Path(path),
        "title": title,
        "size_in": tuple(fig.get_size_inches()),
        "figure_bbox": fig.bbox.frozen(),
        "texts": texts,
        "axes": [{"name": a.name, "bbox": a.bbox.frozen(), "title": a.get_title(),
                  "labels": (a.get_xlabel(), a.get_ylabel()),
                  "geometry": a.get_subplotspec().get_topmost_subplotspec().get_geometry()
                  if a.get_subplotspec() else None,
                  "lines": [(ln.get_label(), ln.get_linestyle()) for ln in a.lines],
                  # every line's data, for monotonic axes and jumps drawn as lines
                  "line_data": [(ln.get_label(), ln.get_linestyle(),
                                 np.asarray(ln.get_xdata(), float),
                                 np.asarray(ln.get_ydata(), float)) for ln in a.lines
                                if a.name != "3d"],
                  # texts placed in the data area (annotations, labels of markers)
                  "annotations": [(t.get_text(), t.get_window_extent()) for t in a.texts
                                  if t.get_visible() and t.get_text().strip()],
                  # the cell-centre coordinates of each pcolormesh, per axis
                  "meshes": [m._coordinates for m in a.collections
                             if type(m).__name__ == "QuadMesh"],
                  "has_data": bool(a.lines or a.collections or a.patches or a.images)}
                 for a in fig.axes],
        "legends": [{"bbox": lb.frozen(), "labels": [t.get_text() for t in leg.get_texts()]}
                    for leg, lb in legend_boxes],
        # legends over an axes' data area, by their labels (1 px of slack for rounding)
        "legend_overlaps": [[t.get_text() for t in leg.get_texts()]
                            for leg, lb in legend_boxes for a in fig.axes
                            if min(lb.x1, a.bbox.x1) - max(lb.x0, a.bbox.x0) > 1.0
                            and min(lb.y1, a.bbox.y1) - max(lb.y0, a.bbox.y0) > 1.0],
        # texts reaching past the figure's edge
        "cut_off": [text for text, bb in texts
                    if bb.x0 < fb.x0 - 1.0 or bb.x1 > fb.x1 + 1.0 or bb.y0 < fb.y0 - 1.0
                    or bb.y1 > fb.y1 + 1.0],
    }


@pytest.fixture(scope="session")
def figure_summary():
    """:func:`_figure_summary`."""
    return _figure_summary


@pytest.fixture(scope="session")
def figure_recorder():
    """A recorder for ``save_figure``: ``figure_recorder(original, records)`` returns a
    stand-in that saves the figure with ``original`` (at the picture's dpi, so that one
    drawing serves both) and appends :func:`_figure_summary` of it to ``records``."""
    from hypoid_exu.plotting.figure import DPI

    def record(original, records):
        def record_then_save(fig, path):
            fig.set_dpi(DPI)
            original(fig, path)
            fig.set_dpi(DPI)  # closing the figure gave it back its first dpi
            records.append(_figure_summary(fig, path, drawn=True))
        return record_then_save

    return record


def _same(a, b) -> None:
    """``a`` and ``b`` are equal field for field: arrays bit for bit with dtype and shape,
    NaN equal to NaN, the same types throughout."""
    assert type(a) is type(b), (type(a), type(b))
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape
        assert a.tobytes() == b.tobytes()  # bit for bit
    elif isinstance(a, float) and np.isnan(a):
        assert np.isnan(b)
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            _same(x, y)
    elif isinstance(a, dict):
        assert list(a) == list(b)
        for k in a:
            _same(a[k], b[k])
    elif hasattr(a, "__dataclass_fields__"):
        for name in a.__dataclass_fields__:
            _same(getattr(a, name), getattr(b, name))
    else:
        assert a == b


@pytest.fixture
def same_result():
    """Assert two results (or fields) equal field for field, bit for bit."""
    return _same


@pytest.fixture
def round_trip(tmp_path, same_result):
    """Save a result, load it back with its class, and assert it is the same."""
    def check(result):
        back = type(result).load(result.save(tmp_path / "result.json"))
        same_result(result, back)
        return back

    return check
