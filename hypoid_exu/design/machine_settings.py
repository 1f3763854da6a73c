"""The machine and cutter settings that generate the tooth flanks (Table 1 of Cheng & Lim
2001): tables ``[gear_machine]``, ``[pinion_machine]`` and ``[pinion_machine_coast]``.

Units inside: m, rad.  The keys are listed in docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..units import MM
from .file_key import _key, _Spec
from .validators import angle, finite, positive

__all__ = ["GearMachineSettings", "PinionMachineSettings", "PinionCoastMachineSettings"]


@dataclass(frozen=True, kw_only=True)
class GearMachineSettings(_Spec):
    """Formate gear machine and cutter settings of Table 1, table ``[gear_machine]``.

    Attributes
    ----------
    machine_root_angle : float
        Machine root angle [rad] (``machine_root_angle_rad``).
    machine_center_to_back : float
        Machine center to back [m] (``machine_center_to_back_mm``).
    horizontal_setting, vertical_setting : float
        Cutter center horizontal and vertical settings [m] (``horizontal_setting_mm``,
        ``vertical_setting_mm``).
    blade_angle : float
        Cutter blade angle [rad] (``blade_angle_rad``).
    nominal_radius : float
        Cutter nominal radius [m] (``nominal_radius_mm``).
    point_width : float
        Cutter point width [m] (``point_width_mm``).
    """

    _section = "gear_machine"
    machine_root_angle: float = _key("machine_root_angle_rad", angle, file_unit="rad")
    machine_center_to_back: float = _key("machine_center_to_back_mm", finite, MM,
                                         file_unit="mm")
    horizontal_setting: float = _key("horizontal_setting_mm", finite, MM, file_unit="mm")
    vertical_setting: float = _key("vertical_setting_mm", finite, MM, file_unit="mm")
    blade_angle: float = _key("blade_angle_rad", angle, file_unit="rad")
    nominal_radius: float = _key("nominal_radius_mm", positive, MM, file_unit="mm")
    point_width: float = _key("point_width_mm", positive, MM, file_unit="mm")


@dataclass(frozen=True, kw_only=True)
class PinionMachineSettings(_Spec):
    """Generated pinion machine and cutter settings of Table 1, table ``[pinion_machine]``.

    Attributes
    ----------
    blade_angle : float
        Cutter blade angle [rad] (``blade_angle_rad``).
    machine_root_angle : float
        Machine root angle [rad] (``machine_root_angle_rad``).
    machine_center_to_back : float
        Machine center to back [m] (``machine_center_to_back_mm``).
    point_radius : float
        Cutter point radius [m] (``point_radius_mm``).
    basic_swivel_angle : float
        Basic swivel angle [rad] (``basic_swivel_angle_rad``).
    radial_setting : float
        Radial setting [m] (``radial_setting_mm``).
    basic_cradle_angle : float
        Basic cradle angle [rad] (``basic_cradle_angle_rad``).
    blank_offset : float
        Blank offset [m] (``blank_offset_mm``).
    sliding_base : float
        Sliding base [m] (``sliding_base_mm``).
    ratio_of_roll : float
        Ratio of roll [-] (``ratio_of_roll``).
    cutter_tilt : float
        Cutter tilt [rad] (``cutter_tilt_rad``, default 0; not in Table 1).
    """

    _section = "pinion_machine"
    blade_angle: float = _key("blade_angle_rad", angle, file_unit="rad")
    machine_root_angle: float = _key("machine_root_angle_rad", angle, file_unit="rad")
    machine_center_to_back: float = _key("machine_center_to_back_mm", finite, MM,
                                         file_unit="mm")
    point_radius: float = _key("point_radius_mm", positive, MM, file_unit="mm")
    basic_swivel_angle: float = _key("basic_swivel_angle_rad", angle, file_unit="rad")
    radial_setting: float = _key("radial_setting_mm", positive, MM, file_unit="mm")
    basic_cradle_angle: float = _key("basic_cradle_angle_rad", angle, file_unit="rad")
    blank_offset: float = _key("blank_offset_mm", finite, MM, file_unit="mm")
    sliding_base: float = _key("sliding_base_mm", finite, MM, file_unit="mm")
    ratio_of_roll: float = _key("ratio_of_roll", positive)
    cutter_tilt: float = _key("cutter_tilt_rad", angle, file_unit="rad", default=0.0)


@dataclass(frozen=True, kw_only=True)
class PinionCoastMachineSettings(PinionMachineSettings):
    """Settings of the pinion convex (coast) flank, table ``[pinion_machine_coast]``.

    The keys of ``[pinion_machine]``; optional.  Without them the coast flank is the
    exact conjugate of the gear's concave flank (docs/nonlinear.md).
    """

    _section = "pinion_machine_coast"
