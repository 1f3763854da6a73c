"""The result of an up/down sweep: its points, branches, jumps and hysteresis band.

A jump is a discontinuity between neighbouring points of a branch: the contact-loss
fraction changes by more than :data:`LOSS_JUMP` (on a continuous branch it starts from
zero and grows smoothly), or the mesh force's AC RMS changes by more than
:data:`JUMP_FACTOR` beyond what the linear model predicts for the same two points (the
linear FRF changes steeply near a resonance too; a jump is what it does not explain;
between two separating points, the AC RMS ratio itself).  A point whose contact state
differs from its predecessor's (it jumped) settles again as long as a point started from
the static state: the jump rings the lightly damped low modes too.
Its kind is "up" when the response moves onto the separating (upper) branch — the
contact-loss fraction rises — or, with the contact state unchanged, rises against the
linear prediction; else "down".

The runs that produce them are :mod:`.continuation` (time domain) and :mod:`.hb_sweep`
(harmonic balance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..post.tension import tension_note
from ..results import Axes, Result

__all__ = ["SweepPoint", "SweepBranch", "Jump", "ContinuationSweep", "find_jumps",
           "join_sweeps", "JUMP_FACTOR", "LOSS_JUMP", "HYSTERESIS_TOL"]

#: a change between neighbouring points this much larger than the linear one is a jump
JUMP_FACTOR = 1.5
#: a change of the contact-loss fraction between neighbouring points above this is a jump
LOSS_JUMP = 0.1
#: branches that differ by more than this fraction of the larger AC RMS are apart
HYSTERESIS_TOL = 0.1


@dataclass(frozen=True, kw_only=True)
class SweepPoint:
    """The settled response at one value of the sweep variable.

    Parameters
    ----------
    value : float
        TE frequency [Hz] or pinion speed [rpm].
    excitation_hz : float
        Frequency of the fundamental: the TE frequency, or the mesh frequency [Hz].
    mean_force, rms_ac : float
        Mean and AC RMS of the net normal tooth force [N].
    harmonics : tuple of float
        Amplitudes of its 1st-3rd harmonics of the excitation (mesh orders 1-3) [N].
    contact_loss_fraction, coast_contact_fraction : float
        Share of the window with no flank in contact, and with the coast flank in contact.
    linear_amplitude : float
        The linear model's amplitude of the 1st harmonic at this point [N] (NaN where the
        design has no TE harmonic to predict it from).
    continued : bool
        True when the point started from the previous point's state.
    stable : bool or None
        Floquet stability of a harmonic-balance point (None for a time-domain point,
        which is stable by being reached).
    """

    value: float
    excitation_hz: float
    mean_force: float
    rms_ac: float
    harmonics: tuple[float, ...]
    contact_loss_fraction: float
    coast_contact_fraction: float
    linear_amplitude: float
    continued: bool
    #: share of the window with the linear law's mesh force below zero (post.tension)
    tension_fraction: float = 0.0
    stable: bool | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON form (SI, N); "stable" for a harmonic-balance point."""
        extra = {} if self.stable is None else {"stable": self.stable}
        return {**extra, "value": self.value, "excitation_hz": self.excitation_hz,
                "mesh_force_mean_N": self.mean_force, "mesh_force_rms_ac_N": self.rms_ac,
                "mesh_force_harmonics_N": list(self.harmonics),
                "contact_loss_fraction": self.contact_loss_fraction,
                "coast_contact_fraction": self.coast_contact_fraction,
                "linear_amplitude_N": (self.linear_amplitude
                                       if math.isfinite(self.linear_amplitude) else None),
                "continued": self.continued, "tension_fraction": self.tension_fraction}


@dataclass(frozen=True, kw_only=True)
class Jump:
    """A jump of the response between two neighbouring points of a branch.

    Parameters
    ----------
    direction : str
        The branch: "up" or "down".
    from_value, to_value : float
        The two points, in sweep order [Hz or rpm].
    kind : str
        "up" (onto the separating branch, or the AC RMS rises against the linear model)
        or "down".
    rms_before, rms_after : float
        AC RMS of the mesh force at the two points [N].
    linear_ratio : float
        The linear model's ratio of the 1st harmonic between the two points [-] (1 where
        unknown).
    """

    direction: str
    from_value: float
    to_value: float
    kind: str
    rms_before: float
    rms_after: float
    linear_ratio: float

    @property
    def value(self) -> float:
        """Where the jump is: midway between its two points [Hz or rpm]."""
        return 0.5 * (self.from_value + self.to_value)

    @property
    def size(self) -> float:
        """AC RMS after over before [-]."""
        return self.rms_after / self.rms_before if self.rms_before > 0.0 else math.inf

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"branch": self.direction, "kind": self.kind, "value": self.value,
                "from_value": self.from_value, "to_value": self.to_value,
                "rms_before_N": self.rms_before, "rms_after_N": self.rms_after,
                "size": self.size, "linear_ratio": self.linear_ratio}


@dataclass(frozen=True, kw_only=True)
class SweepBranch:
    """One direction of a sweep, its points in sweep order."""

    direction: str
    points: tuple[SweepPoint, ...]

    @property
    def values(self) -> NDArray[np.float64]:
        """Sweep values in sweep order."""
        return np.array([p.value for p in self.points], float)

    @property
    def rms_ac(self) -> NDArray[np.float64]:
        """AC RMS of the mesh force [N]."""
        return np.array([p.rms_ac for p in self.points], float)

    @property
    def contact_loss(self) -> NDArray[np.float64]:
        """Contact-loss fractions."""
        return np.array([p.contact_loss_fraction for p in self.points], float)

    def first_contact_loss(self) -> float | None:
        """The first value of the branch (in sweep order) with contact loss, or None."""
        for p in self.points:
            if p.contact_loss_fraction > 0.0:
                return p.value
        return None

    def to_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"direction": self.direction, "first_contact_loss": self.first_contact_loss(),
                "points": [p.to_dict() for p in self.points]}


@dataclass(frozen=True, kw_only=True)
class ContinuationSweep(Result):
    """An up, down or up-and-down sweep with its jumps.

    Parameters
    ----------
    design_name : str
        The design.
    variable : str
        "te_harmonic" (values in Hz) or "rpm" (pinion speed in rpm).
    branches : tuple of SweepBranch
        In the order run ("up" before "down").
    jumps : tuple of Jump
        Detected jumps (:func:`find_jumps`).
    load_torque : float
        Load torque [N m].
    amplitude : float or None
        TE amplitude of a ``te_harmonic`` sweep [m].
    law : str
        The mesh force law.
    wall_s : float
        Solver wall time of all points [s].
    """

    design_name: str
    variable: str
    branches: tuple[SweepBranch, ...]
    jumps: tuple[Jump, ...]
    load_torque: float
    amplitude: float | None
    law: str
    wall_s: float
    runs: tuple[Any, ...] = field(default=(), repr=False)

    @property
    def unit(self) -> str:
        """Unit of the sweep values."""
        return "Hz" if self.variable == "te_harmonic" else "rpm"

    def branch(self, direction: str) -> SweepBranch | None:
        """The branch of ``direction``, or None."""
        return next((b for b in self.branches if b.direction == direction), None)

    def hysteresis(self, tol: float = HYSTERESIS_TOL) -> tuple[float, float] | None:
        """(lowest, highest) value where the up and down branches differ by more than
        ``tol`` of the larger AC RMS, or None (one branch, or no difference)."""
        up, down = self.branch("up"), self.branch("down")
        if up is None or down is None:
            return None
        rd = dict(zip(np.round(down.values, 9), down.rms_ac, strict=True))
        apart = []
        for v, r in zip(up.values, up.rms_ac, strict=True):
            other = rd.get(round(float(v), 9))
            if other is not None and abs(r - other) > tol * max(r, other, 1e-300):
                apart.append(float(v))
        return (min(apart), max(apart)) if apart else None

    @property
    def notes(self) -> list[str]:
        """The tension of a linear mesh, if any point has it: the share of the points'
        windows with the mesh force below zero, and the worst point."""
        points = [p for b in self.branches for p in b.points]
        pulled = [p for p in points if p.tension_fraction > 0.0]
        if not pulled:
            return []
        worst = max(pulled, key=lambda p: p.tension_fraction)
        mean = sum(p.tension_fraction for p in points) / len(points)
        return [tension_note(mean, f"the windows of the {len(points)} points ({len(pulled)}"
                             f" with tension, up to {100 * worst.tension_fraction:.1f} % at"
                             f" {worst.value:g} {self.unit})")]

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``hypoid-exu sweep --json``."""
        band = self.hysteresis()
        return {"design": self.design_name, "variable": self.variable, "unit": self.unit,
                "law": self.law, "load_torque_Nm": self.load_torque,
                "te_amplitude_um": None if self.amplitude is None else self.amplitude * 1e6,
                "branches": [b.to_dict() for b in self.branches],
                "jumps": [j.to_dict() for j in self.jumps],
                "hysteresis": None if band is None else {"from": band[0], "to": band[1]},
                "notes": self.notes, "wall_s": self.wall_s}

    def plot(self, ax: Axes | None = None) -> Axes:
        """AC RMS of the mesh force along the up and down branches."""
        from ..plotting.results import plot_continuation

        return plot_continuation(self, ax=ax)


def join_sweeps(first: ContinuationSweep, second: ContinuationSweep) -> ContinuationSweep:
    """One sweep of the branches of ``first`` then ``second`` (e.g. an up and a down
    branch computed as separate cases), with their jumps and summed wall time."""
    branches = (*first.branches, *second.branches)
    return replace(first, branches=branches,
                   jumps=tuple(j for b in branches for j in find_jumps(b)),
                   wall_s=first.wall_s + second.wall_s)


def find_jumps(branch: SweepBranch, factor: float = JUMP_FACTOR,
               loss_jump: float = LOSS_JUMP) -> tuple[Jump, ...]:
    """Jumps of a branch: neighbouring points whose contact-loss fractions differ by more
    than ``loss_jump``, or whose AC RMS ratio exceeds the linear model's ratio of the same
    two points by more than ``factor`` (either way; between two separating points, where
    the linear model does not hold, the AC RMS ratio itself)."""
    jumps = []
    pts = branch.points
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        if not (a.rms_ac > 0.0 and b.rms_ac > 0.0):
            continue
        lin = (b.linear_amplitude / a.linear_amplitude
               if math.isfinite(a.linear_amplitude) and math.isfinite(b.linear_amplitude)
               and a.linear_amplitude > 0.0 else 1.0)
        separating = a.contact_loss_fraction > 0.0 and b.contact_loss_fraction > 0.0
        # two separating states: the linear model says nothing about them
        excess = math.log(b.rms_ac / a.rms_ac) - (0.0 if separating else math.log(lin))
        loss_step = abs(b.contact_loss_fraction - a.contact_loss_fraction)
        if abs(excess) > math.log(factor) or loss_step > loss_jump:
            # onto the separating (resonant, upper) branch or off it; by the amplitude
            # where the contact state stays
            rises = (b.contact_loss_fraction > a.contact_loss_fraction
                     if loss_step > loss_jump else excess > 0)
            jumps.append(Jump(direction=branch.direction, from_value=a.value,
                              to_value=b.value, kind="up" if rises else "down",
                              rms_before=a.rms_ac, rms_after=b.rms_ac, linear_ratio=lin))
    return tuple(jumps)
