"""Tooth contact analysis over the mesh cycle: mean position, path, TE (docs/tca.md, steps 4–8).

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
   cycles (Fig. 2), the working-cycle path of contact and the mesh vectors h(φ) along it.

Contact that leaves the tooth (blank check, blade tips) inside the working cycle is
reported in ``off_tooth``; with ``strict_blank=True`` it raises ContactError instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..errors import ContactError, ConvergenceError
from ..geometry.arrays import read_only
from ..geometry.blank import OffTooth
from ..geometry.surfaces import ToothSurfaces
from ..units import ARCSEC, DEG, MM
from .solve import ContactPoint, ContactSolver, CorrectorResult, SolvedContact, hermite_predict
from .system import ContactSystem
from .transmission_error import SinglePairTE, te_envelope, transfer_point

__all__ = ["STEPS_PER_PITCH", "March", "OffToothPoint", "TCAResult", "march_contact",
           "run_tca_surfaces"]

#: default march step: one pinion pitch / 72 (0.5° for N1 = 10)
STEPS_PER_PITCH = 72
_APEX_TOL = 1e-11  # [rad] secant stop on φ1*
_MAX_APEX_ITER = 30
_ROLL_TOL = 1e-12  # [rad] two roll angles closer than this are the same node


@dataclass(frozen=True, kw_only=True)
class OffToothPoint(OffTooth):
    """A working-cycle contact off the tooth: ``roll`` [rad] from φ1*, reason, detail."""

    roll: float


@dataclass(frozen=True, kw_only=True)
class TCAResult:
    """Result of a TCA (SI; rolls relative to the mean position unless named otherwise).

    The arrays are read-only: results are cached and shared (:func:`run_tca`).

    Attributes
    ----------
    side : str
        "drive" or "coast".
    pinion_teeth, gear_teeth : int
        N1, N2 [-].
    mean : ContactPoint
        Contact at the mean position (the TE apex).
    mean_pinion_roll, mean_gear_roll : float
        φ1*, φ2* [rad].
    ratio : float
        (φ1′(b) − φ1′(a)) / (φ2′(b) − φ2′(a)) over one mesh cycle [-].
    ratio_at_mean : float
        Instantaneous dφ1′/dφ2′ at φ1* [-].
    transfer_rolls : tuple of float
        Transfer points a, b [rad] from φ1*.
    path : tuple of ContactPoint
        The working cycle a..b of one pair.
    path_roll, path_te : ndarray
        Roll [rad] from φ1* and single-pair TE e_0 [rad] along the path.
    path_on_tooth : ndarray of bool
        Whether each path contact lies on the tooth.
    marched : tuple of ContactPoint
        Every solved contact of the pair, in roll order.
    marched_roll, marched_te : ndarray
        Their roll [rad] from φ1* and TE [rad].
    te_roll, te : ndarray
        Three mesh cycles of roll [rad] from φ1* and the unloaded TE envelope [rad].
    te_pairs : ndarray, shape (7, n)
        Per-pair TE curves [rad], −inf where a pair has no contact.
    te_peak_to_peak : float
        Apex TE − TE at the transfer points [rad].
    transfer_te : float
        Single-pair TE e_0 at the transfer points (= the envelope minimum) [rad].
    off_tooth : tuple of OffToothPoint
        Working-cycle contacts off the tooth: roll [rad] from φ1*, reason, detail.
    n_solves, n_evaluations : int
        Contact solves, and residual evaluations of the march and apex solves.
    max_residual : float
        Max |F| over the path [mm, rad].
    max_normal_relative_velocity : float
        Max |n·v12| over the path [m/rad].
    pitch_cone_point, pitch_cone_normal : ndarray
        The pitch-cone mesh point [m] and normal [-] of the side.
    """

    side: str
    pinion_teeth: int
    gear_teeth: int
    mean: ContactPoint
    mean_pinion_roll: float
    mean_gear_roll: float
    ratio: float
    ratio_at_mean: float
    transfer_rolls: tuple[float, float]
    path: tuple[ContactPoint, ...]
    path_roll: NDArray[np.float64]
    path_te: NDArray[np.float64]
    path_on_tooth: NDArray[np.bool_]
    marched: tuple[ContactPoint, ...]
    marched_roll: NDArray[np.float64]
    marched_te: NDArray[np.float64]
    te_roll: NDArray[np.float64]
    te: NDArray[np.float64]
    te_pairs: NDArray[np.float64]
    te_peak_to_peak: float
    transfer_te: float
    off_tooth: tuple[OffToothPoint, ...]
    n_solves: int
    n_evaluations: int
    max_residual: float
    max_normal_relative_velocity: float
    pitch_cone_point: NDArray[np.float64]
    pitch_cone_normal: NDArray[np.float64]

    @property
    def pitch(self) -> float:
        """Pinion angular pitch 2π/N1 [rad]."""
        return 2.0 * math.pi / self.pinion_teeth

    @property
    def warnings(self) -> tuple[str, ...]:
        """Plain-text warnings about the result (empty if the whole cycle is on the tooth).

        Working-cycle points off the tooth are kept in the path and the TE (computed on
        the extended flanks, as the paper's TCA, which has no blank limits) but left out
        of the mean mesh vectors of :func:`tca_mesh_vectors`.
        """
        if not self.off_tooth:
            return ()
        rolls = [o.roll for o in self.off_tooth]
        reasons = sorted({o.reason.value for o in self.off_tooth})
        return (
            f"{len(self.off_tooth)} of {len(self.path)} working-cycle path points (pinion roll"
            f" {min(rolls) / DEG:+.2f} to {max(rolls) / DEG:+.2f} deg from the mean position)"
            f" are off the tooth ({'; '.join(reasons)}): they stay in the path and the TE"
            " (extended flanks, no edge contact) and are flagged in path_on_tooth; the mean"
            " mesh vectors (mesh_h1_mean, mesh_h2_mean) leave them out",
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the keys of docs/design-file.md; mm, deg, arcsec)."""
        return {
            "side": self.side,
            "mean_point_mm": [float(v) / MM for v in self.mean.point],
            "mean_normal": [float(v) for v in self.mean.normal],
            "mean_pinion_roll_deg": self.mean_pinion_roll / DEG,
            "mean_gear_roll_deg": self.mean_gear_roll / DEG,
            "pitch_cone_point_mm": [float(v) / MM for v in self.pitch_cone_point],
            "pitch_cone_normal": [float(v) for v in self.pitch_cone_normal],
            "ratio": self.ratio,
            "ratio_at_mean": self.ratio_at_mean,
            "nominal_ratio": self.gear_teeth / self.pinion_teeth,
            "transfer_rolls_deg": [t / DEG for t in self.transfer_rolls],
            "te_peak_to_peak_arcsec": self.te_peak_to_peak / ARCSEC,
            "transfer_te_arcsec": self.transfer_te / ARCSEC,
            "te_pinion_roll_deg": [float(v) / DEG for v in self.te_roll],
            "te_arcsec": [float(v) / ARCSEC for v in self.te],
            "path_pinion_roll_deg": [float(v) / DEG for v in self.path_roll],
            "path_point_mm": [[float(c) / MM for c in p.point] for p in self.path],
            "path_normal": [[float(c) for c in p.normal] for p in self.path],
            "path_te_arcsec": [float(v) / ARCSEC for v in self.path_te],
            "path_on_tooth": [bool(v) for v in self.path_on_tooth],
            "path_gear_cone_distance_mm": [
                None if p.blank is None else p.blank.cone_distance / MM for p in self.path],
            "path_gear_height_mm": [
                None if p.blank is None else p.blank.height / MM for p in self.path],
            "off_tooth": [{"pinion_roll_deg": o.roll / DEG, "reason": o.message}
                          for o in self.off_tooth],
            "warnings": list(self.warnings),
            "mean_contact": self.mean.to_dict(),
            "n_solves": self.n_solves,
            "n_evaluations": self.n_evaluations,
            "max_residual": self.max_residual,
            "max_normal_relative_velocity_m_per_rad": self.max_normal_relative_velocity,
        }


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
                steps_per_pitch: int, ratio: float) -> _Pair:
    """March both ways from the mean: at least half a pitch plus a margin each way, then
    on while the contact stays on the tooth, at most 1.25 pitches."""
    h = pitch / steps_per_pitch
    min_steps, max_steps = steps_per_pitch // 2 + 3, int(1.25 * steps_per_pitch)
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
              transfer: tuple[float, float]) -> _Envelope:
    roll = _te_grid(pitch, steps_per_pitch, transfer)
    te, curves = te_envelope(e0, pitch, roll)
    if not np.all(np.isfinite(te)):
        raise ContactError("TCA: non-finite transmission error")
    # p-p = apex − transfer value: e_0 is concave on the cycle, so its maximum is the apex
    # (e_0(0) = 0, on the grid) and the envelope minimum is at the transfer points
    spline = e0.spline
    a, b = transfer
    transfer_te = float(min(spline(a), spline(b)))
    pp = float(max(float(te.max()), float(spline(0.0))) - min(transfer_te, float(te.min())))
    return _Envelope(roll=roll, te=te, pairs=curves, transfer_te=transfer_te, peak_to_peak=pp)


def _result(surfaces: ToothSurfaces, pair: _Pair, cycle: _Cycle, envelope: _Envelope
            ) -> TCAResult:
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
        te_roll=read_only(envelope.roll),
        te=read_only(envelope.te),
        te_pairs=read_only(envelope.pairs),
        te_peak_to_peak=envelope.peak_to_peak,
        transfer_te=envelope.transfer_te,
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
                     strict_blank: bool = False) -> TCAResult:
    """Run the TCA of a pair of flanks (see the module docstring).

    Parameters
    ----------
    surfaces : ToothSurfaces
        The contacting flanks, their blank and pitch cone.
    steps_per_pitch : int
        March steps per pinion pitch (>= 8); the default gives 0.5° for N1 = 10.
    strict_blank : bool
        Raise ContactError if a working-cycle contact lies off the tooth.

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
    pair = _march_pair(solver, apex, _mean_contact(solver, apex), pitch, steps_per_pitch, ratio)
    cycle = _working_cycle(solver, pair, pitch, ratio)
    if strict_blank:
        _raise_if_off_tooth(cycle, pair.mean.roll)
    envelope = _envelope(pair.te, pitch, steps_per_pitch, cycle.transfer)
    return _result(surfaces, pair, cycle, envelope)
