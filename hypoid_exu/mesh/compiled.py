"""The spinning mesh kernel's pair loop compiled with numba, for any law with a compiled form.

:class:`~hypoid_exu.mesh.kernel.SpinningMeshKernel` evaluates its pairs here when its law
offers a compiled form (:class:`~hypoid_exu.mesh.force_law.CompiledMeshLaw`; any other
law object, e.g. one that varies in time, runs the kernel's Python loop).  The loop is
generic in the law: :func:`evaluate` takes the law's numba-compiled scalar function
``pair(p, c, ċ) -> (F, ∂F/∂c, ∂F/∂ċ)`` as an argument, and each law supplies a small
compiled entry ``entry(blob, mode) = evaluate(*unpack(blob) with mode, pair)`` at
module level (numba inlines the loop into the entry, so that the law's function is a
constant of the entry and the entry's machine code is cached like any other compiled
function; the shipped ones are in :mod:`hypoid_exu.mesh.compiled_laws`).  The formulas
are those of the Python loop line by line (docs/nonlinear.md); the tests check both
against each other.

numba is the field's standard for compiled numerical kernels in Python; it turns the
loop over pairs, the cubic cell evaluation and the contact law into machine code, which
the time integration calls at every Newton iteration.  Everything is packed into one
preallocated float array (:func:`blob`), so that one call allocates nothing and numba's
dispatcher checks two arguments; its parts are:

* ``data`` (1-D): the kinematics, the law's parameters (:data:`LAW_SLOTS`), the
  approach below which the law is zero, and one block of :data:`FLANK_SLOTS` numbers
  per flank (:func:`pack`);
* ``cells`` (n_cells, 4, n_columns): the cubic coefficients of every grid cell of every
  flank, highest power first.  The first :data:`BASE_COLUMNS` columns are
  [gu1(3) gt1(2) gu2(3) gt2(2) λ₂ Δφ₂]; further columns (a table may carry more, e.g. a
  loaded stiffness against roll) are interpolated with them into ``work[0, 12:]`` and
  ``work[1, 12:]`` (value and slope at the pair's roll) for a law that reads them;
* ``inp`` (28,): q (12), q̇ (12), the TE as a gear angle and its rate, and the factors
  of the Jacobian (fODE2, fODE2_t);
* outputs: ``force`` (12,), ``jac`` (12, 12), ``rows`` (n_rows, 6).

The return value is the contact mask: bit r set when row r has a positive approach.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["BASE_COLUMNS", "FLANK_SLOTS", "LAW_SLOTS", "MAX_PAIRS", "MODE_FORCE",
           "MODE_JACOBIAN", "MODE_ROWS", "blob", "evaluate", "pack", "unpack"]

BASE_COLUMNS = 12  # [gu1(3) gt1(2) gu2(3) gt2(2) λ₂ Δφ₂]
MAX_PAIRS = 8  # pairs per flank the packed layout holds
LAW_SLOTS = 6  # parameters a law's scalar function receives
_LAW = 9  # first slot of the law's parameters in ``data``
_HEAD = _LAW + LAW_SLOTS + 1  # geometry (9) + law + number of flanks (1)
FLANK_SLOTS = 9 + MAX_PAIRS  # x0 step inv_step last lo hi offset first_cell n_pairs pairs…
MODE_FORCE, MODE_JACOBIAN, MODE_ROWS = 0, 1, 2


def pack(*, signs: tuple[float, float], speed_ratio: float, pitch: float,
         mixing: Sequence[float], skip_below: float,
         law: NDArray[np.float64], flanks: list[dict[str, Any]]
         ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(data, cells) of a kernel; ``law``: the law's parameters (at most :data:`LAW_SLOTS`);
    ``skip_below``: the approach below which the law is zero (the law's ``zero_below``);
    ``flanks``: dicts with x0, step, lo, hi, offset, pairs and cells (n_cells, 4,
    n_columns)."""
    if len(law) > LAW_SLOTS:
        raise ValueError(f"{len(law)} law parameters, the compiled kernel holds {LAW_SLOTS}")
    data = np.zeros(_HEAD + FLANK_SLOTS * len(flanks))
    data[0:9] = [signs[0], signs[1], speed_ratio, pitch, *mixing, skip_below]
    data[_LAW:_LAW + len(law)] = law
    data[_HEAD - 1] = len(flanks)
    first = 0
    for i, fl in enumerate(flanks):
        pairs = list(fl["pairs"])
        if len(pairs) > MAX_PAIRS:
            raise ValueError(f"{len(pairs)} pairs on a flank, the compiled kernel holds"
                             f" {MAX_PAIRS}")
        n_cells = fl["cells"].shape[0]
        b = _HEAD + FLANK_SLOTS * i
        data[b:b + 9] = [fl["x0"], fl["step"], 1.0 / fl["step"], n_cells - 1, fl["lo"],
                         fl["hi"], fl["offset"], first, len(pairs)]
        data[b + 9:b + 9 + len(pairs)] = pairs
        first += n_cells
    cells = np.ascontiguousarray(np.concatenate([fl["cells"] for fl in flanks], axis=0))
    return data, cells


_LAYOUT = 16  # slots of the blob's layout header (offsets and sizes)


def blob(data: NDArray[np.float64], cells: NDArray[np.float64], n_rows: int,
         relief: tuple[float, float]) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """Everything of one kernel in one float array, for a law's compiled entry (:func:`unpack`).

    numba checks the type of every argument at every call (about 0.5 µs an array); one
    array instead of nine saves a few µs per call.  Returns the blob and views into it:
    ``inp`` (28,), ``force`` (12,), ``jac`` (12, 12), ``rows`` (n_rows, 6), ``work``.
    """
    n_col = cells.shape[2]
    sizes = {"inp": 28, "data": data.size, "cells": cells.size, "force": 12, "jac": 144,
             "rows": 6 * n_rows, "work": 3 * max(BASE_COLUMNS, n_col), "relief": 2}
    offsets, at = {}, _LAYOUT
    for name, size in sizes.items():
        offsets[name] = at
        at += size
    out = np.zeros(at)
    out[0:13] = [offsets["inp"], offsets["data"], data.size, offsets["cells"],
                 cells.shape[0], n_col, offsets["force"], offsets["jac"], offsets["rows"],
                 n_rows, offsets["work"], max(BASE_COLUMNS, n_col), offsets["relief"]]
    out[offsets["data"]:offsets["data"] + data.size] = data
    out[offsets["cells"]:offsets["cells"] + cells.size] = cells.ravel()
    out[offsets["relief"]:offsets["relief"] + 2] = relief
    views: dict[str, Any] = {name: out[offsets[name]:offsets[name] + sizes[name]]
                             for name in sizes}
    views["jac"] = views["jac"].reshape(12, 12)
    views["rows"] = views["rows"].reshape(n_rows, 6)
    views["work"] = views["work"].reshape(3, -1)
    views["inp_offset"] = offsets["inp"]
    return out, views


@numba.njit(cache=True, inline="always")
def unpack(b: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                            NDArray[np.float64], NDArray[np.float64],
                                            NDArray[np.float64], NDArray[np.float64],
                                            NDArray[np.float64], NDArray[np.float64]]:
    """(inp, data, cells, force, jac, rows, work, relief): the views of a blob packed by
    :func:`blob`, the arguments of :func:`evaluate` after ``mode``."""
    o_inp, o_data, n_data = int(b[0]), int(b[1]), int(b[2])
    o_cells, n_cells, n_col = int(b[3]), int(b[4]), int(b[5])
    o_force, o_jac, o_rows, n_rows = int(b[6]), int(b[7]), int(b[8]), int(b[9])
    o_work, n_work, o_relief = int(b[10]), int(b[11]), int(b[12])
    cells = b[o_cells:o_cells + n_cells * 4 * n_col].reshape((n_cells, 4, n_col))
    jac = b[o_jac:o_jac + 144].reshape((12, 12))
    rows = b[o_rows:o_rows + 6 * n_rows].reshape((n_rows, 6))
    work = b[o_work:o_work + 3 * n_work].reshape((3, n_work))
    return (b[o_inp:o_inp + 28], b[o_data:o_data + n_data], cells, b[o_force:o_force + 12],
            jac, rows, work, b[o_relief:o_relief + 2])


@numba.njit(cache=True, inline="always")
def evaluate(inp: NDArray[np.float64], mode: int, data: NDArray[np.float64],
             cells: NDArray[np.float64], force: NDArray[np.float64],
             jac: NDArray[np.float64], rows: NDArray[np.float64],
             work: NDArray[np.float64], relief: NDArray[np.float64], law: Any) -> int:
    """One evaluation of the spinning mesh (see the module docstring); ``relief`` holds
    [κ, EDGE_RELIEF_MAX] of the edge relief, ``law(p, c, ċ) -> (F, ∂F/∂c, ∂F/∂ċ)`` is
    the law's compiled scalar function with p its parameters.  A pair below the law's
    zero bound (``skip_below``) is skipped, except for the rows."""
    q = inp[0:12]
    qd = inp[12:24]
    te_angle, te_rate, fk, fd = inp[24], inp[25], inp[26], inp[27]
    s1, s2, rho, pitch = data[0], data[1], data[2], data[3]
    w10, w11, w20, w21, skip_below = data[4], data[5], data[6], data[7], data[8]
    kappa, relief_max = relief[0], relief[1]
    p_law = data[_LAW:_LAW + LAW_SLOTS]
    phi1 = s1 * (q[5] + w10 * q[3] + w11 * q[4])
    phi2 = s2 * (q[11] + w20 * q[9] + w21 * q[10])
    d = phi2 - rho * phi1
    k = math.floor(phi1 / pitch + 0.5)
    xw = phi1 - k * pitch
    n_col = cells.shape[2]
    v = work[0]
    dv = work[1]
    g = work[2]
    if mode == MODE_FORCE:
        force[:] = 0.0
    elif mode == MODE_JACOBIAN:
        jac[:, :] = 0.0
    mask = 0
    row = -1
    for fi in range(int(data[_HEAD - 1])):
        b = _HEAD + FLANK_SLOTS * fi
        x0, step, inv_step, last = data[b], data[b + 1], data[b + 2], int(data[b + 3])
        lo, hi, offset, first = data[b + 4], data[b + 5], data[b + 6], int(data[b + 7])
        for pj in range(int(data[b + 8])):
            row += 1
            x = xw - data[b + 9 + pj] * pitch
            rel, drel, zone = 0.0, 0.0, 1.0
            if x < lo:
                u = lo - x
                rel, drel, zone = kappa * u * u, -2.0 * kappa * u, 2.0
            elif x > hi:
                u = x - hi
                rel, drel, zone = kappa * u * u, 2.0 * kappa * u, 2.0
            if rel > relief_max:
                if mode == MODE_ROWS:
                    rows[row, 0], rows[row, 1] = x, -rel
                    rows[row, 2:6] = 0.0
                continue
            i = int((x - x0) * inv_step)
            i = 0 if i < 0 else (last if i > last else i)
            h = x - x0 - i * step
            cell = cells[first + i]
            for m in range(n_col):
                a3, a2, a1, a0 = cell[0, m], cell[1, m], cell[2, m], cell[3, m]
                v[m] = ((a3 * h + a2) * h + a1) * h + a0
                dv[m] = (3.0 * a3 * h + 2.0 * a2) * h + a1
            lam2, te = v[10], v[11]
            small = (v[0] * q[0] + v[1] * q[1] + v[2] * q[2] + v[3] * q[3] + v[4] * q[4]
                     - v[5] * q[6] - v[6] * q[7] - v[7] * q[8] - v[8] * q[9]
                     - v[9] * q[10])
            c_app = lam2 * (te + te_angle - d) + small - offset - rel
            if c_app < skip_below and mode != MODE_ROWS:
                continue
            dsmall = (dv[0] * q[0] + dv[1] * q[1] + dv[2] * q[2] + dv[3] * q[3]
                      + dv[4] * q[4] - dv[5] * q[6] - dv[6] * q[7] - dv[7] * q[8]
                      - dv[8] * q[9] - dv[9] * q[10])
            p1 = dv[10] * (te + te_angle - d) + lam2 * (dv[11] + rho) + dsmall - drel
            p2 = -lam2
            g[0], g[1], g[2], g[3], g[4] = v[0], v[1], v[2], v[3], v[4]
            g[5] = s1 * p1
            g[6], g[7], g[8], g[9], g[10] = -v[5], -v[6], -v[7], -v[8], -v[9]
            g[11] = s2 * p2
            g[3] += s1 * p1 * w10
            g[4] += s1 * p1 * w11
            g[9] += s2 * p2 * w20
            g[10] += s2 * p2 * w21
            c_rate = lam2 * te_rate
            for m in range(12):
                c_rate += g[m] * qd[m]
            if c_app > 0.0:
                mask |= 1 << row
            f_pair, kt, dt = law(p_law, c_app, c_rate)
            if mode == MODE_ROWS:
                rows[row, 0], rows[row, 1], rows[row, 2] = x, c_app, c_rate
                rows[row, 3], rows[row, 4], rows[row, 5] = f_pair, zone, lam2
            elif mode == MODE_FORCE:
                if f_pair != 0.0:
                    for m in range(12):
                        force[m] -= f_pair * g[m]
            else:
                a = fk * kt + fd * dt
                if a != 0.0:
                    for m in range(12):
                        gm = a * g[m]
                        for n in range(12):
                            jac[m, n] += gm * g[n]
    return mask
