"""The exact gap on a tangent-plane grid at a contact: the grid solver of :mod:`.gap`.

Every node's line along the normal pierces the pinion flank (batched Newton of
:mod:`.flank_lines`) and the gear cone (closed form).  The pinion solves start from a
spine continued along the long axis through the contact in steps of at most
:data:`SPINE_STEP`, then all nodes are solved in one batch from their nearest spine
station with the first-order prediction; nodes left unsolved start again from a solved
neighbour in their column.  Lines that miss the flank (beyond the envelope's edge, below
the pinion root) stay NaN.  Lengths in mm, as in the contact system.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..units import MM
from .contact_point import SolvedContact
from .flank_lines import gear_on_lines, pinion_batch, pinion_on_lines
from .system import ContactSystem

__all__ = ["SPINE_STEP", "exact_gap"]

Array = NDArray[np.float64]

#: largest step [mm] of the continuation along the long axis before the batched solve
SPINE_STEP = 5.0


def _line_jacobian_step(cs: ContactSystem, phi1: float, y: Array, normal: Array,
                        shift: Array) -> Array:
    """First-order change of (u1, θ1, φc, s) when the lines move by ``shift`` (m, 3)."""
    b = pinion_batch(cs, y[:, 0], y[:, 1], y[:, 2], phi1)
    jac = np.zeros((y.shape[0], 4, 4))
    jac[:, 0:3, 0:3] = b.d_point
    jac[:, 0:3, 3] = -normal
    jac[:, 3, 0:3] = b.d_meshing
    rhs = np.zeros((y.shape[0], 4))
    rhs[:, 0:3] = shift
    with np.errstate(all="ignore"):
        try:
            return np.asarray(np.linalg.solve(jac, rhs[:, :, None])[:, :, 0])
        except np.linalg.LinAlgError:
            return np.zeros_like(y)


def _sweep(cs: ContactSystem, phi1: float, normal: Array, y_start: Array, p_start: Array,
           targets: Array) -> Array:
    """Continue the pinion piercing points through successive line sets.

    ``y_start`` (m, 4) solved at the lines through ``p_start`` (m, 3); ``targets``
    (k, m, 3) the next line sets in order.  Returns (k, m, 4), NaN where unsolved; a
    line that fails ends its own continuation (it has left the flank).
    """
    out = np.full((targets.shape[0], *y_start.shape), np.nan)
    y_prev, p_prev = y_start.copy(), p_start.copy()
    alive = np.ones(y_start.shape[0], dtype=bool)
    for i, points in enumerate(targets):
        if not np.any(alive):
            break
        guess = y_prev + _line_jacobian_step(cs, phi1, y_prev, normal, points - p_prev)
        guess = np.where(np.isfinite(guess), guess, y_prev)
        y, ok = pinion_on_lines(cs, phi1, points[alive], normal, guess[alive])
        rows = np.flatnonzero(alive)
        out[i, rows] = y
        alive[rows[~ok]] = False
        y_prev[rows[ok]] = y[ok]
        p_prev[rows[ok]] = points[rows[ok]]
    return out


def _outward(coords: Array) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Indices of coords >= 0 ascending and < 0 descending (sweep order from 0)."""
    pos = np.flatnonzero(coords >= 0.0)
    neg = np.flatnonzero(coords < 0.0)
    return pos[np.argsort(coords[pos])], neg[np.argsort(-coords[neg])]


def _line(cs: ContactSystem, phi1: float, y0: Array, origin: Array, axis: Array,
          normal: Array, coords: Array) -> Array:
    """Piercing parameters (len(coords), 4) along one tangent axis through ``origin``
    (solved at y0), continued outward node by node; NaN where unsolved."""
    out = np.full((coords.size, 4), np.nan)
    for order in _outward(coords):
        if order.size:
            pts = origin + coords[order, None] * axis
            out[order] = _sweep(cs, phi1, normal, y0[None, :], origin[None, :],
                                pts[:, None, :])[:, 0, :]
    return out


def _pinion_grid(cs: ContactSystem, phi1: float, y0: Array, origin: Array, axis_a: Array,
                 axis_b: Array, normal: Array, xi: Array, eta: Array) -> Array:
    """(n_a, n_b, 4) pinion piercing parameters on the grid (mm, rad).

    A spine along ``axis_a`` through the contact is continued in steps of at most
    :data:`SPINE_STEP`; every node then starts from its nearest spine station with
    the first-order prediction, all nodes in one batched Newton solve.  Nodes left
    unsolved start again from a solved neighbour in their column (batched, repeated
    while that solves more); lines that miss the flank (beyond the envelope's edge,
    below the pinion root) stay NaN.
    """
    lo, hi = min(float(xi.min()), 0.0), max(float(xi.max()), 0.0)
    stations = np.unique(np.concatenate([
        np.linspace(lo, 0.0, int(math.ceil(-lo / SPINE_STEP)) + 1),
        np.linspace(0.0, hi, int(math.ceil(hi / SPINE_STEP)) + 1)]))
    spine = _line(cs, phi1, y0, origin, axis_a, normal, stations)
    solved = np.flatnonzero(np.all(np.isfinite(spine), axis=1))
    nearest = solved[np.argmin(np.abs(stations[solved][None, :] - xi[:, None]), axis=1)]
    y_start = np.repeat(spine[nearest], eta.size, axis=0)
    p_start = np.repeat(origin + stations[nearest, None] * axis_a, eta.size, axis=0)
    lines = (origin + xi[:, None, None] * axis_a + eta[None, :, None] * axis_b).reshape(-1, 3)
    guess = y_start + _line_jacobian_step(cs, phi1, y_start, normal, lines - p_start)
    guess = np.where(np.isfinite(guess), guess, y_start)
    y, ok = pinion_on_lines(cs, phi1, lines, normal, guess)
    grid = y.reshape(xi.size, eta.size, 4)
    ok = ok.reshape(xi.size, eta.size)
    node_lines = lines.reshape(xi.size, eta.size, 3)
    tried = ok.copy()
    for _ in range(eta.size):  # unsolved nodes: once, from a solved neighbour in the column
        found = []
        for step in (1, -1):  # node j unsolved, its neighbour j - step solved
            beside = np.zeros_like(ok)
            if step == 1:
                beside[:, 1:] = ok[:, :-1]
            else:
                beside[:, :-1] = ok[:, 1:]
            ij = np.argwhere(~tried & beside)
            found.append(np.column_stack([ij, ij[:, 1] - step]))
        pairs = np.concatenate(found)
        if pairs.size == 0:
            break
        pairs = pairs[np.unique(pairs[:, :2], axis=0, return_index=True)[1]]
        i, j, k = pairs[:, 0], pairs[:, 1], pairs[:, 2]
        tried[i, j] = True
        start = grid[i, k] + _line_jacobian_step(cs, phi1, grid[i, k], normal,
                                                 node_lines[i, j] - node_lines[i, k])
        y, good = pinion_on_lines(cs, phi1, node_lines[i, j], normal, start)
        grid[i[good], j[good]] = y[good]
        ok[i[good], j[good]] = True
    return grid


def exact_gap(cs: ContactSystem, solved: SolvedContact, axis_a: Array, axis_b: Array,
              xi_mm: Array, eta_mm: Array) -> tuple[Array, Array, Array, NDArray[np.bool_]]:
    """The exact gap on the grid contact + ξ axis_a + η axis_b (mm; S_f).

    Parameters
    ----------
    cs : ContactSystem
        The flanks (with their blank) at the contact's rolls.
    solved : SolvedContact
        The unloaded contact (its point, normal and parameters).
    axis_a, axis_b : ndarray, shape (3,)
        Orthonormal tangent axes [-].
    xi_mm, eta_mm : ndarray
        Grid coordinates [mm].

    Returns
    -------
    tuple
        (gap [mm] (n_a, n_b), pinion points [mm] (n_a, n_b, 3), their unit normals out
        of the pinion, on_tooth (n_a, n_b)); the gap is that of the extended flanks (not
        masked), NaN where a line misses a flank.
    """
    x, phi1 = solved.x, solved.roll
    normal = np.asarray(solved.contact.normal)
    origin = solved.contact.point / MM
    y0 = np.array([x[0], x[1], x[2], 0.0])
    grid = _pinion_grid(cs, phi1, y0, origin, axis_a, axis_b, normal, xi_mm, eta_mm)
    flat = grid.reshape(-1, 4)
    lines = (origin + xi_mm[:, None, None] * axis_a + eta_mm[None, :, None] * axis_b
             ).reshape(-1, 3)
    s_gear, u2, _ = gear_on_lines(cs, float(x[5]), lines, normal)
    good = np.all(np.isfinite(flat), axis=1)
    points = np.full_like(lines, np.nan)
    normals = np.full_like(lines, np.nan)
    if np.any(good):
        b = pinion_batch(cs, flat[good, 0], flat[good, 1], flat[good, 2], phi1)
        points[good] = b.point
        normals[good] = -b.normal / np.linalg.norm(b.normal, axis=1)[:, None]
    gap = s_gear - flat[:, 3]
    gear_points = lines + s_gear[:, None] * normal
    on = good & np.isfinite(gap) & (flat[:, 0] >= 0.0) & (u2 >= 0.0)
    blank = cs.surfaces.blank
    if blank is not None:
        for i in np.flatnonzero(on):
            on[i] = (blank.margin(points[i] * MM) >= 0.0
                     and blank.margin(gear_points[i] * MM) >= 0.0)
    shape = (xi_mm.size, eta_mm.size)
    return (gap.reshape(shape), points.reshape(*shape, 3), normals.reshape(*shape, 3),
            on.reshape(shape))
