"""Stage 3: mesh coupling — mesh vectors h (eqs 12-14), the effective mesh point, the
mesh force law and the transmission-error excitation."""

from .excitation import (
    HarmonicTE,
    SampledTE,
    TEExcitation,
    UserTE,
    multisine_lines,
    multisine_te,
    sampled_on_grid,
)
from .force_law import LinearMeshForceLaw
from .resolve import resolve_mesh_point
from .vectors import (
    GEAR_FRAMES,
    MeshPoint,
    MeshVectors,
    gear_frame,
    mesh_vectors,
    mirrored_coast_normal,
    simple_mesh_normal,
)

__all__ = [
    "GEAR_FRAMES",
    "HarmonicTE",
    "LinearMeshForceLaw",
    "SampledTE",
    "TEExcitation",
    "UserTE",
    "multisine_lines",
    "multisine_te",
    "sampled_on_grid",
    "MeshPoint",
    "MeshVectors",
    "gear_frame",
    "mesh_vectors",
    "mirrored_coast_normal",
    "resolve_mesh_point",
    "simple_mesh_normal",
]
