"""hypoid_exu: hypoid gear transmission vibration from manufacturing data.

Implements Cheng & Lim, "Vibration analysis of hypoid transmissions applying an exact
geometry-based gear mesh theory", J. Sound Vib. 240(3) (2001) 519-543, with a linear
14-DOF modal module and an Exudyn multibody model.  Stages (one sub-package each):
design -> geometry -> tca -> ltca -> mesh -> response -> linear / mbs -> planning -> post ->
studies -> plotting, report, cli; every result saves, loads and plots itself (:mod:`.results`).
"""

from typing import TYPE_CHECKING

from .errors import (
    ClusterError,
    ContactError,
    ConvergenceError,
    DesignError,
    HypoidExuError,
    MissingTablesError,
    OutputError,
    SimulationError,
)

if TYPE_CHECKING:  # the names below are imported on first use (see _LAZY_NAMES)
    from .design import (
        DEFAULT_PRESET,
        GearSetDesign,
        GeometryDesign,
        load_design,
        load_geometry,
        load_preset,
        preset_names,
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

#: every stage is imported on first use: ``import hypoid_exu`` (and the command line's
#: start, which Ctrl-C may then interrupt cleanly) loads no numpy, scipy or exudyn;
#: ``.mbs`` is the only stage that imports exudyn
_LAZY_STAGES = ("design", "geometry", "tca", "ltca", "mesh", "response", "linear", "mbs",
                "planning", "post", "studies")
#: names re-exported from the lazily imported stages
_LAZY_NAMES = {
    "DEFAULT_PRESET": "design",
    "GearSetDesign": "design",
    "GeometryDesign": "design",
    "load_design": "design",
    "load_geometry": "design",
    "load_preset": "design",
    "preset_names": "design",
    "FRFResult": "linear",
    "LinearSystem": "linear",
    "ModalResult": "linear",
    "build_linear_system": "linear",
    "dynamic_compliance": "linear",
    "frequency_response": "linear",
    "modal_analysis": "linear",
    "transfer_matrices": "linear",
    "MeshPoint": "mesh",
    "MeshVectors": "mesh",
    "mesh_vectors": "mesh",
    "resolve_mesh_point": "mesh",
    "pitch_cone_from_design": "geometry",
    "run_tca": "tca",
    "tca_mesh_point": "tca",
    "build_model": "mbs",
    "simulate": "mbs",
    "linearize": "mbs",
    "OperatingPoint": "mbs",
    "run_study": "studies",
    "parametric_trends": "studies",
    "run_spinning": "studies.spinning",
    "run_harmonic": "studies.harmonic",
    "campbell": "studies.campbell_diagram",
    "design_mesh": "mesh",
}


def _study_runner(name: str):
    """The runner of a registered study by its function name (``spiral_angle_study``), or
    None: every study of :data:`hypoid_exu.studies.registry.STUDIES` is public here."""
    if not name.endswith("_study"):
        return None
    from .studies.registry import STUDIES

    return next((e.runner for e in STUDIES.values() if e.runner.__name__ == name), None)


def __getattr__(name: str):
    import importlib

    if name in _LAZY_STAGES:
        return importlib.import_module(f".{name}", __name__)
    if name in _LAZY_NAMES:
        return getattr(importlib.import_module(f".{_LAZY_NAMES[name]}", __name__), name)
    runner = _study_runner(name)
    if runner is not None:
        return runner
    raise AttributeError(f"module 'hypoid_exu' has no attribute {name!r}")

__all__ = [
    "DEFAULT_PRESET",
    "ClusterError",
    "ContactError",
    "ConvergenceError",
    "DesignError",
    "FRFResult",
    "GearSetDesign",
    "GeometryDesign",
    "HypoidExuError",
    "LinearSystem",
    "MissingTablesError",
    "MeshPoint",
    "MeshVectors",
    "ModalResult",
    "OutputError",
    "SimulationError",
    "build_linear_system",
    "dynamic_compliance",
    "frequency_response",
    "load_design",
    "load_geometry",
    "load_preset",
    "mesh_vectors",
    "modal_analysis",
    "preset_names",
    "resolve_mesh_point",
    "transfer_matrices",
]
