"""Stage 3: mesh coupling — mesh vectors h (eqs 12-14), the effective mesh point."""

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
    "MeshPoint",
    "MeshVectors",
    "gear_frame",
    "mesh_vectors",
    "mirrored_coast_normal",
    "resolve_mesh_point",
    "simple_mesh_normal",
]
