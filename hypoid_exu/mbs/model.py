"""Builder of the 14-DOF hypoid transmission in Exudyn (model mapping: docs/exudyn.md).

* pinion and gear: 6-DOF rigid bodies on ``RotationRxyz`` nodes, local z' along the
  rotation axis, placed at their centroids (Exudyn global = Q·S_f, :mod:`.frames`);
* bearings: ``ObjectConnectorRigidBodySpringDamper`` to ground, non-intrinsic, joint
  z' along the shaft, stiffness diag(lateral, lateral, axial, bending, bending, 0);
* engine and load: ``Node1D`` + ``ObjectRotationalMass1D`` joined to the spin
  coordinate ψ2 by ``ObjectConnectorCoordinateSpringDamper`` torsional shafts;
* the hypoid mesh connector of :mod:`.connector`: the paper's fixed mesh
  (``kinematics="fixed"``, small motions about a standing driveline) or the spinning mesh
  that follows the teeth (``kinematics="spinning"``);
* an operating point (:class:`OperatingPoint`): the load torque on the load, the torque
  that balances it on the engine (constant loads), every body started at its spin speed
  from the quasi-static loaded state (:func:`quasi_static_state`);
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
    LoadCoordinate,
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
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..mesh.design_kernel import spinning_kernel
from ..mesh.excitation import TEExcitation
from ..mesh.kernel import FixedMeshKernel, MeshKernel, SpinningMeshKernel
from ..mesh.laws import from_design
from ..mesh.mesh_of_design import DesignMesh, design_mesh, mesh_damping_factor, refuse_cell_mesh
from ..mesh.resolve import resolve_mesh_point
from ..mesh.vectors import MeshPoint, MeshVectors, mesh_vectors
from .connector import (
    MeshConnectorHandles,
    create_hypoid_gear_mesh,
    fixed_kernel,
    node_body_coordinates,
)
from .frames import (
    GLOBAL_FROM_SF,
    body_rotation_matrix,
    paper_from_model_matrix,
)
from .governor import add_speed_governor
from .handles import OperatingPoint, SensorHandles, TransmissionHandles
from .static import quasi_static_state

__all__ = ["SensorHandles", "TransmissionHandles", "ExudynModel", "BodyHandles",
           "MeshBuilder", "OperatingPoint", "create_hypoid_transmission", "build_model",
           "quasi_static_state"]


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


#: a custom mesh connector: ``builder(mbs, bodies, kernel, mesh_vectors, excitation)`` adds
#: a connector for the fixed linear mesh ``kernel`` between the bodies and returns its
#: handles (used by the benchmark's built-in reference)
MeshBuilder = Callable[[Any, BodyHandles, FixedMeshKernel, MeshVectors, TEExcitation | None],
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


def _add_torques(mbs: Any, rot: dict[str, tuple[Any, Any, Any]],
                 markers: dict[str, Any], torques: tuple[float, float]) -> tuple[Any, Any]:
    """Constant torques on the engine and load coordinates (model-coordinate signs)."""
    loads = []
    for key, value in zip(("engine", "load"), torques, strict=True):
        loads.append(mbs.AddLoad(LoadCoordinate(name=f"{key}Torque",
                                                markerNumber=markers[f"{key}_coordinate"],
                                                load=float(value))))
    return loads[0], loads[1]


def _mesh_kernel(mbs: Any, design: GearSetDesign, bodies: BodyHandles, mv: MeshVectors, *,
                 kinematics: str, excitation: TEExcitation | None, mesh: DesignMesh | None,
                 operating: OperatingPoint) -> tuple[MeshKernel, dict[str, Any]]:
    """The kernel of the design's mesh on the two nodes just created, and the nodes'
    coordinate maps."""
    coords = {role: node_body_coordinates(mbs, node, body=role, offset=design.offset)
              for role, node in (("pinion", bodies.pinion_node), ("gear", bodies.gear_node))}
    if kinematics == "fixed":
        law = from_design(design)
        backlash = design.mesh.backlash if not law.two_sided else 0.0
        return fixed_kernel(point=mv.mesh_point.position, normal=mv.mesh_point.normal,
                            pinion=coords["pinion"], gear=coords["gear"], offset=design.offset,
                            law=law, backlash=backlash, excitation=excitation), coords
    dm = mesh if mesh is not None else design_mesh(design, load_torque=operating.load_torque)
    return spinning_kernel(dm.table, dm.law, pinion=coords["pinion"], gear=coords["gear"],
                           backlash=dm.backlash, excitation=excitation), coords


def _balancing_torques(kernel: MeshKernel, mv: MeshVectors, load_torque: float,
                       bodies: dict[str, Any]) -> tuple[float, float]:
    """(engine, load) loads on the model coordinates for a load torque T_L.

    The load resists the motion (drive-sense torque −T_L); the engine carries T_L times
    the ratio of the rigid mode (N₁/N₂ when spinning, λ₁/λ₂ of the mean point for the
    fixed mesh), so the external loads do no work on the rigid mode.
    """
    if isinstance(kernel, SpinningMeshKernel):
        ratio = kernel.speed_ratio
    else:
        from ..mesh.table import lever_arms

        lam1, lam2 = lever_arms(mv.mesh_point.position, mv.mesh_point.normal, mv.offset)
        ratio = float(lam1 / lam2)
    s1, s2 = bodies["pinion"].spin_sign, bodies["gear"].spin_sign
    return s1 * load_torque * ratio, -s2 * load_torque


def create_hypoid_transmission(mbs: Any, design: GearSetDesign, *,
                               excitation: TEExcitation | None = None,
                               kinematics: str = "fixed",
                               operating: OperatingPoint | None = None,
                               form: str = "auto",
                               mesh_point: MeshPoint | None = None,
                               mesh: DesignMesh | None = None,
                               sensors: bool = True,
                               graphics: bool = False,
                               mesh_builder: MeshBuilder | None = None,
                               jacobian_update: str = "solver",
                               ) -> TransmissionHandles:
    """Add the hypoid transmission of ``design`` to ``mbs``; return all indices.

    Steps: the two bodies, their bearings, the engine/load shafts, the mesh connector,
    the operating torques and (optionally) the sensors.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to.
    design : GearSetDesign
        The design (stiffness-proportional damping).
    excitation : TEExcitation, optional
        A TE ε(t) [m] in time (the spinning mesh takes its TE from the mesh table).
    kinematics : {"fixed", "spinning"}
        The paper's time-invariant mesh at the mean point, or the mesh that follows the
        teeth (:mod:`hypoid_exu.mesh.kernel`).
    operating : OperatingPoint, optional
        Pinion speed and load torque (default: standing, unloaded).
    form : str
        User-function form: "symbolic", "python" or "auto" (symbolic only for the fixed
        linear mesh).
    mesh_point : MeshPoint, optional
        Mesh point [m] and normal in S_f; default from the design's ``[mesh] source``.
    mesh : DesignMesh, optional
        Mesh table and law of the spinning mesh; default
        :func:`~hypoid_exu.mesh.mesh_of_design.design_mesh` at the operating load.
    sensors : bool
        Add the sensors that :func:`~hypoid_exu.mbs.simulation.simulate` reads.
    graphics : bool
        Attach cone graphics to the bodies and draw the contacts.
    mesh_builder : callable, optional
        A custom connector for the fixed linear mesh (:data:`MeshBuilder`).
    jacobian_update : {"solver", "contact"}
        When the mesh connector's Jacobian is renewed
        (:func:`~hypoid_exu.mbs.connector.create_hypoid_gear_mesh`).

    Returns
    -------
    TransmissionHandles
    """
    if kinematics not in ("fixed", "spinning"):
        raise DesignError(f"kinematics={kinematics!r}: expected 'fixed' or 'spinning'")
    operating = OperatingPoint() if operating is None else operating
    if kinematics == "fixed" and operating.pinion_speed != 0.0:
        raise DesignError("kinematics='fixed' is the paper's mesh about a standing driveline;"
                          " a spinning driveline needs kinematics='spinning'")
    if kinematics == "fixed":
        refuse_cell_mesh(design)  # the spinning model has the loaded teeth' mesh
    beta = mesh_damping_factor(design)
    if mesh_point is None:
        mesh_point = resolve_mesh_point(design)
    mv = mesh_vectors(design, mesh_point)
    ground = mbs.AddObject(ObjectGround())
    bodies = _add_bodies(mbs, design, mv, graphics=graphics)
    markers: dict[str, Any] = {}
    bearings = _add_bearings(mbs, design, ground, bodies, beta, markers)
    rot = _add_shafts(mbs, design, bodies, beta, markers)
    kernel, coords = _mesh_kernel(mbs, design, bodies, mv, kinematics=kinematics,
                          excitation=excitation, mesh=mesh, operating=operating)
    if mesh_builder is not None:
        if not isinstance(kernel, FixedMeshKernel):
            raise DesignError("mesh_builder: a custom connector replaces the fixed linear mesh"
                              " only")
        mesh_handles = mesh_builder(mbs, bodies, kernel, mv, excitation)
    else:
        mesh_handles = create_hypoid_gear_mesh(mbs, pinion_node=bodies.pinion_node,
                                               gear_node=bodies.gear_node, kernel=kernel,
                                               excitation=excitation, form=form,
                                               drawing=graphics and isinstance(
                                                   kernel, SpinningMeshKernel),
                                               jacobian_update=jacobian_update)
    torques = _balancing_torques(kernel, mv, operating.load_torque, coords)
    loads = _add_torques(mbs, rot, markers, torques)
    governor = None
    if operating.governor is not None:
        if not isinstance(kernel, SpinningMeshKernel):
            raise DesignError("operating point: a speed governor needs kinematics='spinning'")
        s1 = coords["pinion"].spin_sign
        governor = add_speed_governor(mbs, engine_node=rot["engine"][0], engine_load=loads[0],
                                      design=design, speed=operating.pinion_speed,
                                      base_torque=s1 * torques[0],
                                      speed_ratio=kernel.speed_ratio,
                                      pinion_teeth=kernel.table.pinion_teeth, sign=s1,
                                      governor=operating.governor, ramp=operating.ramp)
    sensor_handles = _add_sensors(mbs, bodies, rot, bearings) if sensors else None
    return TransmissionHandles(
        ground=ground, pinion_body=bodies.pinion_body, pinion_node=bodies.pinion_node,
        gear_body=bodies.gear_body, gear_node=bodies.gear_node,
        engine_node=rot["engine"][0], engine_mass=rot["engine"][1],
        load_node=rot["load"][0], load_mass=rot["load"][1],
        pinion_bearing=bearings["pinion"], gear_bearing=bearings["gear"],
        engine_shaft=rot["engine"][2], load_shaft=rot["load"][2], markers=markers,
        mesh=mesh_handles, sensors=sensor_handles, mesh_vectors=mv,
        paper_from_model=paper_from_model_matrix(mv),
        pinion_rotation=bodies.pinion_rotation, gear_rotation=bodies.gear_rotation,
        beta=beta, torque_loads=loads, model_torques=torques, operating=operating,
        body_coordinates=coords, governor=governor,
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
    excitation : TEExcitation or None
        The TE ε(t) [m] in time.
    form : str
        Mesh user-function form that was built.
    graphics : bool
        True when the bodies carry graphics.
    initial_state : tuple of ndarray
        (q₀, q̇₀) of the 14 model coordinates (order of
        :data:`~hypoid_exu.mbs.frames.MODEL_COORDINATE_LABELS`): the quasi-static loaded
        state with every body at its spin speed [m, rad], [m/s, rad/s].
    """

    system_container: Any
    mbs: Any
    handles: TransmissionHandles
    design: GearSetDesign
    excitation: TEExcitation | None
    form: str
    graphics: bool = False
    initial_state: tuple[NDArray[np.float64], NDArray[np.float64]] = field(
        default_factory=lambda: (np.zeros(14), np.zeros(14)))
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def kernel(self) -> MeshKernel:
        """The mesh physics of the connector."""
        return self.handles.mesh.kernel

    @property
    def kinematics(self) -> str:
        """"fixed" or "spinning"."""
        return self.handles.mesh.kinematics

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


def build_model(design: GearSetDesign, *, excitation: TEExcitation | None = None,
                kinematics: str = "fixed", operating: OperatingPoint | None = None,
                form: str = "auto", mesh_point: MeshPoint | None = None,
                mesh: DesignMesh | None = None, sensors: bool = True,
                graphics: bool = False,
                mesh_builder: MeshBuilder | None = None,
                jacobian_update: str = "solver") -> ExudynModel:
    """New SystemContainer + MainSystem with the transmission of ``design``, assembled,
    with its initial state (:func:`quasi_static_state`) computed.

    Parameters are those of :func:`create_hypoid_transmission`.

    Returns
    -------
    ExudynModel
    """
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    handles = create_hypoid_transmission(mbs, design, excitation=excitation,
                                         kinematics=kinematics, operating=operating,
                                         form=form, mesh_point=mesh_point,
                                         mesh=mesh, sensors=sensors, graphics=graphics,
                                         mesh_builder=mesh_builder,
                                         jacobian_update=jacobian_update)
    mbs.Assemble()
    model = ExudynModel(system_container=sc, mbs=mbs, handles=handles, design=design,
                        excitation=excitation, form=handles.mesh.form, graphics=graphics)
    state = quasi_static_state(model)
    return ExudynModel(system_container=sc, mbs=mbs, handles=handles, design=design,
                       excitation=excitation, form=handles.mesh.form, graphics=graphics,
                       initial_state=state)
