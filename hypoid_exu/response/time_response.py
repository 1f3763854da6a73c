"""Recorded time histories of one Exudyn run, in the paper's coordinates (physical, SI).

The mesh force follows the sign of the paper and of the linear module (docs/conventions.md,
"Mesh force"): :attr:`TimeResponse.mesh_force` is F_δ of eqs. 30-31, tension positive,
the time-domain counterpart of ``FRFResult.mesh_force_per_te``·ε.  The load the teeth carry,
compression positive, is :attr:`TimeResponse.tooth_force` = −F_δ.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..mesh.kernel import MeshRows
from ..results import Axes, Result

__all__ = ["TimeResponse"]


@dataclass(frozen=True, kw_only=True)
class TimeResponse(Result):
    """Recorded time histories of one run, in the paper's coordinates (physical, SI).

    Arrays are (n_samples,) or (n_rows, n_samples).  ``coordinates`` rows follow
    ``hypoid_exu.linear.DOF_LABELS``.  Bearing forces are the forces of the supports on
    the body in the body frame S_l (x, y, z) [N], as ``FRFResult.bearing_force_per_te``.

    Parameters
    ----------
    time : numpy.ndarray
        Sample times [s].
    coordinates, velocities : numpy.ndarray
        q and q̇ (14, n) [m, rad] and [m/s, rad/s].
    te, te_rate : numpy.ndarray
        ε [m] and ε̇ [m/s] of the TE in time (zeros without one).
    mesh_force : numpy.ndarray
        F_δ [N], the dynamic mesh force along n of eqs. 30-31, tension positive (the
        linear module's sign): minus the net normal tooth force of the mesh kernel at the
        recorded states (:attr:`tooth_force`).
    dte : numpy.ndarray
        δ_d = vᵀq [m] (the paper's mesh deflection at the mean point).
    pinion_bearing_force, gear_bearing_force : numpy.ndarray
        (3, n) support forces on the body in S_1, S_2 [N].
    pinion_displacement, gear_displacement : numpy.ndarray
        (3, n) centroid displacements in S_1, S_2 [m].
    step : float
        Time step [s].
    steps : int
        Total steps, both phases.
    record_from : float
        Start of the recording [s].
    wall_s : float
        Solver wall time, both phases [s].
    form : str
        Mesh user-function form.
    solver : str
        Time integrator.
    mesh_rows : MeshRows
        Approach, force and contact state of every pair and flank (rows × samples).
    pinion_roll, gear_roll : numpy.ndarray
        Drive-sense rolls φ₁′, φ₂′ from the mean position [rad] (unwrapped).
    kinematics : str
        "fixed" or "spinning".
    model_coordinates : numpy.ndarray
        The 14 model coordinates (14, n) as Exudyn integrates them [m, rad].
    speed_ratio : float
        dφ₂′/dφ₁′ = Ω₂/Ω₁ of the rigid motion: N₁/N₂ when spinning, λ₁/λ₂ of the mean
        point for the fixed mesh [-].
    final_state : tuple of numpy.ndarray or None
        (q, q̇) of the 14 model coordinates at the end of the run [m, rad], [m/s, rad/s]
        (the order of the model's ``initial_state``): the start of a continued run.
    form_reason : str
        Why the connector asked as "auto" is the Python one, in words ("" otherwise).
    """

    time: NDArray[np.float64]
    coordinates: NDArray[np.float64]
    velocities: NDArray[np.float64]
    te: NDArray[np.float64]
    te_rate: NDArray[np.float64]
    mesh_force: NDArray[np.float64]
    dte: NDArray[np.float64]
    pinion_bearing_force: NDArray[np.float64]
    gear_bearing_force: NDArray[np.float64]
    pinion_displacement: NDArray[np.float64]
    gear_displacement: NDArray[np.float64]
    step: float
    steps: int
    record_from: float
    wall_s: float
    form: str
    solver: str
    mesh_rows: MeshRows
    pinion_roll: NDArray[np.float64]
    gear_roll: NDArray[np.float64]
    kinematics: str
    model_coordinates: NDArray[np.float64]
    speed_ratio: float = 0.0
    final_state: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    form_reason: str = ""

    @property
    def tooth_force(self) -> NDArray[np.float64]:
        """Net normal tooth force Σ F [N]: the drive-flank pairs' forces minus the
        coast-flank pairs', compression positive (positive when the drive flanks are
        pressed); = −:attr:`mesh_force`."""
        return -self.mesh_force

    @property
    def gear_lead(self) -> NDArray[np.float64]:
        """d = φ₂′ − speed_ratio·φ₁′ [rad]: the gear ahead of its kinematic position (negative
        when it lags under a drive load); its variation is the loaded TE."""
        return self.gear_roll - self.speed_ratio * self.pinion_roll

    def to_columns(self) -> dict[str, NDArray[np.float64]]:
        """Named columns for CSV output (SI units in the names); ``tooth_force_N`` is the
        net normal tooth force (compression positive, = −F_δ)."""
        cols = {"time_s": self.time, "te_m": self.te, "tooth_force_N": self.tooth_force,
                "dte_m": self.dte}
        for i, c in enumerate("xyz"):
            cols[f"pinion_bearing_force_{c}_N"] = self.pinion_bearing_force[i]
        for i, c in enumerate("xyz"):
            cols[f"gear_bearing_force_{c}_N"] = self.gear_bearing_force[i]
        return cols

    def to_dict(self) -> dict[str, Any]:
        """The run's settings and the range of its histories (SI units in the keys)."""
        return {
            "kinematics": self.kinematics,
            "connector": self.form,
            "solver": self.solver,
            "step_s": self.step,
            "steps": self.steps,
            "record_from_s": self.record_from,
            "samples": int(self.time.size),
            "time_s": [float(self.time[0]), float(self.time[-1])] if self.time.size else [],
            "tooth_force_mean_N": float(np.mean(self.tooth_force)) if self.time.size else None,
            "wall_s": self.wall_s,
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """The mesh force F_δ over the recorded time."""
        from ..plotting.results import plot_time_response

        return plot_time_response(self, ax=ax)
