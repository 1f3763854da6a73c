"""Tooth contact analysis over the mesh cycle: mean position, path, TE (spec §11–§14).

``run_tca`` (the orchestrator):

1. cold start near the pitch point (no user start values, §10);
2. the mean position φ1*, φ2* = the TE apex, where dφ2′/dφ1′ = N1/N2 (T10), found by a
   secant iteration on the instantaneous ratio from the contact tangent;
3. a march over the pinion roll angle from φ1* in both directions (step = pitch/72 =
   0.5° by default) with predictor–corrector continuation, at least half a pitch plus
   a margin each way and on while the contact stays on the tooth;
4. the single-pair TE, its transfer points, the unloaded TE envelope over three mesh
   cycles (Fig. 2), the working-cycle path of contact and the mesh vectors h(φ) along it.

Contact that leaves the tooth (blank check, blade tips) inside the working cycle is
reported in ``off_tooth``; with ``strict_blank=True`` it raises ContactError instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ContactError, ConvergenceError
from ..geometry.surfaces import ToothSurfaces
from ..units import ARCSEC, DEG, MM
from .solve import ContactPoint, ContactSolver, hermite_predict
from .system import ContactSystem
from .transmission_error import SinglePairTE, te_envelope, transfer_point

__all__ = ["TCAResult", "run_tca_surfaces", "STEPS_PER_PITCH"]

#: default march step: one pinion pitch / 72 (0.5° for N1 = 10)
STEPS_PER_PITCH = 72
_APEX_TOL = 1e-11  # [rad] secant stop on φ1*
_MAX_APEX_ITER = 30


@dataclass(frozen=True, kw_only=True)
class TCAResult:
    """Result of a TCA (SI; rolls relative to the mean position unless named otherwise)."""

    side: str
    pinion_teeth: int
    gear_teeth: int
    mean: ContactPoint  # contact at the mean position (TE apex)
    mean_pinion_roll: float  # φ1* [rad]
    mean_gear_roll: float  # φ2* [rad]
    ratio: float  # (φ1′(b) − φ1′(a)) / (φ2′(b) − φ2′(a)) over one mesh cycle [-]
    ratio_at_mean: float  # instantaneous dφ1′/dφ2′ at φ1* [-]
    transfer_rolls: tuple[float, float]  # transfer points a, b [rad] from φ1*
    path: tuple[ContactPoint, ...]  # working cycle a..b of one pair
    path_roll: NDArray[np.float64]  # [rad] from φ1*
    path_te: NDArray[np.float64]  # single-pair TE e_0 [rad]
    path_on_tooth: NDArray[np.bool_]
    marched: tuple[ContactPoint, ...]  # every solved point of the pair, in roll order
    marched_roll: NDArray[np.float64]  # [rad] from φ1*
    marched_te: NDArray[np.float64]  # [rad]
    te_roll: NDArray[np.float64]  # three mesh cycles, [rad] from φ1*
    te: NDArray[np.float64]  # unloaded TE envelope [rad]
    te_pairs: NDArray[np.float64]  # per-pair curves, −inf where a pair has no contact
    te_peak_to_peak: float  # apex TE − TE at the transfer points [rad]
    transfer_te: float  # single-pair TE e_0 at the transfer points (= the envelope minimum) [rad]
    off_tooth: tuple[tuple[float, str], ...]  # (roll [rad] from φ1*, reason) in the cycle
    n_solves: int
    n_evaluations: int  # residual evaluations of all corrector solves
    max_residual: float  # max |F| over the path [mm, rad]
    max_normal_relative_velocity: float  # max |n·v12| over the path [m/rad]
    pitch_cone_point: NDArray[np.float64]  # [m]
    pitch_cone_normal: NDArray[np.float64]  # [-]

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
        rolls = [r for r, _ in self.off_tooth]
        reasons = sorted({why.split(" (", 1)[0] for _, why in self.off_tooth})
        return (
            f"{len(self.off_tooth)} of {len(self.path)} working-cycle path points (pinion roll"
            f" {min(rolls) / DEG:+.2f} to {max(rolls) / DEG:+.2f} deg from the mean position)"
            f" are off the tooth ({'; '.join(reasons)}): they stay in the path and the TE"
            " (extended flanks, no edge contact) and are flagged in path_on_tooth; the mean"
            " mesh vectors (mesh_h1_mean, mesh_h2_mean) leave them out",
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (design-file.md keys; mm, deg, arcsec)."""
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
            "off_tooth": [{"pinion_roll_deg": r / DEG, "reason": why}
                          for r, why in self.off_tooth],
            "warnings": list(self.warnings),
            "mean_contact": self.mean.to_dict(),
            "n_solves": self.n_solves,
            "n_evaluations": self.n_evaluations,
            "max_residual": self.max_residual,
            "max_normal_relative_velocity_m_per_rad": self.max_normal_relative_velocity,
        }


def _on_tooth(solver: ContactSolver, cp: ContactPoint) -> tuple[bool, str]:
    try:
        solver.check_on_tooth(cp)
    except ContactError as exc:
        return False, str(exc).split(": contact ", 1)[-1]
    return True, ""


def _find_apex(solver: ContactSolver, phi0: float, x0: NDArray[np.float64], ratio: float,
               pitch: float):
    """Secant on g(φ) = dφ2′/dφ1′ − N1/N2, continuation by the contact tangent."""
    cs = solver.system
    target = 1.0 / ratio

    def at(phi: float, x_start: NDArray[np.float64]):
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
            return phi_b, x_b, n_sol, n_ev
    raise ConvergenceError(
        f"TCA mean position: the TE apex search did not converge (last pinion roll"
        f" {phi_b / DEG:.4f} deg, ratio error {g_b:.3g})"
    )


def _march(solver: ContactSolver, phi_s: float, x_s: NDArray[np.float64], h: float,
           min_steps: int, max_steps: int):
    """March from the mean position in steps h (signed); keep going to ``min_steps``
    even off the tooth, then while on the tooth, up to ``max_steps``."""
    cs = solver.system
    dx_s, _ = cs.tangent(x_s, phi_s)
    hist = [(phi_s, x_s, dx_s)]
    out: list[tuple[float, NDArray[np.float64], ContactPoint]] = []
    n_ev = 0
    for j in range(1, max_steps + 1):
        phi = phi_s + j * h
        if len(hist) < 2:
            xp = x_s + dx_s * h
        else:
            (pa, xa, dxa), (pb, xb, dxb) = hist[-2:]
            xp = hermite_predict(pa, xa, dxa, pb, xb, dxb, phi)
        c = solver.correct(phi, xp)
        n_ev += c.nfev
        cp = solver.contact(phi, c.x, (c.message, c.nfev, c.residual), check_blank=False)
        dx = solver.last_tangent
        hist.append((phi, c.x, dx))
        out.append((phi, c.x, cp))
        on, _ = _on_tooth(solver, cp)
        if j >= min_steps and not on:
            break
    return out, n_ev


def run_tca_surfaces(surfaces: ToothSurfaces, *, steps_per_pitch: int = STEPS_PER_PITCH,
                     strict_blank: bool = False) -> TCAResult:
    """Run the TCA of a pair of flanks (see the module docstring)."""
    if steps_per_pitch < 8:
        raise ValueError(f"run_tca: steps_per_pitch={steps_per_pitch} must be >= 8")
    cs = ContactSystem(surfaces)
    solver = ContactSolver(cs)
    n1, n2 = surfaces.pinion_teeth, surfaces.gear_teeth
    ratio_nom = n2 / n1
    pitch = 2.0 * math.pi / n1
    phi0, x0 = solver.cold_start()
    phi_s, x_s, n_sol, n_ev = _find_apex(solver, phi0, x0, ratio_nom, pitch)
    mean = solver.contact(phi_s, x_s, ("TE apex", 0, float(np.max(np.abs(
        cs.residual(x_s, phi_s))))), check_blank=False)
    on, why = _on_tooth(solver, mean)
    if not on:
        raise ContactError(
            f"TCA at the mean position (pinion roll {phi_s / DEG:.4f} deg): contact {why};"
            " the machine settings give no contact on the tooth"
        )
    h = pitch / steps_per_pitch
    min_steps = steps_per_pitch // 2 + 3
    max_steps = int(1.25 * steps_per_pitch)
    fwd, nf = _march(solver, phi_s, x_s, h, min_steps, max_steps)
    bwd, nb = _march(solver, phi_s, x_s, -h, min_steps, max_steps)
    n_ev += nf + nb
    n_sol += len(fwd) + len(bwd)
    pts = [(p, x, c) for p, x, c in reversed(bwd)] + [(phi_s, x_s, mean)] + fwd
    phi2_s = float(x_s[5])
    rolls = np.array([p - phi_s for p, _, _ in pts])
    tes = np.array([(x[5] - phi2_s) - (p - phi_s) / ratio_nom for p, x, _ in pts])
    slopes = np.array([1.0 / c.ratio - 1.0 / ratio_nom for _, _, c in pts])
    e0 = SinglePairTE(roll=rolls, te=tes, slope=slopes)
    a = transfer_point(e0, pitch, -1)
    b = transfer_point(e0, pitch, +1)
    # contacts at the transfer points, predicted from the nearest solved node
    ends = []
    for t in (a, b):
        k = int(np.argmin(np.abs(rolls - t)))
        phi = phi_s + t
        xk = pts[k][1]
        dxk, _ = cs.tangent(xk, pts[k][0])
        cp, xt = solver.solve(phi, xk + dxk * (phi - pts[k][0]), check_blank=False)
        n_sol += 1
        ends.append((phi, xt, cp))
    inner = [(p, x, c) for p, x, c in pts if a + 1e-12 < p - phi_s < b - 1e-12]
    path_pts = [ends[0]] + inner + [ends[1]]
    path = tuple(c for _, _, c in path_pts)
    path_roll = np.array([p - phi_s for p, _, _ in path_pts])
    path_te = np.array([(x[5] - phi2_s) - (p - phi_s) / ratio_nom for p, x, _ in path_pts])
    flags = [_on_tooth(solver, c) for c in path]
    off = tuple((float(r), why) for r, (ok, why) in zip(path_roll, flags, strict=True) if not ok)
    if strict_blank and off:
        r, why = off[0]
        raise ContactError(
            f"TCA at pinion roll {(phi_s + r) / DEG:.4f} deg ({r / DEG:+.3f} deg from the mean"
            f" position, inside the working cycle): contact {why}"
        )
    # ratio over one full mesh cycle, from the solved contacts at a and b = a + pitch
    d_gear = float(ends[1][1][5] - ends[0][1][5])
    ratio_cycle = (b - a) / d_gear
    # TE grid: uniform steps over three mesh cycles plus every transfer point in range
    # (the envelope minima, which a uniform grid steps over)
    grid = np.linspace(-1.5 * pitch, 1.5 * pitch, 3 * steps_per_pitch + 1)
    kinks = [t + k * pitch for t in (a, b) for k in range(-3, 4)]
    kinks = [t for t in kinks if grid[0] < t < grid[-1]
             and np.min(np.abs(grid - t)) > 1e-9]
    te_roll = np.unique(np.concatenate([grid, kinks]))
    te_roll = te_roll[np.concatenate([[True], np.diff(te_roll) > 1e-9])]
    te, curves = te_envelope(e0, pitch, te_roll)
    if not np.all(np.isfinite(te)):
        raise ContactError("TCA: non-finite transmission error")
    # p-p = apex − transfer value: e_0 is concave on the cycle, so its maximum is the apex
    # (e_0(0) = 0, on the grid) and the envelope minimum is at the transfer points
    spline = e0.spline
    transfer_te = float(min(spline(a), spline(b)))
    pp = float(max(float(te.max()), float(spline(0.0))) - min(transfer_te, float(te.min())))
    res = max(c.residual for c in path)
    nv = max(abs(c.normal_relative_velocity) for c in path)
    pc = surfaces.pitch_cone
    return TCAResult(
        side=surfaces.side,
        pinion_teeth=n1,
        gear_teeth=n2,
        mean=mean,
        mean_pinion_roll=phi_s,
        mean_gear_roll=phi2_s,
        ratio=ratio_cycle,
        ratio_at_mean=mean.ratio,
        transfer_rolls=(a, b),
        path=path,
        path_roll=path_roll,
        path_te=path_te,
        path_on_tooth=np.array([ok for ok, _ in flags]),
        marched=tuple(c for _, _, c in pts),
        marched_roll=rolls,
        marched_te=tes,
        te_roll=te_roll,
        te=te,
        te_pairs=curves,
        te_peak_to_peak=pp,
        transfer_te=transfer_te,
        off_tooth=off,
        n_solves=n_sol,
        n_evaluations=n_ev,
        max_residual=float(res),
        max_normal_relative_velocity=float(nv),
        pitch_cone_point=pc.point.copy(),
        pitch_cone_normal=pc.normal(surfaces.side if surfaces.side in ("drive", "coast")
                                    else "drive"),
    )
