"""hypoid_exu: hypoid gear transmission vibration from manufacturing data.

Implements Cheng & Lim, "Vibration analysis of hypoid transmissions applying an exact
geometry-based gear mesh theory", J. Sound Vib. 240(3) (2001) 519-543, with a linear
14-DOF modal module and an Exudyn multibody model.  Stages (one sub-package each):
design -> geometry -> tca -> mesh -> linear / mbs -> post -> studies -> plotting, report, cli.
"""

from .design import (
    DEFAULT_PRESET,
    GearSetDesign,
    load_design,
    load_preset,
    preset_names,
)
from .errors import ContactError, ConvergenceError, DesignError, HypoidExuError, SimulationError
from .linear import (
    FRFResult,
    LinearSystem,
    ModalResult,
    build_linear_system,
    dynamic_compliance,
    frequency_response,
    modal_analysis,
    transfer_matrices,
)
from .mesh import MeshPoint, MeshVectors, mesh_vectors, resolve_mesh_point

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_PRESET",
    "ContactError",
    "ConvergenceError",
    "DesignError",
    "FRFResult",
    "GearSetDesign",
    "HypoidExuError",
    "LinearSystem",
    "MeshPoint",
    "MeshVectors",
    "ModalResult",
    "SimulationError",
    "build_linear_system",
    "dynamic_compliance",
    "frequency_response",
    "load_design",
    "load_preset",
    "mesh_vectors",
    "modal_analysis",
    "preset_names",
    "resolve_mesh_point",
    "transfer_matrices",
]
