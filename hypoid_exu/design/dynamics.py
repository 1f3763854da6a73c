"""The lumped dynamic model of a design: the gear bodies on their supports (``[pinion]``,
``[gear]``), the drive-line inertias (``[engine]``, ``[load]``) and the damping
(``[damping]``).

Units inside: kg, kg m^2, m, N/m, N m/rad, N m, s.  The keys are listed in
docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, get_args

from ..units import MM
from .file_key import _key, _Spec
from .validators import choice, finite, fraction, nonnegative, positive

__all__ = ["BodySpec", "EngineSpec", "LoadSpec", "DampingSpec", "DampingModel",
           "DAMPING_MODELS"]

DampingModel = Literal["stiffness_proportional", "modal"]

DAMPING_MODELS: tuple[str, ...] = get_args(DampingModel)


@dataclass(frozen=True, kw_only=True)
class BodySpec(_Spec):
    """A gear body with its bearing supports and shaft, table ``[pinion]`` or ``[gear]``.

    Attributes
    ----------
    role : str
        Which body, ``"pinion"`` or ``"gear"``, used in messages (not a design-file key,
        not compared).
    mass : float
        Body mass [kg] (``mass_kg``).
    polar_inertia : float
        Moment of inertia about the body's own axis [kg m^2] (``polar_inertia_kg_m2``).
    transverse_inertia : float
        Moment of inertia about each radial axis [kg m^2] (``transverse_inertia_kg_m2``).
    centroid_axial_offset : float
        Centroid from the foot of P on the body axis, + away from the crossing point [m]
        (``centroid_axial_offset_mm``, default 0).
    axial_stiffness : float
        Bearing support along the axis [N/m] (``axial_stiffness_N_per_m``).
    lateral_stiffness : float
        Bearing support in both radial directions [N/m] (``lateral_stiffness_N_per_m``).
    bending_stiffness : float
        Shaft-bearing tilt stiffness about both radial axes [N m/rad]
        (``bending_stiffness_Nm_per_rad``).
    shaft_torsional_stiffness : float
        Engine-pinion or gear-load shaft [N m/rad]
        (``shaft_torsional_stiffness_Nm_per_rad``).
    """

    role: str = field(default="body", compare=False)
    mass: float = _key("mass_kg", positive, file_unit="kg")
    polar_inertia: float = _key("polar_inertia_kg_m2", positive, file_unit="kg m^2")
    transverse_inertia: float = _key("transverse_inertia_kg_m2", positive,
                                     file_unit="kg m^2")
    centroid_axial_offset: float = _key("centroid_axial_offset_mm", finite, MM,
                                        file_unit="mm", default=0.0)
    axial_stiffness: float = _key("axial_stiffness_N_per_m", positive, file_unit="N/m")
    lateral_stiffness: float = _key("lateral_stiffness_N_per_m", positive, file_unit="N/m")
    bending_stiffness: float = _key("bending_stiffness_Nm_per_rad", positive,
                                    file_unit="N m/rad")
    shaft_torsional_stiffness: float = _key("shaft_torsional_stiffness_Nm_per_rad", positive,
                                            file_unit="N m/rad")

    @property
    def _where(self) -> str:
        return self.role


@dataclass(frozen=True, kw_only=True)
class EngineSpec(_Spec):
    """Driving inertia (engine side of the pinion shaft), table ``[engine]``.

    Attributes
    ----------
    inertia : float
        Engine inertia [kg m^2] (``inertia_kg_m2``).
    """

    _section = "engine"
    inertia: float = _key("inertia_kg_m2", positive, file_unit="kg m^2")


@dataclass(frozen=True, kw_only=True)
class LoadSpec(_Spec):
    """Driven inertia (load side of the gear shaft) and mean torque, table ``[load]``.

    Attributes
    ----------
    inertia : float
        Load inertia [kg m^2] (``inertia_kg_m2``).
    mean_torque : float
        Mean load torque [N m] (``mean_torque_Nm``, default 0), >= 0.
    """

    _section = "load"
    inertia: float = _key("inertia_kg_m2", positive, file_unit="kg m^2")
    mean_torque: float = _key("mean_torque_Nm", nonnegative, file_unit="N m", default=0.0)


@dataclass(frozen=True, kw_only=True)
class DampingSpec(_Spec):
    """Damping model, table ``[damping]``.

    Attributes
    ----------
    model : {"stiffness_proportional", "modal"}
        ``c = beta * k`` on every spring, or one modal damping ratio (``model``).
    beta : float
        Stiffness-proportional factor beta [s] (``beta_s``, default 0), >= 0.
    ratio : float
        Modal damping ratio xi of every elastic mode [-] (``ratio``, default 0), in [0, 1).
    """

    _section = "damping"
    model: DampingModel = _key("model", choice(DAMPING_MODELS),
                               default="stiffness_proportional")
    beta: float = _key("beta_s", nonnegative, file_unit="s", default=0.0)
    ratio: float = _key("ratio", fraction, default=0.0)
