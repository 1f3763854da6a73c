"""Approach of every tooth pair and the mesh forces on the two bodies' coordinates.

This is the numerical core of the mesh connector, in plain Python and numpy (no
exudyn): the Exudyn adapter (:mod:`hypoid_exu.mbs.connector`) calls it from its user
functions, post-processing calls it on recorded states, tests call it directly.

Coordinates.  Each body is a 6-coordinate rigid-body node: displacement u (3), two tilt
angles and the spin angle.  :class:`BodyCoordinates` says how they map to the small
displacement and tilt in S_f and to the drive-sense roll angle (docs/nonlinear.md).

Two kinematics:

* :class:`SpinningMeshKernel` — the mesh follows the teeth.  With φ₁′, φ₂′ the drive-sense
  rolls from the mean position, d = φ₂′ − (N₁/N₂)·φ₁′ the gear lead, and for pair j of a
  flank x = φ₁′ − j·p₁ (φ₁′ reduced to one pitch), the approach is

      c = λ₂(x)·(Δφ₂(x) − d) + n(x)·(u₁ − u₂) + ((r − C₁) × n)·θ₁ − ((r − C₂) × n)·θ₂ − b

  exact in the spins and to first order in the small coordinates; b is the backlash on
  the coast flank.  The generalised force is −Σ F·∂c/∂q (virtual work), the tangent
  Σ (∂F/∂c)·∇c∇cᵀ (+ damping).  Because ∂c/∂φ₁′ is the exact derivative (it includes
  λ₂′(Δφ₂ − d) and the variation of the small-motion terms along the path), the mesh
  forces are the gradient of a potential: without damping the energy is conserved.
* :class:`FixedMeshKernel` — the paper's time-invariant mesh: c = −(b·q + ε(t)) with the
  constant mesh vector b of eq. 14 on the node coordinates (non-spinning runs).
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from ..errors import DesignError
from .coordinates import (
    EDGE_RELIEF_MAX,
    EDGE_RELIEF_RATE,
    EDGE_RELIEF_ROLL,
    BodyCoordinates,
    body_coordinates,
    edge_relief,
)
from .fixed_kernel import FixedMeshKernel, fixed_mesh_vector
from .force_law import CompiledMeshLaw, MeshForceLaw
from .kernel_base import N_COORD as _N_COORD
from .kernel_base import MeshKernel, MeshRows, samples
from .kernel_base import te_value as _te_value
from .laws import as_law
from .table import FlankTable, MeshTable

# the coordinate maps, the rows and the fixed kernel live in their own modules and stay
# importable from here
__all__ = ["EDGE_RELIEF_MAX", "EDGE_RELIEF_RATE", "EDGE_RELIEF_ROLL", "edge_relief",
           "BodyCoordinates",
           "body_coordinates",
           "FixedMeshKernel", "MeshKernel", "MeshRows",
           "SpinningMeshKernel", "fixed_mesh_vector"]

_PUT12 = struct.Struct("12d").pack_into  # 12 floats into a float64 buffer at a byte offset
_NO_MATRIX = np.zeros((0, 0))  # placeholder of the tangent outside the tangent mode


# ------------------------------------------------------------------------------------------
# spinning kernel
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _FlankCells:
    """Cubic coefficients per grid cell of the 12 columns [gu1(3) gt1(2) gu2(3) gt2(2) λ₂ Δφ₂]."""

    flank: str
    x0: float
    step: float
    inv_step: float
    last: int
    cells: tuple[tuple[tuple[float, ...], ...], ...]
    lo: float
    hi: float
    pairs: tuple[int, ...]
    offset: float  # b: backlash subtracted from the approach [m]
    table: FlankTable
    array: NDArray[np.float64]  # the cells as (n_cells, 4, n_columns)


def _columns(ft: FlankTable, pinion: BodyCoordinates, gear: BodyCoordinates
             ) -> NDArray[np.float64]:
    r, n = ft.point, ft.normal
    a1 = np.cross(r - pinion.centroid, n)
    a2 = np.cross(r - gear.centroid, n)
    return np.column_stack([n @ pinion.translation, a1 @ pinion.tilt, n @ gear.translation,
                            a2 @ gear.tilt, ft.lever_arm2, ft.te])


def _cells(ft: FlankTable, table: MeshTable, pinion: BodyCoordinates, gear: BodyCoordinates,
           offset: float) -> _FlankCells:
    cols = _columns(ft, pinion, gear)
    if ft.periodic:
        cols[-1] = cols[0]  # close the period exactly for the periodic spline
        spline = CubicSpline(ft.roll, cols, axis=0, bc_type="periodic")
    else:
        spline = CubicSpline(ft.roll, cols, axis=0)
    c = np.moveaxis(spline.c, 0, 1)  # (n_cells, 4, 12), highest power first
    cells = tuple(tuple(tuple(float(v) for v in c[i, :, k]) for k in range(c.shape[2]))
                  for i in range(c.shape[0]))
    lo, hi = ft.roll_range(table.blank_rule)
    return _FlankCells(flank=ft.flank, x0=float(ft.roll[0]), step=ft.step,
                       inv_step=1.0 / ft.step, last=len(cells) - 1, cells=cells, lo=lo, hi=hi,
                       pairs=table.pairs(ft), offset=offset, table=ft,
                       array=np.ascontiguousarray(c))


class SpinningMeshKernel(MeshKernel):
    """Mesh of a spinning driveline from a :class:`~hypoid_exu.mesh.table.MeshTable`.

    Parameters
    ----------
    table : MeshTable
        Drive (and coast) paths of tooth pair 0.
    law : MeshForceLaw
        Force of one pair from its approach.  A two-sided law acts on the drive flank of
        one periodic (one-row) table only.
    pinion, gear : BodyCoordinates
        Coordinate maps of the two nodes.
    backlash : float
        Normal backlash B_n on the coast flank [m], ≥ 0.
    excitation : object or None
        Optional TE in time ε(t) [m] along the drive normal (``value(t, xp)``,
        ``rate(t, xp)``), applied to every pair as a gear angle error −ε/λ₂,ref.
    """

    def __init__(self, table: MeshTable, law: MeshForceLaw, *, pinion: BodyCoordinates,
                 gear: BodyCoordinates, backlash: float = 0.0, excitation: Any = None
                 ) -> None:
        law = as_law(law, "mesh kernel")
        if not (math.isfinite(backlash) and backlash >= 0.0):
            raise DesignError(f"mesh kernel: backlash={backlash!r}, expected >= 0 [m]")
        if law.two_sided and not table.drive.periodic:
            raise DesignError("mesh kernel: a two-sided law (linear) acts on one effective"
                              " mesh; use the one-row mean-point table, not a tooth-pair path")
        self.table = table
        self.law = law
        self.pinion = pinion
        self.gear = gear
        self.backlash = float(backlash)
        self.excitation = excitation
        self.speed_ratio = table.speed_ratio  # N₁/N₂ = Ω₂/Ω₁
        self.pitch = table.pitch
        flanks = [_cells(table.drive, table, pinion, gear, 0.0)]
        if table.coast is not None and not law.two_sided:
            flanks.append(_cells(table.coast, table, pinion, gear, self.backlash))
        self._flanks = tuple(flanks)
        self.rows = tuple((f.flank, j) for f in self._flanks for j in f.pairs)
        lam_ref = float(np.interp(0.0, table.drive.roll, table.drive.lever_arm2))
        self.reference_lever_arm2 = lam_ref  # λ₂ at the mean position [m]
        self._s1, self._s2 = pinion.spin_sign, gear.spin_sign
        self._w1 = tuple(float(v) for v in pinion.spin_mixing)
        self._w2 = tuple(float(v) for v in gear.spin_mixing)
        self._mix = any(self._w1) or any(self._w2)
        self._zero_below = float(law.zero_below())
        self._compiled = self._compile()
        if self._compiled is not None:
            self._closures()

    def _compile(self) -> dict[str, Any] | None:
        """Packed data and preallocated buffers of the compiled pair loop
        (:mod:`hypoid_exu.mesh.compiled`); None when the law has no compiled form."""
        form = self.law.compiled_form() if isinstance(self.law, CompiledMeshLaw) else None
        if form is None:
            return None
        from . import compiled

        entry, law = form
        if any(len(f.pairs) > compiled.MAX_PAIRS for f in self._flanks):
            return None
        data, cells = compiled.pack(
            signs=(self._s1, self._s2), speed_ratio=self.speed_ratio, pitch=self.pitch,
            mixing=(*self._w1, *self._w2), skip_below=self._zero_below,
            law=np.asarray(law, float),
            flanks=[{"x0": f.x0, "step": f.step, "lo": f.lo, "hi": f.hi, "offset": f.offset,
                     "pairs": f.pairs, "cells": f.array} for f in self._flanks])
        packed, views = compiled.blob(data, cells, len(self.rows),
                                      (EDGE_RELIEF_RATE, EDGE_RELIEF_MAX))
        # load (or compile) the machine code now, in plain Python: inside an Exudyn user
        # function a Ctrl-C during the first call would become an Exudyn error
        entry(packed, compiled.MODE_ROWS)
        return {"evaluate": entry, "blob": packed,
                "raw": memoryview(packed.data).cast("B"), "inp_byte": 8 * views["inp_offset"],
                **views, "data": data, "cells": cells}

    @property
    def compiled(self) -> bool:
        """True when the pairs are evaluated by the compiled loop (the shipped laws)."""
        return self._compiled is not None

    def _run(self, q: Sequence[float], qd: Sequence[float], t: float, mode: int,
             fk: float = 0.0, fd: float = 0.0) -> int:
        if mode == 1:
            return int(self._jacobian(q, qd, t, fk, fd)[1])
        cp = self._compiled
        assert cp is not None
        self._fill(q, qd, t)
        return int(cp["evaluate"](cp["blob"], mode))

    def force_into(self, q: Sequence[float], qd: Sequence[float], t: float
                   ) -> tuple[NDArray[np.float64], int]:
        """(generalised force (12,), contact mask) in a buffer that the next call
        overwrites; the mask has bit r set when row r has a positive approach (0 for a
        law without the compiled loop).  The connector's force user function."""
        if self._compiled is None:
            return np.asarray(self._loop(q, qd, t, 0), float), 0
        mask = self._run(q, qd, t, 0)
        return self._compiled["force"], mask

    def jacobian_into(self, q: Sequence[float], qd: Sequence[float], t: float,
                      stiffness_factor: float, damping_factor: float
                      ) -> tuple[NDArray[np.float64], int]:
        """(stiffness_factor·K + damping_factor·D (12, 12), contact mask) in a buffer
        that the next call overwrites (see :meth:`force_into`)."""
        if self._compiled is None:
            k, d = self._loop(q, qd, t, 1)
            return stiffness_factor * k + damping_factor * d, 0
        mask = self._run(q, qd, t, 1, stiffness_factor, damping_factor)
        return self._compiled["jac"], mask

    def user_functions(self) -> tuple[Any, Any]:
        if self._compiled is None:
            return self.force_into, self.jacobian_into
        return self._force, self._jacobian

    def _closures(self) -> None:
        """The compiled evaluation as closures over the blob (no attribute look-ups)."""
        cp = self._compiled
        assert cp is not None
        packed, raw, evaluate = cp["blob"], cp["raw"], cp["evaluate"]
        inp, force_out, jac_out, b0 = cp["inp"], cp["force"], cp["jac"], cp["inp_byte"]
        b1 = b0 + 96
        put, excitation, lam_ref = _PUT12, self.excitation, self.reference_lever_arm2

        def fill(q: Sequence[float], qd: Sequence[float], t: float) -> None:
            put(raw, b0, *q)  # q and q̇ arrive as lists: struct packs them in place
            put(raw, b1, *qd)
            if excitation is not None:
                eps, eps_rate = _te_value(excitation, t)
                inp[24] = -eps / lam_ref
                inp[25] = -eps_rate / lam_ref

        def force(q: Sequence[float], qd: Sequence[float], t: float
                  ) -> tuple[NDArray[np.float64], int]:
            put(raw, b0, *q)  # fill() inlined: this runs at every Newton iteration
            put(raw, b1, *qd)
            if excitation is not None:
                eps, eps_rate = _te_value(excitation, t)
                inp[24] = -eps / lam_ref
                inp[25] = -eps_rate / lam_ref
            return force_out, evaluate(packed, 0)

        def jacobian(q: Sequence[float], qd: Sequence[float], t: float, fk: float, fd: float
                     ) -> tuple[NDArray[np.float64], int]:
            fill(q, qd, t)
            inp[26] = fk
            inp[27] = fd
            return jac_out, evaluate(packed, 1)

        self._fill, self._force, self._jacobian = fill, force, jacobian

    # -- kinematics -------------------------------------------------------------------
    def rolls(self, q: Sequence[float]) -> tuple[float, float]:
        """Drive-sense rolls (φ₁′, φ₂′) [rad] from the mean position."""
        w1, w2 = self._w1, self._w2
        phi1 = self._s1 * (q[5] + w1[0] * q[3] + w1[1] * q[4])
        phi2 = self._s2 * (q[11] + w2[0] * q[9] + w2[1] * q[10])
        return phi1, phi2

    # -- the one loop over pairs ------------------------------------------------------
    def _loop(self, q: Sequence[float], qd: Sequence[float], t: float, mode: int
              ) -> Any:
        """mode 0: generalised force; 1: tangent (K, D); 2: rows (x, c, ċ, F, in, λ₂)."""
        s1, s2, rho, pitch = self._s1, self._s2, self.speed_ratio, self.pitch
        w1, w2 = self._w1, self._w2
        phi1, phi2 = self.rolls(q)
        d = phi2 - rho * phi1
        eps, eps_rate = _te_value(self.excitation, t)
        lam_ref = self.reference_lever_arm2
        te_angle, te_angle_rate = -eps / lam_ref, -eps_rate / lam_ref
        k = math.floor(phi1 / pitch + 0.5)
        xw = phi1 - k * pitch
        u0, u1, u2 = q[0], q[1], q[2]
        law = self.law
        skip_below = self._zero_below
        f = [0.0] * _N_COORD
        kmat = dmat = _NO_MATRIX
        if mode == 1:
            kmat, dmat = np.zeros((_N_COORD, _N_COORD)), np.zeros((_N_COORD, _N_COORD))
        rows: list[tuple[float, float, float, float, float, float]] = []
        for fc in self._flanks:
            for j in fc.pairs:
                x = xw - j * pitch
                relief, drelief = edge_relief(x, fc.lo, fc.hi)
                zone = 1.0 if relief == 0.0 and fc.lo <= x <= fc.hi else 2.0
                if relief > EDGE_RELIEF_MAX:
                    if mode == 2:
                        rows.append((x, -relief, 0.0, 0.0, 0.0, 0.0))
                    continue
                i = int((x - fc.x0) * fc.inv_step)
                i = 0 if i < 0 else (fc.last if i > fc.last else i)
                h = x - fc.x0 - i * fc.step
                cell = fc.cells[i]
                v = [((a * h + b) * h + c) * h + e for a, b, c, e in cell]
                lam2, te = v[10], v[11]
                small = (v[0] * u0 + v[1] * u1 + v[2] * u2 + v[3] * q[3] + v[4] * q[4]
                         - v[5] * q[6] - v[6] * q[7] - v[7] * q[8] - v[8] * q[9]
                         - v[9] * q[10])
                c_app = lam2 * (te + te_angle - d) + small - fc.offset - relief
                if c_app < skip_below and mode != 2:
                    continue  # below the law's zero bound: no force, no tangent
                dv = [(3.0 * a * h + 2.0 * b) * h + c for a, b, c, _ in cell]
                dsmall = (dv[0] * u0 + dv[1] * u1 + dv[2] * u2 + dv[3] * q[3] + dv[4] * q[4]
                          - dv[5] * q[6] - dv[6] * q[7] - dv[7] * q[8] - dv[8] * q[9]
                          - dv[9] * q[10])
                p1 = dv[10] * (te + te_angle - d) + lam2 * (dv[11] + rho) + dsmall - drelief
                p2 = -lam2
                g = [v[0], v[1], v[2], v[3], v[4], s1 * p1,
                     -v[5], -v[6], -v[7], -v[8], -v[9], s2 * p2]
                if self._mix:
                    g[3] += s1 * p1 * w1[0]
                    g[4] += s1 * p1 * w1[1]
                    g[9] += s2 * p2 * w2[0]
                    g[10] += s2 * p2 * w2[1]
                c_rate = sum(gi * vi for gi, vi in zip(g, qd, strict=True)) + lam2 * te_angle_rate
                force = law.force(c_app, c_rate, t, phi1)
                if mode == 2:
                    rows.append((x, c_app, c_rate, force, zone, lam2))
                elif mode == 0:
                    if force != 0.0:
                        for m in range(_N_COORD):
                            f[m] -= force * g[m]
                else:
                    kt, dt = law.tangent(c_app, c_rate, t, phi1)
                    if kt != 0.0 or dt != 0.0:
                        ga = np.asarray(g)
                        gg = np.outer(ga, ga)
                        kmat += kt * gg
                        dmat += dt * gg
        if mode == 0:
            return f
        if mode == 1:
            return kmat, dmat
        return rows

    def generalized_force(self, q: Sequence[float], qd: Sequence[float], t: float
                          ) -> list[float]:
        if self._compiled is None:
            return self._loop(q, qd, t, 0)
        self._run(q, qd, t, 0)
        return self._compiled["force"].tolist()

    def tangent(self, q: Sequence[float], qd: Sequence[float], t: float
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if self._compiled is None:
            return self._loop(q, qd, t, 1)
        self._run(q, qd, t, 1, 1.0, 0.0)
        k = self._compiled["jac"].copy()
        self._run(q, qd, t, 1, 0.0, 1.0)
        return k, self._compiled["jac"].copy()

    def states(self, q: NDArray[np.float64], qd: NDArray[np.float64],
               t: NDArray[np.float64]) -> MeshRows:
        q, qd, t = samples(q, qd, t)
        n = t.size
        out = np.zeros((6, len(self.rows), n))
        for s in range(n):
            if self._compiled is None:
                rows = np.asarray(self._loop(q[:, s].tolist(), qd[:, s].tolist(),
                                             float(t[s]), 2), float)
            else:
                self._run(q[:, s].tolist(), qd[:, s].tolist(), float(t[s]), 2)
                rows = self._compiled["rows"]
            out[:, :, s] = rows.T
        return MeshRows(flank=tuple(r[0] for r in self.rows), pair=tuple(r[1] for r in self.rows),
                        roll=out[0], approach=out[1], approach_rate=out[2], force=out[3],
                        in_range=out[4] == 1.0, lever_arm2=out[5], edge=out[4] == 2.0,
                        two_sided=self.law.two_sided)

    def contact_points(self, q: Sequence[float]) -> list[tuple[str, int, NDArray[np.float64],
                                                                NDArray[np.float64]]]:
        """(flank, pair, r [m], n [-]) in S_f of every pair in range at the state q.

        Pair j's point is pair 0's table point at x, rotated with the pinion by the roll
        φ₁′ − x it has made since (identical teeth); used for drawing.
        """
        phi1, _ = self.rolls(q)
        k = math.floor(phi1 / self.pitch + 0.5)
        xw = phi1 - k * self.pitch
        out = []
        for fc in self._flanks:
            ft = fc.table
            for j in fc.pairs:
                x = xw - j * self.pitch
                if not fc.lo <= x <= fc.hi:
                    continue
                r = np.array([np.interp(x, ft.roll, ft.point[:, i]) for i in range(3)])
                n = np.array([np.interp(x, ft.roll, ft.normal[:, i]) for i in range(3)])
                out.append((fc.flank, j, r, n / np.linalg.norm(n)))
        return out
