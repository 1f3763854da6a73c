"""The spinning mesh kernel of the loaded teeth: one effective contact with the force law
F(x, c) of a :class:`~hypoid_exu.mesh.loaded_table.LoadedMeshTable`.

Kinematics as :class:`~hypoid_exu.mesh.kernel.SpinningMeshKernel` (docs/nonlinear.md):
φ₁′, φ₂′ the drive-sense rolls, d = φ₂′ − (N₁/N₂)·φ₁′ the gear lead, x = φ₁′ reduced to
one pitch.  The approach is

    c = λ_e(x)·(d₀(x) + ε_θ − d) + n_e·(u₁ − u₂) + ((r_e − C₁) × n_e)·θ₁ − ((r_e − C₂) × n_e)·θ₂

(ε_θ = −ε/λ_ref an optional TE in time, as a gear angle), and the mesh is the gradient of
its potential V(x, c) = ∫₀^c F dc: the generalised force is −F·∂c/∂q − V_x·∂x/∂q, with
F = max(0, F_el + β·(dF_el/dc)·ċ) rounded over the smoothing s of the contact law
(½(f + √(f² + (k s)²))): stiffness-proportional damping that acts only in contact,
grows with the contact stiffness from zero at first touch, and never pulls.  The tangent
is (∂F/∂c)∇c∇cᵀ + ∂F/∂x (∇c e_xᵀ + e_x∇cᵀ) and the damping (∂F/∂ċ)∇c∇cᵀ; as in the point
contact kernel the geometric terms F·∂²c/∂q² are left out.

The evaluation is compiled with numba (one call per Newton iteration).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from .force_law import DEFAULT_SMOOTHING
from .kernel import _PUT12, BodyCoordinates, MeshRows, SpinningMeshKernel, _te_value
from .loaded_table import LoadedMeshTable, hermite_force

__all__ = ["LoadedMeshKernel", "LoadedMeshLaw"]

_N = 12
# parameter slots of the packed array
_X0, _STEP, _ROWS, _PITCH, _RHO, _S1, _S2, _W1A, _W1B, _W2A, _W2B, _BETA, _SMOOTH = range(13)


@dataclass(frozen=True, kw_only=True)
class LoadedMeshLaw:
    """The force law of the loaded mesh (SI): F(x, c) of the table, damping β·dF/dc.

    Satisfies :class:`~hypoid_exu.mesh.force_law.MeshForceLaw`; ``force`` and ``tangent``
    take the pinion roll φ₁′ as the roll x (reduced to one pitch).

    Parameters
    ----------
    table : LoadedMeshTable
        The loaded mesh over one pitch.
    damping_factor : float
        β [s] of the stiffness-proportional damping.
    smoothing : float
        Width over which the "never pulls" kink is rounded [m].
    """

    table: LoadedMeshTable
    damping_factor: float = 0.0
    smoothing: float = DEFAULT_SMOOTHING

    def __post_init__(self) -> None:
        for name in ("damping_factor", "smoothing"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise DesignError(f"loaded mesh law: {name}={v!r}, expected >= 0")

    @property
    def two_sided(self) -> bool:
        return False

    def zero_below(self) -> float:
        """0: for c <= 0 the table's force and slope are zero, so the rounded total is
        exactly zero, whatever the approach rate."""
        return 0.0

    def _elastic(self, phi1: float, c: float) -> tuple[float, float, float, float, float]:
        t = self.table
        x = np.asarray(t.roll)
        pitch = float(x[-1] - x[0])
        xr = phi1 - math.floor(phi1 / pitch + 0.5) * pitch
        step = float(x[1] - x[0])
        i = min(max(int((xr - x[0]) / step), 0), x.size - 2)
        tau = (xr - x[i]) / step
        a = hermite_force(c, t.approach[i], t.force[i], t.slope[i], t.potential[i])
        b = hermite_force(c, t.approach[i + 1], t.force[i + 1], t.slope[i + 1],
                          t.potential[i + 1])
        blend = [(1.0 - tau) * u + tau * v for u, v in zip(a, b, strict=True)]
        return blend[0], blend[1], blend[2], blend[3], (b[0] - a[0]) / step

    def force(self, approach: float, approach_rate: float, time: float,
              pinion_roll: float) -> float:
        f, k, _, _, _ = self._elastic(pinion_roll, approach)
        return _rounded(f + self.damping_factor * k * approach_rate, k * self.smoothing)[0]

    def tangent(self, approach: float, approach_rate: float, time: float,
                pinion_roll: float) -> tuple[float, float]:
        f, k, k2, _, _ = self._elastic(pinion_roll, approach)
        beta = self.damping_factor
        _, h = _rounded(f + beta * k * approach_rate, k * self.smoothing)
        return h * (k + beta * k2 * approach_rate), h * beta * k


@numba.njit(cache=True)
def _rounded(f: float, s: float) -> tuple[float, float]:
    """(½(f + √(f² + s²)), its derivative in f): max(0, f) rounded over s."""
    root = math.sqrt(f * f + s * s)
    if root == 0.0:
        return 0.0, 0.0
    return 0.5 * (f + root), 0.5 * (1.0 + f / root)


_hermite = numba.njit(cache=True)(hermite_force)


@numba.njit(cache=True)
def _evaluate(par: NDArray[np.float64], geo: NDArray[np.float64], nodes: NDArray[np.float64],
              inp: NDArray[np.float64], out: NDArray[np.float64], mode: int) -> int:
    """One evaluation; ``out`` = force (12) | jac (144) | row (6).  mode 0 force, 1
    Jacobian (inp[26], inp[27] the factors), 2 row.  Returns the contact mask."""
    q = inp[0:12]
    qd = inp[12:24]
    te, te_rate = inp[24], inp[25]
    s1, s2, rho, pitch = par[_S1], par[_S2], par[_RHO], par[_PITCH]
    w1a, w1b, w2a, w2b = par[_W1A], par[_W1B], par[_W2A], par[_W2B]
    phi1 = s1 * (q[5] + w1a * q[3] + w1b * q[4])
    phi2 = s2 * (q[11] + w2a * q[9] + w2b * q[10])
    d = phi2 - rho * phi1
    x = phi1 - math.floor(phi1 / pitch + 0.5) * pitch
    step = par[_STEP]
    last = int(par[_ROWS]) - 1
    i = int((x - par[_X0]) / step)
    i = 0 if i < 0 else (last - 1 if i > last - 1 else i)
    tau = (x - par[_X0] - i * step) / step
    v = np.empty(12)
    dv = np.empty(12)
    for m in range(12):
        a, b = geo[i, m], geo[i + 1, m]
        v[m] = a + tau * (b - a)
        dv[m] = (b - a) / step
    lam, d0 = v[10], v[11]
    small = (v[0] * q[0] + v[1] * q[1] + v[2] * q[2] + v[3] * q[3] + v[4] * q[4]
             - v[5] * q[6] - v[6] * q[7] - v[7] * q[8] - v[8] * q[9] - v[9] * q[10])
    dsmall = (dv[0] * q[0] + dv[1] * q[1] + dv[2] * q[2] + dv[3] * q[3] + dv[4] * q[4]
              - dv[5] * q[6] - dv[6] * q[7] - dv[7] * q[8] - dv[8] * q[9] - dv[9] * q[10])
    gap = d0 + te - d
    c = lam * gap + small
    p1 = dv[10] * gap + lam * (dv[11] + rho) + dsmall
    g = np.empty(12)
    g[0], g[1], g[2], g[3], g[4] = v[0], v[1], v[2], v[3], v[4]
    g[5] = s1 * p1
    g[6], g[7], g[8], g[9], g[10] = -v[5], -v[6], -v[7], -v[8], -v[9]
    g[11] = -s2 * lam
    g[3] += s1 * p1 * w1a
    g[4] += s1 * p1 * w1b
    g[9] += -s2 * lam * w2a
    g[10] += -s2 * lam * w2b
    ex = np.zeros(12)  # ∂x/∂q
    ex[5] = s1
    ex[3] = s1 * w1a
    ex[4] = s1 * w1b
    cd = lam * te_rate
    for m in range(12):
        cd += g[m] * qd[m]
    fa, ka, k2a, va = _hermite(c, nodes[0, i], nodes[1, i], nodes[2, i], nodes[3, i])
    fb, kb, k2b, vb = _hermite(c, nodes[0, i + 1], nodes[1, i + 1], nodes[2, i + 1],
                               nodes[3, i + 1])
    f_el = fa + tau * (fb - fa)
    k_el = ka + tau * (kb - ka)
    k2_el = k2a + tau * (k2b - k2a)
    f_x = (fb - fa) / step
    v_x = (vb - va) / step
    beta = par[_BETA]
    force, h = _rounded(f_el + beta * k_el * cd, k_el * par[_SMOOTH])
    mask = 1 if c > 0.0 else 0
    if mode == 0:
        for m in range(12):
            out[m] = -force * g[m] - v_x * ex[m]
    elif mode == 1:
        fk, fd = inp[26], inp[27]
        kc = h * (k_el + beta * k2_el * cd)
        kd = h * beta * k_el
        kx = h * f_x
        for a in range(12):
            for b in range(12):
                out[a * 12 + b] = (fk * (kc * g[a] * g[b] + kx * g[a] * ex[b] + f_x * ex[a] * g[b])
                                   + fd * kd * g[a] * g[b])
    else:
        out[0], out[1], out[2], out[3], out[4], out[5] = x, c, cd, force, 1.0, lam
    return mask


class LoadedMeshKernel(SpinningMeshKernel):
    """Spinning mesh of the loaded teeth: one effective contact, the law of a
    :class:`LoadedMeshLaw` (module docstring).  Drive flanks only: with contact lost the
    teeth fly free (no coast contact).

    Parameters
    ----------
    law : LoadedMeshLaw
        The loaded mesh and its damping.
    pinion, gear : BodyCoordinates
        Coordinate maps of the two nodes.
    excitation : object or None
        Optional TE in time ε(t) [m] along the drive normal, applied as a gear angle
        error −ε/λ_ref.
    """

    def __init__(self, law: LoadedMeshLaw, *, pinion: BodyCoordinates, gear: BodyCoordinates,
                 excitation: Any = None) -> None:  # noqa: D107 - the base is not called
        if not isinstance(law, LoadedMeshLaw):
            raise DesignError(f"loaded mesh kernel: law={law!r}, expected a LoadedMeshLaw")
        lt = law.table
        table = lt.table
        self.table = table
        self.law = law
        self.pinion, self.gear = pinion, gear
        self.backlash = 0.0
        self.excitation = excitation
        self.speed_ratio = table.speed_ratio
        self.pitch = table.pitch
        self.rows = (("drive", 0),)
        self.reference_lever_arm2 = float(lt.reference_lever_arm)
        self._s1, self._s2 = pinion.spin_sign, gear.spin_sign
        self._w1 = tuple(float(v) for v in pinion.spin_mixing)
        self._w2 = tuple(float(v) for v in gear.spin_mixing)
        self._mix = any(self._w1) or any(self._w2)
        self._compiled = None
        ft = table.drive
        r, n = np.asarray(ft.point), np.asarray(ft.normal)
        a1 = np.cross(r - pinion.centroid, n)
        a2 = np.cross(r - gear.centroid, n)
        self._geo = np.ascontiguousarray(np.column_stack(
            [n @ pinion.translation, a1 @ pinion.tilt, n @ gear.translation, a2 @ gear.tilt,
             ft.lever_arm2, ft.te]))
        self._nodes = np.ascontiguousarray(np.stack([lt.approach, lt.force, lt.slope,
                                                     lt.potential]))
        self._par = np.array([ft.roll[0], ft.step, ft.roll.size, self.pitch, self.speed_ratio,
                              self._s1, self._s2, *self._w1, *self._w2,
                              law.damping_factor, law.smoothing], float)
        self._inp = np.zeros(28)
        self._raw = memoryview(self._inp.data).cast("B")  # q, q̇ packed in place
        self._force_out = np.zeros(_N)
        self._jac_flat = np.zeros(_N * _N)
        self._jac_out = self._jac_flat.reshape(_N, _N)
        self._row_out = np.zeros(6)
        # compile (or load) now, in plain Python: a Ctrl-C inside the first call from an
        # Exudyn user function would become an Exudyn error
        _evaluate(self._par, self._geo, self._nodes, self._inp, self._row_out, 2)

    @property
    def compiled(self) -> bool:
        """Always True: the loaded mesh is evaluated by its compiled function."""
        return True

    def _call(self, q: Any, qd: Any, t: float, mode: int,
              out: NDArray[np.float64], fk: float = 0.0, fd: float = 0.0) -> int:
        inp = self._inp
        if isinstance(q, list) and isinstance(qd, list):  # the connector's lists
            _PUT12(self._raw, 0, *q)
            _PUT12(self._raw, 96, *qd)
        else:
            inp[0:12] = q
            inp[12:24] = qd
        if self.excitation is not None:
            eps, eps_rate = _te_value(self.excitation, t)
            lam_ref = self.reference_lever_arm2
            inp[24], inp[25] = -eps / lam_ref, -eps_rate / lam_ref
        inp[26], inp[27] = fk, fd
        return int(_evaluate(self._par, self._geo, self._nodes, inp, out, mode))

    def generalized_force(self, q: Sequence[float], qd: Sequence[float], t: float
                          ) -> list[float]:
        self._call(q, qd, t, 0, self._force_out)
        return self._force_out.tolist()

    def tangent(self, q: Sequence[float], qd: Sequence[float], t: float
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        self._call(q, qd, t, 1, self._jac_flat, 1.0, 0.0)
        k = self._jac_out.copy()
        self._call(q, qd, t, 1, self._jac_flat, 0.0, 1.0)
        return k, self._jac_out.copy()

    def force_into(self, q: Sequence[float], qd: Sequence[float], t: float
                   ) -> tuple[NDArray[np.float64], int]:
        return self._force_out, self._call(q, qd, t, 0, self._force_out)

    def jacobian_into(self, q: Sequence[float], qd: Sequence[float], t: float,
                      stiffness_factor: float, damping_factor: float
                      ) -> tuple[NDArray[np.float64], int]:
        mask = self._call(q, qd, t, 1, self._jac_flat, stiffness_factor, damping_factor)
        return self._jac_out, mask

    def user_functions(self) -> tuple[Any, Any]:
        return self.force_into, self.jacobian_into

    def states(self, q: NDArray[np.float64], qd: NDArray[np.float64],
               t: NDArray[np.float64]) -> MeshRows:
        q = np.asarray(q, float)
        qd = np.asarray(qd, float)
        t = np.atleast_1d(np.asarray(t, float))
        if q.ndim == 1:
            q, qd = q[:, None], qd[:, None]
        out = np.zeros((6, 1, t.size))
        for s in range(t.size):
            self._call(q[:, s], qd[:, s], float(t[s]), 2, self._row_out)
            out[:, 0, s] = self._row_out
        return MeshRows(flank=("drive",), pair=(0,), roll=out[0], approach=out[1],
                        approach_rate=out[2], force=out[3], in_range=out[4] == 1.0,
                        lever_arm2=out[5], edge=np.zeros((1, t.size), bool), two_sided=False)

    def contact_points(self, q: Sequence[float]) -> list[tuple[str, int, NDArray[np.float64],
                                                                NDArray[np.float64]]]:
        """The effective point and normal at the state q (for drawing)."""
        phi1, _ = self.rolls(q)
        x = phi1 - math.floor(phi1 / self.pitch + 0.5) * self.pitch
        ft = self.table.drive
        r = np.array([np.interp(x, ft.roll, ft.point[:, i]) for i in range(3)])
        n = np.array([np.interp(x, ft.roll, ft.normal[:, i]) for i in range(3)])
        return [("drive", 0, r, n / np.linalg.norm(n))]
