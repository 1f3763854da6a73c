"""``CreateHypoidGearMesh``: the Exudyn-style builder of the hypoid mesh and its argument
checks (also bound as ``mbs.CreateHypoidGearMesh`` through Exudyn's plugin hook).

Every argument is checked here, before anything is added to ``mbs``, with one line that
names it; the kernel comes from :func:`hypoid_exu.mesh.design_kernel.kernel_for` and the
Exudyn items from :func:`hypoid_exu.mbs.connector.create_hypoid_gear_mesh`.
"""

from __future__ import annotations

from typing import Any

import exudyn as exu
import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..mesh.design_kernel import kernel_for
from ..mesh.excitation import TEExcitation
from ..mesh.force_law import ContactLaw, LinearMeshLaw, MeshForceLaw
from ..mesh.forms import check_form, no_symbolic_form, resolve_form
from ..mesh.table import MeshTable
from .connector import KINEMATICS, create_hypoid_gear_mesh, node_body_coordinates
from .frames import GLOBAL_FROM_SF

__all__ = ["CreateHypoidGearMesh", "MAX_BACKLASH", "STIFFNESS_RANGE"]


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


def _check_law_stiffness(law: MeshForceLaw) -> None:
    """A shipped law's stiffness in the plausible range of :data:`STIFFNESS_RANGE` [N/m]."""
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
        form: str = "auto", userFunction: str | None = None,  # noqa: N803
        globalFromSf: Any = None,  # noqa: N803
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
            (``hypoid_exu.mesh.mesh_of_design``).
        meshTable: the tooth-pair paths (``hypoid_exu.mesh.table.MeshTable``).
        law: force of one pair (``LinearMeshLaw``, ``ContactLaw`` or your own object with
            ``force``, ``tangent`` and ``two_sided``).  With a design, a one-sided law gets
            the design's tooth-pair paths (as ``[mesh] law = "contact"``: the TCA paths of
            a ``source = "tca"`` design), a two-sided law its one effective mesh.
        backlash: normal backlash [m] (coast flank), at most 1 mm.
        excitation: TE ε(t) [m] in time (``hypoid_exu.mesh.excitation.HarmonicTE`` ...).
        kinematics: "spinning" (the mesh follows the teeth, any speed) or "fixed" (the
            paper's time-invariant mesh at the mean point, small motions only).
        form: the user-function form, "auto", "python" or "symbolic" (linear fixed mesh
            only).
        userFunction: the former name of ``form``, refused with a message naming it
            (Exudyn's ``*UserFunction`` arguments take functions, this takes a string).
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
    if userFunction is not None:
        raise DesignError(f"{where}: userFunction={userFunction!r} is now form={userFunction!r}"
                          " ('auto', 'python' or 'symbolic': the user-function form; Exudyn's"
                          " *UserFunction arguments take functions)")
    check_form(form, argument="form", caller=where)
    if kinematics == "spinning" and form == "symbolic":  # before the mesh table
        raise DesignError(no_symbolic_form("form", where))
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
    kernel = kernel_for(design=design, table=meshTable, law=law, backlash=backlash,
                         excitation=excitation, kinematics=kinematics, offset=offset,
                         pinion=bodies["pinion"], gear=bodies["gear"],
                         load_torque=loadTorque)
    _check_law_stiffness(kernel.law)
    built = resolve_form(form, kernel, excitation, argument="form", caller=where)
    handles = create_hypoid_gear_mesh(mbs, pinion_node=pinion_node, gear_node=gear_node,
                                      kernel=kernel, excitation=excitation, form=built,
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
