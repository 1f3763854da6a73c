"""The effective mesh of a design, table ``[mesh]``, and its admissible choices.

Units inside: m, N/m, rad.  The keys are listed in docs/design-file.md.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, ClassVar, Literal, get_args

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..units import DEG, MM, UM
from .file_key import _as_typed, _key, _Spec, file_keys
from .validators import (
    choice,
    contact_exponent,
    finite_list,
    nonnegative,
    positive,
    unit_vec3,
    vec3,
    whole_number_list,
)

__all__ = ["MeshSpec", "MeshSource", "MeshSide", "MeshLaw", "BlankRule", "StiffnessSource",
           "MESH_SOURCES", "MESH_SIDES", "MESH_LAWS", "BLANK_RULES", "STIFFNESS_SOURCES"]

MeshSource = Literal["explicit", "tca", "pitch_cone"]
MeshSide = Literal["drive", "coast"]
MeshLaw = Literal["linear", "contact", "hertz"]  # one entry each in mesh/laws.py
#: what a pair does past the tooth blank: "strict" carries no load there (edge contact is
#: not modelled); "extend" lets the flank surfaces continue (what the unloaded TCA assumes)
BlankRule = Literal["strict", "extend"]
StiffnessSource = Literal["given", "ltca"]

MESH_SOURCES: tuple[str, ...] = get_args(MeshSource)
MESH_SIDES: tuple[str, ...] = get_args(MeshSide)
MESH_LAWS: tuple[str, ...] = get_args(MeshLaw)
BLANK_RULES: tuple[str, ...] = get_args(BlankRule)
STIFFNESS_SOURCES: tuple[str, ...] = get_args(StiffnessSource)


def _frozen_vector(value: Any) -> NDArray[np.float64]:
    """A read-only float copy: a frozen design cannot share a caller's mutable array."""
    arr = np.array(value, dtype=float)
    arr.setflags(write=False)
    return arr


def _unit(value: Any) -> NDArray[np.float64]:
    """``value`` scaled to length 1, read-only; a vector already of unit length to
    rounding is kept bit for bit, so that a design written and read back compares equal."""
    n = np.array(value, dtype=float)
    norm = float(np.linalg.norm(n))
    unit = n if abs(norm - 1.0) <= 4e-16 else n / norm
    unit.setflags(write=False)
    return unit


@dataclass(frozen=True, kw_only=True)
class MeshSpec(_Spec):
    """Effective mesh, table ``[mesh]``.

    Attributes
    ----------
    source : {"explicit", "tca", "pitch_cone"}
        Where the mesh point and normal come from (``source``); with ``"tca"`` and
        ``"pitch_cone"`` a later stage computes them.
    stiffness : float
        Mesh stiffness K_m [N/m] (``stiffness_N_per_m``).
    stiffness_source : {"given", "ltca"}
        Where the linear module's mesh stiffness comes from (``stiffness_source``,
        default ``"given"``): ``stiffness`` on the one effective point (the paper's
        K_m hᵀh), or the loaded tooth contact analysis at ``[load] mean_torque_Nm``: the
        cycle-mean sum over the contact cells (eq. 30a); needs ``source = "tca"``.
    point : ndarray, shape (3,), or None
        Effective mesh point P in S_f [m] (``point_mm``); read-only; required for
        ``source = "explicit"``.
    normal : ndarray, shape (3,), or None
        Unit line of action n in S_f [-] (``normal``); read-only, scaled to length 1
        (a value within 1e-3 of unit length is admitted); required for
        ``source = "explicit"``.
    side : {"drive", "coast"}
        Flank pair in contact (``side``).
    law : {"linear", "contact", "hertz"}
        Mesh force law of the time-domain model (``law``, default ``"linear"``): the
        paper's two-sided spring on one effective mesh, or one-sided contact per tooth
        pair and flank, with a power-law spring or Hertzian (docs/nonlinear.md;
        ``hypoid_exu.mesh.laws`` is the registry).
    backlash : float
        Normal backlash B_n [m] (``backlash_um``, default 0), >= 0; contact law only.
    pair_stiffness : float or None
        Stiffness of one tooth pair [N/m] (``pair_stiffness_N_per_m``); None: calibrated
        so that the cycle-mean mesh stiffness at ``[load] mean_torque_Nm`` equals
        ``stiffness``.
    contact_exponent : float
        Exponent e of the contact law F = k_p c^e (``contact_exponent``, default 1), in
        [1, 3].
    blank_rule : {"strict", "extend"}
        Whether a loaded pair carries load past the tooth blank (``blank_rule``, default
        ``"strict"``: no, edge contact is not modelled; ``"extend"``: the flanks continue).
    te_orders : tuple of int
        Mesh orders k >= 1 of a TE given for designs without a TCA table (``te_orders``).
    te_amplitudes : tuple of float
        Their amplitudes along the normal [m] (``te_amplitudes_um``, in µm in the file).
    te_phases : tuple of float
        Their phases [rad] (``te_phases_deg``, in deg in the file; default 0).
    """

    _section = "mesh"
    source: MeshSource = _key("source", choice(MESH_SOURCES), default="explicit")
    stiffness: float = _key("stiffness_N_per_m", positive, file_unit="N/m")
    stiffness_source: StiffnessSource = _key("stiffness_source", choice(STIFFNESS_SOURCES),
                                             default="given")
    point: NDArray[np.float64] | None = _key("point_mm", vec3, MM, file_unit="mm",
                                             default=None)
    normal: NDArray[np.float64] | None = _key("normal", unit_vec3, default=None)
    side: MeshSide = _key("side", choice(MESH_SIDES), default="drive")
    law: MeshLaw = _key("law", choice(MESH_LAWS), default="linear")
    backlash: float = _key("backlash_um", nonnegative, UM, file_unit="um", default=0.0)
    pair_stiffness: float | None = _key("pair_stiffness_N_per_m", positive, file_unit="N/m",
                                        default=None)
    contact_exponent: float = _key("contact_exponent", contact_exponent, default=1.0)
    blank_rule: BlankRule = _key("blank_rule", choice(BLANK_RULES), default="strict")
    te_orders: tuple[int, ...] = _key("te_orders", whole_number_list, default=())
    te_amplitudes: tuple[float, ...] = _key("te_amplitudes_um", finite_list, UM,
                                            file_unit="um", default=())
    te_phases: tuple[float, ...] = _key("te_phases_deg", finite_list, DEG, file_unit="deg",
                                        default=())

    #: keys beyond the paper's mesh (the loaded contact, the time-domain extension),
    #: written only when they differ from the default
    _NONLINEAR_KEYS: ClassVar[tuple[str, ...]] = (
        "stiffness_source", "law", "backlash_um", "pair_stiffness_N_per_m",
        "contact_exponent", "blank_rule", "te_orders", "te_amplitudes_um", "te_phases_deg")

    def __post_init__(self) -> None:
        if self.source == "explicit":
            for name, key in (("point", "point_mm"), ("normal", "normal")):
                if getattr(self, name) is None:
                    raise DesignError(
                        f'[mesh] {key}: missing, required when source = "explicit"')
        self._check_fields()
        self._check_te_lists()
        if self.stiffness_source == "ltca" and self.source != "tca":
            raise DesignError(f'[mesh] stiffness_source = "ltca": needs source = "tca" (the'
                              f" loaded contact is computed from the machine settings), got"
                              f' source = "{self.source}"')
        # Declared fields set once, after validation: `dataclasses.replace` and direct
        # construction hand in any array-like; the frozen, hashable spec must own a
        # read-only float copy, and n is stored at unit length.
        if self.point is not None:
            object.__setattr__(self, "point", _frozen_vector(self.point))
        if self.normal is not None:
            object.__setattr__(self, "normal", _unit(self.normal))

    def _check_te_lists(self) -> None:
        n = len(self.te_orders)
        if n and self.source == "tca":
            raise DesignError('[mesh] te_orders: given with source = "tca", whose TE comes from'
                              " the tooth contact analysis; remove te_orders (and"
                              " te_amplitudes_um, te_phases_deg) or choose source ="
                              ' "explicit" or "pitch_cone"')
        if len(self.te_amplitudes) != n:
            um = [_as_typed(a / UM) for a in self.te_amplitudes]
            raise DesignError(f"[mesh] te_amplitudes_um = {um!r}: expected one amplitude per"
                              f" mesh order in te_orders ({n})")
        if self.te_phases and len(self.te_phases) != n:
            raise DesignError(f"[mesh] te_phases_deg: {len(self.te_phases)} phases, expected"
                              f" one per mesh order in te_orders ({n}) or none")

    @property
    def te_phases_or_zero(self) -> tuple[float, ...]:
        """The TE phases [rad], zeros when none are given."""
        return self.te_phases if self.te_phases else (0.0,) * len(self.te_orders)

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        defaults = {key.name: key.to_file(f.default) for f, key in file_keys(self).values()
                    if key.name in self._NONLINEAR_KEYS}
        for name in self._NONLINEAR_KEYS:
            if out[name] is None or out[name] == defaults[name]:
                del out[name]
        return out

    def _compared(self) -> tuple[Any, ...]:
        """Every declared field, arrays as tuples: equality and hash by value (a new
        field is compared without being listed here)."""
        def value(a: Any) -> Any:
            return tuple(float(x) for x in a) if isinstance(a, np.ndarray) else a

        return tuple(value(getattr(self, f.name)) for f in fields(self) if f.compare)

    def __eq__(self, other: object) -> bool:  # arrays compare by value
        return isinstance(other, MeshSpec) and self._compared() == other._compared()

    def __hash__(self) -> int:
        return hash(self._compared())
