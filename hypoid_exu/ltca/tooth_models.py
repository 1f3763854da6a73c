"""The tooth models by name, and the cached compliance of one member of a design.

The table is a module of its own: the models (:mod:`.tooth_fe`, :mod:`.tooth_plate`)
take their base class from :mod:`.tooth`, and this module imports all three.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

from ..design.spec import GearMachineSettings, GearSetBlank, GeometryDesign, PinionMachineSettings
from ..errors import DesignError
from ..geometry.surfaces import SIDES, pinion_settings_of_side
from .tooth import _CACHE_SIZE, MEMBERS, ToothCompliance
from .tooth_fe import fe_tooth_compliance
from .tooth_plate import plate_tooth_compliance

__all__ = ["TOOTH_MODELS", "tooth_compliance"]


_Builder = Callable[[GearSetBlank, GearMachineSettings, PinionMachineSettings, str, str],
                    ToothCompliance]


def _plate(gearset: GearSetBlank, gear_machine: GearMachineSettings,
           pinion_machine: PinionMachineSettings, member: str, side: str) -> ToothCompliance:
    return plate_tooth_compliance(gearset, gear_machine, pinion_machine, member, side)


def _fe(gearset: GearSetBlank, gear_machine: GearMachineSettings,
        pinion_machine: PinionMachineSettings, member: str, side: str) -> ToothCompliance:
    return fe_tooth_compliance(gearset, gear_machine, pinion_machine, member, side)


#: the tooth models by name: builder(gearset, gear_machine, pinion_machine, member, side)
TOOTH_MODELS: dict[str, _Builder] = {"fe": _fe, "plate": _plate}


@functools.lru_cache(maxsize=_CACHE_SIZE)
def _cached(gearset: GearSetBlank, gear_machine: GearMachineSettings,
            pinion_machine: PinionMachineSettings, member: str, model: str, side: str
            ) -> ToothCompliance:
    return TOOTH_MODELS[model](gearset, gear_machine, pinion_machine, member, side)


def tooth_compliance(design: GeometryDesign, member: str, *, model: str = "fe",
                     side: str = "drive") -> ToothCompliance:
    """The tooth compliance model of one member of a design (built once, cached).

    Parameters
    ----------
    design : GeometryDesign
        Needs ``[gearset]``, ``[gear_machine]`` and the pinion settings of ``side``
        (``[pinion_machine]`` for drive, ``[pinion_machine_coast]`` for coast): the
        pinion tooth is placed in the gear slot at the TCA mean position.
    member : {"pinion", "gear"}
        Which member's tooth.
    model : {"fe", "plate"}
        The finite-element tooth or the approximate plate model.
    side : {"drive", "coast"}
        The loaded flank pair.

    Returns
    -------
    ToothCompliance
        Its :meth:`~ToothCompliance.matrix` gives the influence coefficients [m/N].

    Raises
    ------
    DesignError
        If the member, model or side is unknown or a table is missing.
    """
    if member not in MEMBERS:
        raise DesignError(f"tooth_compliance: member={member!r}, expected one of {MEMBERS}")
    if model not in TOOTH_MODELS:
        raise DesignError(f"tooth_compliance: model={model!r}, expected one of"
                          f" {tuple(TOOTH_MODELS)}")
    if side not in SIDES:
        raise DesignError(f"tooth_compliance: side={side!r}, expected one of {SIDES}")
    design.require_tables("gearset", "gear_machine", purpose="tooth compliance")
    gearset, gear_machine = design.gearset, design.gear_machine
    assert gearset is not None and gear_machine is not None  # checked above
    pinion_machine = pinion_settings_of_side(design, side)
    return _cached(gearset, gear_machine, pinion_machine, member, model, side)
