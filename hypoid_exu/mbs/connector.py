"""The hypoid mesh connector in Exudyn: the mesh kernel on the two bodies' node coordinates.

The connector is an ``ObjectGenericODE2`` on the pinion and gear ``RotationRxyz`` nodes
(12 coordinates, spin = third angle of each node; docs/exudyn.md).  The physics is the
mesh kernel of :mod:`hypoid_exu.mesh.kernel` (plain Python, tested without Exudyn); this
module adapts it:

* the geometric (spinning) mesh, or any nonlinear force law: a Python
  ``forceUserFunction`` returning the kernel's generalised forces and a
  ``jacobianUserFunction`` returning its tangent (contact state of the current iterate),
  so that Newton and Exudyn's linearization see the mesh;
* the paper's linear fixed mesh (the exact linear special case, F = K_m(−b·q − ε)): the
  constant matrices K_m bbᵀ, C_m bbᵀ in the object and the TE ε(t) as coordinate loads,
  either recorded as ``exudyn.symbolic`` expressions (C++, ``kind="symbolic"``) or as one
  Python user function (``kind="python"``).

Why the geometric mesh has no symbolic form: in exudyn 1.13.6 a symbolic user function
of an ``ObjectGenericODE2`` receives its coordinates in a symbolic vector whose storage
holds 7 numbers; the connector's 12 coordinates overrun it (reproduced: invalid writes
under valgrind, aborts when the vector is read).  The TE loads of the linear mesh read no
coordinates and are safe (docs/exudyn.md, pitfalls).

:func:`CreateHypoidGearMesh` is also bound as ``mbs.CreateHypoidGearMesh`` through
Exudyn's plugin hook (``exudyn.misc.extensionRegistry``, exudyn >= 1.13).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import exudyn as exu
import numpy as np
from exudyn import symbolic as esym
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (
    LoadCoordinate,
    MarkerNodeCoordinate,
    ObjectGenericODE2,
    SensorNode,
    SensorUserFunction,
    VObjectGenericODE2,
)
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError, SimulationError
from ..mesh.excitation import SampledTE, TEExcitation
from ..mesh.force_law import LinearMeshLaw, MeshForceLaw
from ..mesh.kernel import (
    BodyCoordinates,
    FixedMeshKernel,
    MeshKernel,
    SpinningMeshKernel,
    body_coordinates,
    fixed_mesh_vector,
)
from ..mesh.loaded_kernel import LoadedMeshKernel, LoadedMeshLaw
from ..mesh.table import MeshTable
from .frames import GLOBAL_FROM_SF

__all__ = [
    "CONNECTOR_KINDS",
    "KINEMATICS",
    "CreateHypoidGearMesh",
    "JACOBIAN_UPDATES",
    "MAX_BACKLASH",
    "MeshConnectorHandles",
    "MeshDesignNote",
    "STIFFNESS_RANGE",
    "create_hypoid_gear_mesh",
    "fixed_kernel",
    "fixed_law",
    "node_body_coordinates",
    "resolve_connector_kind",
    "symbolic_form_unavailable",
]

#: user-function forms: "symbolic" only for the linear fixed mesh, "python" always
CONNECTOR_KINDS = ("symbolic", "python", "auto")
#: "spinning": the mesh follows the teeth; "fixed": the paper's time-invariant mesh
KINEMATICS = ("spinning", "fixed")
#: when the kernel adapter's Jacobian is renewed: as modified Newton decides, or also
#: after every change of the contact state
JACOBIAN_UPDATES = ("solver", "contact")
Kinematics = Literal["spinning", "fixed"]



@dataclass(frozen=True, kw_only=True)
class MeshConnectorHandles:
    """Indices and live objects of one mesh connector.

    Parameters
    ----------
    object_number : exudyn.ObjectIndex
        The ``ObjectGenericODE2``.
    node_numbers : tuple
        Pinion and gear node indices.
    kind : str
        "symbolic" or "python" (a custom ``MeshBuilder`` may name its own).
    kernel : MeshKernel
        The mesh physics (approach of every pair, forces, tangent).
    excitation : TEExcitation or None
        TE ε(t) [m] of the fixed mesh (None: none, or the TE is in the mesh table).
    mesh_vector : numpy.ndarray or None
        b (12,) of the linear fixed mesh, δ = b·q; None otherwise.
    load_numbers : tuple
        TE coordinate loads of the linear fixed mesh.
    sensor_number : exudyn.SensorIndex or None
        Mesh-state sensor: [net normal tooth force (drive flanks minus coast flanks) [N],
        pairs in contact, coast pairs in contact,
        largest approach [m]] per step.
    keep_alive : list
        Python closures and symbolic user functions Exudyn references but does not own:
        they must live as long as ``mbs``.
    marker_numbers : tuple
        Markers the connector added.
    kind_reason : str
        Why ``kind`` "auto" became "python" (:func:`symbolic_form_unavailable`), else "".
    """

    object_number: Any
    node_numbers: tuple[Any, Any]
    kind: str
    kernel: MeshKernel
    excitation: TEExcitation | None = None
    mesh_vector: NDArray[np.float64] | None = None
    load_numbers: tuple[Any, ...] = ()
    sensor_number: Any = None
    keep_alive: list[Any] = field(default_factory=list, repr=False)
    marker_numbers: tuple[Any, ...] = ()
    kind_reason: str = ""

    @property
    def kinematics(self) -> str:
        """"spinning" or "fixed"."""
        return "spinning" if isinstance(self.kernel, SpinningMeshKernel) else "fixed"


def resolve_connector_kind(kind: str, kernel: MeshKernel, excitation: TEExcitation | None,
                           *, argument: str = "kind", caller: str = "mesh connector") -> str:
    """The form to build: "symbolic" only for the linear fixed mesh with a recordable TE.

    Parameters
    ----------
    kind : str
        One of :data:`CONNECTOR_KINDS`.
    kernel : MeshKernel
        The mesh physics.
    excitation : TEExcitation or None
        The TE ε(t) [m].
    argument, caller : str
        The name under which the caller took ``kind`` and the caller's name, for the
        messages (``CreateHypoidGearMesh`` takes it as ``userFunction=``).

    Returns
    -------
    str
        "symbolic" or "python".
    """
    _check_kind(kind, argument=argument, caller=caller)
    linear_fixed = _is_linear_fixed(kernel)
    recordable = excitation is None or excitation.symbolic
    if kind == "auto":
        return "symbolic" if linear_fixed and recordable else "python"
    if kind == "symbolic" and not linear_fixed:
        raise DesignError(_no_symbolic_mesh(argument, caller))
    if kind == "symbolic" and not recordable:
        raise DesignError(f"{caller}: {type(excitation).__name__} has no symbolic form;"
                          f" use {argument}='python' (or 'auto')")
    return kind


def symbolic_form_unavailable(kernel: MeshKernel, excitation: TEExcitation | None
                              ) -> str | None:
    """Why the faster symbolic form cannot be built for this mesh (None when it can).

    Parameters
    ----------
    kernel : MeshKernel
        The mesh physics.
    excitation : TEExcitation or None
        The TE ε(t) [m].

    Returns
    -------
    str or None
        The reason in words, for the note of a run whose ``"auto"`` form became
        ``"python"``.
    """
    if not _is_linear_fixed(kernel):
        return ("the mesh reads all 12 node coordinates (contact law or spinning mesh), which"
                " exudyn's symbolic user functions cannot hold")
    if excitation is not None and not excitation.symbolic:
        what = ("a table sampled on the time-step grid" if isinstance(excitation, SampledTE)
                else f"a {type(excitation).__name__}")
        return f"the TE is {what}, which has no symbolic form"
    return None


def _check_kind(kind: Any, *, argument: str, caller: str) -> None:
    if not isinstance(kind, str) or kind not in CONNECTOR_KINDS:
        raise DesignError(f"{caller}: {argument}={kind!r}, expected one of"
                          f" {', '.join(CONNECTOR_KINDS)}")


def _no_symbolic_mesh(argument: str, caller: str) -> str:
    return (f"{caller}: {argument}='symbolic' exists for the paper's linear fixed mesh"
            " only; the geometric and contact meshes read all 12 node coordinates, which"
            " exudyn 1.13.6's symbolic user functions cannot hold (docs/exudyn.md); use"
            f" {argument}='python' or 'auto'")


def _is_linear_fixed(kernel: MeshKernel) -> bool:
    return (isinstance(kernel, FixedMeshKernel) and isinstance(kernel.law, LinearMeshLaw)
            and len(kernel.rows) == 1)


# ------------------------------------------------------------------------------------------
# node checks and coordinate maps
# ------------------------------------------------------------------------------------------
def node_body_coordinates(mbs: Any, node: Any, *, body: str, offset: float,
                          global_from_sf: NDArray[np.float64] = GLOBAL_FROM_SF,
                          origin: NDArray[np.float64] | None = None) -> BodyCoordinates:
    """Coordinate map of a ``RotationRxyz`` node that spins about its local z axis.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system holding the node.
    node : exudyn.NodeIndex
        The node.
    body : {"pinion", "gear"}
        Which gear body it carries (:func:`hypoid_exu.mesh.kernel.body_coordinates`).
    offset : float
        Hypoid offset E [m].
    global_from_sf : ndarray, shape (3, 3)
        Rotation from S_f to Exudyn global components (default: the package's Q).
    origin : ndarray, shape (3,), optional
        Position of the S_f origin in Exudyn global coordinates [m] (default 0).

    Returns
    -------
    BodyCoordinates
    """
    try:
        data = mbs.GetNode(node)
    except (exu.ExudynError, RuntimeError, IndexError, TypeError) as exc:
        raise DesignError(f"hypoid mesh: {body} node {node!r} does not exist ({exc})") from None
    if data.get("nodeType") != "RigidBodyRxyz":
        raise DesignError(
            f"hypoid mesh: {body} node {int(node)} is a {data.get('nodeType')!r} node, expected"
            " a rigid-body node with Tait-Bryan rotations (exudyn NodeType.RotationRxyz,"
            " e.g. mbs.CreateRigidBody(..., nodeType=exu.NodeType.RotationRxyz)) spinning"
            " about its local z axis")
    ref = np.asarray(data["referenceCoordinates"], float)
    return body_coordinates(position=ref[:3], angles=ref[3:6], body=body, offset=offset,
                            global_from_sf=global_from_sf, origin=origin,
                            name=f"{body} node {int(node)}")


# ------------------------------------------------------------------------------------------
# the connector
# ------------------------------------------------------------------------------------------
def _te_load_function(excitation: TEExcitation, c_value: float, c_rate: float) -> Any:
    """loadUserFunction(mbs, t, load) = c_value·ε(t) + c_rate·ε̇(t), one sine per TE line,
    written with exudyn.symbolic (for recording)."""

    def load_uf(mbs: Any, t: Any, load: Any) -> Any:
        return excitation.linear_combination(t, esym, c_value, c_rate)

    return load_uf


def _linear_fixed_object(mbs: Any, nodes: list[Any], kernel: FixedMeshKernel, kind: str,
                         excitation: TEExcitation | None, name: str, keep: list[Any]
                         ) -> tuple[Any, tuple[Any, ...], tuple[Any, ...], NDArray]:
    """K_m bbᵀ, C_m bbᵀ in the object; ε(t) as loads (symbolic) or one Python UF."""
    law = kernel.law
    assert isinstance(law, LinearMeshLaw)
    b = -np.asarray(kernel.gradients[0], float)  # c = −(b·q + ε): ∇c = −b
    bb = np.outer(b, b)
    uf: Any = 0
    if excitation is not None and kind == "python":
        nb = -b

        def uf_mesh_te(mbs: Any, t: float, itemNumber: int, q: Any, q_t: Any  # noqa: N803
                       ) -> Any:
            return nb * excitation.linear_combination(t, np, law.stiffness, law.damping)

        uf = uf_mesh_te
        keep.append(uf)
    obj = mbs.AddObject(ObjectGenericODE2(
        name=name, nodeNumbers=nodes, massMatrix=np.zeros((12, 12)),
        stiffnessMatrix=law.stiffness * bb, dampingMatrix=law.damping * bb,
        forceVector=np.zeros(12), forceUserFunction=uf))
    markers: list[Any] = []
    loads: list[Any] = []
    if excitation is not None and kind == "symbolic":
        for i, bi in enumerate(b):
            if bi == 0.0:
                continue
            node, coordinate = nodes[i // 6], i % 6
            m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))

            load_uf = _te_load_function(excitation, -float(bi) * law.stiffness,
                                        -float(bi) * law.damping)
            try:
                sym = CreateSymbolicUserFunction(mbs, load_uf, "loadUserFunction",
                                                 itemTypeName="LoadCoordinate")
            except (TypeError, ValueError, RuntimeError) as exc:
                raise SimulationError(f"mesh connector: recording the symbolic TE failed ({exc});"
                                      " use kind='python'") from None
            keep.extend([load_uf, sym])
            markers.append(m)
            loads.append(mbs.AddLoad(LoadCoordinate(markerNumber=m, load=0.0,
                                                    loadUserFunction=sym)))
    return obj, tuple(markers), tuple(loads), b


def _kernel_object(mbs: Any, nodes: list[Any], kernel: MeshKernel, name: str,
                   keep: list[Any], visualization: dict[str, Any] | None,
                   jacobian_update: str = "solver") -> Any:
    """Python force and Jacobian user functions around the kernel.

    The kernel writes into its own preallocated buffers (``force_into``,
    ``jacobian_into``; the compiled pair loop for the shipped laws), which the functions
    return as they are.  Modified Newton keeps its Jacobian while the iteration converges
    (``jacobian_update="solver"``).  With ``"contact"`` the contact mask that comes with
    every evaluation (which pairs have a positive approach) is compared with the mask of
    the last Jacobian, and when it differs the solver is asked for a new Jacobian at its
    next step (``conv.jacobianUpdateRequested`` of the solver that ``SolveDynamic``
    stores in ``mbs.sys["dynamicSolver"]``): the Jacobian then follows the contact state.
    """
    force_into, jacobian_into = kernel.user_functions()
    jacobian_mask = [0]

    def uf_mesh(mbs: Any, t: float, itemNumber: int, q: Any, q_t: Any) -> Any:  # noqa: N803
        return force_into(q, q_t, t)[0]

    def uf_mesh_renewing(mbs: Any, t: float, itemNumber: int, q: Any,  # noqa: N803
                         q_t: Any) -> Any:
        f, mask = force_into(q, q_t, t)
        if mask != jacobian_mask[0]:  # a pair entered or left contact
            solver = mbs.sys.get("dynamicSolver")
            if solver is not None:
                solver.conv.jacobianUpdateRequested = True
        return f

    def uf_mesh_jacobian(mbs: Any, t: float, itemNumber: int, q: Any, q_t: Any,  # noqa: N803
                         fODE2: float, fODE2_t: float) -> Any:  # noqa: N803
        jac, jacobian_mask[0] = jacobian_into(q, q_t, t, fODE2, fODE2_t)
        return jac

    force = uf_mesh_renewing if jacobian_update == "contact" else uf_mesh
    keep.extend([force, uf_mesh_jacobian])
    zeros = np.zeros((12, 12))
    kwargs: dict[str, Any] = {}
    if visualization is not None:
        kwargs["visualization"] = visualization
    return mbs.AddObject(ObjectGenericODE2(
        name=name, nodeNumbers=nodes, massMatrix=zeros, stiffnessMatrix=zeros,
        dampingMatrix=zeros, forceVector=np.zeros(12), forceUserFunction=force,
        jacobianUserFunction=uf_mesh_jacobian, **kwargs))


def _state_sensor(mbs: Any, nodes: list[Any], kernel: MeshKernel, keep: list[Any],
                  file_name: str | None = None) -> Any:
    """SensorUserFunction: [ΣF [N], pairs in contact, coast pairs in contact, max c [m]],
    stored internally and, with ``file_name``, written to that sensor file."""
    ovt = exu.OutputVariableType
    inputs = [mbs.AddSensor(SensorNode(nodeNumber=n, outputVariableType=v, writeToFile=False))
              for n in nodes for v in (ovt.Coordinates, ovt.Coordinates_t)]
    coast = np.array([r[0] == "coast" for r in kernel.rows])

    def uf_sensor(mbs: Any, t: float, sensorNumbers: Any, factors: Any,  # noqa: N803
                  configuration: Any) -> Any:
        vals = [mbs.GetSensorValues(s, configuration=configuration) for s in sensorNumbers]
        q = np.concatenate([vals[0], vals[2]])
        qd = np.concatenate([vals[1], vals[3]])
        rows = kernel.states(q, qd, np.array([t]))
        on = rows.in_contact[:, 0]
        return [float(rows.total_force()[0]), float(on.sum()), float((on & coast).sum()),
                float(rows.approach[:, 0].max())]

    keep.append(uf_sensor)
    to_file = {"writeToFile": True, "fileName": str(file_name)} if file_name else {
        "writeToFile": False}
    return mbs.AddSensor(SensorUserFunction(sensorNumbers=inputs, factors=[],
                                            sensorUserFunction=uf_sensor, storeInternal=True,
                                            **to_file))


def _drawing(kernel: MeshKernel, nodes: list[Any], global_from_sf: NDArray[np.float64],
             origin: NDArray[np.float64], keep: list[Any]) -> dict[str, Any] | None:
    """Visualization of the contact points (spheres) and the force of each pair (arrows)."""
    if not isinstance(kernel, SpinningMeshKernel):
        raise DesignError("hypoid mesh: drawing=True needs the spinning mesh; the fixed mesh"
                          " acts at one mean point and has no tooth contacts to draw (use"
                          " kinematics='spinning', or drawing=False)")
    import exudyn.graphics as graphics

    ovt, visual = exu.OutputVariableType, exu.ConfigurationType.Visualization
    ref_force = 1e4  # [N] per 10 mm of arrow

    def uf_graphics(mbs: Any, itemNumber: int) -> list[Any]:  # noqa: N803
        q = np.concatenate([mbs.GetNodeOutput(n, ovt.Coordinates, configuration=visual)
                            for n in nodes])
        qd = np.concatenate([mbs.GetNodeOutput(n, ovt.Coordinates_t, configuration=visual)
                             for n in nodes])
        rows = kernel.states(q, qd, np.array([0.0]))
        force = dict(zip(kernel.rows, rows.force[:, 0], strict=True))
        out = []
        for flank, pair, r, n in kernel.contact_points(q.tolist()):
            p = origin + global_from_sf @ r
            f = force[(flank, pair)]
            color = graphics.color.red if flank == "drive" else graphics.color.blue
            out.append(graphics.Sphere(point=p.tolist(), radius=0.0015, color=color, nTiles=8))
            if f > 0.0:
                arrow = global_from_sf @ n * (0.01 * f / ref_force)
                out.append(graphics.Arrow(pAxis=p.tolist(), vAxis=arrow.tolist(),
                                          radius=0.0008, color=color))
        return out

    keep.append(uf_graphics)
    return dict(VObjectGenericODE2(show=True, graphicsDataUserFunction=uf_graphics))


def create_hypoid_gear_mesh(mbs: Any, *, pinion_node: Any, gear_node: Any,
                            kernel: MeshKernel, excitation: TEExcitation | None = None,
                            kind: str = "auto", name: str = "hypoidMesh",
                            sensor: bool = False, drawing: bool = False,
                            global_from_sf: NDArray[np.float64] = GLOBAL_FROM_SF,
                            origin: NDArray[np.float64] | None = None,
                            sensor_file: str | None = None,
                            jacobian_update: str = "solver") -> MeshConnectorHandles:
    """Add the mesh connector of ``kernel`` between two Rxyz rigid-body nodes.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to.
    pinion_node, gear_node : exudyn.NodeIndex
        The two 6-coordinate rigid-body nodes (Rxyz), in the kernel's coordinate maps.
    kernel : MeshKernel
        The mesh physics (:class:`~hypoid_exu.mesh.kernel.SpinningMeshKernel` or
        :class:`~hypoid_exu.mesh.kernel.FixedMeshKernel`).
    excitation : TEExcitation, optional
        TE ε(t) [m]; must be the kernel's own excitation (it is passed to the kernel).
    kind : str
        "symbolic", "python" or "auto" (:func:`resolve_connector_kind`).
    name : str
        Object name.
    sensor : bool
        Add the mesh-state sensor (``MeshConnectorHandles.sensor_number``).
    drawing : bool
        Draw the contact points and forces (spinning mesh).
    global_from_sf, origin : ndarray, optional
        Placement of S_f in Exudyn global coordinates (for drawing).
    sensor_file : str, optional
        Also write the mesh-state sensor to this file (with ``sensor``).
    jacobian_update : {"solver", "contact"}
        When the Jacobian of the kernel adapter is renewed: "solver" (default) as
        Exudyn's modified Newton decides (when the iteration stops contracting);
        "contact" also at the step after a pair entered or left contact (one of
        :data:`JACOBIAN_UPDATES`; docs/exudyn.md has the measured cost of both).

    Returns
    -------
    MeshConnectorHandles
    """
    if int(pinion_node) == int(gear_node):
        raise DesignError(f"hypoid mesh: pinion and gear are the same node ({int(pinion_node)});"
                          " expected two different rigid-body nodes")
    if excitation is not None and getattr(kernel, "excitation", None) is not excitation:
        raise DesignError("hypoid mesh: the excitation must be the kernel's own (give it to"
                          " the kernel)")
    form = resolve_connector_kind(kind, kernel, excitation)
    if jacobian_update not in JACOBIAN_UPDATES:
        raise DesignError(f"hypoid mesh: jacobianUpdate={jacobian_update!r}, expected one of"
                          f" {', '.join(JACOBIAN_UPDATES)}")
    nodes = [pinion_node, gear_node]
    keep: list[Any] = []
    b: NDArray[np.float64] | None = None
    markers: tuple[Any, ...] = ()
    loads: tuple[Any, ...] = ()
    if _is_linear_fixed(kernel):
        assert isinstance(kernel, FixedMeshKernel)
        obj, markers, loads, b = _linear_fixed_object(mbs, nodes, kernel, form, excitation,
                                                      name, keep)
    else:
        o = np.zeros(3) if origin is None else np.asarray(origin, float)
        vis = _drawing(kernel, nodes, np.asarray(global_from_sf, float), o, keep) \
            if drawing else None
        obj = _kernel_object(mbs, nodes, kernel, name, keep, vis, jacobian_update)
    sensor_number = _state_sensor(mbs, nodes, kernel, keep, sensor_file) if sensor else None
    reason = (symbolic_form_unavailable(kernel, excitation) or ""
              if kind == "auto" and form == "python" else "")
    return MeshConnectorHandles(object_number=obj, node_numbers=(pinion_node, gear_node),
                                kind=form, kernel=kernel, excitation=excitation,
                                mesh_vector=b, load_numbers=loads, sensor_number=sensor_number,
                                keep_alive=keep, marker_numbers=markers, kind_reason=reason)


def fixed_kernel(*, point: NDArray[np.float64], normal: NDArray[np.float64],
                 pinion: BodyCoordinates, gear: BodyCoordinates, offset: float,
                 law: MeshForceLaw, backlash: float = 0.0,
                 excitation: TEExcitation | None = None) -> FixedMeshKernel:
    """The paper's fixed mesh at a mean point, with the mirrored coast flank for a
    one-sided law (docs/nonlinear.md).

    Parameters
    ----------
    point, normal : ndarray, shape (3,)
        Mean point [m] and drive normal [-] in S_f.
    pinion, gear : BodyCoordinates
        Node coordinate maps.
    offset : float
        Hypoid offset E [m].
    law : MeshForceLaw
        Force of the pair.
    backlash : float
        Normal backlash [m] on the coast flank.
    excitation : TEExcitation, optional
        TE ε(t) [m].

    Returns
    -------
    FixedMeshKernel
    """
    from ..mesh.table import lever_arms
    from ..mesh.vectors import mirrored_coast_normal

    b_drive = fixed_mesh_vector(point, normal, pinion=pinion, gear=gear, offset=offset)
    coast_vector = None
    factor = 1.0
    if not law.two_sided:
        nc = mirrored_coast_normal(point, normal, offset)
        coast_vector = fixed_mesh_vector(point, nc, pinion=pinion, gear=gear, offset=offset)
        factor = abs(float(lever_arms(point, nc, offset)[1])
                     / float(lever_arms(point, normal, offset)[1]))
    return FixedMeshKernel(law, drive_vector=b_drive, coast_vector=coast_vector,
                           backlash=backlash, coast_te_factor=factor, excitation=excitation)


def fixed_law(design: GearSetDesign) -> MeshForceLaw:
    """Force law of the paper's fixed mesh: :func:`hypoid_exu.mesh.design_mesh.fixed_mesh_law`
    (kept here for the callers of the Exudyn stage)."""
    from ..mesh.design_mesh import fixed_mesh_law

    return fixed_mesh_law(design)


def _nodes_of(mbs: Any, body_numbers: Any, node_numbers: Any) -> tuple[Any, Any]:
    if (body_numbers is None) == (node_numbers is None):
        raise DesignError("CreateHypoidGearMesh: give bodyNumbers=[pinion, gear] or"
                          " nodeNumbers=[pinion, gear], one of them")
    items = body_numbers if body_numbers is not None else node_numbers
    arg, what = (("bodyNumbers", "rigid-body object indices") if body_numbers is not None
                 else ("nodeNumbers", "RotationRxyz node indices"))
    if not isinstance(items, (list, tuple)) or len(items) != 2:
        raise DesignError(f"CreateHypoidGearMesh: {arg}={items!r}, expected [pinion, gear],"
                          f" two {what}")
    for role, item in zip(("pinion", "gear"), items, strict=True):
        if not _is_index(item):
            raise DesignError(f"CreateHypoidGearMesh: {arg}={list(items)!r}: the {role}"
                              f" {item!r} is not an index; expected [pinion, gear], two"
                              f" {what}")
    if node_numbers is not None:
        return items[0], items[1]
    nodes = []
    for role, body in zip(("pinion", "gear"), items, strict=True):
        try:
            obj = mbs.GetObject(body)
        except (exu.ExudynError, RuntimeError, IndexError, TypeError) as exc:
            raise DesignError(f"CreateHypoidGearMesh: {role} body {body!r} does not exist"
                              f" ({exc})") from None
        if "nodeNumber" not in obj:
            raise DesignError(f"CreateHypoidGearMesh: {role} body {int(body)} is a"
                              f" {obj.get('objectType')!r} with no single node; expected a"
                              " rigid body")
        nodes.append(obj["nodeNumber"])
    return nodes[0], nodes[1]


def _is_index(item: Any) -> bool:
    """An Exudyn item index or a plain whole number (not a string, bool or float)."""
    if isinstance(item, (str, bytes, bool, float)):
        return False
    try:
        int(item)
    except (TypeError, ValueError):
        return False
    return True


def _design_argument(design: Any) -> GearSetDesign | None:
    """``design=``: a GearSetDesign, a preset name or a design file (``.toml``)."""
    import os
    from pathlib import Path

    if design is None or isinstance(design, GearSetDesign):
        return design
    if isinstance(design, os.PathLike) or (isinstance(design, str)
                                           and design.endswith(".toml")):
        from ..design import load_design

        return load_design(Path(design))
    if isinstance(design, str):
        from ..design import load_preset, preset_names

        if design not in preset_names():
            raise DesignError(f"CreateHypoidGearMesh: design={design!r} is not a shipped"
                              f" preset (expected one of: {', '.join(preset_names())}), nor a"
                              " design file .toml")
        return load_preset(design)
    raise DesignError(f"CreateHypoidGearMesh: design={design!r} ({type(design).__name__}),"
                      " expected a GearSetDesign (hypoid_exu.load_preset or load_design), a"
                      " preset name such as 'cheng-lim-2001-tca' or a design file .toml")


def _check_placement(global_from_sf: Any, origin: Any
                     ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """``globalFromSf=`` (a 3×3 rotation) and ``originSf=`` (3 finite numbers [m])."""
    q_mat = GLOBAL_FROM_SF if global_from_sf is None else _float_array(
        "globalFromSf", global_from_sf, (3, 3), "a 3x3 rotation matrix")
    if not (np.allclose(q_mat @ q_mat.T, np.eye(3), atol=1e-9)
            and np.linalg.det(q_mat) > 0.0):
        raise DesignError(f"CreateHypoidGearMesh: globalFromSf={q_mat.tolist()!r}, expected a"
                          " 3x3 rotation matrix (orthonormal, determinant +1)")
    o = None if origin is None else _float_array("originSf", origin, (3,),
                                                 "3 finite numbers [m]")
    return q_mat, o


def _float_array(name: str, value: Any, shape: tuple[int, ...], expected: str
                 ) -> NDArray[np.float64]:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        a = np.zeros(0)
    if a.shape != shape or not np.all(np.isfinite(a)):
        shown = value.tolist() if isinstance(value, np.ndarray) else value
        raise DesignError(f"CreateHypoidGearMesh: {name}={shown!r}, expected {expected}")
    return a


def _check_mesh_arguments(table: Any, backlash: Any, excitation: Any) -> None:
    """``meshTable=``, ``backlash=`` and ``excitation=`` of the right kind."""
    if table is not None and not isinstance(table, MeshTable):
        raise DesignError(f"CreateHypoidGearMesh: meshTable={table!r}, expected a"
                          " hypoid_exu.mesh.MeshTable")
    if backlash is not None and (isinstance(backlash, bool)
                                 or not isinstance(backlash, (int, float))
                                 or not (np.isfinite(backlash) and backlash >= 0.0)):
        raise DesignError(f"CreateHypoidGearMesh: backlash={backlash!r}, expected a finite"
                          " number >= 0 [m]")
    if backlash is not None and backlash > MAX_BACKLASH:
        raise DesignError(f"CreateHypoidGearMesh: backlash={backlash!r} m is not a plausible"
                          f" normal backlash (expected 0 to {MAX_BACKLASH:g} m = 1 mm); the"
                          " value is in metres, e.g. 50e-6 for 50 um")
    if excitation is not None and not all(callable(getattr(excitation, f, None))
                                          for f in ("value", "rate")):
        raise DesignError(f"CreateHypoidGearMesh: excitation={excitation!r}, expected a TE"
                          " in time with value(t) and rate(t) [m, m/s], e.g."
                          " hypoid_exu.mesh.HarmonicTE")


#: largest normal backlash [m] accepted by CreateHypoidGearMesh (1 mm: a value above it is
#: a number in mm or µm given as metres)
MAX_BACKLASH = 1e-3
#: plausible stiffness of one tooth pair or of the mesh [N/m]: a value outside is a number
#: in N/mm or N/µm, or a typo
STIFFNESS_RANGE = (1e6, 1e11)


class MeshDesignNote(UserWarning):
    """A default that ``CreateHypoidGearMesh`` took from the design (e.g. the torque at
    which the contact law's pair stiffness is calibrated)."""


def _check_law_stiffness(law: MeshForceLaw) -> None:
    """A shipped law's stiffness in the plausible range of :data:`STIFFNESS_RANGE` [N/m]."""
    from ..mesh.force_law import ContactLaw

    if isinstance(law, LinearMeshLaw):
        name, k = "stiffness", law.stiffness
    elif isinstance(law, ContactLaw) and law.exponent == 1.0:
        name, k = "pair_stiffness", law.pair_stiffness
    else:
        return
    lo, hi = STIFFNESS_RANGE
    if not lo <= k <= hi:
        raise DesignError(f"CreateHypoidGearMesh: law {name}={k:g} N/m is outside the"
                          f" plausible range {lo:g} to {hi:g} N/m of a gear mesh (SI units:"
                          " N/m, not N/mm or N/um)")


def _swapped_bodies(mbs: Any, pinion_node: Any, gear_node: Any, *, offset: float,
                    q_mat: NDArray[np.float64], origin: NDArray[np.float64] | None) -> bool:
    """True when the two nodes fit the mesh with the roles exchanged."""
    try:
        node_body_coordinates(mbs, gear_node, body="pinion", offset=offset,
                              global_from_sf=q_mat, origin=origin)
        node_body_coordinates(mbs, pinion_node, body="gear", offset=offset,
                              global_from_sf=q_mat, origin=origin)
    except DesignError:
        return False
    return True


def CreateHypoidGearMesh(  # noqa: N802 (Exudyn naming)
        mbs: Any, bodyNumbers: Any = None, nodeNumbers: Any = None, *,  # noqa: N803
        design: GearSetDesign | str | None = None,
        meshTable: MeshTable | None = None,  # noqa: N803
        law: MeshForceLaw | None = None, backlash: float | None = None,
        excitation: TEExcitation | None = None, kinematics: str = "spinning",
        userFunction: str = "auto", globalFromSf: Any = None,  # noqa: N803
        originSf: Any = None, sensor: bool = True, drawing: bool = False,  # noqa: N803
        name: str = "hypoidMesh", returnDict: bool = False,  # noqa: N803
        loadTorque: float | None = None, sensorFile: str | None = None,  # noqa: N803
        jacobianUpdate: str = "solver") -> Any:  # noqa: N803
    """Exudyn-style builder of the hypoid mesh (also ``mbs.CreateHypoidGearMesh``).

    The mesh acts between a pinion and a gear rigid body whose nodes are ``RotationRxyz``
    nodes spinning about their local z axis (create them with
    ``mbs.CreateRigidBody(..., nodeType=exu.NodeType.RotationRxyz)``), placed on the body
    axes of the design's frame S_f (pinion axis y_f, gear axis ∥ x_f at z = E).

    Args:
        mbs: the MainSystem.
        bodyNumbers: [pinion, gear] rigid bodies (or give nodeNumbers).
        nodeNumbers: [pinion, gear] Rxyz nodes.
        design: a GearSetDesign, a preset name (``"cheng-lim-2001-tca"``, loaded with
            ``hypoid_exu.load_preset``) or a design file ``.toml``; its mesh table, force
            law and backlash are used unless meshTable / law / backlash are given
            (``hypoid_exu.mesh.design_mesh``).
        meshTable: the tooth-pair paths (``hypoid_exu.mesh.table.MeshTable``).
        law: force of one pair (``LinearMeshLaw``, ``ContactLaw`` or your own object with
            ``force``, ``tangent`` and ``two_sided``).  With a design, a one-sided law gets
            the design's tooth-pair paths (as ``[mesh] law = "contact"``: the TCA paths of
            a ``source = "tca"`` design), a two-sided law its one effective mesh.
        backlash: normal backlash [m] (coast flank), at most 1 mm.
        excitation: TE ε(t) [m] in time (``hypoid_exu.mesh.excitation.HarmonicTE`` ...).
        kinematics: "spinning" (the mesh follows the teeth, any speed) or "fixed" (the
            paper's time-invariant mesh at the mean point, small motions only).
        userFunction: "auto", "python" or "symbolic" (linear fixed mesh only).
        globalFromSf: 3×3 rotation from S_f to global (default: the package's frame, pinion
            axis global y, gear axis global z).
        originSf: global position of the S_f origin [m] (default 0).
        sensor: add the mesh-state sensor [ΣF, pairs in contact, coast pairs, max approach].
        drawing: draw the contact points and force arrows.
        name: object name.
        returnDict: return the MeshConnectorHandles instead of the object index.
        loadTorque: the load torque [N m] at which a calibrated pair stiffness of the
            contact law gives the design's mean mesh stiffness K_m (default: the
            design's ``[load] mean_torque_Nm``, with a ``MeshDesignNote`` warning that
            says so).
        sensorFile: also write the mesh-state sensor to this file (Exudyn's sensor file
            format: time and the sensor's columns, every ``solution.sensors.writePeriod``),
            next to the solution file, e.g. for ``mbs.PlotSensor``.
        jacobianUpdate: "solver" (default: the Jacobian is renewed when modified Newton
            stops contracting) or "contact" (also after a pair entered or left contact).

    Returns:
        The ObjectIndex of the mesh (``returnDict=True``: the MeshConnectorHandles with the
        kernel, sensor, loads and the live user functions).

    Example:
        >>> import hypoid_exu as hx, hypoid_exu.mbs  # binds mbs.CreateHypoidGearMesh
        >>> design = hx.load_preset("cheng-lim-2001-tca")
        >>> oMesh = mbs.CreateHypoidGearMesh(bodyNumbers=[bPinion, bGear], design=design)
    """
    if kinematics not in KINEMATICS:
        raise DesignError(f"CreateHypoidGearMesh: kinematics={kinematics!r}, expected one of"
                          f" {', '.join(KINEMATICS)}")
    where = "CreateHypoidGearMesh"
    _check_kind(userFunction, argument="userFunction", caller=where)
    if kinematics == "spinning" and userFunction == "symbolic":  # before the mesh table
        raise DesignError(_no_symbolic_mesh("userFunction", where))
    pinion_node, gear_node = _nodes_of(mbs, bodyNumbers, nodeNumbers)
    if int(pinion_node) == int(gear_node):
        raise DesignError(f"CreateHypoidGearMesh: pinion and gear are the same node"
                          f" ({int(pinion_node)}); expected two different rigid-body nodes")
    design = _design_argument(design)
    if design is None and meshTable is None:
        raise DesignError("CreateHypoidGearMesh: give design= or meshTable= (with law=)")
    _check_mesh_arguments(meshTable, backlash, excitation)
    q_mat, origin = _check_placement(globalFromSf, originSf)
    if loadTorque is not None and (isinstance(loadTorque, bool)
                                   or not isinstance(loadTorque, (int, float))
                                   or not np.isfinite(loadTorque)):
        raise DesignError(f"CreateHypoidGearMesh: loadTorque={loadTorque!r}, expected a"
                          " finite number [N m]")
    if drawing and kinematics != "spinning":
        raise DesignError("CreateHypoidGearMesh: drawing=True needs kinematics='spinning';"
                          " the fixed mesh acts at one mean point and has no tooth contacts"
                          " to draw")
    offset = _offset_of(design, meshTable)
    try:
        bodies = {role: node_body_coordinates(mbs, n, body=role, offset=offset,
                                              global_from_sf=q_mat, origin=origin)
                  for role, n in (("pinion", pinion_node), ("gear", gear_node))}
    except DesignError:
        if _swapped_bodies(mbs, pinion_node, gear_node, offset=offset, q_mat=q_mat,
                           origin=origin):
            arg = "bodyNumbers" if bodyNumbers is not None else "nodeNumbers"
            given = bodyNumbers if bodyNumbers is not None else nodeNumbers
            raise DesignError(
                f"CreateHypoidGearMesh: pinion and gear are swapped: {arg}="
                f"{[int(i) for i in given]!r} puts the pinion first, but node"
                f" {int(gear_node)} sits on the pinion axis and node {int(pinion_node)} on"
                f" the gear axis; expected {arg}={[int(i) for i in given][::-1]!r}"
            ) from None
        raise
    kernel = _kernel_for(design=design, table=meshTable, law=law, backlash=backlash,
                         excitation=excitation, kinematics=kinematics, offset=offset,
                         pinion=bodies["pinion"], gear=bodies["gear"],
                         load_torque=loadTorque)
    _check_law_stiffness(kernel.law)
    form = resolve_connector_kind(userFunction, kernel, excitation, argument="userFunction",
                                  caller=where)
    handles = create_hypoid_gear_mesh(mbs, pinion_node=pinion_node, gear_node=gear_node,
                                      kernel=kernel, excitation=excitation, kind=form,
                                      name=name, sensor=sensor or sensorFile is not None,
                                      drawing=drawing, global_from_sf=q_mat, origin=origin,
                                      sensor_file=sensorFile,
                                      jacobian_update=jacobianUpdate)
    return handles if returnDict else handles.object_number


def _offset_of(design: GearSetDesign | None, table: MeshTable | None) -> float:
    if design is not None:
        return design.offset
    assert table is not None
    return table.drive.offset


def _kernel_for(*, design: GearSetDesign | None, table: MeshTable | None,
                law: MeshForceLaw | None, backlash: float | None,
                excitation: TEExcitation | None, kinematics: str, offset: float,
                pinion: BodyCoordinates, gear: BodyCoordinates,
                load_torque: float | None = None) -> MeshKernel:
    """The kernel of a design or of an explicit table and law (``load_torque`` [N m]: the
    calibration torque of a calibrated pair stiffness, default the design's)."""
    if design is not None and kinematics == "fixed" and law is None:
        law = fixed_law(design)
    if design is not None and (table is None or law is None):
        import dataclasses

        from ..mesh.design_mesh import design_mesh

        if law is not None:
            # the table follows the law given: tooth-pair paths for a one-sided law (the
            # design's [mesh] law = "contact"), the one effective mesh for a two-sided one
            if design.mesh.law != ("linear" if law.two_sided else "contact"):
                design = dataclasses.replace(design, mesh=dataclasses.replace(
                    design.mesh, law="linear" if law.two_sided else "contact"))
        dm = design_mesh(design, load_torque=load_torque)
        if dm.pair_stiffness_calibrated and load_torque is None and law is None:
            import warnings

            torque = design.load.mean_torque
            note = next((n for n in dm.notes if n.startswith("pair stiffness")), "")
            warnings.warn(
                f"CreateHypoidGearMesh: {note}; the torque is the design's [load]"
                f" mean_torque_Nm = {torque:g} N m"
                + (" (the key is absent or 0)" if torque == 0.0 else "")
                + ": give loadTorque= for your operating load", MeshDesignNote, stacklevel=3)
        table = dm.table if table is None else table
        law = dm.law if law is None else law
        backlash = dm.backlash if backlash is None else backlash
    if table is None or law is None:
        raise DesignError("CreateHypoidGearMesh: a meshTable needs a law")
    b = 0.0 if backlash is None else float(backlash)
    if kinematics == "spinning" and isinstance(law, LoadedMeshLaw):  # the loaded teeth
        return LoadedMeshKernel(law, pinion=pinion, gear=gear, excitation=excitation)
    if kinematics == "spinning":
        return SpinningMeshKernel(table, law, pinion=pinion, gear=gear, backlash=b,
                                  excitation=excitation)
    i0 = int(np.argmin(np.abs(table.drive.roll)))
    return fixed_kernel(point=table.drive.point[i0], normal=table.drive.normal[i0],
                        pinion=pinion, gear=gear, offset=offset, law=law, backlash=b,
                        excitation=excitation)

