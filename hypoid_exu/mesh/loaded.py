"""Loaded mesh cycle with rigid supports, and the pair stiffness calibrated to K_m.

Rigid teeth joined by a pair spring (the contact law) share a torque between the pairs
whose gaps are closed: at pinion roll φ₁ the gear lags its nominal position by −d until
Σ F_j·λ₂,j equals the torque, with the approach of pair j c_j = λ₂,j·(Δφ₂,j − d).  Over
one mesh cycle this gives the loaded TE, the number of pairs in contact and the mesh
stiffness k(φ₁) = Σ (∂F/∂c)_j·(λ₂,j/λ₂,ref)² referred to the mean point's lever arm —
a loaded TCA with rigid bodies.  The supports' compliance is not in it; the time
integration has it.

The paper's mesh stiffness K_m is a cycle mean.  :func:`calibrate_pair_stiffness` picks
the pair stiffness k_p so that the cycle mean of k(φ₁) at the design's load torque equals
K_m, which keeps the linear module and the spinning model on the same baseline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from ..errors import ConvergenceError, DesignError
from .force_law import ContactLaw
from .kernel import EDGE_RELIEF_MAX, edge_relief
from .table import FlankTable, MeshTable

__all__ = ["LoadedMeshCycle", "calibrate_pair_stiffness", "loaded_mesh_cycle"]

_SAMPLES = 144  # rolls per mesh cycle (0.25° for N1 = 10)


@dataclass(frozen=True, kw_only=True)
class LoadedMeshCycle:
    """One mesh cycle under a constant torque, rigid supports (SI).

    Attributes
    ----------
    roll : ndarray (n,)
        Pinion roll φ₁ over one pitch from the mean position [rad].
    gear_lead : ndarray (n,)
        d = φ₂′ − (N₁/N₂)·φ₁′ at equilibrium [rad] (negative: the gear lags).
    pairs_in_contact : ndarray of int (n,)
        Pairs carrying load.
    stiffness : ndarray (n,)
        k(φ₁) along the mean-point normal [N/m].
    edge_cut : ndarray of bool (n,)
        A pair past the blank would still be compressed (edge-contact risk; strict rule).
    load_torque : float
        Torque on the gear [N m] (drive flank for > 0, coast flank for < 0).
    reference_lever_arm2 : float
        λ₂ of the flank at the mean position [m].
    """

    roll: NDArray[np.float64]
    gear_lead: NDArray[np.float64]
    pairs_in_contact: NDArray[np.int_]
    stiffness: NDArray[np.float64]
    edge_cut: NDArray[np.bool_]
    load_torque: float
    reference_lever_arm2: float

    @property
    def mean_stiffness(self) -> float:
        """Cycle mean of k(φ₁) [N/m]."""
        return float(np.mean(self.stiffness))

    @property
    def loaded_te_peak_to_peak(self) -> float:
        """Peak-to-peak of the gear lead over the cycle: the loaded TE [rad]."""
        return float(np.ptp(self.gear_lead))

    def to_dict(self) -> dict[str, Any]:
        arcsec = math.pi / 180.0 / 3600.0
        return {"load_torque_Nm": self.load_torque,
                "loaded_te_pp_arcsec": self.loaded_te_peak_to_peak / arcsec,
                "mean_stiffness_N_per_m": self.mean_stiffness,
                "pairs_in_contact_mean": float(np.mean(self.pairs_in_contact)),
                "edge_cut_fraction": float(np.mean(self.edge_cut))}


class _FlankSplines:
    def __init__(self, ft: FlankTable, table: MeshTable) -> None:
        self.lam2 = CubicSpline(ft.roll, ft.lever_arm2)
        self.te = CubicSpline(ft.roll, ft.te)
        self.lo, self.hi = ft.roll_range(table.blank_rule)
        self.x0, self.x1 = float(ft.roll[0]), float(ft.roll[-1])
        self.pairs = table.pairs(ft)
        self.periodic = ft.periodic


def loaded_mesh_cycle(table: MeshTable, law: Any, load_torque: float, *,
                      samples: int = _SAMPLES) -> LoadedMeshCycle:
    """Equilibrium over one mesh cycle at a constant torque on the gear (rigid supports).

    Parameters
    ----------
    table : MeshTable
        Flank paths.
    law : MeshForceLaw
        One-sided pair law (e.g. :class:`~hypoid_exu.mesh.force_law.ContactLaw`); damping plays
        no part (static).
    load_torque : float
        Drive-sense torque the mesh transmits to the gear [N m]: > 0 loads the drive flank,
        < 0 the coast flank, 0 gives the unloaded contact (the TE envelope).
    samples : int
        Rolls per cycle.

    Returns
    -------
    LoadedMeshCycle
    """
    if not math.isfinite(load_torque):
        raise DesignError(f"loaded mesh: load_torque={load_torque!r}, expected a finite number"
                          " [N m]")
    ft = table.drive if load_torque >= 0.0 else table.coast
    if ft is None:
        raise DesignError("loaded mesh: a negative torque loads the coast flank, and the mesh"
                          " table has none")
    fs = _FlankSplines(ft, table)
    pitch = table.pitch
    sign = 1.0 if load_torque >= 0.0 else -1.0  # coast: λ₂ < 0, torque < 0
    lam_ref = float(fs.lam2(0.0))
    rolls = np.linspace(-0.5 * pitch, 0.5 * pitch, samples, endpoint=False)
    lead = np.zeros(samples)
    pairs = np.zeros(samples, int)
    stiff = np.zeros(samples)
    cut = np.zeros(samples, bool)
    for s, phi in enumerate(rolls):
        xs = np.array([phi - j * pitch for j in fs.pairs])
        inside = (xs >= fs.lo) & (xs <= fs.hi)
        if not inside.any():
            raise DesignError(f"loaded mesh: no pair can touch at pinion roll"
                              f" {math.degrees(phi):.2f} deg (the tooth paths leave a gap in"
                              " the mesh cycle)")
        # past the edges the flank recedes like the kernel's tip relief
        relief = np.array([edge_relief(float(x), fs.lo, fs.hi)[0] for x in xs])
        active = relief < EDGE_RELIEF_MAX
        lam, te = fs.lam2(xs), fs.te(xs) - relief / fs.lam2(xs)

        def torque(d: float, lam=lam, te=te, active=active, phi=phi) -> float:
            c = lam * (te - d)
            f = np.array([law.force(float(ci), 0.0, 0.0, phi) if ok else 0.0
                          for ci, ok in zip(c, active, strict=True)])
            return float(np.sum(f * lam))

        d_touch = sign * float(np.max(sign * te[active]))
        if load_torque == 0.0:
            d = d_touch
        else:
            d_far = d_touch - sign * 1e-3
            for _ in range(60):  # widen until the torque is reached
                if sign * (torque(d_far) - load_torque) >= 0.0:
                    break
                d_far = d_touch - 2.0 * (d_touch - d_far)
            else:  # pragma: no cover - a law that never carries the torque
                raise ConvergenceError(f"loaded mesh: the law does not carry {load_torque} N m"
                                       f" at pinion roll {math.degrees(phi):.2f} deg")
            a, b = sorted((d_far, d_touch))
            d = brentq(lambda dd: torque(dd) - load_torque, a, b, xtol=1e-15, rtol=1e-13)
        c = lam * (te - d)
        on = inside & (c > 0.0)
        kt = np.array([law.tangent(float(ci), 0.0, 0.0, phi)[0] if ok else 0.0
                       for ci, ok in zip(c, active, strict=True)])
        lead[s] = d
        pairs[s] = int(on.sum()) if load_torque != 0.0 else 1
        stiff[s] = float(np.sum(kt * (lam / lam_ref) ** 2))
        cut[s] = bool(np.any(~inside & active & (c > 0.0))) and load_torque != 0.0
    return LoadedMeshCycle(roll=rolls, gear_lead=lead, pairs_in_contact=pairs,
                           stiffness=stiff, edge_cut=cut, load_torque=float(load_torque),
                           reference_lever_arm2=lam_ref)


def calibrate_pair_stiffness(table: MeshTable, *, mesh_stiffness: float, load_torque: float,
                             exponent: float = 1.0, damping_factor: float = 0.0,
                             samples: int = _SAMPLES) -> ContactLaw:
    """Contact law whose cycle-mean mesh stiffness at ``load_torque`` equals K_m.

    Parameters
    ----------
    table : MeshTable
        Flank paths.
    mesh_stiffness : float
        K_m [N/m] (the design's ``[mesh] stiffness_N_per_m``).
    load_torque : float
        Torque on the gear [N m] at which the mean is taken (the design load).
    exponent : float
        Contact exponent e of the law.
    damping_factor : float
        β [s]: the law's pair damping is β·k_p (for e = 1).
    samples : int
        Rolls per cycle.

    Returns
    -------
    ContactLaw
        With the calibrated ``pair_stiffness``.  At zero load one pair carries the mesh,
        so k_p = K_m.
    """
    if not (math.isfinite(mesh_stiffness) and mesh_stiffness > 0.0):
        raise DesignError(f"pair stiffness calibration: mesh_stiffness={mesh_stiffness!r},"
                          " expected > 0 [N/m]")

    def law(kp: float) -> ContactLaw:
        return ContactLaw(pair_stiffness=kp, pair_damping=damping_factor * kp,
                          exponent=exponent)

    if load_torque == 0.0 and exponent == 1.0:
        return law(mesh_stiffness)

    def mismatch(log_kp: float) -> float:
        cyc = loaded_mesh_cycle(table, law(math.exp(log_kp)), load_torque, samples=samples)
        return math.log(cyc.mean_stiffness / mesh_stiffness)

    # for e = 1 the mean stiffness is k_p times the mean (weighted) pair count, between 1
    # and the number of pairs; for e != 1 it scales as k_p^(1/e): bracket generously
    k0 = math.log(mesh_stiffness)
    try:
        if exponent == 1.0:
            n_pairs = max(len(table.pairs(f)) for f in table.flanks())
            lo, hi = k0 - math.log(n_pairs + 1.0), k0 + 0.1
        else:
            # march up from k_p = K_m in steps of e: a far too stiff pair carries the load
            # at approaches the loaded cycle cannot resolve, so the bracket stays close
            lo, hi = k0 - 12.0, k0
            while mismatch(hi) < 0.0 and hi < k0 + 12.0:
                lo, hi = hi, hi + 1.0
        root = brentq(mismatch, lo, hi, xtol=1e-10)
    except ValueError:
        raise ConvergenceError(
            f"pair stiffness calibration: no pair stiffness gives a cycle-mean mesh stiffness"
            f" of {mesh_stiffness:.4g} N/m at {load_torque} N m") from None
    return law(math.exp(root))
