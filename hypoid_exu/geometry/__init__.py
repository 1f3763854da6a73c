"""Stage 1: geometry — frames, pitch cones, the Formate gear and the generated pinion
surfaces, and the effective mesh point type."""

from .cone_geometry import PITCH_CONE_PRESSURE_ANGLE, PitchCone, pitch_cone_normal
from .mesh_point import MeshPoint
from .pitch_point import (
    pitch_cone,
    pitch_cone_from_blank,
    pitch_cone_from_design,
    pitch_cone_mesh_point,
)
from .surfaces import ToothSurfaces, conjugate_tooth_surfaces, tooth_surfaces

__all__ = [
    "PITCH_CONE_PRESSURE_ANGLE",
    "MeshPoint",
    "PitchCone",
    "ToothSurfaces",
    "conjugate_tooth_surfaces",
    "pitch_cone",
    "pitch_cone_from_blank",
    "pitch_cone_from_design",
    "pitch_cone_mesh_point",
    "pitch_cone_normal",
    "tooth_surfaces",
]
