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
from .force_law import CompiledMeshLaw, MeshForceLaw
from .laws import as_law
from .table import FlankTable, MeshTable

__all__ = ["EDGE_RELIEF_MAX", "EDGE_RELIEF_RATE", "EDGE_RELIEF_ROLL", "edge_relief",
           "BodyCoordinates",
           "body_coordinates",
           "FixedMeshKernel", "MeshKernel", "MeshRows",
           "SpinningMeshKernel", "fixed_mesh_vector"]

_N_COORD = 12  # pinion node (6) + gear node (6)
#: past the end of a pair's roll range (the blank edge under the "strict" rule, the end of
#: the table under "extend") the flank recedes like a steep tip relief: r = κ·u², u the
#: roll past the edge; 100 µm at 0.5° of roll, so a loaded pair unloads within a fraction
#: of a degree and the force stays a smooth gradient (edge contact is not modelled)
EDGE_RELIEF_ROLL = math.radians(0.5)  # [rad] roll over which the relief reaches 100 µm
EDGE_RELIEF_RATE = 100e-6 / EDGE_RELIEF_ROLL ** 2  # κ [m/rad^2]
EDGE_RELIEF_MAX = 1e-3  # [m] relief beyond which a pair is not evaluated


def edge_relief(x: float, lo: float, hi: float) -> tuple[float, float]:
    """(r [m], dr/dx [m/rad]) of the edge relief at roll x for the roll range [lo, hi]."""
    if x < lo:
        u = lo - x
        return EDGE_RELIEF_RATE * u * u, -2.0 * EDGE_RELIEF_RATE * u
    if x > hi:
        u = x - hi
        return EDGE_RELIEF_RATE * u * u, 2.0 * EDGE_RELIEF_RATE * u
    return 0.0, 0.0


_PUT12 = struct.Struct("12d").pack_into  # 12 floats into a float64 buffer at a byte offset
_NO_MATRIX = np.zeros((0, 0))  # placeholder of the tangent outside the tangent mode


@dataclass(frozen=True, kw_only=True)
class BodyCoordinates:
    """Map of one rigid-body node's 6 coordinates to small motions in S_f.

    Node coordinates: (u_x, u_y, u_z, α, β, ψ) — displacement, two tilt angles and the
    spin angle about the body axis.

    Parameters
    ----------
    centroid : ndarray, shape (3,)
        Node reference position C_l in S_f [m].
    translation : ndarray, shape (3, 3)
        S_f displacement = translation @ (u_x, u_y, u_z) [-].
    tilt : ndarray, shape (3, 2)
        Small rotation in S_f perpendicular to the axis = tilt @ (α, β) [-].
    spin_mixing : ndarray, shape (2,)
        Rotation about the body axis = ψ + spin_mixing @ (α, β) [-].
    spin_sign : float
        +1 or −1: the drive-sense roll is spin_sign × the rotation about the axis.
    """

    centroid: NDArray[np.float64]
    translation: NDArray[np.float64]
    tilt: NDArray[np.float64]
    spin_mixing: NDArray[np.float64]
    spin_sign: float

    def __post_init__(self) -> None:
        for name, shape in (("centroid", (3,)), ("translation", (3, 3)), ("tilt", (3, 2)),
                            ("spin_mixing", (2,))):
            a = np.asarray(getattr(self, name), float)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise DesignError(f"body coordinates: {name} has shape {a.shape}, expected"
                                  f" {shape} finite values")
        if self.spin_sign not in (1.0, -1.0):
            raise DesignError(f"body coordinates: spin_sign={self.spin_sign!r}, expected ±1")


@dataclass(frozen=True, kw_only=True)
class MeshRows:
    """State of every pair and flank at one or many instants (rows × samples).

    Arrays are (n_rows, n_samples); ``flank`` and ``pair`` name the rows.
    """

    flank: tuple[str, ...]
    pair: tuple[int, ...]
    roll: NDArray[np.float64]  # x of the pair [rad] from the mean position
    approach: NDArray[np.float64]  # c [m], compression positive
    approach_rate: NDArray[np.float64]  # ċ [m/s]
    force: NDArray[np.float64]  # F [N], compression positive
    in_range: NDArray[np.bool_]  # the contact lies on the tooth (blank rule)
    lever_arm2: NDArray[np.float64]  # λ₂ [m] (signed: negative on the coast flank)
    edge: NDArray[np.bool_]  # the pair is past its edge, in the relief zone
    two_sided: bool = False  # the law pulls as well: its pair never separates

    @property
    def in_contact(self) -> NDArray[np.bool_]:
        """Rows whose teeth touch on the tooth: in range and approach c > 0 (every row in
        range for a two-sided law, whose spring never separates)."""
        if self.two_sided:
            return self.in_range.copy()
        return self.in_range & (self.approach > 0.0)

    @property
    def edge_loaded(self) -> NDArray[np.bool_]:
        """Rows compressed past their edge (edge-contact risk, not modelled)."""
        return self.edge & (self.approach > 0.0)

    def total_force(self) -> NDArray[np.float64]:
        """Net normal tooth force (n_samples,) [N]: Σ F of the drive rows − Σ F of the
        coast rows, positive when the drive flanks are pressed (a coast-flank contact
        pushes the other way)."""
        sign = np.array([-1.0 if f == "coast" else 1.0 for f in self.flank])
        return sign @ self.force if self.force.size else np.zeros(self.force.shape[1:])

    def torque_on_gear(self) -> NDArray[np.float64]:
        """Σ F·λ₂ (n_samples,) [N m]: the drive-sense torque of the mesh on the gear."""
        return np.sum(self.force * self.lever_arm2, axis=0)


class MeshKernel:
    """Common interface of the mesh kernels (see the module docstring)."""

    #: rows: (flank, pair) of every evaluated pair
    rows: tuple[tuple[str, int], ...]
    #: force of one pair
    law: MeshForceLaw

    def generalized_force(self, q: Sequence[float], qd: Sequence[float], t: float
                          ) -> list[float]:
        """−Σ F·∂c/∂q on the 12 node coordinates (pinion, gear) [N, N m]."""
        raise NotImplementedError  # pragma: no cover - abstract

    def tangent(self, q: Sequence[float], qd: Sequence[float], t: float
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(K, D): derivatives of the left-hand side −f w.r.t. q and q̇ (12 × 12)."""
        raise NotImplementedError  # pragma: no cover - abstract

    def states(self, q: NDArray[np.float64], qd: NDArray[np.float64],
               t: NDArray[np.float64]) -> MeshRows:
        """Row states for samples q, qd (12, n) at times t (n,)."""
        raise NotImplementedError  # pragma: no cover - abstract

    def force_into(self, q: Sequence[float], qd: Sequence[float], t: float
                   ) -> tuple[NDArray[np.float64], int]:
        """(generalised force (12,), contact mask): the connector's force user function.

        A kernel may return a buffer that its next call overwrites.  The mask has bit r
        set when row r has a positive approach; 0 means the kernel does not report it
        (the connector then never asks for a new Jacobian on a contact change).
        """
        return np.asarray(self.generalized_force(q, qd, t), float), 0

    def jacobian_into(self, q: Sequence[float], qd: Sequence[float], t: float,
                      stiffness_factor: float, damping_factor: float
                      ) -> tuple[NDArray[np.float64], int]:
        """(stiffness_factor·K + damping_factor·D (12, 12), contact mask), as
        :meth:`force_into`."""
        k, d = self.tangent(q, qd, t)
        return stiffness_factor * k + damping_factor * d, 0

    def user_functions(self) -> tuple[Any, Any]:
        """(force, jacobian): :meth:`force_into` and :meth:`jacobian_into` as plain
        functions of (q, q̇, t) and (q, q̇, t, stiffness_factor, damping_factor), for a
        caller that evaluates them at every Newton iteration."""
        return self.force_into, self.jacobian_into


_AXIS_TOL = 1e-9  # |local z × body axis| admitted for "spins about local z"
_ON_AXIS_TOL = 1e-9  # [m] distance of a node from its body axis


def body_coordinates(*, position: Any, angles: Any, body: str, offset: float,
                     global_from_sf: Any, origin: Any = None,
                     name: str = "node") -> BodyCoordinates:
    """Coordinate map of a rigid-body node with Tait-Bryan angles A = R_x R_y R_z(ψ).

    The node must spin about its local z axis (its third angle) and that axis must be
    the body's axis: pinion y_f, gear the line (t, 0, E) ∥ x_f; the node must lie on it.
    Small rotations θ = G(ψ)Δψ (G: :func:`hypoid_exu.geometry.frames.rxyz_rate_matrix`,
    independent of the spin angle), so the map holds at any spin.

    Parameters
    ----------
    position : array_like, shape (3,)
        Node reference position in global coordinates [m].
    angles : array_like, shape (3,)
        Node reference angles ψ [rad].
    body : {"pinion", "gear"}
        Which gear body.
    offset : float
        Hypoid offset E [m].
    global_from_sf : array_like, shape (3, 3)
        Rotation from S_f to global components.
    origin : array_like, shape (3,), optional
        Global position of the S_f origin [m] (default 0).
    name : str
        The node's name in messages.

    Returns
    -------
    BodyCoordinates
    """
    from ..geometry.frames import rot_x, rot_y, rot_z, rxyz_rate_matrix
    from .table import drive_axes

    if body not in ("pinion", "gear"):
        raise DesignError(f"body coordinates: body={body!r}, expected 'pinion' or 'gear'")
    q_mat = np.asarray(global_from_sf, float)
    o = np.zeros(3) if origin is None else np.asarray(origin, float)
    psi = np.asarray(angles, float)
    a = rot_x(psi[0]) @ rot_y(psi[1]) @ rot_z(psi[2])
    axis_f = q_mat.T @ a[:, 2]
    a1, a2 = drive_axes()
    drive = a1 if body == "pinion" else a2
    if np.linalg.norm(np.cross(axis_f, drive)) > _AXIS_TOL:
        raise DesignError(
            f"hypoid mesh: {name} has its local z axis along {np.round(axis_f, 6).tolist()}"
            f" in S_f, expected the {body} axis {np.abs(drive).tolist()} (the spin is the"
            " node's third rotation angle)")
    centroid = q_mat.T @ (np.asarray(position, float) - o)
    foot = np.zeros(3) if body == "pinion" else np.array([0.0, 0.0, offset])
    rel = centroid - foot
    dist = float(np.linalg.norm(rel - (rel @ drive) * drive))
    if dist > _ON_AXIS_TOL:
        raise DesignError(f"hypoid mesh: {name} lies {dist * 1e3:.4g} mm off the {body} axis;"
                          " expected the node on its spin axis")
    tilt_g = rxyz_rate_matrix(psi)[:, :2]
    tilt = (np.eye(3) - np.outer(axis_f, axis_f)) @ q_mat.T @ tilt_g
    return BodyCoordinates(centroid=centroid, translation=q_mat.T.copy(), tilt=tilt,
                           spin_mixing=a[:, 2] @ tilt_g,
                           spin_sign=float(np.sign(axis_f @ drive)))


def _te_value(excitation: Any, t: float) -> tuple[float, float]:
    if excitation is None:
        return 0.0, 0.0
    return float(excitation.value(t, math)), float(excitation.rate(t, math))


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
        q = np.asarray(q, float)
        qd = np.asarray(qd, float)
        t = np.atleast_1d(np.asarray(t, float))
        if q.ndim == 1:
            q, qd = q[:, None], qd[:, None]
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


# ------------------------------------------------------------------------------------------
# fixed (paper) kernel
# ------------------------------------------------------------------------------------------
class FixedMeshKernel(MeshKernel):
    """The paper's time-invariant mesh with a force law: c = −(b·q + ε(t)).

    Parameters
    ----------
    law : MeshForceLaw
        Force of the pair from its approach.
    drive_vector : array_like, shape (12,)
        b with δ = b·q on the node coordinates (eq. 14 in node coordinates).
    coast_vector : array_like, shape (12,) or None
        The same for the coast flank (mirrored normal); None: no coast contact.
    backlash : float
        Normal backlash B_n [m] subtracted from the coast approach.
    coast_te_factor : float
        |λ₂,coast/λ₂,drive|: the TE, a gear angle error, moves the coast flank by this
        factor times ε, in the opposite sense.
    excitation : object or None
        ε(t) [m] along the drive normal.
    """

    def __init__(self, law: MeshForceLaw, *, drive_vector: Any, coast_vector: Any = None,
                 backlash: float = 0.0, coast_te_factor: float = 1.0,
                 excitation: Any = None) -> None:
        law = as_law(law, "mesh kernel")
        if not (math.isfinite(backlash) and backlash >= 0.0):
            raise DesignError(f"mesh kernel: backlash={backlash!r}, expected >= 0 [m]")
        self.law = law
        self.excitation = excitation
        vectors = [("drive", np.asarray(drive_vector, float), 0.0, 1.0)]
        if coast_vector is not None and not law.two_sided:
            vectors.append(("coast", np.asarray(coast_vector, float), float(backlash),
                            -float(coast_te_factor)))
        for name, b, _, _ in vectors:
            if b.shape != (_N_COORD,) or not np.all(np.isfinite(b)):
                raise DesignError(f"mesh kernel: {name} mesh vector has shape {b.shape},"
                                  " expected 12 finite values")
        self._vectors = tuple((name, tuple(float(x) for x in -b), off, te)
                              for name, b, off, te in vectors)
        self.rows = tuple((name, 0) for name, _, _, _ in vectors)

    @property
    def gradients(self) -> tuple[NDArray[np.float64], ...]:
        """∇c (12,) of each row: −b of its flank [-, m]."""
        return tuple(np.array(g) for _, g, _, _ in self._vectors)

    def _loop(self, q: Sequence[float], qd: Sequence[float], t: float, mode: int) -> Any:
        eps, eps_rate = _te_value(self.excitation, t)
        f = [0.0] * _N_COORD
        kmat, dmat = np.zeros((_N_COORD, _N_COORD)), np.zeros((_N_COORD, _N_COORD))
        rows = []
        for _, g, off, te in self._vectors:
            c_app = sum(gi * qi for gi, qi in zip(g, q, strict=True)) - te * eps - off
            c_rate = sum(gi * vi for gi, vi in zip(g, qd, strict=True)) - te * eps_rate
            if mode == 2:
                rows.append((0.0, c_app, c_rate, self.law.force(c_app, c_rate, t, 0.0), True,
                             0.0))
            elif mode == 0:
                force = self.law.force(c_app, c_rate, t, 0.0)
                for m in range(_N_COORD):
                    f[m] -= force * g[m]
            else:
                kt, dt = self.law.tangent(c_app, c_rate, t, 0.0)
                gg = np.outer(g, g)
                kmat += kt * gg
                dmat += dt * gg
        return f if mode == 0 else ((kmat, dmat) if mode == 1 else rows)

    def generalized_force(self, q: Sequence[float], qd: Sequence[float], t: float
                          ) -> list[float]:
        return self._loop(q, qd, t, 0)

    def tangent(self, q: Sequence[float], qd: Sequence[float], t: float
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return self._loop(q, qd, t, 1)

    def states(self, q: NDArray[np.float64], qd: NDArray[np.float64],
               t: NDArray[np.float64]) -> MeshRows:
        q = np.asarray(q, float)
        qd = np.asarray(qd, float)
        t = np.atleast_1d(np.asarray(t, float))
        if q.ndim == 1:
            q, qd = q[:, None], qd[:, None]
        if self.excitation is None:
            eps = eps_rate = np.zeros(t.size)
        else:
            eps = np.asarray(self.excitation.value(t, np), float) * np.ones(t.size)
            eps_rate = np.asarray(self.excitation.rate(t, np), float) * np.ones(t.size)
        n_rows = len(self.rows)
        c = np.zeros((n_rows, t.size))
        cd = np.zeros((n_rows, t.size))
        for i, (_, g, off, te) in enumerate(self._vectors):
            ga = np.asarray(g)
            c[i] = ga @ q - te * eps - off
            cd[i] = ga @ qd - te * eps_rate
        force = np.vectorize(lambda a, b, tt: self.law.force(a, b, tt, 0.0),
                             otypes=[float])(c, cd, t[None, :]) if c.size else c
        return MeshRows(flank=tuple(r[0] for r in self.rows), pair=tuple(r[1] for r in self.rows),
                        roll=np.zeros_like(c), approach=c, approach_rate=cd, force=force,
                        in_range=np.ones_like(c, bool), lever_arm2=np.zeros_like(c),
                        edge=np.zeros_like(c, bool), two_sided=self.law.two_sided)


def fixed_mesh_vector(point: NDArray[np.float64], normal: NDArray[np.float64], *,
                      pinion: BodyCoordinates, gear: BodyCoordinates,
                      offset: float) -> NDArray[np.float64]:
    """b (12,) with the paper's δ = b·q on the node coordinates (eq. 14), for any node frames.

    The mesh deflection δ is the separation of the gear's flank point from the pinion's
    along n (docs/conventions.md); each body's spin enters through its own lever arm
    (λ₁ for the pinion, as the paper; not the tooth ratio).

    Parameters
    ----------
    point, normal : ndarray, shape (3,)
        Mesh point P [m] and normal n [-] in S_f.
    pinion, gear : BodyCoordinates
        Coordinate maps of the two nodes.
    offset : float
        Hypoid offset E [m].

    Returns
    -------
    ndarray, shape (12,)
        b [-] for displacements, [m] for angles.
    """
    from .table import lever_arms

    p = np.asarray(point, float)
    n = np.asarray(normal, float)
    lam1, lam2 = (float(v) for v in lever_arms(p, n, offset))
    a1 = np.cross(p - pinion.centroid, n)
    a2 = np.cross(p - gear.centroid, n)
    g = np.concatenate([n @ pinion.translation,
                        a1 @ pinion.tilt + pinion.spin_sign * lam1 * pinion.spin_mixing,
                        [pinion.spin_sign * lam1],
                        -(n @ gear.translation),
                        -(a2 @ gear.tilt) - gear.spin_sign * lam2 * gear.spin_mixing,
                        [-gear.spin_sign * lam2]])
    return -g
