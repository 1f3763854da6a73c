"""Results of the loaded tooth contact analysis: one roll position, one mesh cycle.

SI inside; :meth:`LTCAResult.to_dict` gives the JSON view (mm, µm, MPa, arcsec, deg).
Rolls are pinion rolls from the mean position φ1* (the TE apex); the gear lead is
d = φ2′ − (N1/N2)·φ1′ from the same origin, negative when the gear lags under a drive
load, as in the mesh stage (docs/nonlinear.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..results import Axes, Result
from ..units import ARCSEC, DEG, MM, UM
from .coupling import cell_matrix, cell_rows

__all__ = ["LTCAResult", "LoadedPair", "LoadedRoll"]


@dataclass(frozen=True, kw_only=True)
class LoadedPair:
    """One tooth pair in mesh at one roll position (SI).

    Attributes
    ----------
    pair : int
        j: the pair that is where pair 0 was j pinion pitches earlier.
    roll : float
        Pair 0's roll x = φ1 − j·p1 that this pair is at [rad].
    load : float
        Normal force the pair carries, Σ f [N].
    torque : float
        Its share of the gear torque, Σ f λ2 [N m].
    max_pressure : float
        Largest cell pressure [Pa].
    approach : float
        Rigid approach at the pair's unloaded contact point, λ2 (e_0(x) − d) [m].
    edge : bool
        The loaded area reaches a boundary of the tooth (a cell in contact next to a
        grid node off the tooth): edge contact, which the model does not resolve.
    """

    pair: int
    roll: float
    load: float
    torque: float
    max_pressure: float
    approach: float
    edge: bool


@dataclass(frozen=True, kw_only=True)
class LoadedRoll:
    """The loaded contact at one roll position (SI, S_f).

    Attributes
    ----------
    roll : float
        Pinion roll φ1 from φ1* [rad].
    gear_lead : float
        d at equilibrium [rad].
    pairs : tuple of LoadedPair
        The pairs discretized at this roll (those within reach and on the tooth).
    stiffness : float
        Mesh stiffness k = dF/dδ along the mean normal [N/m] (F = T/λ2_ref,
        δ = −λ2_ref·d), from the contact set.
    torque_residual : float
        |Σ f λ2 − T| / T [-].
    cell_points, cell_normals : ndarray (n, 3)
        Pinion flank points [m] and unit normals [-] of the cells in contact.
    cell_forces : ndarray (n,)
        Their forces [N].
    cell_pressures : ndarray (n,)
        Their pressures [Pa].
    cell_stiffness : ndarray (n,)
        k_s of eq. 30a: the force change per unit of the cell's own approach under a
        rigid gear rotation [N/m] (Σ k_s λ_s² = dT/d(−d)).
    cell_lever_arms : ndarray (n,)
        λ2 of each cell [m].
    cell_pair : ndarray of int (n,)
        The pair j of each cell.
    cell_face_pct, cell_depth_pct : ndarray (n,)
        The cells on the gear tooth's projection: toe → heel in % of the face width,
        pinion tip line → gear face cone in % of the working depth.
    marked_face_pct, marked_depth_pct : ndarray (m,)
        The same projection of the cells whose loaded separation is within the paint
        layer (the loaded pattern a marking compound shows; contact cells included).
    cut_off : bool
        A pair past the tooth blank would be compressed here (its rigid approach at its
        unloaded contact is positive): under the strict blank rule it carries nothing.
    iterations : int
        Active-set iterations of the solve (all passes).
    """

    roll: float
    gear_lead: float
    pairs: tuple[LoadedPair, ...]
    stiffness: float
    torque_residual: float
    cell_points: NDArray[np.float64]
    cell_normals: NDArray[np.float64]
    cell_forces: NDArray[np.float64]
    cell_pressures: NDArray[np.float64]
    cell_stiffness: NDArray[np.float64]
    cell_lever_arms: NDArray[np.float64]
    cell_pair: NDArray[np.int_]
    cell_face_pct: NDArray[np.float64]
    cell_depth_pct: NDArray[np.float64]
    marked_face_pct: NDArray[np.float64]
    marked_depth_pct: NDArray[np.float64]
    cut_off: bool
    iterations: int

    @property
    def pairs_in_contact(self) -> int:
        """Pairs that carry load [-]."""
        return sum(1 for p in self.pairs if p.load > 0.0)

    @property
    def edge(self) -> bool:
        """Some pair's loaded area reaches the tooth boundary."""
        return any(p.edge for p in self.pairs)

    def effective_mesh(self, reference_lever_arm: float
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """The one effective point, normal and stiffness of eq. 30a this roll implies.

        Weights w_s = k_s λ_s² (each cell's share of the torsional stiffness): point
        Σ w_s r_s / Σ w_s, normal Σ w_s n_s normalized, stiffness Σ w_s / λ_ref² (the
        mesh stiffness along the mean normal).

        Parameters
        ----------
        reference_lever_arm : float
            λ2 of the mean contact [m].

        Returns
        -------
        (point [m], normal [-], stiffness [N/m])
        """
        w = self.cell_stiffness * self.cell_lever_arms ** 2
        total = float(w.sum())
        point = (w @ self.cell_points) / total
        normal = w @ self.cell_normals
        return point, normal / np.linalg.norm(normal), total / reference_lever_arm ** 2

    def mesh_matrix(self, centre1: NDArray[np.float64], centre2: NDArray[np.float64]
                    ) -> NDArray[np.float64]:
        """Σ_s k_s h_sᵀ h_s of eq. 30a on the 12 coordinates (u1, θ1, u2, θ2) in S_f
        [N/m, N, N m/rad], with h_s = (n_s, (r_s − c1) × n_s, −n_s, −(r_s − c2) × n_s).

        Parameters
        ----------
        centre1, centre2 : ndarray (3,)
            Pinion and gear body centres in S_f [m].
        """
        rows = cell_rows(self.cell_points, self.cell_normals, centre1, centre2)
        return cell_matrix(rows, self.cell_stiffness)


@dataclass(frozen=True, kw_only=True)
class LTCAResult(Result):
    """A loaded tooth contact analysis over one mesh cycle at one torque (SI).

    Attributes
    ----------
    torque : float
        Gear torque T = Σ f λ2 [N m] (drive flank).
    compliance : str
        "fe", "plate" (tooth bending/shear of both members + half-space) or
        "halfspace" (contact flattening only).
    blank_rule : str
        "strict": a pair touches only while its unloaded contact is on the tooth, and
        only cells on the tooth carry load (the TCA's te_peak_to_peak_strict rule).
    rolls : tuple of LoadedRoll
        In roll order; the uniform samples and the rolls where a pair enters or leaves.
    uniform : ndarray of bool
        Which rolls are the uniform samples over one pitch (the means use only these).
    reference_lever_arm : float
        λ2 of the mean contact [m] (µm of TE = rad × λ2_ref).
    pitch : float
        Pinion pitch 2π/N1 [rad].
    unloaded_te_peak_to_peak : float
        The TCA's unloaded TE p-p under the same blank rule [rad].
    cells : tuple of int
        Grid nodes along the long and the short axis of each pair's contact.
    paint : float
        Paint layer of the marked pattern [m].
    """

    torque: float
    compliance: str
    blank_rule: str
    rolls: tuple[LoadedRoll, ...]
    uniform: NDArray[np.bool_]
    reference_lever_arm: float
    pitch: float
    unloaded_te_peak_to_peak: float
    cells: tuple[int, int]
    paint: float

    @property
    def roll(self) -> NDArray[np.float64]:
        """Pinion rolls [rad]."""
        return np.array([r.roll for r in self.rolls])

    @property
    def gear_lead(self) -> NDArray[np.float64]:
        """Gear lead d over the rolls [rad]."""
        return np.array([r.gear_lead for r in self.rolls])

    @property
    def stiffness(self) -> NDArray[np.float64]:
        """Mesh stiffness k(φ1) over the rolls [N/m]."""
        return np.array([r.stiffness for r in self.rolls])

    @property
    def pairs_in_contact(self) -> NDArray[np.int_]:
        """Pairs carrying load over the rolls [-]."""
        return np.array([r.pairs_in_contact for r in self.rolls], int)

    @property
    def loaded_te_peak_to_peak(self) -> float:
        """max − min of the gear lead over every roll: the loaded TE [rad]."""
        return float(np.ptp(self.gear_lead))

    @property
    def mean_stiffness(self) -> float:
        """Mean of k(φ1) over the uniform rolls of one pitch [N/m]."""
        return float(np.mean(self.stiffness[self.uniform]))

    @property
    def mean_pairs_in_contact(self) -> float:
        """Mean number of loaded pairs over the uniform rolls (the loaded contact
        ratio) [-]."""
        return float(np.mean(self.pairs_in_contact[self.uniform]))

    @property
    def max_pressure(self) -> float:
        """Largest cell pressure over the cycle [Pa]."""
        return max(float(np.max(r.cell_pressures, initial=0.0)) for r in self.rolls)

    @property
    def edge_contact(self) -> bool:
        """The loaded area reaches a tooth boundary at some roll."""
        return any(r.edge for r in self.rolls)

    @property
    def max_torque_residual(self) -> float:
        """Largest |Σ f λ2 − T| / T over the rolls [-]."""
        return max(r.torque_residual for r in self.rolls)

    def mean_mesh_matrix(self, centre1: NDArray[np.float64], centre2: NDArray[np.float64]
                         ) -> NDArray[np.float64]:
        """Cycle mean (uniform rolls) of Σ_s k_s h_sᵀ h_s of eq. 30a on the 12 coordinates
        (u1, θ1, u2, θ2) in S_f (:meth:`LoadedRoll.mesh_matrix`): the loaded contact's
        counterpart of the paper's constant K_m hᵀh.

        Parameters
        ----------
        centre1, centre2 : ndarray (3,)
            Pinion and gear body centres in S_f [m].
        """
        mats = [r.mesh_matrix(centre1, centre2)
                for r, u in zip(self.rolls, self.uniform, strict=True) if u]
        return np.asarray(np.mean(mats, axis=0), float)

    def pattern(self) -> dict[str, Any]:
        """The loaded pattern on the tooth projection over the cycle (% of face width
        toe → heel and of working depth root → top): extent of the contact and of the
        paint-marked area, force-weighted centroid, and where it touches the tooth
        boundary."""
        face = np.concatenate([r.cell_face_pct for r in self.rolls])
        depth = np.concatenate([r.cell_depth_pct for r in self.rolls])
        force = np.concatenate([r.cell_forces for r in self.rolls])
        m_face = np.concatenate([r.marked_face_pct for r in self.rolls])
        m_depth = np.concatenate([r.marked_depth_pct for r in self.rolls])
        total = float(force.sum())
        return {
            "face_width_pct": [float(face.min()), float(face.max())],
            "working_depth_pct": [float(depth.min()), float(depth.max())],
            "marked_face_width_pct": [float(m_face.min()), float(m_face.max())],
            "marked_working_depth_pct": [float(m_depth.min()), float(m_depth.max())],
            "paint_um": self.paint / UM,
            "centroid_pct": [float(face @ force) / total, float(depth @ force) / total],
            "max_pressure_MPa": self.max_pressure / 1e6,
            "edge_contact_rolls_deg": [r.roll / DEG for r in self.rolls if r.edge],
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, µm, MPa, arcsec, deg)."""
        lam = self.reference_lever_arm
        te = self.gear_lead
        return {
            "torque_Nm": self.torque,
            "compliance": self.compliance,
            "blank_rule": self.blank_rule,
            "loaded_te_pp_arcsec": self.loaded_te_peak_to_peak / ARCSEC,
            "loaded_te_pp_um": self.loaded_te_peak_to_peak * lam / UM,
            "unloaded_te_pp_arcsec": self.unloaded_te_peak_to_peak / ARCSEC,
            "mean_mesh_stiffness_N_per_m": self.mean_stiffness,
            "pairs_in_contact_mean": self.mean_pairs_in_contact,
            "max_pressure_MPa": self.max_pressure / 1e6,
            "edge_contact": self.edge_contact,
            "cut_off_fraction": float(np.mean([r.cut_off for r, u
                                               in zip(self.rolls, self.uniform, strict=True)
                                               if u])),
            "max_torque_residual": self.max_torque_residual,
            "reference_lever_arm_mm": lam / MM,
            "cells": list(self.cells),
            "pattern": self.pattern(),
            "pinion_roll_deg": [r.roll / DEG for r in self.rolls],
            "uniform_roll": [bool(u) for u in self.uniform],
            "gear_lead_arcsec": [float(v) / ARCSEC for v in te],
            "loaded_te_um": [float(v - te.max()) * lam / UM for v in te],
            "mesh_stiffness_N_per_m": [float(v) for v in self.stiffness],
            "pairs_in_contact": [int(v) for v in self.pairs_in_contact],
            "pair_loads_N": [{str(p.pair): p.load for p in r.pairs} for r in self.rolls],
            "edge": [r.edge for r in self.rolls],
            "effective_mesh": [self._effective(r) for r in self.rolls],
        }

    def _effective(self, r: LoadedRoll) -> dict[str, Any]:
        if r.cell_stiffness.size == 0 or not math.isfinite(float(r.cell_stiffness.sum())):
            return {"point_mm": None, "normal": None, "stiffness_N_per_m": None}
        point, normal, k = r.effective_mesh(self.reference_lever_arm)
        return {"point_mm": [float(v) / MM for v in point],
                "normal": [float(v) for v in normal], "stiffness_N_per_m": k}

    def plot(self, ax: Axes | None = None) -> Axes:
        """The loaded TE over one mesh cycle."""
        from ..plotting.results import plot_ltca

        return plot_ltca(self, ax=ax)
