"""Where a tooth pair's contact is on the tooth (docs/tca.md, step 8).

A contact is on the tooth when both blade parameters are >= 0 (u1: above the pinion
root, u2: above the gear root) and the point lies inside the gear blank (face width,
face cone, pinion tip line): :attr:`ContactPoint.on_tooth`.  Along a marched pair this
flag changes between two marched contacts; :func:`on_tooth_intervals` finds the roll
where it changes by solving the contact at intermediate rolls (Brent's method on the
signed margin to the nearest limit, :meth:`ContactPoint.on_tooth_margin`), so the ends
of the on-tooth range are exact to the root tolerance, not to the march step.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from scipy.optimize import brentq

from ..geometry.blank import OffToothReason
from .contact_point import ContactPoint, SolvedContact
from .predictor import hermite_predict
from .solve import ContactSolver

__all__ = ["BOUNDARY_ROLL_TOL", "OnToothBoundary", "OnToothRange", "on_tooth_intervals"]

#: absolute tolerance [rad] of the roll where a path enters or leaves the tooth
BOUNDARY_ROLL_TOL = 1e-12


@dataclass(frozen=True, kw_only=True)
class OnToothBoundary:
    """A roll where the pair's contact enters or leaves the tooth.

    Attributes
    ----------
    roll : float
        Pinion roll from φ1* [rad].
    entering : bool
        True if the contact comes onto the tooth as the roll increases.
    reason : OffToothReason
        The limit crossed (from the marched contact on the off-tooth side).
    contact : ContactPoint
        The contact solved at ``roll`` (on the limit, margin 0 to the root tolerance).
    """

    roll: float
    entering: bool
    reason: OffToothReason
    contact: ContactPoint


@dataclass(frozen=True, kw_only=True)
class OnToothRange:
    """The on-tooth parts of a marched pair.

    Attributes
    ----------
    intervals : tuple of (float, float)
        Closed roll intervals [rad from φ1*] where the contact is on the tooth, in roll
        order; an interval that reaches the end of the marched range ends there.
    boundaries : tuple of OnToothBoundary
        Every roll inside the marched range where the contact enters or leaves.
    n_solves, n_evaluations : int
        Contact solves and residual evaluations spent on the boundaries.
    """

    intervals: tuple[tuple[float, float], ...]
    boundaries: tuple[OnToothBoundary, ...]
    n_solves: int
    n_evaluations: int


def _boundary(solver: ContactSolver, a: SolvedContact, b: SolvedContact, mean_roll: float
              ) -> tuple[OnToothBoundary, int, int]:
    """The boundary between two consecutive marched contacts with different flags."""
    blank = solver.system.surfaces.blank
    count = [0, 0]
    solved: dict[float, SolvedContact] = {}

    def margin(phi: float) -> float:
        if phi == a.roll:
            return a.contact.on_tooth_margin(blank)
        if phi == b.roll:
            return b.contact.on_tooth_margin(blank)
        x0 = hermite_predict(a.roll, a.x, a.tangent, b.roll, b.x, b.tangent, phi)
        s = solver.solve_contact(phi, x0, check_blank=False)
        count[0] += 1
        count[1] += s.n_evaluations
        solved[phi] = s
        return s.contact.on_tooth_margin(blank)

    # margin >= 0 on the tooth, < 0 off it: a sign change between a and b
    root = float(brentq(margin, a.roll, b.roll, xtol=BOUNDARY_ROLL_TOL, rtol=1e-15))
    if root == a.roll or root == b.roll:
        contact = a.contact if root == a.roll else b.contact
    else:
        if root not in solved:
            margin(root)
        contact = solved[root].contact
    off = b if a.contact.on_tooth else a
    reason = off.contact.off_tooth
    assert reason is not None  # one of the two is off the tooth
    return (OnToothBoundary(roll=root - mean_roll, entering=not a.contact.on_tooth,
                            reason=reason.reason, contact=contact), count[0], count[1])


def on_tooth_intervals(solver: ContactSolver, contacts: Sequence[SolvedContact],
                       mean_roll: float) -> OnToothRange:
    """The on-tooth intervals of a marched pair, their ends solved.

    Parameters
    ----------
    solver : ContactSolver
        The solver of the march (its surfaces carry the blank).
    contacts : sequence of SolvedContact
        The marched contacts of one pair in increasing roll.
    mean_roll : float
        φ1* [rad]; the intervals are given relative to it.

    Returns
    -------
    OnToothRange
        Intervals [rad from φ1*], boundaries (with the limit crossed and the contact
        there) and the solver work spent.

    Raises
    ------
    ConvergenceError
        If a contact between two marched contacts cannot be solved.
    """
    intervals: list[tuple[float, float]] = []
    boundaries: list[OnToothBoundary] = []
    n_solves = n_evaluations = 0
    start: float | None = None
    for i, c in enumerate(contacts):
        on = c.contact.on_tooth
        if i > 0 and on != contacts[i - 1].contact.on_tooth:
            bnd, ns, ne = _boundary(solver, contacts[i - 1], c, mean_roll)
            boundaries.append(bnd)
            n_solves, n_evaluations = n_solves + ns, n_evaluations + ne
            if on:
                start = bnd.roll
            else:
                assert start is not None
                intervals.append((start, bnd.roll))
                start = None
        elif i == 0 and on:
            start = c.roll - mean_roll
    if start is not None:
        intervals.append((start, contacts[-1].roll - mean_roll))
    return OnToothRange(intervals=tuple(intervals), boundaries=tuple(boundaries),
                        n_solves=n_solves, n_evaluations=n_evaluations)

