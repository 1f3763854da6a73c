"""The spinning mesh from the loaded teeth: a force law F(x, c) over one mesh cycle, built
from loaded tooth contact analyses at several torques (``[mesh] stiffness_source = "ltca"``).

The loaded contact (:func:`hypoid_exu.ltca.run_ltca`) gives, at each pinion roll x of one
pitch and for a gear torque T, the gear lead d(x, T) (the loaded TE) and the mesh
stiffness k(x, T) = dF/dδ.  All tooth pairs in mesh share that one gear lead, so the whole
mesh acts as one contact whose approach is measured from the unloaded gear lead d₀(x) (the
TCA's envelope under the same blank rule):

    c = λ_e(x)·(d₀(x) − d) + n_e(x)·(u₁ − u₂) + ((r_e − C₁) × n_e)·θ₁ − ((r_e − C₂) × n_e)·θ₂

with r_e(x), n_e(x) the effective point and normal of the loaded cells (eq. 30a,
:func:`.cells.implied_point`) and λ_e = n_e·(a₂ × (r_e − C₂)) its gear lever arm.  At each
x the analyses give the nodes c_k = λ_e (d₀ − d(x, T_k)), F_k = T_k/λ_e with the slopes
dF/dc = k(x, T_k)·λ_ref²/λ_e² (the LTCA's stiffness is along the mean contact's lever arm
λ_ref).  Between them, and from the unloaded contact (c = 0, F = 0, dF/dc = 0: Hertz's
F ∝ c^{3/2} starts flat) to the first node, F is a monotone cubic Hermite in c
(Fritsch-Carlson limited slopes), C¹; past the last node it continues with the last
slope; for c <= 0 it is 0.  The potential V(x, c) = ∫₀^c F dc' is kept with it: the
mesh is the gradient of V, so the pinion also feels −∂V/∂x (the stiffness variation's
torque) and an undamped mesh conserves energy.

Rolls.  The analyses' rolls are the uniform samples of one pitch plus the rolls where a
pair enters or leaves the tooth.  Under the strict blank rule the gear lead steps there
(a pair past the blank that would be compressed carries nothing until its contact reaches
the tooth); the dynamics cannot take a step, so each step becomes a ramp over
:data:`~hypoid_exu.mesh.kernel.EDGE_RELIEF_ROLL` (0.5°, the point-contact mesh's edge
relief) centred on it, a cubic smoothstep.  Elsewhere the samples are joined linearly.
Both are linear in the sampled data with the same weights for every torque, so the order
of the torques (c_k increasing) survives the interpolation.  The table is resampled on a
fine uniform grid of x over one pitch; the kernel interpolates linearly in x between its
rows (the force law and its potential with the same weights, so the mesh stays exactly
conservative).  See docs/ltca.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from ..design.spec import GearSetDesign
from ..errors import ContactError, DesignError
from ..progress import Progress, span
from .cells import implied_point
from .kernel import EDGE_RELIEF_ROLL
from .table import FlankTable, MeshTable, lever_arms

__all__ = ["LOADED_TORQUE_FACTORS", "LoadedMeshTable", "build_loaded_table",
           "hermite_force", "loaded_mesh_table"]

#: torques of the analyses behind the table, as factors of [load] mean_torque_Nm: the
#: mesh force of a spinning run at the design load stays well inside 0.25..1.5 of its mean
LOADED_TORQUE_FACTORS = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5)
#: rows of the resampled table over one pinion pitch
LOADED_ROWS_PER_PITCH = 2048
_SAME_ROLL = 1e-6  # [rad] analysis rolls closer than this are the two sides of one roll


@dataclass(frozen=True, kw_only=True)
class LoadedMeshTable:
    """The loaded mesh over one pinion pitch (SI; see the module docstring).

    Attributes
    ----------
    table : MeshTable
        One periodic row table: the effective point r_e(x), normal n_e(x) and the unloaded
        gear lead d₀(x) as its ``te`` column, on the uniform grid ``x``.
    torques : ndarray (K,)
        Gear torques of the analyses [N m], increasing.
    approach, force, slope, potential : ndarray (n_x, K + 1)
        Per row of x: the nodes c_k [m] (c_0 = 0), F_k [N], dF/dc [N/m] and V [J] of the
        force law.
    loaded_gear_lead : ndarray (n_x, K)
        d(x, T_k) [rad] interpolated as the force law is (the quasi-static loaded TE).
    reference_lever_arm : float
        λ_ref of the loaded contact (its mean contact) [m].
    compliance : str
        Tooth model of the analyses.
    limited_slopes : int
        Nodes whose LTCA slope the monotone limiter reduced.
    """

    table: MeshTable
    torques: NDArray[np.float64]
    approach: NDArray[np.float64]
    force: NDArray[np.float64]
    slope: NDArray[np.float64]
    potential: NDArray[np.float64]
    loaded_gear_lead: NDArray[np.float64]
    reference_lever_arm: float
    compliance: str
    limited_slopes: int

    @property
    def roll(self) -> NDArray[np.float64]:
        """The rows' pinion rolls x [rad] (one pitch, last = first + pitch)."""
        return np.asarray(self.table.drive.roll)

    @property
    def lever_arm(self) -> NDArray[np.float64]:
        """λ_e(x) of the effective point [m]."""
        return np.asarray(self.table.drive.lever_arm2)

    @property
    def unloaded_gear_lead(self) -> NDArray[np.float64]:
        """d₀(x) [rad]."""
        return np.asarray(self.table.drive.te)

    def loaded_te_peak_to_peak(self, k: int) -> float:
        """p-p of the interpolated gear lead at torque ``torques[k]`` [rad]."""
        return float(np.ptp(self.loaded_gear_lead[:, k]))

    def notes(self) -> list[str]:
        """What the spinning mesh assumes, in words."""
        t = ", ".join(f"{v:g}" for v in self.torques)
        return [f"mesh: loaded tooth contact ({self.compliance} tooth model) at {t} N m, one"
                " effective contact with the force law F(roll, approach) of the loaded"
                " cells; drive flanks only (no coast contact), no edge contact",
                "mesh: the loaded TE's steps where a pair enters or leaves the tooth (strict"
                f" blank rule) are ramps over {math.degrees(EDGE_RELIEF_ROLL):g} deg of"
                " pinion roll"]


def hermite_force(c: float, nodes: NDArray[np.float64], force: NDArray[np.float64],
                  slope: NDArray[np.float64], potential: NDArray[np.float64]
                  ) -> tuple[float, float, float, float]:
    """(F, dF/dc, d²F/dc², V) of one row's force law at the approach c [m].

    The nodes c_0 = 0 < c_1 < … hold F, dF/dc and V; cubic Hermite between them, linear
    past the last, 0 for c <= 0.
    """
    if c <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    n = nodes.size
    k = n - 1
    if c >= nodes[k]:
        dc = c - nodes[k]
        return (force[k] + slope[k] * dc, slope[k], 0.0,
                potential[k] + force[k] * dc + 0.5 * slope[k] * dc * dc)
    i = 0
    while c > nodes[i + 1]:
        i += 1
    h = nodes[i + 1] - nodes[i]
    t = (c - nodes[i]) / h
    fa, fb, sa, sb = force[i], force[i + 1], slope[i] * h, slope[i + 1] * h
    t2, t3 = t * t, t * t * t
    f = (2 * t3 - 3 * t2 + 1) * fa + (t3 - 2 * t2 + t) * sa + (-2 * t3 + 3 * t2) * fb \
        + (t3 - t2) * sb
    df = ((6 * t2 - 6 * t) * fa + (3 * t2 - 4 * t + 1) * sa + (-6 * t2 + 6 * t) * fb
          + (3 * t2 - 2 * t) * sb) / h
    d2f = ((12 * t - 6) * fa + (6 * t - 4) * sa + (-12 * t + 6) * fb + (6 * t - 2) * sb) / h**2
    t4 = t2 * t2
    v = potential[i] + h * ((0.5 * t4 - t3 + t) * fa + (0.25 * t4 - 2 * t3 / 3 + 0.5 * t2) * sa
                            + (-0.5 * t4 + t3) * fb + (0.25 * t4 - t3 / 3) * sb)
    return f, df, d2f, v


def _limited(c: NDArray[np.float64], f: NDArray[np.float64], s: NDArray[np.float64]
             ) -> tuple[NDArray[np.float64], int]:
    """Fritsch-Carlson: slopes that keep the Hermite cubic monotone on every interval."""
    s = s.copy()
    count = 0
    for i in range(c.size - 1):
        secant = (f[i + 1] - f[i]) / (c[i + 1] - c[i])
        a, b = s[i] / secant, s[i + 1] / secant
        r = a * a + b * b
        if r > 9.0:
            tau = 3.0 / math.sqrt(r)
            s[i], s[i + 1] = tau * a * secant, tau * b * secant
            count += 1
    return s, count


def _node_potential(c: NDArray[np.float64], f: NDArray[np.float64], s: NDArray[np.float64]
                    ) -> NDArray[np.float64]:
    h = np.diff(c)
    parts = 0.5 * h * (f[:-1] + f[1:]) + h**2 * (s[:-1] - s[1:]) / 12.0
    return np.concatenate([[0.0], np.cumsum(parts)])


def _resample(roll: NDArray[np.float64], values: NDArray[np.float64], pitch: float,
              x: NDArray[np.float64], width: float) -> NDArray[np.float64]:
    """``values`` (n, m) at the sorted rolls of one pitch, resampled at x (periodic):
    linear between samples, a smoothstep ramp of ``width`` across each step (two samples
    closer than :data:`_SAME_ROLL` with different values)."""
    groups: list[list[int]] = []
    for i in range(roll.size):
        if groups and roll[i] - roll[groups[-1][-1]] < _SAME_ROLL:
            groups[-1].append(i)
        else:
            groups.append([i])
    nodes: list[tuple[float, NDArray[np.float64]]] = []
    ramps: list[tuple[float, float]] = []
    for g in groups:
        a, b = values[g[0]], values[g[-1]]
        r = 0.5 * (roll[g[0]] + roll[g[-1]])
        if len(g) > 1 and np.any(np.abs(a - b) > 1e-12 * (np.abs(a) + np.abs(b) + 1e-300)):
            nodes += [(r - 0.5 * width, a), (r + 0.5 * width, b)]
            ramps.append((r - 0.5 * width, r + 0.5 * width))
        else:
            nodes.append((r, a))
    keep = [(r, v) for r, v in nodes
            if not any(lo < r < hi for lo, hi in ramps)]
    nr = np.array([r for r, _ in keep])
    nv = np.array([v for _, v in keep])
    # one period either side, so that the joins across ±pitch/2 are interpolated too
    nr = np.concatenate([nr - pitch, nr, nr + pitch])
    nv = np.concatenate([nv, nv, nv])
    order = np.argsort(nr, kind="stable")
    nr, nv = nr[order], nv[order]
    j = np.clip(np.searchsorted(nr, x, side="right") - 1, 0, nr.size - 2)
    t = (x - nr[j]) / (nr[j + 1] - nr[j])
    ramp_lo = np.array([lo for lo, _ in ramps])
    is_ramp = np.zeros(x.size, bool)
    for lo in ramp_lo:
        for shift in (-pitch, 0.0, pitch):
            is_ramp |= np.isclose(nr[j], lo + shift, rtol=0.0, atol=1e-12)
    t = np.where(is_ramp, t * t * (3.0 - 2.0 * t), t)
    return np.asarray(nv[j] * (1.0 - t)[:, None] + nv[j + 1] * t[:, None], float)


def _unloaded_lead(tca: Any, rolls: NDArray[np.float64]) -> NDArray[np.float64]:
    """d₀(φ) = the largest single-pair TE of the pairs on the tooth (strict envelope)."""
    e0 = CubicSpline(tca.marched_roll, tca.marched_te)
    lo, hi = tca.on_tooth_intervals[0]
    p = tca.pitch
    out = np.empty(rolls.size)
    for i, phi in enumerate(rolls):
        xs = [phi - j * p for j in range(-4, 5) if lo <= phi - j * p <= hi]
        if not xs:
            raise ContactError(f"loaded mesh: no pair on the tooth at pinion roll"
                               f" {math.degrees(phi):.3f} deg")
        out[i] = max(float(e0(x)) for x in xs)
    return out


def build_loaded_table(results: list[Any], tca: Any, *, offset: float,
                       rows: int = LOADED_ROWS_PER_PITCH,
                       width: float = EDGE_RELIEF_ROLL,
                       design_torque: float | None = None) -> LoadedMeshTable:
    """The loaded mesh table from loaded contact analyses of one design.

    Parameters
    ----------
    results : list of LTCAResult
        Analyses at increasing torques, with the same rolls and tooth model.
    tca : TCAResult
        The unloaded TCA of the drive flank (the envelope d₀ and the pitch).
    offset : float
        Hypoid offset E [m].
    rows : int
        Rows of the resampled table over one pitch.
    width : float
        Roll of the ramp that replaces a step of the loaded TE [rad].
    design_torque : float, optional
        The analysis nearest this torque [N m] places the effective point and normal
        (default: the middle one).

    Returns
    -------
    LoadedMeshTable
    """
    torques = np.array([r.torque for r in results])
    if torques.size < 2 or np.any(np.diff(torques) <= 0.0):
        raise DesignError(f"loaded mesh: torques {torques.tolist()} N m; expected at least two,"
                          " increasing")
    roll = results[0].roll
    for r in results[1:]:
        if r.roll.shape != roll.shape or np.max(np.abs(r.roll - roll)) > 1e-12:
            raise DesignError("loaded mesh: the analyses must share their rolls")
    pitch = float(tca.pitch)
    ref = results[int(np.argmin(np.abs(np.log(torques / (
        torques[torques.size // 2] if design_torque is None else design_torque)))))]
    eff = np.array([np.concatenate([p.position, p.normal]) for p in
                    (implied_point(r.cell_points, r.cell_normals, r.cell_stiffness)
                     for r in ref.rolls)])
    lam_ref = float(ref.reference_lever_arm)
    samples = np.column_stack([eff, _unloaded_lead(tca, roll)]
                              + [r.gear_lead for r in results]
                              + [r.stiffness for r in results])
    x = np.linspace(-0.5 * pitch, 0.5 * pitch, rows + 1)
    fine = _resample(roll, samples, pitch, x, width)
    fine[-1] = fine[0]  # exactly periodic
    point = fine[:, 0:3]
    normal = fine[:, 3:6] / np.linalg.norm(fine[:, 3:6], axis=1)[:, None]
    d0 = fine[:, 6]
    n_t = torques.size
    lead = fine[:, 7:7 + n_t]
    stiff = fine[:, 7 + n_t:7 + 2 * n_t]
    _, lam = lever_arms(point, normal, offset)
    c = np.column_stack([np.zeros(x.size), lam[:, None] * (d0[:, None] - lead)])
    if np.any(np.diff(c, axis=1) <= 0.0):
        i = int(np.argmax(np.any(np.diff(c, axis=1) <= 0.0, axis=1)))
        raise ContactError(f"loaded mesh: at pinion roll {math.degrees(x[i]):.3f} deg the loaded"
                           " approach does not grow with the torque; the analyses do not"
                           " describe one elastic contact")
    f = np.column_stack([np.zeros(x.size), torques[None, :] / lam[:, None]])
    s = np.column_stack([np.zeros(x.size), stiff * (lam_ref / lam[:, None]) ** 2])
    limited = 0
    v = np.empty_like(c)
    for i in range(x.size):
        s[i], n_lim = _limited(c[i], f[i], s[i])
        limited += n_lim
        v[i] = _node_potential(c[i], f[i], s[i])
    drive = FlankTable(flank="drive", roll=x, point=point, normal=normal, te=d0,
                       on_tooth=np.ones(x.size, bool), offset=offset, periodic=True)
    table = MeshTable(pinion_teeth=int(tca.pinion_teeth), gear_teeth=int(tca.gear_teeth),
                      drive=drive, coast=None, blank_rule="strict", source="ltca")
    return LoadedMeshTable(table=table, torques=torques, approach=c, force=f, slope=s,
                           potential=v, loaded_gear_lead=lead, reference_lever_arm=lam_ref,
                           compliance=results[0].compliance, limited_slopes=limited)


_CACHE: dict[tuple[Any, ...], LoadedMeshTable] = {}
_CACHE_SIZE = 4


def _cached(design: GearSetDesign, torques: tuple[float, ...], compliance: str,
            design_torque: float, progress: Progress | None) -> LoadedMeshTable:
    key = (design, torques, compliance, design_torque)
    if key in _CACHE:
        return _CACHE[key]
    from ..ltca.analysis import run_ltca  # seconds per torque: run once per design
    from ..tca import run_tca

    results = [run_ltca(design, t, compliance=compliance,
                        progress=span(progress, k / len(torques), (k + 1) / len(torques)))
               for k, t in enumerate(torques)]
    table = build_loaded_table(results, run_tca(design, side="drive"), offset=design.offset,
                               design_torque=design_torque)
    while len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = table
    return table


def loaded_mesh_table(design: GearSetDesign, *, torque: float | None = None,
                      factors: tuple[float, ...] = LOADED_TORQUE_FACTORS,
                      compliance: str | None = None,
                      progress: Progress | None = None) -> LoadedMeshTable:
    """The loaded mesh table of a design (cached per design, torques and tooth model;
    the first call runs one loaded contact analysis per torque, minutes in all).

    Parameters
    ----------
    design : GearSetDesign
        A design with the TCA tables (``[mesh] source = "tca"``).
    torque : float, optional
        Design gear torque [N m] > 0 the factors multiply; default ``[load]
        mean_torque_Nm``.
    factors : tuple of float
        Torques of the analyses as factors of ``torque`` (> 0, increasing).
    compliance : str, optional
        Tooth model (default :data:`~hypoid_exu.mesh.loaded_contact.LTCA_COMPLIANCE`).
    progress : callable, optional
        Called with the fraction of the analyses done.

    Returns
    -------
    LoadedMeshTable
    """
    from .loaded_contact import LTCA_COMPLIANCE

    t = design.load.mean_torque if torque is None else float(torque)
    if not (math.isfinite(t) and t > 0.0):
        raise DesignError(f"[load] mean_torque_Nm = {t:g}: the loaded mesh needs a drive"
                          " torque > 0 [N m] (the loaded contact is of the drive flanks)")
    if design.mesh.source != "tca":
        raise DesignError(f'[mesh] source = "{design.mesh.source}": the loaded mesh needs'
                          ' the machine settings (source = "tca")')
    if len(factors) < 2 or any(not (b > a > 0.0)
                               for a, b in zip(factors, factors[1:], strict=False)):
        raise DesignError(f"loaded mesh: factors={factors!r}, expected at least two"
                          " increasing factors > 0")
    return _cached(design, tuple(float(t * k) for k in factors),
                   LTCA_COMPLIANCE if compliance is None else compliance, t, progress)
