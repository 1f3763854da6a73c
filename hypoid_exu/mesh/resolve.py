"""Where the effective mesh point comes from: explicit, TCA or pitch cone ([mesh] source)."""

from __future__ import annotations

from ..design.spec import GearSetDesign
from ..errors import DesignError
from .vectors import MeshPoint, simple_mesh_normal

__all__ = ["resolve_mesh_point"]


def resolve_mesh_point(design: GearSetDesign, *, simple: bool = False) -> MeshPoint:
    """The effective mesh point and normal in S_f that the dynamic model uses.

    ``source = "explicit"`` takes ``point_mm``/``normal``; ``"tca"`` runs the tooth contact
    analysis on the machine settings (mean contact point and normal); ``"pitch_cone"`` the
    pitch-cone synthesis from the blank data.  With ``simple=True`` the normal is replaced
    by the earlier simple model's (0, 0, ∓1) (drive/coast), at the same point.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    simple : bool
        Replace the normal by the simple model's.

    Returns
    -------
    MeshPoint
        Position [m] and unit normal in S_f.
    """
    source = design.mesh.source
    if source == "explicit":
        if design.mesh.point is None or design.mesh.normal is None:
            raise DesignError('[mesh] source = "explicit": expected point_mm and normal')
        point = MeshPoint.from_values(design.mesh.point, design.mesh.normal)
    elif source == "tca":
        from ..tca import tca_mesh_point  # lazy: the TCA stage is heavier

        point = tca_mesh_point(design)
    else:
        from ..geometry import pitch_cone_mesh_point

        point = pitch_cone_mesh_point(design)
    if simple:
        point = MeshPoint.from_values(point.position, simple_mesh_normal(design.mesh.side))
    return point
