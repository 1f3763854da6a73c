"""The finite-element tooth compliance (hypoid_exu.ltca.tooth_fe, docs/ltca.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import skfem

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.ltca.tooth import STEEL_POISSON_RATIO, STEEL_YOUNG_MODULUS
from hypoid_exu.ltca.tooth_fe import (
    COARSE_TOOTH_MESH,
    FEToothCompliance,
    ToothMesh,
    boussinesq_displacement,
    fe_tooth_compliance,
)
from hypoid_exu.ltca.tooth_fe_solver import elastic_solver
from hypoid_exu.ltca.tooth_models import tooth_compliance
from hypoid_exu.ltca.tooth_points import flank_grid
from hypoid_exu.tca import run_tca

E, NU = STEEL_YOUNG_MODULUS, STEEL_POISSON_RATIO
G = E / (2 * (1 + NU))
UM_PER_KN = 1e-9  # m/N


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


def _fe(design, member, mesh=COARSE_TOOTH_MESH) -> FEToothCompliance:
    return fe_tooth_compliance(design.gearset, design.gear_machine, design.pinion_machine,
                               member, "drive", mesh=mesh)


@pytest.fixture(scope="module")
def gear_fe(design) -> FEToothCompliance:
    return _fe(design, "gear")


def _mean(design, member):
    c = run_tca(design).mean
    if member == "pinion":
        return c.point_pinion[None], c.normal_pinion[None]
    return c.point_gear[None], c.normal_gear[None]


# the solver against a cantilever ---------------------------------------------------------

def _cantilever(length, height, width, n, *, poisson=NU):
    """Tip deflection [m] of a box cantilever under a uniform unit tip shear traction."""
    mesh = skfem.MeshHex.init_tensor(np.linspace(0, length, n[0] + 1),
                                     np.linspace(0, height, n[1] + 1),
                                     np.linspace(0, width, n[2] + 1))
    basis = skfem.CellBasis(mesh, skfem.ElementHex2(), intorder=4)
    clamped = np.nonzero(np.isclose(basis.doflocs[0], 0.0))[0]
    solver = elastic_solver(mesh, clamped, young=E, poisson=poisson)
    tip = mesh.facets_satisfying(lambda x: np.isclose(x[0], length))
    fb = skfem.FacetBasis(mesh, skfem.ElementHex2(), facets=tip, intorder=4)
    area = skfem.asm(skfem.LinearForm(lambda v, w: v), fb)
    f = np.zeros((solver.n_dofs, 1))
    f[1::3, 0] = area / (height * width)  # total force 1 N along y
    u = solver.solve(f)
    on_tip = area > 1e-9 * area.max()
    return float(np.average(u[1::3, 0][on_tip], weights=area[on_tip])), solver, f


def test_cantilever_against_timoshenko():
    # a steel beam 40 x 4 x 4 mm, 10 x 1 x 1 triquadratic elements: Timoshenko's tip
    # deflection P L³/(3EI) + P L/(κ G A), κ = 5/6, within 2 % (measured 0.9857: the
    # clamp also holds the Poisson contraction of the root section, which the beam lets go)
    length, h, b = 40e-3, 4e-3, 4e-3
    tip, _, _ = _cantilever(length, h, b, (10, 1, 1))
    inertia = b * h**3 / 12
    timoshenko = length**3 / (3 * E * inertia) + 1.2 * length / (G * b * h)
    assert tip / timoshenko == pytest.approx(0.986, abs=0.02)


def test_solver_is_reciprocal():
    # Maxwell–Betti on the assembled, factorised stiffness: f_a·u_b = f_b·u_a to round-off
    _, solver, _ = _cantilever(20e-3, 4e-3, 8e-3, (4, 1, 2))
    rng = np.random.default_rng(1)
    f = np.zeros((solver.n_dofs, 2))
    f[solver.free] = rng.standard_normal((solver.free.size, 2))
    u = solver.solve(f)
    assert f[:, 0] @ u[:, 1] == pytest.approx(f[:, 1] @ u[:, 0], rel=1e-9)


def test_boussinesq_limits():
    # on the axis under the load: u = (3 − 2ν) / (4π G z) (Johnson eq. 3.22 at r = 0)
    z = 2e-3
    u = boussinesq_displacement(np.array([0.0, 0.0, -z]), np.array([0.0, 0.0, 1.0]),
                                young=E, poisson=NU)
    assert u[2] == pytest.approx(-(3 - 2 * NU) / (4 * math.pi * G * z), rel=1e-12)
    assert u[0] == 0.0 and u[1] == 0.0
    # on the surface at r: normal (1 − ν)/(2π G r), radial −(1 − 2ν)/(4π G r) (inward)
    r = 3e-3
    u = boussinesq_displacement(np.array([r, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]),
                                young=E, poisson=NU)
    assert -u[2] == pytest.approx((1 - NU) / (2 * math.pi * G * r), rel=1e-12)
    assert u[0] == pytest.approx(-(1 - 2 * NU) / (4 * math.pi * G * r), rel=1e-12)


# the tooth ---------------------------------------------------------------------------------

def test_invalid_mesh_options():
    with pytest.raises(DesignError, match="n_depth=0"):
        ToothMesh(n_depth=0)
    with pytest.raises(DesignError, match="fillet_per_space=0.8"):
        ToothMesh(fillet_per_space=0.8)


def test_grid_symmetry_and_definiteness(gear_fe):
    # the mid-plane reading under flank loads is not exactly reciprocal: 5.2 % of the
    # largest coefficient on the coarse mesh (4.1 % on the default one); under 7 %
    assert gear_fe.asymmetry < 0.07
    c = gear_fe.grid_matrix
    assert np.array_equal(c, c.T)
    # the FE reading alone is positive semidefinite up to the FE error: its smallest
    # eigenvalue is −2e-4 of the largest (coarse mesh); the half-space part subtracted
    # from it makes the tooth term indefinite on purpose (only the sum with the loaded
    # contact's half-space must be definite)
    eig = np.linalg.eigvalsh(gear_fe.mid_plane_matrix)
    assert eig[0] > -1e-3 * eig[-1]


def test_decays_away_from_the_load(gear_fe):
    n_x, n_y = (g.size for g in gear_fe.load_grid)
    c = gear_fe.mid_plane_matrix.reshape(n_x, n_y, n_x, n_y)
    mid, depth = n_x // 2, 3 * (n_y - 1) // 4
    row = c[mid, depth, :, depth]
    # falls monotonically along the face on both sides of the load ...
    assert np.all(np.diff(row[mid:]) < 0) and np.all(np.diff(row[:mid + 1]) > 0)
    # ... to under a quarter at the face ends (the plate's kernel leaves 0.19 there)
    assert row[0] < 0.25 * row[mid] and row[-1] < 0.25 * row[mid]


def test_matrix_is_the_interpolated_grid(design, gear_fe):
    pts, nrm = flank_grid(design, "gear", n_length=7, n_depth=3).flat()
    c = gear_fe.matrix(pts, nrm)
    w = gear_fe.interpolation(pts, nrm)
    assert np.allclose(np.asarray(w.sum(axis=1)).ravel(), 1.0, rtol=0, atol=1e-12)
    assert np.array_equal(c, c.T)
    assert np.allclose(c, w @ (w @ gear_fe.grid_matrix).T, rtol=1e-12, atol=0)


def test_gear_against_plate(design, gear_fe):
    # point compliance at the mean contact, coarse mesh: the mid-plane reading 1.37, the
    # plate 1.13, the half-space-matched tooth term 0.94 µm/kN.  The FE reading and the
    # plate agree within a factor 1.5, and the matched term is below the reading by the
    # half-space part at the mid-plane.
    pts, nrm = _mean(design, "gear")
    plate = tooth_compliance(design, "gear", model="plate").matrix(pts, nrm)[0, 0]
    w = gear_fe.interpolation(pts, nrm)
    mid = float((w @ (w @ gear_fe.mid_plane_matrix).T)[0, 0])
    matched = float(gear_fe.matrix(pts, nrm)[0, 0])
    assert 1 / 1.5 < mid / plate < 1.5
    assert matched == pytest.approx(0.9405 * UM_PER_KN, rel=0.01)  # regression, coarse mesh
    assert 0.0 < matched < mid


@pytest.mark.slow
def test_default_mesh_through_the_registry(design):
    # the default mesh of tooth_compliance (about 25 s per member on 2 shared cores)
    for member, ref in (("gear", 1.065), ("pinion", 0.134)):
        model = tooth_compliance(design, member, model="fe")
        assert isinstance(model, FEToothCompliance)
        value = model.matrix(*_mean(design, member))[0, 0] / UM_PER_KN
        assert value == pytest.approx(ref, abs=0.01)  # regression values, default mesh
        assert model.asymmetry < 0.15
    # mesh convergence of the gear's point compliance: the coarse mesh (0.94) is 12 %
    # below the default mesh; the two must agree within 15 %
    coarse = _fe(design, "gear").matrix(*_mean(design, "gear"))[0, 0] / UM_PER_KN
    assert coarse == pytest.approx(1.065, rel=0.15)


def _line_compliance(model: FEToothCompliance, design, member) -> float:
    """Per-unit-width compliance [m²/N] of the FE reading under a uniform line load
    across the face at the mean contact's depth (read at mid-face)."""
    pts, nrm = _mean(design, member)
    a, h, _ = model.tooth.section(pts, nrm)
    fraction = float(model.tooth.from_root(a, h)[0] / model.tooth.depth(a)[0])
    x, depth = model.load_grid
    c = model.mid_plane_matrix.reshape(x.size, depth.size, x.size, depth.size)
    weights = np.full(x.size, x[1] - x[0])
    weights[[0, -1]] *= 0.5
    rows = [c[x.size // 2, b, :, b] @ weights for b in range(depth.size)]
    return float(np.interp(fraction, depth, rows))


@pytest.mark.slow
def test_stiffness_per_face_width_against_plate(design):
    # c' = 1/(q_pinion + q_gear) of the FE reading on the default mesh: 25.1 N/(mm·µm),
    # the plate 24.2: within 10 % (the plate's beam with Weber's root rotation against
    # the FE tooth on its rim slab)
    q_fe = sum(_line_compliance(tooth_compliance(design, m, model="fe"), design, m)
               for m in ("pinion", "gear"))
    q_plate = sum(float(tooth_compliance(design, m, model="plate").line_compliance(
        *_mean(design, m))[0]) for m in ("pinion", "gear"))
    assert (1 / q_fe) / 1e9 == pytest.approx(25.1, abs=0.1)  # regression, default mesh
    assert q_fe / q_plate == pytest.approx(1.0, abs=0.1)
