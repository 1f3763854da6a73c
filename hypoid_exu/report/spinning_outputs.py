"""Files of a spinning run: CSV time series, PNG figure and JSON summary.

``write_spinning_outputs`` writes, all or none (:func:`staged_outputs`):

* ``simulate_spinning.csv`` — the analysis window, one row per step: time, pinion and
  gear roll, gear lead (loaded TE), total normal tooth force, the force of every tooth
  pair and flank (``force_drive_pair-1_N``, ``force_coast_pair0_N``, ...) and the bearing
  forces of pinion and gear;
* ``simulate_spinning.png`` — tooth forces over a few mesh periods, loaded TE against
  the pinion roll, amplitude spectrum of the mesh force in mesh orders (order tracking
  over the pinion roll);
* ``simulate_spinning.json`` — the run's ``to_dict()`` with ``"files"``, the names of
  the files written (the ``simulate --speed-rpm --json`` object).

The numbers come from :mod:`hypoid_exu.studies.spinning` and :mod:`hypoid_exu.post`;
this module only arranges and writes them.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..post.orders import order_spectrum
from .tables import write_csv
from .time_domain_outputs import staged_outputs, write_json

if TYPE_CHECKING:  # the studies import exudyn; the report imports them only to type
    from ..studies.spinning import SpinningRun

__all__ = ["SPINNING_FILES", "pair_label", "spinning_columns", "mesh_order_spectrum",
           "write_spinning_outputs"]

#: the files of one spinning run (the PNG only with plots)
SPINNING_FILES = ("simulate_spinning.csv", "simulate_spinning.png", "simulate_spinning.json")


def _window(run: SpinningRun) -> slice:
    """The analysis window of ``run``: its last ``window_s / step`` samples."""
    n = int(round(run.window_s / run.step))
    return slice(len(run.response.time) - n, None)


def pair_label(flank: str, pair: int) -> str:
    """Column stem of one tooth pair and flank: ``force_drive_pair-1`` for pair −1.

    Parameters
    ----------
    flank : str
        "drive" or "coast".
    pair : int
        Pair index j [-] (pair j reaches pair 0's place after j more pinion pitches).

    Returns
    -------
    str
        ``force_<flank>_pair<j>``; the CSV column adds the unit, ``_N``.
    """
    return f"force_{flank}_pair{pair}"


def spinning_columns(run: SpinningRun) -> dict[str, NDArray[np.float64]]:
    """Time series of the analysis window of a spinning run, SI units in the names.

    Parameters
    ----------
    run : SpinningRun
        A run of :func:`hypoid_exu.studies.spinning.run_spinning`.

    Returns
    -------
    dict of str to numpy.ndarray
        Equal-length columns: ``time_s`` [s]; ``pinion_roll_rad``, ``gear_roll_rad``
        (drive-sense rolls from the mean position) and ``gear_lead_rad`` (φ₂′ −
        (N₁/N₂)φ₁′, the loaded TE) [rad]; ``tooth_force_N`` (total normal tooth force,
        compression positive) and one ``force_<flank>_pair<j>_N`` per tooth pair and
        flank [N]; ``pinion_bearing_force_{x,y,z}_N``, ``gear_bearing_force_{x,y,z}_N``
        (support forces on the body in its frame) [N].
    """
    resp, sl = run.response, _window(run)
    cols: dict[str, NDArray[np.float64]] = {
        "time_s": resp.time[sl],
        "pinion_roll_rad": resp.pinion_roll[sl],
        "gear_roll_rad": resp.gear_roll[sl],
        "gear_lead_rad": resp.gear_lead[sl],
        "tooth_force_N": resp.tooth_force[sl],
    }
    rows = resp.mesh_rows
    for i, (flank, pair) in enumerate(zip(rows.flank, rows.pair, strict=True)):
        cols[f"{pair_label(flank, pair)}_N"] = rows.force[i, sl]
    for body, force in (("pinion", resp.pinion_bearing_force),
                        ("gear", resp.gear_bearing_force)):
        for i, c in enumerate("xyz"):
            cols[f"{body}_bearing_force_{c}_N"] = force[i, sl]
    return cols


def mesh_order_spectrum(run: SpinningRun) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Amplitude spectrum of the total mesh force over the window, in mesh orders.

    Order tracking (:func:`hypoid_exu.post.orders.order_spectrum`): the force is resampled
    over the pinion roll, so every mesh order falls on a line even when the speed varies.

    Parameters
    ----------
    run : SpinningRun
        A spinning run.

    Returns
    -------
    orders : numpy.ndarray
        Orders of the tooth-passing period [-].
    amplitude : numpy.ndarray
        Single-sided amplitudes of the mesh force [N] (mean removed).
    """
    resp, sl = run.response, _window(run)
    spec = order_spectrum(resp.pinion_roll[sl], resp.mesh_force[sl],
                          period=2.0 * np.pi / run.mesh.table.pinion_teeth)
    amplitude = spec.amplitude.copy()
    amplitude[0] = 0.0
    return spec.orders, amplitude


def write_spinning_outputs(run: SpinningRun, out: Path, *, plots: bool = True) -> list[str]:
    """Write the CSV, PNG and JSON of a spinning run into ``out``, all or none.

    Parameters
    ----------
    run : SpinningRun
        A run of :func:`hypoid_exu.studies.spinning.run_spinning`.
    out : pathlib.Path
        Output folder (created if needed).
    plots : bool
        Write the PNG.

    Returns
    -------
    list of str
        The names of the files written.
    """
    with staged_outputs(out) as stage:
        return _write(run, stage, plots=plots)


def _write(run: SpinningRun, out: Path, *, plots: bool) -> list[str]:
    csv_name, png_name, json_name = SPINNING_FILES
    cols = spinning_columns(run)
    write_csv(out / csv_name, cols)
    files = [csv_name]
    if plots:
        from ..plotting.figure import figure_title
        from ..plotting.time_domain import plot_spinning_run

        rows = run.response.mesh_rows
        orders, amplitude = mesh_order_spectrum(run)
        plot_spinning_run(
            time=cols["time_s"], tooth_force=cols["tooth_force_N"],
            pair_forces={f"{flank} pair {pair}": cols[f"{pair_label(flank, pair)}_N"]
                         for flank, pair in zip(rows.flank, rows.pair, strict=True)},
            pinion_roll=cols["pinion_roll_rad"], gear_lead=cols["gear_lead_rad"],
            mesh_frequency_hz=run.mesh_frequency_hz, spectrum_order=orders,
            spectrum_amplitude=amplitude, order_amplitudes=run.mesh_force_order_amplitudes,
            title=figure_title(
                "simulate_spinning",
                f"Spinning run at {run.pinion_speed_rpm:g} rpm and {run.load_torque:g} N m,"
                f" mesh law {run.law}: mean force {run.tooth_force_mean:.5g} N, AC RMS"
                f" {run.mesh_force_rms_ac:.4g} N ({run.design_name})"),
            path=out / png_name)
        files.append(png_name)
    files.append(json_name)
    write_json(out / json_name, {**run.to_dict(), "files": files})
    return files
