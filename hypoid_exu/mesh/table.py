"""The mesh table: where each tooth pair touches as a function of the pinion roll angle.

A spinning driveline needs more than the paper's single effective mesh point: as the
pinion turns, each tooth pair's contact point, normal and unloaded gear position follow
the path that the tooth contact analysis computes.  A :class:`FlankTable` holds that path
for one flank (drive or coast) of one tooth pair, sampled on a uniform grid of the pinion
roll x measured from the mean position (the TE apex):

* ``point`` r(x) and ``normal`` n(x) in S_f, n outward from the pinion flank in contact;
* ``te`` Δφ₂(x): the gear's unloaded contact position minus its nominal one
  (φ₂ − φ₂* − (N₁/N₂)·x, eq. 11) [rad] — the kinematic transmission error of this pair;
* ``on_tooth`` whether the contact lies inside both tooth blanks.

Every pair is the same table shifted by whole pinion pitches (identical teeth): pair j
at pinion roll φ₁ is where pair 0 was at φ₁ − j·p₁.  A :class:`MeshTable` bundles the
drive flank, the optional coast flank and the rule that decides what happens past the
blank.  Designs without machine settings get a one-row table (:func:`mean_point_table`):
constant point and normal at the effective mesh point, one pair, and an optional TE given
in mesh orders.  See docs/nonlinear.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..design.spec import BLANK_RULES, BlankRule
from ..errors import DesignError
from .excitation import MeshOrderTE

__all__ = [
    "BLANK_RULES",
    "FLANKS",
    "FlankTable",
    "MeshTable",
    "drive_axes",
    "lever_arms",
    "mean_point_table",
]

FLANKS = ("drive", "coast")

Flank = Literal["drive", "coast"]

_UNIT_TOL = 1e-6  # |n| − 1 allowed in a table (normals come from the TCA, unit to round-off)
_GRID_TOL = 1e-9  # relative spread of the roll steps of a "uniform" grid


def drive_axes() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unit rotation vectors of the drive senses in S_f: pinion −y_f, gear −x_f.

    In these senses the pinion drives the gear with positive roll angles φ₁′, φ₂′ and a
    positive ratio dφ₂′/dφ₁′ (docs/tca.md, rotation senses).
    """
    return np.array([0.0, -1.0, 0.0]), np.array([-1.0, 0.0, 0.0])


def lever_arms(point: NDArray[np.float64], normal: NDArray[np.float64], offset: float
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lever arms λ₁ = n·(a₁ × r), λ₂ = n·(a₂ × (r − (0, 0, E))) about the drive axes [m].

    ``point``/``normal`` may be one vector (3,) or rows (n, 3).  A drive-sense pinion
    rotation dφ₁′ moves the pinion flank point by λ₁·dφ₁′ along n (into the gear); a gear
    rotation dφ₂′ moves the gear flank point by λ₂·dφ₂′ along n (away from the pinion).
    Both are positive on the drive flank and negative on the coast flank.
    """
    a1, a2 = drive_axes()
    r = np.asarray(point, float)
    n = np.asarray(normal, float)
    lam1 = np.sum(n * np.cross(a1, r), axis=-1)
    lam2 = np.sum(n * np.cross(a2, r - np.array([0.0, 0.0, offset])), axis=-1)
    return lam1, lam2


def _frozen(a: Any, dtype: Any = float) -> NDArray[Any]:
    out = np.array(a, dtype=dtype)  # a copy: the table owns its arrays
    out.setflags(write=False)
    return out


@dataclass(frozen=True, kw_only=True)
class FlankTable:
    """One flank of tooth pair 0 along its path (SI, S_f; see the module docstring).

    Parameters
    ----------
    flank : {"drive", "coast"}
        Which flank pair the path belongs to.
    roll : ndarray, shape (n,)
        Pinion roll x from the mean position, uniform and increasing [rad].
    point : ndarray, shape (n, 3)
        Contact point r(x) in S_f [m].
    normal : ndarray, shape (n, 3)
        Unit normal n(x) in S_f, outward from the pinion flank in contact [-].
    te : ndarray, shape (n,)
        Unloaded gear position of this pair minus the nominal one, Δφ₂(x) [rad].
    on_tooth : ndarray of bool, shape (n,)
        The contact lies inside both tooth blanks.
    offset : float
        Hypoid offset E of the gear set [m] (for the gear lever arm).
    periodic : bool
        One-row tables: the samples span exactly one pinion pitch, which repeats; one
        pair carries the whole mesh and never leaves it.
    on_tooth_span : tuple of float, optional
        Exact rolls [rad] where the path enters and leaves the tooth (e.g. solved by the
        TCA); default: the span of the on-tooth samples.
    """

    flank: Flank
    roll: NDArray[np.float64]
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    te: NDArray[np.float64]
    on_tooth: NDArray[np.bool_]
    offset: float
    periodic: bool = False
    on_tooth_span: tuple[float, float] | None = None
    lever_arm1: NDArray[np.float64] = field(init=False, repr=False)
    lever_arm2: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        where = f"mesh table ({self.flank} flank)"
        if self.flank not in FLANKS:
            raise DesignError(f"{where}: flank={self.flank!r}, expected 'drive' or 'coast'")
        roll = np.asarray(self.roll, float)
        n = roll.size
        if roll.ndim != 1 or n < 4:
            raise DesignError(f"{where}: roll has {n} samples, expected >= 4")
        shapes = {"point": (n, 3), "normal": (n, 3), "te": (n,), "on_tooth": (n,)}
        for name, shape in shapes.items():
            if np.shape(getattr(self, name)) != shape:
                raise DesignError(f"{where}: {name} has shape {np.shape(getattr(self, name))},"
                                  f" expected {shape}")
        for name in ("roll", "point", "normal", "te"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise DesignError(f"{where}: {name} holds non-finite values")
        steps = np.diff(roll)
        if steps.min() <= 0.0 or np.ptp(steps) > _GRID_TOL * abs(steps.mean()) * n:
            raise DesignError(f"{where}: roll must be a uniform increasing grid [rad]")
        norms = np.linalg.norm(np.asarray(self.normal, float), axis=1)
        if np.max(np.abs(norms - 1.0)) > _UNIT_TOL:
            raise DesignError(f"{where}: normals are not unit vectors (max ||n| - 1| ="
                              f" {np.max(np.abs(norms - 1.0)):.2e})")
        if not np.any(self.on_tooth):
            raise DesignError(f"{where}: no sample lies on the tooth; the pair never touches")
        if self.on_tooth_span is not None:
            lo, hi = (float(v) for v in self.on_tooth_span)
            if not (roll[0] - 1e-9 <= lo < hi <= roll[-1] + 1e-9):
                raise DesignError(f"{where}: on_tooth_span={self.on_tooth_span!r}, expected"
                                  " lo < hi inside the roll grid [rad]")
        if not math.isfinite(self.offset):
            raise DesignError(f"{where}: offset={self.offset!r}, expected a finite number [m]")
        lam1, lam2 = lever_arms(self.point, self.normal, self.offset)
        want = 1.0 if self.flank == "drive" else -1.0
        if np.any(np.sign(lam2) != want) or np.any(np.sign(lam1) != want):
            raise DesignError(
                f"{where}: the lever arms about the drive axes must be "
                f"{'positive' if want > 0 else 'negative'} along the whole path (normal"
                " outward from the pinion flank in contact, docs/conventions.md); got λ₂ in"
                f" [{lam2.min() * 1e3:.3f}, {lam2.max() * 1e3:.3f}] mm")
        for name, value, dtype in (("roll", roll, float), ("point", self.point, float),
                                   ("normal", np.asarray(self.normal, float)
                                    / norms[:, None], float),
                                   ("te", self.te, float), ("on_tooth", self.on_tooth, bool),
                                   ("lever_arm1", lam1, float), ("lever_arm2", lam2, float)):
            object.__setattr__(self, name, _frozen(value, dtype))

    @property
    def step(self) -> float:
        """Roll step of the grid [rad]."""
        return float(self.roll[1] - self.roll[0])

    def roll_range(self, blank_rule: BlankRule) -> tuple[float, float]:
        """Roll interval [rad] in which this pair can carry load under ``blank_rule``.

        ``strict``: the span of the on-tooth samples (the path leaves the blank at its
        ends; a gap inside the span is not expected and is refused); ``extend``: the whole
        table.  Periodic tables: one pitch, always.
        """
        if self.periodic or blank_rule == "extend":
            return float(self.roll[0]), float(self.roll[-1])
        if self.on_tooth_span is not None:
            return float(self.on_tooth_span[0]), float(self.on_tooth_span[1])
        idx = np.flatnonzero(self.on_tooth)
        if idx[-1] - idx[0] + 1 != idx.size:
            raise DesignError(f"mesh table ({self.flank} flank): the path leaves the tooth and"
                              " comes back; the blank rule 'strict' needs one on-tooth span")
        return float(self.roll[idx[0]]), float(self.roll[idx[-1]])


@dataclass(frozen=True, kw_only=True)
class MeshTable:
    """Drive and coast flank paths of a gear set with their blank rule.

    Parameters
    ----------
    pinion_teeth, gear_teeth : int
        N₁, N₂.
    drive : FlankTable
        Path of the drive flank (pinion concave against gear convex).
    coast : FlankTable or None
        Path of the coast flank; None: the coast flanks never touch (no backlash model).
    blank_rule : {"strict", "extend"}
        What a loaded pair does past the tooth blank (see :data:`BLANK_RULES`).
    source : str
        Where the paths come from: ``"tca"`` or ``"mean_point"``.
    coast_model : str
        How the coast path was obtained, in words (reported with the results).
    """

    pinion_teeth: int
    gear_teeth: int
    drive: FlankTable
    coast: FlankTable | None = None
    blank_rule: BlankRule = "strict"
    source: str = "tca"
    coast_model: str = ""

    def __post_init__(self) -> None:
        for name in ("pinion_teeth", "gear_teeth"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise DesignError(f"mesh table: {name}={v!r}, expected a whole number >= 1")
        if self.blank_rule not in BLANK_RULES:
            raise DesignError(f"mesh table: blank_rule={self.blank_rule!r}, expected one of"
                              f" {', '.join(BLANK_RULES)}")
        if self.drive.flank != "drive" or (self.coast is not None
                                           and self.coast.flank != "coast"):
            raise DesignError("mesh table: drive and coast tables are swapped")
        if self.coast is not None and self.coast.periodic != self.drive.periodic:
            raise DesignError("mesh table: drive and coast tables must both be periodic"
                              " (one-row) or both be tooth-pair paths")
        pitch = self.pitch
        for ft in self.flanks():
            if ft.periodic and abs((ft.roll[-1] - ft.roll[0]) - pitch) > 1e-9 * pitch:
                raise DesignError(f"mesh table ({ft.flank} flank): a periodic table must span"
                                  " exactly one pinion pitch")

    @property
    def pitch(self) -> float:
        """Pinion angular pitch p₁ = 2π/N₁ [rad]."""
        return 2.0 * math.pi / self.pinion_teeth

    @property
    def gear_pitch(self) -> float:
        """Gear angular pitch p₂ = 2π/N₂ [rad]."""
        return 2.0 * math.pi / self.gear_teeth

    @property
    def speed_ratio(self) -> float:
        """Kinematic speed ratio N₁/N₂ = dφ₂/dφ₁ = Ω₂/Ω₁ of a spinning driveline [-]."""
        return self.pinion_teeth / self.gear_teeth

    def flanks(self) -> tuple[FlankTable, ...]:
        """The drive table, then the coast table if there is one."""
        return (self.drive,) if self.coast is None else (self.drive, self.coast)

    def pairs(self, flank: FlankTable) -> tuple[int, ...]:
        """Pair numbers j that can touch: φ₁ − j·p₁ can fall in the flank's roll range.

        The pinion roll is reduced to one pitch around the mean, φ₁ ∈ [−p₁/2, p₁/2), so
        pair j covers x ∈ [−p₁/2 − j·p₁, p₁/2 − j·p₁).
        """
        if flank.periodic:
            return (0,)
        lo, hi = flank.roll_range(self.blank_rule)
        p = self.pitch
        j_lo = math.ceil((-0.5 * p - hi) / p - 1e-12)
        j_hi = math.floor((0.5 * p - lo) / p + 1e-12)
        return tuple(j for j in range(j_lo, j_hi + 1)
                     if (-0.5 - j) * p < hi and (0.5 - j) * p > lo)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (deg, mm)."""
        out: dict[str, Any] = {"source": self.source, "blank_rule": self.blank_rule,
                               "coast_model": self.coast_model,
                               "pinion_teeth": self.pinion_teeth,
                               "gear_teeth": self.gear_teeth}
        for ft in self.flanks():
            lo, hi = ft.roll_range(self.blank_rule)
            out[ft.flank] = {"roll_range_deg": [math.degrees(lo), math.degrees(hi)],
                             "pairs": list(self.pairs(ft)), "samples": int(ft.roll.size),
                             "periodic": ft.periodic}
        return out


def mean_point_table(*, point: NDArray[np.float64], normal: NDArray[np.float64],
                     coast_normal: NDArray[np.float64] | None, offset: float,
                     pinion_teeth: int, gear_teeth: int, te: MeshOrderTE | None = None,
                     samples_per_pitch: int = 288, coast_model: str = "") -> MeshTable:
    """One-row table at an effective mesh point, with an optional TE in mesh orders.

    Parameters
    ----------
    point, normal : ndarray, shape (3,)
        Effective mesh point [m] and drive normal [-] in S_f.
    coast_normal : ndarray, shape (3,) or None
        Coast normal at the same point (e.g. the mirrored normal); None: no coast flank.
    offset : float
        Hypoid offset E [m].
    pinion_teeth, gear_teeth : int
        N₁, N₂.
    te : MeshOrderTE, optional
        The drive flank's TE in mesh orders of the pinion roll (along the normal; positive:
        the gear ahead of its nominal position).
    samples_per_pitch : int
        Grid points per pinion pitch (the TE is interpolated between them).

    Returns
    -------
    MeshTable
        Periodic one-pair table, source ``"mean_point"``.
    """
    if te is not None and te.orders and samples_per_pitch < 16 * max(te.orders):
        samples_per_pitch = 16 * max(te.orders)
    pitch = 2.0 * math.pi / pinion_teeth
    x = np.linspace(-0.5 * pitch, 0.5 * pitch, samples_per_pitch + 1)
    p = np.tile(np.asarray(point, float), (x.size, 1))
    tables = []
    for flank, n_vec in (("drive", normal), ("coast", coast_normal)):
        if n_vec is None:
            continue
        n = np.tile(np.asarray(n_vec, float) / np.linalg.norm(n_vec), (x.size, 1))
        _, lam2 = lever_arms(p[0], n[0], offset)
        angle = np.zeros_like(x)
        if flank == "drive" and te is not None:
            angle = te.value(x, pinion_teeth) / float(lam2)  # displacement -> gear angle
        tables.append(FlankTable(flank=flank, roll=x, point=p, normal=n, te=angle,  # type: ignore[arg-type]
                                 on_tooth=np.ones(x.size, bool), offset=offset,
                                 periodic=True))
    return MeshTable(pinion_teeth=pinion_teeth, gear_teeth=gear_teeth, drive=tables[0],
                     coast=tables[1] if len(tables) > 1 else None, blank_rule="extend",
                     source="mean_point", coast_model=coast_model)


def flank_table_from_tca(result: Any, *, offset: float) -> FlankTable:
    """The drive-flank path of a TCA run: every solved contact of pair 0.

    Parameters
    ----------
    result : hypoid_exu.tca.TCAResult
        A TCA run; its ``marched`` contacts cover the whole path of one pair on a uniform
        roll grid (both directions from the mean position, until the contact leaves the
        tooth).
    offset : float
        Hypoid offset E [m].

    Returns
    -------
    FlankTable
        The path with the TCA's single-pair TE and on-tooth flags (blank limits and blade
        tips).
    """
    pts = result.marched
    on = np.asarray(result.marched_on_tooth, bool)
    spans = list(result.on_tooth_intervals)
    if len(spans) > 1:
        raise DesignError(f"mesh table: the TCA path leaves the tooth and comes back"
                          f" ({len(spans)} on-tooth intervals); one span is expected")
    return FlankTable(flank="drive" if result.side == "drive" else "coast",
                      roll=np.asarray(result.marched_roll, float),
                      point=np.array([c.point for c in pts]),
                      normal=np.array([c.normal for c in pts]),
                      te=np.asarray(result.marched_te, float), on_tooth=on, offset=offset,
                      on_tooth_span=(float(spans[0][0]), float(spans[0][1])) if spans else None)
