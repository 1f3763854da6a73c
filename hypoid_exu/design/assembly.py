"""The assembly (mounting) errors of a design, table ``[assembly]``.

Units inside: m, rad.  The keys are listed in docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..units import DEG, MM
from .file_key import _key, _Spec, file_keys
from .validators import assembly_error_deg, assembly_error_mm

__all__ = ["AssemblySpec"]


@dataclass(frozen=True, kw_only=True)
class AssemblySpec(_Spec):
    """Assembly (mounting) errors, table ``[assembly]``; every key optional, default 0.

    In S_f (docs/tca.md, "Assembly errors"); positive ΔP and ΔG move a member out of
    mesh, as in Gleason's V-H practice.

    Attributes
    ----------
    offset_error : float
        ΔE [m] (``offset_error_mm``): the gear axis at z_f = E + ΔE.
    pinion_axial_error : float
        ΔP [m] (``pinion_axial_error_mm``): the pinion moved along its axis, +y_f (away
        from the crossing point, out of mesh).
    gear_axial_error : float
        ΔG [m] (``gear_axial_error_mm``): the gear moved along its axis, out of mesh
        (−x_f, toward the gear's back).
    shaft_angle_error : float
        ΔΣ [rad] (``shaft_angle_error_deg``): the gear axis turned about +z_f through
        the gear crossing point.
    """

    _section = "assembly"
    offset_error: float = _key("offset_error_mm", assembly_error_mm, MM, file_unit="mm",
                               default=0.0)
    pinion_axial_error: float = _key("pinion_axial_error_mm", assembly_error_mm, MM,
                                     file_unit="mm", default=0.0)
    gear_axial_error: float = _key("gear_axial_error_mm", assembly_error_mm, MM,
                                   file_unit="mm", default=0.0)
    shaft_angle_error: float = _key("shaft_angle_error_deg", assembly_error_deg, DEG,
                                    file_unit="deg", default=0.0)

    @property
    def is_zero(self) -> bool:
        """True if every error is 0 (the nominal assembly, bit for bit)."""
        return (self.offset_error == 0.0 and self.pinion_axial_error == 0.0
                and self.gear_axial_error == 0.0 and self.shaft_angle_error == 0.0)

    def nonzero_keys(self) -> list[str]:
        """The design-file keys of the errors that are not 0, with their values."""
        return [f"{key.name} = {key.in_file_units(getattr(self, f.name))!r}"
                for f, key in file_keys(self).values() if getattr(self, f.name) != 0.0]
