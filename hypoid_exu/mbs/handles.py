"""What a built transmission model is made of: its operating point and the handles of
every node, object, marker and sensor (frozen records; the builder is
:mod:`hypoid_exu.mbs.model`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import DesignError
from ..mesh.vectors import MeshVectors
from .connector import MeshConnectorHandles
from .governor import GovernorState, SpeedGovernor, SpeedRamp

__all__ = ["OperatingPoint", "SensorHandles", "TransmissionHandles"]


@dataclass(frozen=True, kw_only=True)
class OperatingPoint:
    """Where the driveline runs: pinion speed and load torque.

    Parameters
    ----------
    pinion_speed : float
        Pinion speed Ω₁ in its drive sense [rad/s], >= 0 (0: a standing driveline, e.g. a
        preloaded harmonic TE run).
    load_torque : float
        Load torque T_L [N m] resisting the motion on the load inertia (> 0 loads the drive
        flanks, < 0 the coast flanks); the engine carries the torque that balances it
        through the mesh kinematics, so the rigid mode carries no net torque.
    governor : SpeedGovernor, optional
        Hold the mean pinion speed with a PI correction of the engine torque
        (:mod:`hypoid_exu.mbs.governor`), as a test rig's drive motor does; without it the
        torques stay constant and the driveline slows down as its vibration dissipates
        power.  Needs a spinning driveline.
    ramp : SpeedRamp, optional
        A run-up of the governor's set point from ``pinion_speed`` (needs ``governor``).
    """

    pinion_speed: float = 0.0
    load_torque: float = 0.0
    governor: SpeedGovernor | None = None
    ramp: SpeedRamp | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.pinion_speed, (int, float)) and math.isfinite(self.pinion_speed)
                and self.pinion_speed >= 0.0):
            raise DesignError(f"operating point: pinion_speed={self.pinion_speed!r}, expected a"
                              " finite number >= 0 [rad/s]")
        if not (isinstance(self.load_torque, (int, float)) and math.isfinite(self.load_torque)):
            raise DesignError(f"operating point: load_torque={self.load_torque!r}, expected a"
                              " finite number [N m]")
        if self.governor is not None:
            if not isinstance(self.governor, SpeedGovernor):
                raise DesignError(f"operating point: governor={self.governor!r}, expected a"
                                  " SpeedGovernor or None")
            if self.pinion_speed <= 0.0:
                raise DesignError("operating point: a speed governor needs pinion_speed > 0"
                                  " [rad/s]")


@dataclass(frozen=True, kw_only=True)
class SensorHandles:
    """Sensor indices (all ``storeInternal``; columns [t, values...]).

    Parameters
    ----------
    pinion_coordinates, pinion_velocities, gear_coordinates, gear_velocities
        The 6 node coordinates [m, rad] and their rates [m/s, rad/s].
    engine, engine_velocity, load, load_velocity
        The Node1D rotation [rad] and rate [rad/s] of the engine and load inertias.
    pinion_bearing_force, gear_bearing_force
        Bearing connector ``ForceLocal`` in its joint frame x′, y′, z′ [N].
    pinion_displacement, gear_displacement
        Body centroid displacement, Exudyn global components [m].
    """

    pinion_coordinates: Any
    pinion_velocities: Any
    gear_coordinates: Any
    gear_velocities: Any
    engine: Any
    engine_velocity: Any
    load: Any
    load_velocity: Any
    pinion_bearing_force: Any
    gear_bearing_force: Any
    pinion_displacement: Any
    gear_displacement: Any


@dataclass(frozen=True, kw_only=True)
class TransmissionHandles:
    """Every index of the built transmission (nodes, objects, markers, sensors).

    Parameters
    ----------
    ground, pinion_body, gear_body, engine_mass, load_mass : exudyn.ObjectIndex
        Ground, the two rigid bodies and the engine/load ``ObjectRotationalMass1D``.
    pinion_node, gear_node, engine_node, load_node : exudyn.NodeIndex
        Their nodes.
    pinion_bearing, gear_bearing, engine_shaft, load_shaft : exudyn.ObjectIndex
        The bearing and torsional-shaft connectors.
    markers : dict of str to exudyn.MarkerIndex
        Every marker, by role (``"pinion_bearing_ground"``, ``"gear_spin"``, ...).
    mesh : MeshConnectorHandles
        The mesh connector.
    sensors : SensorHandles or None
        The sensors (None when built without).
    mesh_vectors : MeshVectors
        The mesh geometry (physical, SI).
    paper_from_model : numpy.ndarray
        T (14×14): q_paper = T q_model [-].
    pinion_rotation, gear_rotation : numpy.ndarray
        A_l (3×3): Exudyn local axes of the body in global components [-].
    beta : float
        Stiffness-proportional damping factor β [s].
    torque_loads : tuple
        The engine and load ``LoadCoordinate`` of the operating torques.
    model_torques : tuple of float
        Their values on the engine and load coordinates [N m].
    operating : OperatingPoint
        Pinion speed and load torque.
    body_coordinates : dict
        ``"pinion"``/``"gear"`` -> :class:`~hypoid_exu.mesh.kernel.BodyCoordinates` of
        the nodes (spin signs, maps to S_f).
    governor : GovernorState or None
        The running speed governor (``operating.governor``), with its torque history.
    """

    ground: Any
    pinion_body: Any
    pinion_node: Any
    gear_body: Any
    gear_node: Any
    engine_node: Any
    engine_mass: Any
    load_node: Any
    load_mass: Any
    pinion_bearing: Any
    gear_bearing: Any
    engine_shaft: Any
    load_shaft: Any
    markers: dict[str, Any]
    mesh: MeshConnectorHandles
    sensors: SensorHandles | None
    mesh_vectors: MeshVectors
    paper_from_model: np.ndarray
    pinion_rotation: np.ndarray
    gear_rotation: np.ndarray
    beta: float
    torque_loads: tuple[Any, Any] = ()  # type: ignore[assignment]
    model_torques: tuple[float, float] = (0.0, 0.0)
    operating: OperatingPoint = field(default_factory=OperatingPoint)
    body_coordinates: dict[str, Any] = field(default_factory=dict)
    governor: GovernorState | None = None
