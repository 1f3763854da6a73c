"""Builder of the 14-DOF hypoid transmission in Exudyn (model mapping: docs/exudyn.md).

* pinion and gear: 6-DOF rigid bodies on ``RotationRxyz`` nodes, local z' along the
  rotation axis, placed at their centroids (Exudyn global = Q·S_f, :mod:`.frames`);
* bearings: ``ObjectConnectorRigidBodySpringDamper`` to ground, non-intrinsic, joint
  z' along the shaft, stiffness diag(lateral, lateral, axial, bending, bending, 0);
* engine and load: ``Node1D`` + ``ObjectRotationalMass1D`` joined to the spin
  coordinate ψ2 by ``ObjectConnectorCoordinateSpringDamper`` torsional shafts;
* the hypoid mesh connector of :mod:`.connector`;
* damping: C = βK element by element (``stiffness_proportional``).  The linear module's
  ``modal`` damping has no element form and is refused with a DesignError.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    MarkerBodyRigid,
    MarkerNodeCoordinate,
    Node1D,
    ObjectConnectorCoordinateSpringDamper,
    ObjectConnectorRigidBodySpringDamper,
    ObjectGround,
    ObjectRotationalMass1D,
    SensorNode,
    SensorObject,
)
from exudyn.rigidBodyUtilities import RigidBodyInertia

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..mesh.excitation import TEExcitation
from ..mesh.force_law import LinearMeshForceLaw
from ..mesh.resolve import resolve_mesh_point
from ..mesh.vectors import MeshPoint, MeshVectors, mesh_vectors
from .connector import MeshConnectorHandles, create_hypoid_gear_mesh
from .frames import (
    GLOBAL_FROM_SF,
    body_rotation_matrix,
    mesh_vector_model,
    paper_from_model_matrix,
)

__all__ = ["SensorHandles", "TransmissionHandles", "ExudynModel", "BodyHandles",
           "MeshBuilder", "create_hypoid_transmission", "build_model", "mesh_force_law"]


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


def mesh_force_law(design: GearSetDesign) -> LinearMeshForceLaw:
    """The linear mesh law of a design: K_m and C_m = βK_m (stiffness-proportional only).

    Parameters
    ----------
    design : GearSetDesign
        The design; ``[damping] model = "modal"`` is refused (no element form).

    Returns
    -------
    LinearMeshForceLaw
        K_m [N/m], C_m [N s/m].
    """
    if design.damping.model != "stiffness_proportional":
        raise DesignError(
            f'[damping] model = "{design.damping.model}": the Exudyn model needs element'
            ' damping; use model = "stiffness_proportional" with beta_s (modal damping is'
            " linear-module only)")
    return LinearMeshForceLaw(stiffness=design.mesh.stiffness,
                              damping=design.damping.beta * design.mesh.stiffness)


def _cone(radius: float, length: float, color: list[float]) -> list:
    import exudyn.graphics as graphics

    contour = [[-0.5 * length, 0.0], [-0.5 * length, radius], [0.5 * length, 0.6 * radius],
               [0.5 * length, 0.0]]
    return [graphics.SolidOfRevolution(pAxis=[0.0, 0.0, 0.0], vAxis=[0.0, 0.0, 1.0],
                                       contour=contour, color=color, nTiles=32)]


@dataclass(frozen=True, kw_only=True)
class BodyHandles:
    """The two gear bodies in Exudyn: indices and placement.

    Parameters
    ----------
    pinion_body, gear_body : exudyn.ObjectIndex
        Rigid-body objects.
    pinion_node, gear_node : exudyn.NodeIndex
        Their ``RotationRxyz`` nodes.
    pinion_rotation, gear_rotation : numpy.ndarray
        A_l (3×3): Exudyn local axes of the body in Exudyn global components [-].
    pinion_position, gear_position : numpy.ndarray
        Centroids in Exudyn global components [m].
    """

    pinion_body: Any
    pinion_node: Any
    gear_body: Any
    gear_node: Any
    pinion_rotation: np.ndarray
    gear_rotation: np.ndarray
    pinion_position: np.ndarray
    gear_position: np.ndarray


#: a custom mesh connector: ``builder(mbs, bodies, mesh_vectors, force_law, excitation)``
#: adds the connector between the bodies and returns its handles
MeshBuilder = Callable[[Any, BodyHandles, MeshVectors, LinearMeshForceLaw, TEExcitation],
                       MeshConnectorHandles]


def _add_bodies(mbs: Any, design: GearSetDesign, mv: MeshVectors, *,
                graphics: bool) -> BodyHandles:
    """Pinion and gear: 6-DOF rigid bodies on Rxyz nodes at their centroids."""
    a1 = body_rotation_matrix(mv.pinion_frame)
    a2 = body_rotation_matrix(mv.gear_frame)
    c1 = GLOBAL_FROM_SF @ mv.pinion_centroid_f
    c2 = GLOBAL_FROM_SF @ mv.gear_centroid_f
    created = {}
    for key, spec, a, c, color, radius in (
            ("pinion", design.pinion, a1, c1, [0.8, 0.3, 0.2, 1.0], mv.radii1[1]),
            ("gear", design.gear, a2, c2, [0.3, 0.4, 0.8, 1.0], mv.radii2[1])):
        gfx = _cone(radius, 0.3 * radius + 0.01, color) if graphics else []
        inertia = RigidBodyInertia(mass=spec.mass, inertiaTensor=np.diag(
            [spec.transverse_inertia, spec.transverse_inertia, spec.polar_inertia]))
        d = mbs.CreateRigidBody(name=key, inertia=inertia, referencePosition=c,
                                referenceRotationMatrix=a, nodeType=exu.NodeType.RotationRxyz,
                                graphicsDataList=gfx, returnDict=True)
        created[key] = (d["bodyNumber"], d["nodeNumber"])
    return BodyHandles(pinion_body=created["pinion"][0], pinion_node=created["pinion"][1],
                       gear_body=created["gear"][0], gear_node=created["gear"][1],
                       pinion_rotation=a1, gear_rotation=a2, pinion_position=c1,
                       gear_position=c2)


def _add_bearings(mbs: Any, design: GearSetDesign, ground: Any, bodies: BodyHandles,
                  beta: float, markers: dict[str, Any]) -> dict[str, Any]:
    """Bearing connectors to ground, joint z' along the shaft, D = βK."""
    bearings = {}
    for key, spec, body, a, c in (
            ("pinion", design.pinion, bodies.pinion_body, bodies.pinion_rotation,
             bodies.pinion_position),
            ("gear", design.gear, bodies.gear_body, bodies.gear_rotation,
             bodies.gear_position)):
        k6 = np.diag([spec.lateral_stiffness, spec.lateral_stiffness, spec.axial_stiffness,
                      spec.bending_stiffness, spec.bending_stiffness, 0.0])
        m0 = mbs.AddMarker(MarkerBodyRigid(
            bodyNumber=ground, localHT=exu.HT().Set(rotation=a, translation=c)))
        m1 = mbs.AddMarker(MarkerBodyRigid(
            bodyNumber=body, localHT=exu.HT().Set(rotation=np.eye(3), translation=np.zeros(3))))
        markers[f"{key}_bearing_ground"] = m0
        markers[f"{key}_bearing_body"] = m1
        bearings[key] = mbs.AddObject(ObjectConnectorRigidBodySpringDamper(
            name=f"{key}Bearing", markerNumbers=[m0, m1], stiffness=k6, damping=beta * k6,
            useIntrinsicFormulation=False))
    return bearings


def _add_shafts(mbs: Any, design: GearSetDesign, bodies: BodyHandles, beta: float,
                markers: dict[str, Any]) -> dict[str, tuple[Any, Any, Any]]:
    """Engine and load inertias on 1-D nodes, joined to the spin ψ2 by torsional shafts."""
    rot = {}
    for key, inertia, spec, body_key, body_node in (
            ("engine", design.engine.inertia, design.pinion, "pinion", bodies.pinion_node),
            ("load", design.load.inertia, design.gear, "gear", bodies.gear_node)):
        node = mbs.AddNode(Node1D(name=key, referenceCoordinates=[0.0],
                                  initialCoordinates=[0.0], initialVelocities=[0.0]))
        mass = mbs.AddObject(ObjectRotationalMass1D(name=f"{key}Inertia", nodeNumber=node,
                                                    inertia=inertia))
        me = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
        ms = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=body_node, coordinate=5))
        markers[f"{key}_coordinate"] = me
        markers[f"{body_key}_spin"] = ms
        k = spec.shaft_torsional_stiffness
        shaft = mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
            name=f"{key}Shaft", markerNumbers=[me, ms], stiffness=k, damping=beta * k))
        rot[key] = (node, mass, shaft)
    return rot


def _add_sensors(mbs: Any, bodies: BodyHandles, rot: dict[str, tuple[Any, Any, Any]],
                 bearings: dict[str, Any]) -> SensorHandles:
    """Internal-storage sensors of the node states, bearing forces and displacements."""
    ovt = exu.OutputVariableType

    def node_sensor(node: Any, variable: Any) -> Any:
        return mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True,
                                        writeToFile=False, outputVariableType=variable))

    def force_sensor(obj: Any) -> Any:
        return mbs.AddSensor(SensorObject(objectNumber=obj, storeInternal=True,
                                          writeToFile=False, outputVariableType=ovt.ForceLocal))

    pn, gn = bodies.pinion_node, bodies.gear_node
    return SensorHandles(
        pinion_coordinates=node_sensor(pn, ovt.Coordinates),
        pinion_velocities=node_sensor(pn, ovt.Coordinates_t),
        gear_coordinates=node_sensor(gn, ovt.Coordinates),
        gear_velocities=node_sensor(gn, ovt.Coordinates_t),
        engine=node_sensor(rot["engine"][0], ovt.Coordinates),
        engine_velocity=node_sensor(rot["engine"][0], ovt.Coordinates_t),
        load=node_sensor(rot["load"][0], ovt.Coordinates),
        load_velocity=node_sensor(rot["load"][0], ovt.Coordinates_t),
        pinion_bearing_force=force_sensor(bearings["pinion"]),
        gear_bearing_force=force_sensor(bearings["gear"]),
        pinion_displacement=node_sensor(pn, ovt.Displacement),
        gear_displacement=node_sensor(gn, ovt.Displacement),
    )


def create_hypoid_transmission(mbs: Any, design: GearSetDesign, *,
                               excitation: TEExcitation,
                               connector: str = "auto",
                               mesh_point: MeshPoint | None = None,
                               sensors: bool = True,
                               graphics: bool = False,
                               mesh_builder: MeshBuilder | None = None,
                               ) -> TransmissionHandles:
    """Add the hypoid transmission of ``design`` to ``mbs``; return all indices.

    Steps: the two bodies, their bearings, the engine/load shafts, the mesh connector
    and (optionally) the sensors.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to.
    design : GearSetDesign
        The design (stiffness-proportional damping).
    excitation : TEExcitation
        The TE ε(t) [m].
    connector : str
        Mesh user-function form: "symbolic", "python" or "auto".
    mesh_point : MeshPoint, optional
        Mesh point [m] and normal in S_f; default from the design's ``[mesh] source``.
    sensors : bool
        Add the sensors that :func:`~hypoid_exu.mbs.simulate.simulate` reads.
    graphics : bool
        Attach cone graphics to the bodies.
    mesh_builder : callable, optional
        A custom mesh connector (:data:`MeshBuilder`) instead of
        :func:`~hypoid_exu.mbs.connector.create_hypoid_gear_mesh`; ``connector`` is then
        not used.

    Returns
    -------
    TransmissionHandles
    """
    law = mesh_force_law(design)
    beta = design.damping.beta
    if mesh_point is None:
        mesh_point = resolve_mesh_point(design)
    mv = mesh_vectors(design, mesh_point)
    ground = mbs.AddObject(ObjectGround())
    bodies = _add_bodies(mbs, design, mv, graphics=graphics)
    markers: dict[str, Any] = {}
    bearings = _add_bearings(mbs, design, ground, bodies, beta, markers)
    rot = _add_shafts(mbs, design, bodies, beta, markers)
    if mesh_builder is not None:
        mesh = mesh_builder(mbs, bodies, mv, law, excitation)
    else:
        mesh = create_hypoid_gear_mesh(mbs, pinion_node=bodies.pinion_node,
                                       gear_node=bodies.gear_node,
                                       mesh_vector=mesh_vector_model(mv), force_law=law,
                                       excitation=excitation, kind=connector)
    sensor_handles = _add_sensors(mbs, bodies, rot, bearings) if sensors else None
    return TransmissionHandles(
        ground=ground, pinion_body=bodies.pinion_body, pinion_node=bodies.pinion_node,
        gear_body=bodies.gear_body, gear_node=bodies.gear_node,
        engine_node=rot["engine"][0], engine_mass=rot["engine"][1],
        load_node=rot["load"][0], load_mass=rot["load"][1],
        pinion_bearing=bearings["pinion"], gear_bearing=bearings["gear"],
        engine_shaft=rot["engine"][2], load_shaft=rot["load"][2], markers=markers,
        mesh=mesh, sensors=sensor_handles, mesh_vectors=mv,
        paper_from_model=paper_from_model_matrix(mv),
        pinion_rotation=bodies.pinion_rotation, gear_rotation=bodies.gear_rotation,
        beta=beta,
    )


@dataclass(frozen=True, kw_only=True)
class ExudynModel:
    """A built and assembled Exudyn model of one design (owns its SystemContainer).

    Parameters
    ----------
    system_container : exudyn.SystemContainer
        Keeps ``mbs`` alive.
    mbs : exudyn.MainSystem
        The assembled system.
    handles : TransmissionHandles
        Every index of the transmission.
    design : GearSetDesign
        The design it was built from.
    excitation : TEExcitation
        The TE ε(t) [m].
    connector : str
        Mesh user-function form that was built.
    graphics : bool
        True when the bodies carry graphics.
    """

    system_container: Any
    mbs: Any
    handles: TransmissionHandles
    design: GearSetDesign
    excitation: TEExcitation
    connector: str
    graphics: bool = False
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def model_coordinate_indices(self) -> np.ndarray:
        """ODE2 indices of the 14 model coordinates (order of frames.MODEL_COORDINATE_LABELS)."""
        if "idx" not in self._cache:
            h, m = self.handles, self.mbs
            ip, ig = m.GetNodeODE2Index(h.pinion_node), m.GetNodeODE2Index(h.gear_node)
            idx = [m.GetNodeODE2Index(h.engine_node)] + [ip + i for i in range(6)]
            idx += [m.GetNodeODE2Index(h.load_node)] + [ig + i for i in range(6)]
            cached = np.asarray(idx, dtype=int)
            cached.setflags(write=False)  # handed out on every call: read-only
            self._cache["idx"] = cached
        return self._cache["idx"]


def build_model(design: GearSetDesign, *, excitation: TEExcitation, connector: str = "auto",
                mesh_point: MeshPoint | None = None, sensors: bool = True,
                graphics: bool = False,
                mesh_builder: MeshBuilder | None = None) -> ExudynModel:
    """New SystemContainer + MainSystem with the transmission of ``design``, assembled.

    Parameters are those of :func:`create_hypoid_transmission`.

    Returns
    -------
    ExudynModel
    """
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    handles = create_hypoid_transmission(mbs, design, excitation=excitation,
                                         connector=connector, mesh_point=mesh_point,
                                         sensors=sensors, graphics=graphics,
                                         mesh_builder=mesh_builder)
    mbs.Assemble()
    return ExudynModel(system_container=sc, mbs=mbs, handles=handles, design=design,
                       excitation=excitation, connector=handles.mesh.kind, graphics=graphics)
