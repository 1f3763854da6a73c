"""The unloaded gap (ease-off) around a TCA contact and the relative curvatures there.

At the unloaded contact of tooth pair 0 at a pinion roll (from the mean position φ1*),
both members stand at their unloaded rolls φ1′, φ2′.  On the tangent plane at the
contact point r0 with unit normal n (Table-2 sign: out of the pinion flank, toward the
gear) take the grid r0 + ξ·a + η·b.  The line through each node along n pierces the
pinion flank at r0 + ξa + ηb + s_p n and the gear flank at … + s_g n; the **gap** is

    g(ξ, η) = s_g − s_p   [m]     (0 at the contact, >= 0 for flanks that ease off)

computed from the exact surfaces (:mod:`.flank_lines`: the generated pinion envelope by
Newton, the Formate gear cone in closed form), not from a quadratic form.

To second order g ≈ ½ (κ_a ξ² + κ_b η²) with the principal relative curvatures
κ_a <= κ_b along the unit tangents a (``direction_a``) and b = n × a.  They come from
the surfaces' second fundamental forms (:func:`relative_curvature`: finite differences of
each flank's parametrisation, the shape matrices projected on the common tangent plane,
gear minus pinion) and, independently, from the exact gap at small offsets
(:func:`relative_curvature_from_gap`); the tests check that both agree.

``direction_a`` is oriented toward the heel (increasing gear cone distance); the grid
axis ξ runs along it, η along ``direction_b``.

Contact of pair j at pinion roll φ1 is pair 0's at φ1 − j·p1 (identical teeth); the
loaded contact adds that pair's unloaded separation itself.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GeometryDesign
from ..errors import ContactError, DesignError
from ..geometry.arrays import read_only
from ..geometry.surfaces import ToothSurfaces, pinion_settings_of_side, tooth_surfaces
from ..units import DEG, MM, UM
from .analysis import TCAResult
from .api import run_tca
from .contact_point import SolvedContact
from .flank_lines import pinion_batch
from .gap_grid import exact_gap
from .solve import ContactSolver
from .system import ContactSystem

__all__ = ["GapField", "RelativeCurvature", "gap_field", "relative_curvature",
           "relative_curvature_from_gap"]

Array = NDArray[np.float64]

#: finite-difference steps of the second fundamental forms: blade parameter [mm] and
#: cutter angle [rad] (checked against the gap fit; both give the same curvatures to
#: about 1e-6 relative, tests/tca/test_gap.py)
_SFF_STEP_U = 0.02
_SFF_STEP_THETA = 2e-4
#: offsets of the gap fit along the principal directions [mm] (and half of them, for a
#: Richardson step that removes the quartic term)
_FIT_STEP_A = 0.5
_FIT_STEP_B = 0.05
_CACHE = 64


@dataclass(frozen=True, kw_only=True)
class RelativeCurvature:
    """Principal relative curvatures of the two flanks at a contact (S_f).

    Attributes
    ----------
    kappa_a : float
        Smaller principal relative curvature [1/m] (long axis of the contact ellipse).
    kappa_b : float
        Larger one [1/m] (short axis).
    direction_a : ndarray, shape (3,)
        Unit tangent along which ``kappa_a`` acts [-], oriented toward the heel.
    direction_b : ndarray, shape (3,)
        Unit tangent normal × direction_a [-], along which ``kappa_b`` acts.
    """

    kappa_a: float
    kappa_b: float
    direction_a: Array
    direction_b: Array

    def ellipse_semi_axes(self, paint: float) -> tuple[float, float]:
        """Semi-axes √(2 t/κ_a), √(2 t/κ_b) [m] of the quadratic gap's contour g = t.

        Parameters
        ----------
        paint : float
            Gap level t (the paint layer) [m], > 0.

        Returns
        -------
        tuple of float
            (major, minor) [m]; the major is inf if κ_a <= 0.
        """
        major = math.sqrt(2.0 * paint / self.kappa_a) if self.kappa_a > 0.0 else math.inf
        minor = math.sqrt(2.0 * paint / self.kappa_b) if self.kappa_b > 0.0 else math.inf
        return major, minor

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (1/m, and the ratio κ_b/κ_a)."""
        return {
            "kappa_a_per_m": self.kappa_a,
            "kappa_b_per_m": self.kappa_b,
            "curvature_ratio": self.kappa_b / self.kappa_a if self.kappa_a else None,
            "direction_a": [float(v) for v in self.direction_a],
            "direction_b": [float(v) for v in self.direction_b],
        }


@dataclass(frozen=True, kw_only=True)
class GapField:
    """The exact unloaded gap on a tangent-plane grid at one contact (SI, S_f).

    Attributes
    ----------
    roll : float
        Pinion roll from the mean position φ1* [rad].
    gear_roll : float
        The unloaded gear roll of this contact, from φ2* [rad] (so
        ``gear_roll − roll·N1/N2`` is the single-pair TE e_0 at ``roll``).
    origin : ndarray, shape (3,)
        Contact point [m].
    normal : ndarray, shape (3,)
        Unit normal at the contact, out of the pinion flank [-].
    axis_a, axis_b : ndarray, shape (3,)
        The grid axes ξ, η [-]: ``curvature.direction_a`` and ``direction_b``.
    xi : ndarray, shape (n_a,)
        Grid coordinates along ``axis_a`` [m].
    eta : ndarray, shape (n_b,)
        Grid coordinates along ``axis_b`` [m].
    gap : ndarray, shape (n_a, n_b)
        Separation of the flanks along ``normal`` [m]; NaN off the tooth (or where a
        line misses a flank).
    pinion_points : ndarray, shape (n_a, n_b, 3)
        The pinion flank points [m] (of the extended flank, also off the tooth).
    pinion_normals : ndarray, shape (n_a, n_b, 3)
        Their unit normals, out of the pinion flank [-].
    on_tooth : ndarray of bool, shape (n_a, n_b)
        Inside both blanks: face width, gear tip, pinion tip line, u1 >= 0, u2 >= 0.
    curvature : RelativeCurvature
        The relative curvatures at the contact.
    """

    roll: float
    gear_roll: float
    origin: Array
    normal: Array
    axis_a: Array
    axis_b: Array
    xi: Array
    eta: Array
    gap: Array
    pinion_points: Array
    pinion_normals: Array
    on_tooth: NDArray[np.bool_]
    curvature: RelativeCurvature

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (mm, µm, deg)."""
        return {
            "roll_deg": self.roll / DEG,
            "gear_roll_deg": self.gear_roll / DEG,
            "origin_mm": [float(v) / MM for v in self.origin],
            "normal": [float(v) for v in self.normal],
            "axis_a": [float(v) for v in self.axis_a],
            "axis_b": [float(v) for v in self.axis_b],
            "xi_mm": [float(v) / MM for v in self.xi],
            "eta_mm": [float(v) / MM for v in self.eta],
            "gap_um": [[None if math.isnan(v) else float(v) / UM for v in row]
                       for row in self.gap],
            "on_tooth": [[bool(v) for v in row] for row in self.on_tooth],
            "curvature": self.curvature.to_dict(),
        }


# -- the flanks and the contact of a design --------------------------------------------

@dataclass(frozen=True)
class _Flanks:
    surfaces: ToothSurfaces
    system: ContactSystem
    solver: ContactSolver
    tca: TCAResult


def _key(design: GeometryDesign, side: str) -> tuple[Any, ...]:
    """The design data the flanks depend on (hashable)."""
    return (design.gearset, design.gear_machine, pinion_settings_of_side(design, side), side,
            getattr(design, "assembly", None))


@functools.lru_cache(maxsize=_CACHE)
def _flanks_cached(key: tuple[Any, ...], design: GeometryDesign, side: str) -> _Flanks:
    surfaces = tooth_surfaces(design, side=side)
    system = ContactSystem(surfaces)
    return _Flanks(surfaces, system, ContactSolver(system), run_tca(design, side=side))


def _flanks(design: GeometryDesign, side: str) -> _Flanks:
    key = _key(design, side)
    return _flanks_cached(key, design, side)


def _x_of(contact_parameters: Array, gear_roll: float) -> Array:
    u1, th1, phic, u2, th2 = (float(v) for v in contact_parameters)
    return np.array([u1 / MM, th1, phic, u2 / MM, th2, gear_roll])


@functools.lru_cache(maxsize=4 * _CACHE)
def _contact_cached(key: tuple[Any, ...], design: GeometryDesign, side: str, roll: float
                    ) -> SolvedContact:
    fl = _flanks_cached(key, design, side)
    res = fl.tca
    marched = res.marched_roll
    step = float(np.max(np.diff(marched))) if marched.size > 1 else 0.0
    if not (marched[0] - step <= roll <= marched[-1] + step):
        raise ContactError(
            f"gap: pinion roll {roll / DEG:+.3f} deg from the mean position is outside the"
            f" marched path of pair 0 ({marched[0] / DEG:+.2f} to {marched[-1] / DEG:+.2f}"
            " deg)")
    near = res.marched[int(np.argmin(np.abs(marched - roll)))]
    phi = res.mean_pinion_roll + roll
    x = _x_of(near.parameters, near.gear_roll)
    dx, _ = fl.system.tangent(x, near.pinion_roll)
    return fl.solver.solve_contact(phi, x + dx * (phi - near.pinion_roll), check_blank=False)


def _contact(design: GeometryDesign, roll: float, side: str) -> tuple[_Flanks, SolvedContact]:
    if not math.isfinite(roll):
        raise DesignError(f"gap: roll={roll!r}, expected a finite pinion roll [rad]")
    key = _key(design, side)
    return _flanks_cached(key, design, side), _contact_cached(key, design, side, float(roll))


# -- the relative curvature ---------------------------------------------------------------

def _heel_direction(surfaces: ToothSurfaces, point_mm: Array) -> Array:
    """Gradient of the gear cone distance at a point (toward the heel), S_f [-]."""
    pc = surfaces.pitch_cone
    g = pc.gear_pitch_angle
    y, z = point_mm[1], point_mm[2] - surfaces.offset / MM
    radius = math.hypot(y, z)
    return np.array([-math.cos(g), math.sin(g) * y / radius, math.sin(g) * z / radius])


def _tangent_basis(normal: Array, toward: Array) -> tuple[Array, Array]:
    """Orthonormal tangent pair (e1 along ``toward`` projected, e2 = n × e1)."""
    e1 = toward - (toward @ normal) * normal
    e1 = e1 / np.linalg.norm(e1)
    return e1, np.cross(normal, e1)


def _shape_matrix(points: Array, h1: float, h2: float, normal: Array, basis: Array) -> Array:
    """Hessian [1/mm] of a surface's height along ``normal`` over the tangent basis.

    ``points`` (3, 3, 3): the surface at parameter offsets (i h1, j h2), i, j = −1, 0, 1.
    """
    r1 = (points[2, 1] - points[0, 1]) / (2.0 * h1)
    r2 = (points[1, 2] - points[1, 0]) / (2.0 * h2)
    r11 = (points[2, 1] - 2.0 * points[1, 1] + points[0, 1]) / h1**2
    r22 = (points[1, 2] - 2.0 * points[1, 1] + points[1, 0]) / h2**2
    r12 = (points[2, 2] - points[2, 0] - points[0, 2] + points[0, 0]) / (4.0 * h1 * h2)
    jac = np.column_stack([r1, r2])
    second = np.array([[r11 @ normal, r12 @ normal], [r12 @ normal, r22 @ normal]])
    proj = np.linalg.solve(jac.T @ jac, jac.T @ basis)  # tangent coords -> parameters
    return np.asarray(proj.T @ second @ proj)


def _pinion_stencil(cs: ContactSystem, x: Array, phi1: float) -> Array:
    """Pinion flank points [mm] at (u1 ± h, θ1 ± h), φc solved from f = 0."""
    i, j = np.meshgrid([-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0], indexing="ij")
    u1 = x[0] + _SFF_STEP_U * i.ravel()
    th1 = x[1] + _SFF_STEP_THETA * j.ravel()
    phic = np.full(9, x[2])
    for _ in range(30):
        b = pinion_batch(cs, u1, th1, phic, phi1)
        step = b.meshing / b.d_meshing[:, 2]
        phic = phic - step
        if np.max(np.abs(step)) < 1e-15:
            break
    return pinion_batch(cs, u1, th1, phic, phi1).point.reshape(3, 3, 3)


def _gear_stencil(cs: ContactSystem, x: Array) -> Array:
    out = np.empty((3, 3, 3))
    for a, di in enumerate((-1.0, 0.0, 1.0)):
        for b, dj in enumerate((-1.0, 0.0, 1.0)):
            out[a, b] = cs.gear(x[3] + _SFF_STEP_U * di, x[4] + _SFF_STEP_THETA * dj, x[5],
                                False)[0]
    return out


def _principal(hessian: Array, basis: Array, heel: Array) -> tuple[float, float, Array]:
    """(κ_a, κ_b [1/mm], direction_a) of a 2×2 gap Hessian in ``basis`` (3, 2)."""
    values, vectors = np.linalg.eigh(0.5 * (hessian + hessian.T))
    direction = basis @ vectors[:, 0]
    if direction @ heel < 0.0:
        direction = -direction
    return float(values[0]), float(values[1]), direction / np.linalg.norm(direction)


def _curvature(fl: _Flanks, solved: SolvedContact) -> RelativeCurvature:
    cs, x, phi1 = fl.system, solved.x, solved.roll
    normal = np.asarray(solved.contact.normal)
    point_mm = solved.contact.point / MM
    heel = _heel_direction(fl.surfaces, point_mm)
    e1, e2 = _tangent_basis(normal, heel)
    basis = np.column_stack([e1, e2])
    h_pinion = _shape_matrix(_pinion_stencil(cs, x, phi1), _SFF_STEP_U, _SFF_STEP_THETA,
                             normal, basis)
    h_gear = _shape_matrix(_gear_stencil(cs, x), _SFF_STEP_U, _SFF_STEP_THETA, normal, basis)
    ka, kb, da = _principal(h_gear - h_pinion, basis, heel)
    return _make_curvature(ka, kb, da, normal)


def _make_curvature(ka_mm: float, kb_mm: float, direction_a: Array, normal: Array
                    ) -> RelativeCurvature:
    return RelativeCurvature(kappa_a=ka_mm / MM, kappa_b=kb_mm / MM,
                             direction_a=read_only(direction_a),
                             direction_b=read_only(np.cross(normal, direction_a)))


@functools.lru_cache(maxsize=4 * _CACHE)
def _curvature_cached(key: tuple[Any, ...], design: GeometryDesign, side: str, roll: float
                      ) -> RelativeCurvature:
    fl = _flanks_cached(key, design, side)
    return _curvature(fl, _contact_cached(key, design, side, roll))


def relative_curvature(design: GeometryDesign, roll: float, *, side: str = "drive"
                       ) -> RelativeCurvature:
    """Principal relative curvatures at the unloaded contact of pair 0 (cached).

    From the second fundamental forms of the two flanks (finite differences of their
    parametrisations in (u, θ), the pinion's cradle angle solved from the generation
    meshing equation), projected on the common tangent plane: gear minus pinion, so that
    the gap is ½ (κ_a ξ² + κ_b η²) to second order.

    Parameters
    ----------
    design : GeometryDesign
        As for :func:`~.api.run_tca`.
    roll : float
        Pinion roll from the mean position φ1* [rad], on pair 0's marched path.
    side : {"drive", "coast"}
        Flank pair.

    Returns
    -------
    RelativeCurvature
        κ_a <= κ_b [1/m] and their directions in S_f.

    Raises
    ------
    ContactError
        If the roll is outside the marched path.
    """
    _contact(design, roll, side)  # checks the roll, solves and caches the contact
    return _curvature_cached(_key(design, side), design, side, float(roll))


# -- the exact gap ---------------------------------------------------------------------

def _check_grid(half_width_a: float, half_width_b: float, n_a: int, n_b: int) -> None:
    for name, value in (("half_width_a", half_width_a), ("half_width_b", half_width_b)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
            raise DesignError(f"gap_field: {name}={value!r}, expected a length > 0 [m]")
    for name, count in (("n_a", n_a), ("n_b", n_b)):
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
            raise DesignError(f"gap_field: {name}={count!r}, expected a whole number >= 1")


@functools.lru_cache(maxsize=_CACHE)
def _gap_cached(key: tuple[Any, ...], design: GeometryDesign, side: str, roll: float,
                half_a: float, half_b: float, n_a: int, n_b: int) -> GapField:
    fl = _flanks_cached(key, design, side)
    solved = _contact_cached(key, design, side, roll)
    curvature = _curvature_cached(key, design, side, roll)
    xi = np.linspace(-half_a, half_a, n_a) if n_a > 1 else np.zeros(1)
    eta = np.linspace(-half_b, half_b, n_b) if n_b > 1 else np.zeros(1)
    a, b = np.asarray(curvature.direction_a), np.asarray(curvature.direction_b)
    gap, points, normals, on = exact_gap(fl.system, solved, a, b, xi / MM, eta / MM)
    gap_m = np.where(on, gap * MM, np.nan)
    cp = solved.contact
    return GapField(
        roll=roll, gear_roll=cp.gear_roll - fl.tca.mean_gear_roll,
        origin=read_only(np.array(cp.point)), normal=read_only(np.array(cp.normal)),
        axis_a=curvature.direction_a, axis_b=curvature.direction_b,
        xi=read_only(xi), eta=read_only(eta), gap=read_only(gap_m),
        pinion_points=read_only(points * MM), pinion_normals=read_only(normals),
        on_tooth=read_only(on), curvature=curvature)


def gap_field(design: GeometryDesign, roll: float, *, half_width_a: float,
              half_width_b: float, n_a: int, n_b: int, side: str = "drive") -> GapField:
    """The exact separation of the flanks on a tangent-plane grid at the unloaded
    contact of pair 0 at pinion roll ``roll`` (from φ1*), from the exact surfaces.

    Cached per design, side, roll and grid; the arrays of the result are read-only.

    Parameters
    ----------
    design : GeometryDesign
        As for :func:`~.api.run_tca`.
    roll : float
        Pinion roll from the mean position φ1* [rad], on pair 0's marched path.
    half_width_a, half_width_b : float
        Half extents of the grid along ``direction_a`` and ``direction_b`` [m].
    n_a, n_b : int
        Grid nodes along each axis (odd counts put a node on the contact).
    side : {"drive", "coast"}
        Flank pair.

    Returns
    -------
    GapField
        Gap [m] (NaN off the tooth), pinion points and normals, on-tooth mask and the
        relative curvatures.

    Raises
    ------
    DesignError
        If a grid argument is not valid.
    ContactError
        If the roll is outside the marched path.
    """
    _check_grid(half_width_a, half_width_b, n_a, n_b)
    _contact(design, roll, side)
    return _gap_cached(_key(design, side), design, side, float(roll), float(half_width_a),
                       float(half_width_b), int(n_a), int(n_b))


def _gap_at(fl: _Flanks, solved: SolvedContact, offsets_mm: Array, axis: Array) -> Array:
    """Exact gap [mm] at points offset along one tangent ``axis``."""
    normal = np.asarray(solved.contact.normal)
    other = np.cross(normal, axis)
    gap, *_ = exact_gap(fl.system, solved, axis, other, offsets_mm, np.zeros(1))
    return gap[:, 0]


def relative_curvature_from_gap(design: GeometryDesign, roll: float, *,
                                side: str = "drive") -> RelativeCurvature:
    """The relative curvatures fitted to the exact gap at small offsets.

    The gap's Hessian on the tangent plane by central differences (offsets 0.5 mm
    along the long axis, 0.05 mm across, each with a Richardson step at half the
    offset), iterated once in its own principal axes.  An independent check of
    :func:`relative_curvature`, which uses the surfaces' second fundamental forms.

    Parameters
    ----------
    design : GeometryDesign
        As for :func:`~.api.run_tca`.
    roll : float
        Pinion roll from the mean position φ1* [rad].
    side : {"drive", "coast"}
        Flank pair.

    Returns
    -------
    RelativeCurvature
        κ_a <= κ_b [1/m] and their directions in S_f (toward the heel).
    """
    fl, solved = _contact(design, roll, side)
    normal = np.asarray(solved.contact.normal)
    heel = _heel_direction(fl.surfaces, solved.contact.point / MM)
    e1, e2 = _tangent_basis(normal, heel)
    for _ in range(2):
        basis = np.column_stack([e1, e2])
        second = np.empty((2, 2))
        for i, (axis, h) in enumerate(((e1, _FIT_STEP_A), (e2, _FIT_STEP_B))):
            g = _gap_at(fl, solved, np.array([-h, -0.5 * h, 0.5 * h, h]), axis)
            d_h = (g[0] + g[3]) / h**2
            d_half = (g[1] + g[2]) / (0.5 * h) ** 2
            second[i, i] = (4.0 * d_half - d_h) / 3.0  # Richardson: the h² term removed
        h = _FIT_STEP_B
        diag = (e1 + e2) / math.sqrt(2.0)
        anti = (e1 - e2) / math.sqrt(2.0)
        gp = _gap_at(fl, solved, np.array([-h, h]), diag)
        gm = _gap_at(fl, solved, np.array([-h, h]), anti)
        # g(d) − g(a) along the two diagonals = 2 H12 h² (second order)
        second[0, 1] = second[1, 0] = (np.sum(gp) - np.sum(gm)) / (2.0 * h**2)
        ka, kb, da = _principal(second, basis, heel)
        e1, e2 = da, np.cross(normal, da)
    return _make_curvature(ka, kb, e1, normal)
