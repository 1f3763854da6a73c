"""Tooth contact analysis over the mesh cycle: mean position, path, TE (docs/tca.md, steps 4–9).

``run_tca_surfaces`` (the orchestrator):

1. cold start near the pitch point (no user start values);
2. the mean position φ1*, φ2* = the TE apex, where dφ2′/dφ1′ = N1/N2 (the paper does
   not define its "theoretical mean position"; this reading, assumption T10 of
   docs/tca.md, reproduces the Table 2 TCA row best), found by a secant iteration on
   the instantaneous ratio from the contact tangent;
3. a march over the pinion roll angle from φ1* in both directions (step = pitch/72 =
   0.5° by default) with predictor–corrector continuation, at least half a pitch plus
   a margin each way and on while the contact stays on the tooth (:func:`march_contact`);
4. the single-pair TE, its transfer points, the unloaded TE envelope over three mesh
   cycles (Fig. 2), the working-cycle path of contact and the mesh vectors h(φ) along it;
5. the rolls where the pair's contact enters and leaves the tooth, and the unloaded TE
   under the blank rule (a pair touches only while on the tooth: the strict envelope).

Either side: drive (pinion concave / gear convex) or coast (pinion convex / gear
concave), with the same roll senses, TE and normal conventions; only the envelope sense
differs (max over the pairs for drive, min for coast, :mod:`.transmission_error`).

Contact that leaves the tooth (blank check, blade tips) inside the working cycle is
reported in ``off_tooth``; with ``strict_blank=True`` it raises ContactError instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ..errors import ContactError, ConvergenceError
from ..geometry.arrays import read_only
from ..geometry.surfaces import ToothSurfaces
from ..units import DEG
from .contact_point import SolvedContact
from .corrector import CorrectorResult
from .on_tooth import OnToothRange, on_tooth_intervals
from .predictor import hermite_predict
from .result import OffToothPoint, TCAResult
from .solve import ContactSolver
from .system import ContactSystem
from .transmission_error import (
    SIDE_SENSE,
    SinglePairTE,
    StrictEnvelope,
    strict_envelope,
    te_envelope,
    transfer_point,
)

__all__ = ["STEPS_PER_PITCH", "March", "OffToothPoint", "TCAResult", "march_contact",
           "run_tca_surfaces"]

#: default march step: one pinion pitch / 72 (0.5° for N1 = 10)
STEPS_PER_PITCH = 72
_APEX_TOL = 1e-11  # [rad] secant stop on φ1*
_MAX_APEX_ITER = 30
_ROLL_TOL = 1e-12  # [rad] two roll angles closer than this are the same node


@dataclass(frozen=True, kw_only=True)
class March:
    """The contacts of a march in marching order, and its residual evaluations."""

    steps: tuple[SolvedContact, ...]
    n_evaluations: int


def march_contact(solver: ContactSolver, start: SolvedContact, step: float, *,
                  min_steps: int, max_steps: int,
                  predictor: Literal["hermite", "previous"] = "hermite") -> March:
    """March the contact from a solved start in equal roll steps.

    Keeps going to ``min_steps`` even off the tooth, then while the contact stays on the
    tooth, up to ``max_steps``.

    Parameters
    ----------
    solver : ContactSolver
        The solver of the corrector steps (analytic, or hybr with a finite-difference
        Jacobian).
    start : SolvedContact
        The solved contact to start from (e.g. the mean position).
    step : float
        Signed pinion roll step [rad].
    min_steps, max_steps : int
        Steps taken at least / at most.
    predictor : {"hermite", "previous"}
        Start value of each corrector: the cubic Hermite prediction from the last two
        solutions and their tangents, or the previous solution (the paper's
        continuation).

    Returns
    -------
    March
        The solved contacts (roll [rad] absolute, ContactPoint in SI, scaled solution)
        and the residual evaluations of their corrector solves.
    """
    if predictor not in ("hermite", "previous"):
        raise ValueError(f"march_contact: predictor={predictor!r}, expected 'hermite' or"
                         " 'previous'")
    steps: list[SolvedContact] = []
    before: SolvedContact | None = None
    last = start
    n_evaluations = 0
    for j in range(1, max_steps + 1):
        roll = start.roll + j * step
        if predictor == "previous":
            x0 = last.x
        elif before is None:
            x0 = last.x + last.tangent * step
        else:
            x0 = hermite_predict(before.roll, before.x, before.tangent, last.roll, last.x,
                                 last.tangent, roll)
        solved = solver.solve_contact(roll, x0, check_blank=False)
        n_evaluations += solved.n_evaluations
        steps.append(solved)
        before, last = last, solved
        if j >= min_steps and solved.contact.off_tooth is not None:
            break
    return March(steps=tuple(steps), n_evaluations=n_evaluations)


@dataclass(frozen=True, kw_only=True)
class _Apex:
    """The TE apex found by the secant search (scaled solution, counts)."""

    roll: float
    x: NDArray[np.float64]
    n_solves: int
    n_evaluations: int


def _find_apex(solver: ContactSolver, phi0: float, x0: NDArray[np.float64], ratio: float,
               pitch: float) -> _Apex:
    """Secant on g(φ) = dφ2′/dφ1′ − N1/N2, continuation by the contact tangent."""
    cs = solver.system
    target = 1.0 / ratio

    def at(phi: float, x_start: NDArray[np.float64]
           ) -> tuple[NDArray[np.float64], NDArray[np.float64], float, int]:
        c = solver.correct(phi, x_start)
        dx, rate = cs.tangent(c.x, phi)
        return c.x, dx, rate - target, c.nfev

    x_a, dx_a, g_a, nf = at(phi0, x0)
    n_ev, n_sol = nf, 1
    step = 1.0 * DEG
    phi_b = phi0 + step
    x_b, dx_b, g_b, nf = at(phi_b, x_a + dx_a * step)
    n_ev, n_sol = n_ev + nf, n_sol + 1
    phi_a = phi0
    for _ in range(_MAX_APEX_ITER):
        if g_b == g_a:
            break
        phi_n = phi_b - g_b * (phi_b - phi_a) / (g_b - g_a)
        if abs(phi_n - phi0) > pitch:
            raise ConvergenceError(
                f"TCA mean position: the TE apex search left one pitch around the start"
                f" (pinion roll {phi_n / DEG:.3f} deg): the TE has no apex (not parabolic)"
            )
        x_n, dx_n, g_n, nf = at(phi_n, x_b + dx_b * (phi_n - phi_b))
        n_ev, n_sol = n_ev + nf, n_sol + 1
        phi_a, x_a, dx_a, g_a = phi_b, x_b, dx_b, g_b
        phi_b, x_b, dx_b, g_b = phi_n, x_n, dx_n, g_n
        if abs(phi_b - phi_a) < _APEX_TOL:
            return _Apex(roll=phi_b, x=x_b, n_solves=n_sol, n_evaluations=n_ev)
    raise ConvergenceError(
        f"TCA mean position: the TE apex search did not converge (last pinion roll"
        f" {phi_b / DEG:.4f} deg, ratio error {g_b:.3g})"
    )


def _mean_contact(solver: ContactSolver, apex: _Apex) -> SolvedContact:
    """The contact at the TE apex; ContactError if it is off the tooth."""
    residual = float(np.max(np.abs(solver.system.residual(apex.x, apex.roll))))
    mean = solver.finish(apex.roll, CorrectorResult(
        x=apex.x, nfev=0, residual=residual, message="TE apex", start_tangent=None),
        check_blank=False)
    off = mean.contact.off_tooth
    if off is not None:
        raise ContactError(
            f"TCA at the mean position (pinion roll {apex.roll / DEG:.4f} deg): contact"
            f" {off.message}; the machine settings give no contact on the tooth"
        )
    return mean


def _single_pair_te(pair: list[SolvedContact], mean: SolvedContact, ratio: float
                    ) -> SinglePairTE:
    """e_0 on the marched range: roll and TE from φ1*, exact slopes from the tangents."""
    phi_s, phi2_s = mean.roll, float(mean.x[5])
    return SinglePairTE(
        roll=np.array([p.roll - phi_s for p in pair]),
        te=np.array([(p.x[5] - phi2_s) - (p.roll - phi_s) / ratio for p in pair]),
        slope=np.array([1.0 / p.contact.ratio - 1.0 / ratio for p in pair]),
    )


@dataclass(frozen=True, kw_only=True)
class _Pair:
    """Every solved contact of one tooth pair, in roll order, with its single-pair TE."""

    mean: SolvedContact
    contacts: list[SolvedContact]
    te: SinglePairTE
    n_solves: int
    n_evaluations: int


def _march_pair(solver: ContactSolver, apex: _Apex, mean: SolvedContact, pitch: float,
                steps_per_pitch: int, ratio: float, reach: float | None = None) -> _Pair:
    """March both ways from the mean: at least half a pitch plus a margin each way, then
    on while the contact stays on the tooth, at most 1.25 pitches; with ``reach`` (in
    pitches) exactly that far each way, on the tooth or not (extended flanks)."""
    h = pitch / steps_per_pitch
    min_steps, max_steps = steps_per_pitch // 2 + 3, int(1.25 * steps_per_pitch)
    if reach is not None:
        min_steps = max_steps = max(min_steps, math.ceil(reach * steps_per_pitch))
    fwd = march_contact(solver, mean, h, min_steps=min_steps, max_steps=max_steps)
    bwd = march_contact(solver, mean, -h, min_steps=min_steps, max_steps=max_steps)
    contacts = [*reversed(bwd.steps), mean, *fwd.steps]
    return _Pair(mean=mean, contacts=contacts, te=_single_pair_te(contacts, mean, ratio),
                 n_solves=apex.n_solves + len(fwd.steps) + len(bwd.steps),
                 n_evaluations=apex.n_evaluations + fwd.n_evaluations + bwd.n_evaluations)


@dataclass(frozen=True, kw_only=True)
class _Cycle:
    """The working cycle between the transfer points a, b [rad from φ1*]."""

    transfer: tuple[float, float]
    ends: tuple[SolvedContact, SolvedContact]  # solved afresh at a and b
    contacts: list[SolvedContact]
    roll: NDArray[np.float64]  # [rad] from φ1*
    te: NDArray[np.float64]  # single-pair TE [rad]
    off_tooth: tuple[OffToothPoint, ...]


def _transfer_contacts(solver: ContactSolver, pair: _Pair, transfer: tuple[float, float]
                       ) -> tuple[SolvedContact, SolvedContact]:
    """Contacts at the transfer points, predicted from the nearest solved node."""
    ends = []
    for t in transfer:
        near = pair.contacts[int(np.argmin(np.abs(pair.te.roll - t)))]
        phi = pair.mean.roll + t
        ends.append(solver.solve_contact(phi, near.x + near.tangent * (phi - near.roll),
                                         check_blank=False))
    return ends[0], ends[1]


def _off_tooth_points(path: list[SolvedContact], path_roll: NDArray[np.float64]
                      ) -> tuple[OffToothPoint, ...]:
    return tuple(OffToothPoint(roll=float(r), reason=off.reason, detail=off.detail)
                 for r, p in zip(path_roll, path, strict=True)
                 if (off := p.contact.off_tooth) is not None)


def _working_cycle(solver: ContactSolver, pair: _Pair, pitch: float, ratio: float) -> _Cycle:
    """Transfer points, the contacts solved there, and the path of contact between them."""
    a = transfer_point(pair.te, pitch, -1)
    b = transfer_point(pair.te, pitch, +1)
    ends = _transfer_contacts(solver, pair, (a, b))
    phi_s, phi2_s = pair.mean.roll, float(pair.mean.x[5])
    inner = [p for p in pair.contacts if a + _ROLL_TOL < p.roll - phi_s < b - _ROLL_TOL]
    path = [ends[0], *inner, ends[1]]
    roll = np.array([p.roll - phi_s for p in path])
    te = np.array([(p.x[5] - phi2_s) - (p.roll - phi_s) / ratio for p in path])
    return _Cycle(transfer=(a, b), ends=ends, contacts=path, roll=roll, te=te,
                  off_tooth=_off_tooth_points(path, roll))


def _raise_if_off_tooth(cycle: _Cycle, mean_roll: float) -> None:
    if cycle.off_tooth:
        first = cycle.off_tooth[0]
        raise ContactError(
            f"TCA at pinion roll {(mean_roll + first.roll) / DEG:.4f} deg"
            f" ({first.roll / DEG:+.3f} deg from the mean position, inside the working"
            f" cycle): contact {first.message}"
        )


@dataclass(frozen=True, kw_only=True)
class _Envelope:
    """The unloaded TE over three mesh cycles and its peak-to-peak value [rad]."""

    roll: NDArray[np.float64]  # [rad] from φ1*
    te: NDArray[np.float64]
    pairs: NDArray[np.float64]
    transfer_te: float
    peak_to_peak: float


def _te_grid(pitch: float, steps_per_pitch: int, transfer: tuple[float, float]
             ) -> NDArray[np.float64]:
    """Uniform steps over three mesh cycles plus every transfer point in range (the
    envelope minima, which a uniform grid steps over) [rad] from φ1*."""
    a, b = transfer
    grid = np.linspace(-1.5 * pitch, 1.5 * pitch, 3 * steps_per_pitch + 1)
    kinks = [t + k * pitch for t in (a, b) for k in range(-3, 4)]
    kinks = [t for t in kinks if grid[0] < t < grid[-1]
             and np.min(np.abs(grid - t)) > 1e-9]
    te_roll = np.unique(np.concatenate([grid, kinks]))
    return te_roll[np.concatenate([[True], np.diff(te_roll) > 1e-9])]


def _envelope(e0: SinglePairTE, pitch: float, steps_per_pitch: int,
              transfer: tuple[float, float], side: str) -> _Envelope:
    roll = _te_grid(pitch, steps_per_pitch, transfer)
    te, curves = te_envelope(e0, pitch, roll, side=side)
    if not np.all(np.isfinite(te)):
        raise ContactError("TCA: non-finite transmission error")
    # p-p = |apex − transfer value|: on the drive side e_0 is concave on the cycle, so its
    # maximum is the apex (e_0(0) = 0, on the grid) and the envelope minimum is at the
    # transfer points; on the coast side (min envelope) it is the other way round
    spline = e0.spline
    a, b = transfer
    apex = float(spline(0.0))
    if SIDE_SENSE[side] > 0:
        transfer_te = float(min(spline(a), spline(b)))
        pp = float(max(float(te.max()), apex) - min(transfer_te, float(te.min())))
    else:
        transfer_te = float(max(spline(a), spline(b)))
        pp = float(max(float(te.max()), transfer_te) - min(apex, float(te.min())))
    return _Envelope(roll=roll, te=te, pairs=curves, transfer_te=transfer_te, peak_to_peak=pp)


def _result(surfaces: ToothSurfaces, pair: _Pair, cycle: _Cycle, envelope: _Envelope,
            on_tooth: OnToothRange, strict: StrictEnvelope) -> TCAResult:
    """Assemble the TCAResult; its arrays read-only (it is cached and shared)."""
    mean = pair.mean
    a, b = cycle.transfer
    path = tuple(p.contact for p in cycle.contacts)
    pc = surfaces.pitch_cone
    return TCAResult(
        side=surfaces.side,
        pinion_teeth=surfaces.pinion_teeth,
        gear_teeth=surfaces.gear_teeth,
        mean=mean.contact,
        mean_pinion_roll=mean.roll,
        mean_gear_roll=float(mean.x[5]),
        # ratio over one full mesh cycle, from the solved contacts at a and b = a + pitch
        ratio=(b - a) / float(cycle.ends[1].x[5] - cycle.ends[0].x[5]),
        ratio_at_mean=mean.contact.ratio,
        transfer_rolls=(a, b),
        path=path,
        path_roll=read_only(cycle.roll),
        path_te=read_only(cycle.te),
        path_on_tooth=read_only(np.array([c.off_tooth is None for c in path])),
        marched=tuple(p.contact for p in pair.contacts),
        marched_roll=read_only(pair.te.roll.copy()),
        marched_te=read_only(pair.te.te.copy()),
        marched_on_tooth=read_only(np.array([p.contact.on_tooth for p in pair.contacts])),
        on_tooth_intervals=on_tooth.intervals,
        on_tooth_boundaries=on_tooth.boundaries,
        te_roll=read_only(envelope.roll),
        te=read_only(envelope.te),
        te_pairs=read_only(envelope.pairs),
        te_peak_to_peak=envelope.peak_to_peak,
        transfer_te=envelope.transfer_te,
        te_strict_roll=read_only(strict.roll),
        te_strict=read_only(strict.te),
        te_peak_to_peak_strict=strict.peak_to_peak,
        strict_gaps=strict.gaps,
        off_tooth=cycle.off_tooth,
        n_solves=pair.n_solves + len(cycle.ends),
        n_evaluations=pair.n_evaluations,
        max_residual=float(max(c.residual for c in path)),
        max_normal_relative_velocity=float(max(abs(c.normal_relative_velocity) for c in path)),
        pitch_cone_point=read_only(pc.point.copy()),
        pitch_cone_normal=read_only(pc.normal(surfaces.side if surfaces.side
                                              in ("drive", "coast") else "drive")),
    )


def run_tca_surfaces(surfaces: ToothSurfaces, *, steps_per_pitch: int = STEPS_PER_PITCH,
                     strict_blank: bool = False, reach: float | None = None) -> TCAResult:
    """Run the TCA of a pair of flanks (see the module docstring).

    Parameters
    ----------
    surfaces : ToothSurfaces
        The contacting flanks, their blank and pitch cone.
    steps_per_pitch : int
        March steps per pinion pitch (>= 8); the default gives 0.5° for N1 = 10.
    strict_blank : bool
        Raise ContactError if a working-cycle contact lies off the tooth.
    reach : float, optional
        March exactly this many pinion pitches each way from the mean position, on the
        tooth or not (the path of extended flanks, for the time-domain mesh table).

    Returns
    -------
    TCAResult
        Mean contact, path, TE (read-only arrays; SI, TE [rad]).

    Raises
    ------
    ConvergenceError
        If a contact solve, the cold start or the apex search fails.
    ContactError
        If the mean contact is off the tooth, no transfer exists, or (``strict_blank``)
        the working cycle leaves the tooth.
    """
    if steps_per_pitch < 8:
        raise ValueError(f"run_tca: steps_per_pitch={steps_per_pitch} must be >= 8")
    solver = ContactSolver(ContactSystem(surfaces))
    ratio = surfaces.ratio
    pitch = 2.0 * math.pi / surfaces.pinion_teeth
    phi0, x0 = solver.cold_start()
    apex = _find_apex(solver, phi0, x0, ratio, pitch)
    pair = _march_pair(solver, apex, _mean_contact(solver, apex), pitch, steps_per_pitch, ratio,
                       reach)
    cycle = _working_cycle(solver, pair, pitch, ratio)
    if strict_blank:
        _raise_if_off_tooth(cycle, pair.mean.roll)
    envelope = _envelope(pair.te, pitch, steps_per_pitch, cycle.transfer, surfaces.side)
    on_tooth = on_tooth_intervals(solver, pair.contacts, pair.mean.roll)
    strict = strict_envelope(pair.te, pitch, on_tooth.intervals, envelope.roll,
                             side=surfaces.side)
    return _result(surfaces, pair, cycle, envelope, on_tooth, strict)
