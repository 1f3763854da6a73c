"""The Exudyn model of the hypoid transmission (the only sub-package importing exudyn).

Importing it binds ``mbs.CreateHypoidGearMesh`` through Exudyn's plugin hook
(``exudyn.misc.extensionRegistry``, exudyn >= 1.13); the plain functions
:func:`CreateHypoidGearMesh`, :func:`create_hypoid_gear_mesh` and
:func:`create_hypoid_transmission` work without it.
"""

from __future__ import annotations

import exudyn

from .connector import (
    FORMS,
    KINEMATICS,
    MeshConnectorHandles,
    create_hypoid_gear_mesh,
    fixed_kernel,
    node_body_coordinates,
)
from .frames import MODEL_COORDINATE_LABELS, mesh_vector_model, paper_from_model_matrix
from .gear_mesh import CreateHypoidGearMesh
from .governor import GovernorState, SpeedGovernor, SpeedRamp, add_speed_governor
from .linearization import LinearizedModel, linearize
from .model import (
    BodyHandles,
    ExudynModel,
    MeshBuilder,
    OperatingPoint,
    SensorHandles,
    TransmissionHandles,
    build_model,
    create_hypoid_transmission,
    quasi_static_state,
)
from .simulation import TimeResponse, simulate

__all__ = [
    "BodyHandles",
    "GovernorState",
    "SpeedGovernor",
    "add_speed_governor",
    "SpeedRamp",
    "FORMS",
    "KINEMATICS",
    "OperatingPoint",
    "CreateHypoidGearMesh",
    "ExudynModel",
    "LinearizedModel",
    "MeshBuilder",
    "MODEL_COORDINATE_LABELS",
    "MeshConnectorHandles",
    "SensorHandles",
    "TimeResponse",
    "TransmissionHandles",
    "build_model",
    "create_hypoid_gear_mesh",
    "create_hypoid_transmission",
    "fixed_kernel",
    "linearize",
    "node_body_coordinates",
    "quasi_static_state",
    "mesh_vector_model",
    "paper_from_model_matrix",
    "simulate",
    "PLUGIN_BOUND",
]


def _install_plugin() -> bool:
    """Bind mbs.CreateHypoidGearMesh; False on exudyn < 1.13 (plain function only)."""
    try:
        from exudyn.misc.extensionRegistry import extends, install
    except ImportError:  # pragma: no cover - exudyn < 1.13
        return False
    if hasattr(exudyn.MainSystem, "CreateHypoidGearMesh"):
        return True

    @extends(exudyn.MainSystem, name="CreateHypoidGearMesh")
    def _MainSystemCreateHypoidGearMesh(mbs, **kwargs):  # noqa: N802
        return CreateHypoidGearMesh(mbs, **kwargs)

    _MainSystemCreateHypoidGearMesh.__doc__ = CreateHypoidGearMesh.__doc__
    install()
    return True


#: True when ``mbs.CreateHypoidGearMesh`` is available
PLUGIN_BOUND: bool = _install_plugin()
