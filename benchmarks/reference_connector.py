"""Speed reference for the mesh connector benchmark: the linear mesh emulated with
Exudyn's built-in ``ObjectConnectorRigidBodySpringDamper``.

A spring-damper between the contact points on both bodies with its joint x axis along
n and only K_m, C_m on that axis; ε enters as ``offset[0] = −ε(t)``, set once per step
in a Python preStep function (it replaces any other preStep function of ``mbs``).  Valid
at zero mean speed only, and the C_m·ε̇ force is not represented, so its F_δ is not the
mesh law's: it serves as a speed reference and for the linearization check, never for
time-domain results.

    from reference_connector import build_reference_model
    model = build_reference_model(design, excitation=te, sensors=False)
"""

from __future__ import annotations

from typing import Any

import exudyn as exu
import numpy as np
from exudyn.itemInterface import MarkerBodyRigid, ObjectConnectorRigidBodySpringDamper

from hypoid_exu.design.spec import GearSetDesign
from hypoid_exu.mbs.connector import MeshConnectorHandles
from hypoid_exu.mbs.frames import GLOBAL_FROM_SF
from hypoid_exu.mbs.model import BodyHandles, ExudynModel, build_model
from hypoid_exu.mesh.excitation import TEExcitation
from hypoid_exu.mesh.force_law import LinearMeshLaw
from hypoid_exu.mesh.kernel import FixedMeshKernel
from hypoid_exu.mesh.vectors import MeshVectors

__all__ = ["KIND", "reference_mesh_connector", "build_reference_model"]

#: ``MeshConnectorHandles.kind`` (and ``ExudynModel.form``) of the reference
KIND = "builtin"


def reference_mesh_connector(mbs: Any, bodies: BodyHandles, kernel: FixedMeshKernel,
                             mv: MeshVectors,
                             excitation: TEExcitation | None) -> MeshConnectorHandles:
    """Add the spring-damper emulation of the mesh (a ``MeshBuilder`` of hypoid_exu.mbs)."""
    force_law = kernel.law
    assert isinstance(force_law, LinearMeshLaw)
    pos = GLOBAL_FROM_SF @ mv.mesh_point.position
    n = GLOBAL_FROM_SF @ mv.mesh_point.normal
    n = n / np.linalg.norm(n)
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e2 = np.cross(n, helper)
    e2 /= np.linalg.norm(e2)
    joint = np.column_stack([n, e2, np.cross(n, e2)])  # joint frame -> global, x = n
    markers = []
    for body, rotation, centroid in ((bodies.pinion_body, bodies.pinion_rotation,
                                      bodies.pinion_position),
                                     (bodies.gear_body, bodies.gear_rotation,
                                      bodies.gear_position)):
        contact_local = rotation.T @ (pos - centroid)
        markers.append(mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localHT=exu.HT(
            rotation=rotation.T @ joint, translation=contact_local))))
    k6 = np.zeros((6, 6))
    k6[0, 0] = force_law.stiffness
    d6 = np.zeros((6, 6))
    d6[0, 0] = force_law.damping
    obj = mbs.AddObject(ObjectConnectorRigidBodySpringDamper(
        markerNumbers=markers, stiffness=k6, damping=d6, useIntrinsicFormulation=False))

    def pre_step(mbs_: Any, t: float) -> bool:
        eps = 0.0 if excitation is None else float(excitation.value(t))
        mbs_.SetObjectParameter(obj, "offset", [-eps, 0.0, 0.0, 0.0, 0.0, 0.0])
        return True

    mbs.SetPreStepUserFunction(pre_step)
    return MeshConnectorHandles(object_number=obj,
                                node_numbers=(bodies.pinion_node, bodies.gear_node),
                                form=KIND, kernel=kernel, excitation=excitation,
                                keep_alive=[pre_step],
                                marker_numbers=tuple(markers))


def build_reference_model(design: GearSetDesign, *, excitation: TEExcitation,
                          sensors: bool = False) -> ExudynModel:
    """The Exudyn model of ``design`` with the reference connector as its mesh."""
    return build_model(design, excitation=excitation, sensors=sensors,
                       mesh_builder=reference_mesh_connector)
