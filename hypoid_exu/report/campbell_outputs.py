"""Files of a Campbell diagram, written all or none (:func:`staged_outputs`):

* ``campbell.csv`` — one row per pinion speed: ``speed_rpm``, the natural frequency of
  every mode (``mode_<r>_hz``), the mesh-order lines (``order_<k>_hz``) and the whirl
  ratio of every mode (``mode_<r>_whirl``, +1 forward, −1 backward);
* ``campbell.png`` — the diagram (:func:`hypoid_exu.plotting.campbell.plot_campbell`);
* ``campbell.json`` — the result's ``to_dict()`` with ``"files"``, the names written (the
  ``campbell --json`` object).

The numbers come from :mod:`hypoid_exu.studies.campbell_diagram`; this module only writes them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..progress import Progress, report
from ..studies.campbell_diagram import CampbellResult
from .tables import staged_outputs, write_csv
from .time_domain_outputs import write_json

__all__ = ["CAMPBELL_FILES", "campbell_columns", "campbell_summary", "write_campbell_outputs"]

#: the files of a Campbell diagram (the PNG only with plots)
CAMPBELL_FILES = ("campbell.csv", "campbell.png", "campbell.json")


def campbell_columns(result: CampbellResult) -> dict[str, NDArray[np.float64]]:
    """The columns of ``campbell.csv``.

    Parameters
    ----------
    result : CampbellResult
        A Campbell diagram.

    Returns
    -------
    dict of str to numpy.ndarray
        ``speed_rpm`` [rpm]; ``mode_<r>_hz`` per mode, sorted order [Hz];
        ``order_<k>_hz`` per mesh order [Hz]; ``mode_<r>_whirl`` per mode [-].
    """
    cols: dict[str, NDArray[np.float64]] = {"speed_rpm": result.speed_rpm}
    freq = result.frequencies_hz
    for r in range(freq.shape[1]):
        cols[f"mode_{r + 1}_hz"] = freq[:, r]
    for k in result.orders:
        cols[f"order_{k}_hz"] = result.order_line_hz(k)
    for r in range(freq.shape[1]):
        cols[f"mode_{r + 1}_whirl"] = result.whirl[:, r]
    return cols


def campbell_summary(result: CampbellResult, files: list[str]) -> dict[str, Any]:
    """The ``campbell --json`` object: ``result.to_dict()`` and the names written."""
    return result.to_dict() | {"files": list(files)}


def write_campbell_outputs(result: CampbellResult, out: Path, *, plots: bool = True,
                           progress: Progress | None = None) -> list[str]:
    """Write ``campbell.csv``, ``campbell.png`` and ``campbell.json`` into ``out``, all or
    none.

    Parameters
    ----------
    result : CampbellResult
        Result of :func:`hypoid_exu.studies.campbell_diagram.campbell`.
    out : Path
        Output folder (created if needed).
    plots : bool
        Write the PNG.
    progress : callable, optional
        Called with the share of the files written (:mod:`hypoid_exu.progress`).

    Returns
    -------
    list of str
        The names of the files written, in order.
    """
    with staged_outputs(out) as stage:
        return _write(result, stage, plots=plots, progress=progress)


def _write(result: CampbellResult, out: Path, *, plots: bool,
           progress: Progress | None) -> list[str]:
    csv_name, png_name, json_name = CAMPBELL_FILES
    write_csv(out / csv_name, campbell_columns(result))
    files = [csv_name]
    report(progress, 0.1)
    if plots:
        from ..plotting.campbell import plot_campbell

        plot_campbell(result, out / png_name)
        files.append(png_name)
    report(progress, 0.9)
    files.append(json_name)
    write_json(out / json_name, campbell_summary(result, files))
    report(progress, 1.0)
    return files
