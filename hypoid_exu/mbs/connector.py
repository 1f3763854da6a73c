"""The hypoid mesh connector: K_m b bᵀ, C_m b bᵀ and the TE excitation ε(t) in Exudyn.

The connector is an ``ObjectGenericODE2`` on the node coordinates of the pinion and gear
Rxyz nodes (docs/exudyn.md, model and coordinate mapping). Its constant stiffness and
damping matrices are the tangent of the mesh force law (:mod:`hypoid_exu.mesh.force_law`),
so the solver's Jacobian and Exudyn's linearization see them exactly; its
``forceUserFunction`` adds the rest of the law, −r(δ, δ̇, ε, ε̇) b, with
r = ``law.residual_force`` (K_m ε + C_m ε̇ for the linear law).  The user function exists
in two forms:

* ``"symbolic"`` — recorded once with ``exudyn.symbolic`` and evaluated in C++;
* ``"python"`` — a plain Python function (for users' own force laws).

:func:`CreateHypoidGearMesh` is also bound as ``mbs.CreateHypoidGearMesh`` through
Exudyn's plugin hook (``exudyn.misc.extensionRegistry``, exudyn ≥ 1.13).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from exudyn import symbolic as esym
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import ObjectGenericODE2

from ..errors import DesignError, SimulationError
from ..mesh.excitation import TEExcitation
from ..mesh.force_law import LinearMeshForceLaw

__all__ = [
    "CONNECTOR_KINDS",
    "MeshConnectorHandles",
    "CreateHypoidGearMesh",
    "create_hypoid_gear_mesh",
    "resolve_connector_kind",
]

#: user-function forms of the mesh connector ("auto": symbolic when ε(t) allows it)
CONNECTOR_KINDS = ("symbolic", "python", "auto")


@dataclass(frozen=True, kw_only=True)
class MeshConnectorHandles:
    """Indices and live objects of one mesh connector.

    Parameters
    ----------
    object_number : exudyn.ObjectIndex
        The connector object (an ``ObjectGenericODE2``).
    node_numbers : tuple
        Pinion and gear node indices.
    kind : str
        User-function form: "symbolic" or "python" (a custom ``MeshBuilder`` of
        :mod:`hypoid_exu.mbs.model` names its own).
    mesh_vector : numpy.ndarray
        b (12,) on the node coordinates, δ = b·q ([-] for displacements, [m] for angles).
    force_law : LinearMeshForceLaw
        The mesh force law (K_m [N/m], C_m [N s/m]).
    excitation : TEExcitation
        The TE ε(t) [m].
    keep_alive : list
        Symbolic user-function objects and Python closures that Exudyn references but
        does not own: they must live as long as ``mbs`` (docs/exudyn.md, pitfalls).
    marker_numbers : tuple
        Markers the connector added (none for the ``ObjectGenericODE2`` on nodes).
    """

    object_number: Any
    node_numbers: tuple[Any, Any]
    kind: str
    mesh_vector: np.ndarray
    force_law: LinearMeshForceLaw
    excitation: TEExcitation
    keep_alive: list[Any] = field(default_factory=list, repr=False)
    marker_numbers: tuple[Any, ...] = ()


def resolve_connector_kind(kind: str, excitation: TEExcitation) -> str:
    """The user-function form to build: "auto" picks symbolic when ε(t) can be recorded.

    Parameters
    ----------
    kind : str
        One of :data:`CONNECTOR_KINDS`.
    excitation : TEExcitation
        The TE ε(t) [m].

    Returns
    -------
    str
        "symbolic" or "python".
    """
    if kind not in CONNECTOR_KINDS:
        raise DesignError(f"mesh connector: kind={kind!r}, expected one of"
                          f" {', '.join(CONNECTOR_KINDS)}")
    if kind == "auto":
        return "symbolic" if excitation.symbolic else "python"
    if kind == "symbolic" and not excitation.symbolic:
        raise DesignError(f"mesh connector: {type(excitation).__name__} has no symbolic form;"
                          " use kind='python' (or 'auto')")
    return kind


def _force_function(b: np.ndarray, law: LinearMeshForceLaw, excitation: TEExcitation,
                    xp: Any):
    """forceUserFunction(mbs, t, itemNumber, q, q_t) -> 12 generalised forces.

    Written once for both forms: ``xp`` is numpy (Python UF) or exudyn.symbolic (recorded).
    """
    nb = [-float(x) for x in b]
    if xp is np:
        nb_arr = np.asarray(nb)

        def uf_mesh_python(mbs, t, itemNumber, q, q_t):  # noqa: N803 (Exudyn signature)
            return nb_arr * law.excitation_residual(excitation, t, np)

        return uf_mesh_python

    def uf_mesh_symbolic(mbs, t, itemNumber, q, q_t):  # noqa: N803
        # one expression per component with b_i folded into the law's coefficients, so
        # each component is a single sine per harmonic.  (esym.Vector * Real would
        # share one expression but crashes exudyn 1.13.6 for vectors longer than 7.)
        return [law.excitation_residual(excitation, t, xp, scale=bi) for bi in nb]

    return uf_mesh_symbolic


def create_hypoid_gear_mesh(mbs: Any, *, pinion_node: Any, gear_node: Any,
                            mesh_vector: Any, force_law: LinearMeshForceLaw,
                            excitation: TEExcitation, kind: str = "auto",
                            name: str = "hypoidMesh") -> MeshConnectorHandles:
    """Add the mesh connector between two Rxyz rigid-body nodes.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to.
    pinion_node, gear_node : exudyn.NodeIndex
        The two 6-coordinate rigid-body nodes (Rxyz).
    mesh_vector : array_like
        b (12,) with δ = b·[q_pinion, q_gear] on the node coordinates ([-] for
        displacements, [m] for angles); see :func:`hypoid_exu.mbs.frames.mesh_vector_model`.
    force_law : LinearMeshForceLaw
        The mesh force law: tangent K_m [N/m], C_m [N s/m] and residual [N].
    excitation : TEExcitation
        The TE ε(t) [m].
    kind : str
        "symbolic" (C++), "python" or "auto".
    name : str
        Object name.

    Returns
    -------
    MeshConnectorHandles
        The object index, the user-function form and the objects to keep alive.
    """
    b = np.asarray(mesh_vector, dtype=float).ravel()
    if b.shape != (12,) or not np.all(np.isfinite(b)):
        raise DesignError(f"mesh connector: mesh_vector has shape {b.shape}, expected 12 finite"
                          " values")
    kind = resolve_connector_kind(kind, excitation)
    bb = np.outer(b, b)
    keep: list[Any] = []
    if kind == "python":
        uf = _force_function(b, force_law, excitation, np)
    else:
        py_function = _force_function(b, force_law, excitation, esym)
        # the recorded expression references the constant esym.Vector held by the closure:
        # keep the closure (and so the vector) alive with the handles, or Exudyn crashes
        keep.append(py_function)
        try:
            uf = CreateSymbolicUserFunction(mbs, py_function, "forceUserFunction",
                                            itemTypeName="ObjectGenericODE2")
        except (TypeError, ValueError, RuntimeError) as exc:
            raise SimulationError(f"mesh connector: recording the symbolic user function failed"
                                  f" ({exc}); use kind='python'") from None
    keep.append(uf)
    obj = mbs.AddObject(ObjectGenericODE2(
        name=name,
        nodeNumbers=[pinion_node, gear_node],
        massMatrix=np.zeros((12, 12)),
        stiffnessMatrix=force_law.tangent_stiffness * bb,
        dampingMatrix=force_law.tangent_damping * bb,
        forceVector=np.zeros(12),
        forceUserFunction=uf,
    ))
    return MeshConnectorHandles(object_number=obj, node_numbers=(pinion_node, gear_node),
                                kind=kind, mesh_vector=b, force_law=force_law,
                                excitation=excitation, keep_alive=keep)


def CreateHypoidGearMesh(mbs: Any, pinionNode: Any, gearNode: Any, meshVector: Any,  # noqa: N802,N803
                         stiffness: float, damping: float = 0.0,
                         excitation: TEExcitation | None = None,
                         userFunction: str = "auto",  # noqa: N803
                         name: str = "hypoidMesh") -> MeshConnectorHandles:
    """Exudyn-style builder of the hypoid mesh connector (also ``mbs.CreateHypoidGearMesh``).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system where the connector is created.
    pinionNode : exudyn.NodeIndex
        The pinion's 6-coordinate rigid-body node (Rxyz).
    gearNode : exudyn.NodeIndex
        The gear's node.
    meshVector : array_like
        12 values b with δ = b·[q_pinion, q_gear] on the node coordinates [-, m].
    stiffness : float
        Mesh stiffness K_m [N/m].
    damping : float
        Mesh damping C_m [N s/m].
    excitation : TEExcitation, optional
        TE ε(t) [m] (``hypoid_exu.mesh.excitation.HarmonicTE`` ...); None: ε = 0.
    userFunction : str
        "symbolic" (C++), "python" or "auto".
    name : str
        Object name.

    Returns
    -------
    MeshConnectorHandles
        The object index, the user-function form and the live user-function objects.

    Examples
    --------
    >>> import hypoid_exu.mbs  # binds mbs.CreateHypoidGearMesh
    >>> h = mbs.CreateHypoidGearMesh(pinionNode=nP, gearNode=nG, meshVector=b,
    ...                             stiffness=6e8, damping=2.7e3,
    ...                             excitation=HarmonicTE(frequencies_hz=(800.,),
    ...                                                   amplitudes_m=(1e-6,)))
    """
    if excitation is None:
        from ..mesh.excitation import UserTE

        excitation = UserTE(function=lambda t, xp: 0.0 * t, max_frequency_hz=1.0,
                            rate_function=lambda t, xp: 0.0 * t, symbolic=True)
    return create_hypoid_gear_mesh(
        mbs, pinion_node=pinionNode, gear_node=gearNode, mesh_vector=meshVector,
        force_law=LinearMeshForceLaw(stiffness=float(stiffness), damping=float(damping)),
        excitation=excitation, kind=userFunction, name=name)
