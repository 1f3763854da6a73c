"""Stage 1: geometry — pitch cones, the Formate gear and the generated pinion surfaces."""

from .pitch_cone import (
    PITCH_CONE_PRESSURE_ANGLE,
    PitchCone,
    pitch_cone,
    pitch_cone_from_design,
    pitch_cone_mesh_point,
    pitch_cone_normal,
)

__all__ = [
    "PITCH_CONE_PRESSURE_ANGLE",
    "PitchCone",
    "pitch_cone",
    "pitch_cone_from_design",
    "pitch_cone_mesh_point",
    "pitch_cone_normal",
]
