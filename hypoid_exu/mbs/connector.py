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
  either recorded as ``exudyn.symbolic`` expressions (C++, ``form="symbolic"``) or as one
  Python user function (``form="python"``); the form is chosen in
  :mod:`hypoid_exu.mesh.forms`.

Why the geometric mesh has no symbolic form: in exudyn 1.13.6 a symbolic user function
of an ``ObjectGenericODE2`` receives its coordinates in a symbolic vector whose storage
holds 7 numbers; the connector's 12 coordinates overrun it (reproduced: invalid writes
under valgrind, aborts when the vector is read).  The TE loads of the linear mesh read no
coordinates and are safe (docs/exudyn.md, pitfalls).

:func:`~hypoid_exu.mbs.gear_mesh.CreateHypoidGearMesh` (its own module, with its argument
checks) is also bound as ``mbs.CreateHypoidGearMesh`` through Exudyn's plugin hook
(``exudyn.misc.extensionRegistry``, exudyn >= 1.13).  The kernel factories are in
``mesh/`` (:mod:`~hypoid_exu.mesh.fixed_kernel`, :mod:`~hypoid_exu.mesh.design_kernel`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal, get_args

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

from ..errors import DesignError, SimulationError
from ..mesh.coordinates import BodyCoordinates, body_coordinates
from ..mesh.design_kernel import MeshDesignNote
from ..mesh.excitation import TEExcitation
from ..mesh.fixed_kernel import FixedMeshKernel, fixed_kernel
from ..mesh.force_law import LinearMeshLaw
from ..mesh.forms import FORMS, is_linear_fixed, resolve_form, symbolic_form_unavailable
from ..mesh.kernel import SpinningMeshKernel
from ..mesh.kernel_base import MeshKernel
from .frames import GLOBAL_FROM_SF

# FORMS, MeshDesignNote, fixed_kernel and symbolic_form_unavailable live in mesh/ and
# stay importable from here
__all__ = [
    "FORMS",
    "KINEMATICS",
    "Kinematics",
    "JACOBIAN_UPDATES",
    "MeshConnectorHandles",
    "MeshDesignNote",
    "create_hypoid_gear_mesh",
    "fixed_kernel",
    "node_body_coordinates",
    "symbolic_form_unavailable",
]

#: "spinning": the mesh follows the teeth; "fixed": the paper's time-invariant mesh
Kinematics = Literal["spinning", "fixed"]
KINEMATICS: tuple[str, ...] = get_args(Kinematics)
#: when the kernel adapter's Jacobian is renewed: as modified Newton decides, or also
#: after every change of the contact state
JACOBIAN_UPDATES = ("solver", "contact")


@dataclass(frozen=True, kw_only=True)
class MeshConnectorHandles:
    """Indices and live objects of one mesh connector.

    Parameters
    ----------
    object_number : exudyn.ObjectIndex
        The ``ObjectGenericODE2``.
    node_numbers : tuple
        Pinion and gear node indices.
    form : str
        The user-function form built: "symbolic" or "python" (a custom ``MeshBuilder``
        may name its own; :data:`~hypoid_exu.mesh.forms.FORMS`).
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
    form_reason : str
        Why the form "auto" became "python" (:func:`symbolic_form_unavailable`), else "".
    """

    object_number: Any
    node_numbers: tuple[Any, Any]
    form: str
    kernel: MeshKernel
    excitation: TEExcitation | None = None
    mesh_vector: NDArray[np.float64] | None = None
    load_numbers: tuple[Any, ...] = ()
    sensor_number: Any = None
    keep_alive: list[Any] = field(default_factory=list, repr=False)
    marker_numbers: tuple[Any, ...] = ()
    form_reason: str = ""

    @property
    def kinematics(self) -> str:
        """"spinning" or "fixed"."""
        return "spinning" if isinstance(self.kernel, SpinningMeshKernel) else "fixed"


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


def _linear_fixed_object(mbs: Any, nodes: list[Any], kernel: FixedMeshKernel, form: str,
                         excitation: TEExcitation | None, name: str, keep: list[Any]
                         ) -> tuple[Any, tuple[Any, ...], tuple[Any, ...], NDArray]:
    """K_m bbᵀ, C_m bbᵀ in the object; ε(t) as loads (symbolic) or one Python UF."""
    law = kernel.law
    assert isinstance(law, LinearMeshLaw)
    b = -np.asarray(kernel.gradients[0], float)  # c = −(b·q + ε): ∇c = −b
    bb = np.outer(b, b)
    uf: Any = 0
    if excitation is not None and form == "python":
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
    if excitation is not None and form == "symbolic":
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
                                      " use form='python'") from None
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
                            form: str = "auto", name: str = "hypoidMesh",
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
    form : str
        "symbolic", "python" or "auto" (:func:`hypoid_exu.mesh.forms.resolve_form`).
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
    built = resolve_form(form, kernel, excitation)
    if jacobian_update not in JACOBIAN_UPDATES:
        raise DesignError(f"hypoid mesh: jacobianUpdate={jacobian_update!r}, expected one of"
                          f" {', '.join(JACOBIAN_UPDATES)}")
    nodes = [pinion_node, gear_node]
    keep: list[Any] = []
    b: NDArray[np.float64] | None = None
    markers: tuple[Any, ...] = ()
    loads: tuple[Any, ...] = ()
    if is_linear_fixed(kernel):
        assert isinstance(kernel, FixedMeshKernel)
        obj, markers, loads, b = _linear_fixed_object(mbs, nodes, kernel, built, excitation,
                                                      name, keep)
    else:
        o = np.zeros(3) if origin is None else np.asarray(origin, float)
        vis = _drawing(kernel, nodes, np.asarray(global_from_sf, float), o, keep) \
            if drawing else None
        obj = _kernel_object(mbs, nodes, kernel, name, keep, vis, jacobian_update)
    sensor_number = _state_sensor(mbs, nodes, kernel, keep, sensor_file) if sensor else None
    reason = (symbolic_form_unavailable(kernel, excitation) or ""
              if form == "auto" and built == "python" else "")
    return MeshConnectorHandles(object_number=obj, node_numbers=(pinion_node, gear_node),
                                form=built, kernel=kernel, excitation=excitation,
                                mesh_vector=b, load_numbers=loads, sensor_number=sensor_number,
                                keep_alive=keep, marker_numbers=markers, form_reason=reason)


