"""One registry of the mesh force laws: the design file's ``[mesh] law`` to a law object.

Every caller that turns a design into a law goes through :func:`from_design` (the fixed
mesh) or :func:`pair_law` (a given or calibrated pair stiffness, the spinning mesh of
:mod:`hypoid_exu.mesh.mesh_of_design`); every caller that takes a law object checks it
with :func:`as_law`, so any object with the methods of
:class:`~hypoid_exu.mesh.force_law.MeshForceLaw` is accepted where a law is taken.

:data:`LAWS` is the table: one :class:`LawEntry` per law name, with the ``[mesh]`` keys
the law reads (which drives the notes on keys a law does not use), whether it is
two-sided (one effective mesh that never separates) or one-sided (tooth pairs and both
flanks), the exponent of its spring (for the pair-stiffness calibration) and its
builder.  Adding a law is its module, one entry here and its name in
``hypoid_exu.design.spec.MeshLaw`` (the design stage validates the file before any law
exists).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..design.spec import MESH_LAWS, GearSetDesign, MeshLaw, MeshSpec, file_keys
from ..errors import DesignError
from .force_law import ContactLaw, LinearMeshLaw, MeshForceLaw

__all__ = ["DEFAULT_LAW", "LAWS", "LAW_KEYS", "LawEntry", "as_law", "from_design",
           "law_entry", "mesh_damping_factor", "pair_law", "unused_key_notes",
           "unused_keys"]


@dataclass(frozen=True, kw_only=True)
class LawEntry:
    """One law of the design file.

    Attributes
    ----------
    name : str
        The ``[mesh] law`` value.
    description : str
        What the law is, in a few words (for messages).
    two_sided : bool
        True: one effective mesh that pushes and pulls (the mean-point table); False:
        one-sided contact per tooth pair and flank (tooth-pair paths, coast flank).
    keys : tuple of str
        ``[mesh]`` keys the law reads beyond those every law reads.
    exponent : callable
        ``exponent(mesh) -> e``: the exponent of the law's spring F ∝ c^e, at which a
        pair stiffness is calibrated to K_m.
    build : callable
        ``build(k, beta, mesh) -> law`` with k the mesh stiffness K_m (two-sided) or the
        pair stiffness k_p [N/m^e] (one-sided) and β [s] the stiffness-proportional
        damping factor.
    """

    name: str
    description: str
    two_sided: bool
    keys: tuple[str, ...]
    exponent: Callable[[MeshSpec], float]
    build: Callable[[float, float, MeshSpec], MeshForceLaw]


def _linear(k: float, beta: float, mesh: MeshSpec) -> MeshForceLaw:
    return LinearMeshLaw(stiffness=k, damping=beta * k)


def _contact(k: float, beta: float, mesh: MeshSpec) -> MeshForceLaw:
    return ContactLaw(pair_stiffness=k, pair_damping=beta * k, exponent=mesh.contact_exponent)


def _hertz(k: float, beta: float, mesh: MeshSpec) -> MeshForceLaw:
    from .hertz_law import HertzLaw  # lazy: its compiled form loads numba

    return HertzLaw(stiffness=k, damping_factor=beta)


LAWS: dict[str, LawEntry] = {e.name: e for e in (
    LawEntry(name="linear", description="the paper's two-sided mesh spring", two_sided=True,
             keys=(), exponent=lambda m: 1.0, build=_linear),
    LawEntry(name="contact", description="one-sided contact per tooth pair and flank",
             two_sided=False, keys=("backlash_um", "pair_stiffness_N_per_m",
                                    "contact_exponent"),
             exponent=lambda m: m.contact_exponent, build=_contact),
    LawEntry(name="hertz", description="Hertzian pair contact k c^1.5 with damping"
             " proportional to its contact stiffness", two_sided=False,
             keys=("backlash_um", "pair_stiffness_N_per_m"), exponent=lambda m: 1.5,
             build=_hertz),
)}
#: every ``[mesh]`` key that some law reads and another does not
LAW_KEYS: tuple[str, ...] = tuple(dict.fromkeys(k for e in LAWS.values() for k in e.keys))
#: the law a design gets when a law object of this sidedness is given in its place
#: (two-sided: the one effective mesh; one-sided: the tooth-pair paths)
DEFAULT_LAW: dict[bool, MeshLaw] = {True: "linear", False: "contact"}

if set(LAWS) != set(MESH_LAWS):  # pragma: no cover - a law named in one place only
    raise ImportError(f"mesh laws {sorted(LAWS)} differ from the design file's"
                      f" {sorted(MESH_LAWS)} (hypoid_exu.design.spec.MeshLaw)")


def law_entry(name: str) -> LawEntry:
    """The registry entry of ``[mesh] law = name``."""
    try:
        return LAWS[name]
    except KeyError:
        raise DesignError(f"[mesh] law = {name!r}: expected one of"
                          f" {', '.join(LAWS)}") from None


def mesh_damping_factor(design: GearSetDesign) -> float:
    """β [s] of the design's stiffness-proportional damping (refuses modal damping)."""
    if design.damping.model != "stiffness_proportional":
        raise DesignError(
            f'[damping] model = "{design.damping.model}": the time-domain model needs element'
            ' damping; use model = "stiffness_proportional" with beta_s (modal damping is'
            " linear-module only)")
    return design.damping.beta


def pair_law(design: GearSetDesign, stiffness: float | None = None) -> MeshForceLaw:
    """The design's law with the stiffness ``stiffness`` (K_m for a two-sided law, the
    pair stiffness k_p otherwise; default: K_m, or ``pair_stiffness_N_per_m`` when given
    for a one-sided law) and c = βk."""
    beta = mesh_damping_factor(design)
    m = design.mesh
    entry = law_entry(m.law)
    if stiffness is None:
        stiffness = (m.stiffness if entry.two_sided or m.pair_stiffness is None
                     else m.pair_stiffness)
    return entry.build(stiffness, beta, m)


def from_design(design: GearSetDesign) -> MeshForceLaw:
    """Force law of the paper's fixed mesh (one pair) of ``design``: K_m two-sided for
    ``law = "linear"``; for a one-sided law the pair stiffness (default K_m) and the
    damping of the design's β.

    Parameters
    ----------
    design : GearSetDesign
        The design (stiffness-proportional damping).

    Returns
    -------
    MeshForceLaw
    """
    return pair_law(design)


def as_law(law: Any, where: str = "mesh") -> MeshForceLaw:
    """``law`` itself when it satisfies :class:`MeshForceLaw`, else a clear refusal."""
    if not isinstance(law, MeshForceLaw):
        raise DesignError(f"{where}: law={law!r} lacks force()/tangent()/zero_below()"
                          "/two_sided (hypoid_exu.mesh.MeshForceLaw)")
    return law


def unused_keys(design: GearSetDesign) -> list[str]:
    """``[mesh]`` keys given (not at their default) that the design's law does not read."""
    m = design.mesh
    own = set(law_entry(m.law).keys)
    spec = file_keys(type(m))
    return [key for key in LAW_KEYS if key not in own
            and getattr(m, spec[key][0].name) != spec[key][0].default]


def unused_key_notes(design: GearSetDesign) -> list[str]:
    """One note naming the given keys that the design's law does not use, and the laws
    that do."""
    keys = unused_keys(design)
    if not keys:
        return []
    entry = law_entry(design.mesh.law)
    users = [f'law = "{e.name}"' for e in LAWS.values() if set(keys) & set(e.keys)]
    return [f"[mesh] {', '.join(keys)}: not used by law = \"{entry.name}\""
            f" ({entry.description}); {' or '.join(users)} uses them"]
