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
from .errors import (
    ContactError,
    ConvergenceError,
    DesignError,
    HypoidExuError,
    OutputError,
    SimulationError,
)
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

#: stages imported on first use: ``hypoid_exu.tca``, ``.geometry``, ``.post``, ``.studies``
#: and ``.mbs`` (the only one that imports exudyn) stay out of the numeric core's import
_LAZY_STAGES = ("geometry", "tca", "mbs", "post", "studies")
#: names re-exported from the lazily imported stages
_LAZY_NAMES = {
    "pitch_cone_from_design": "geometry",
    "run_tca": "tca",
    "tca_mesh_point": "tca",
    "build_model": "mbs",
    "simulate": "mbs",
    "linearize": "mbs",
    "OperatingPoint": "mbs",
    "spiral_angle_study": "studies",
    "drive_coast_study": "studies",
    "run_spinning": "studies.spinning",
    "run_harmonic": "studies.harmonic",
    "design_mesh": "mesh",
}


def __getattr__(name: str):
    import importlib

    if name in _LAZY_STAGES:
        return importlib.import_module(f".{name}", __name__)
    if name in _LAZY_NAMES:
        return getattr(importlib.import_module(f".{_LAZY_NAMES[name]}", __name__), name)
    raise AttributeError(f"module 'hypoid_exu' has no attribute {name!r}")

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
    "OutputError",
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
