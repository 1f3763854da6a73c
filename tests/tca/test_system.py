"""ContactSystem: the written-out surface chains and Jacobian against the geometry stage."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_exu.geometry.surfaces import tooth_surfaces
from hypoid_exu.tca import ContactSystem
from hypoid_exu.units import DEG, MM


@pytest.fixture(scope="module")
def system(design):
    return ContactSystem(tooth_surfaces(design))


@pytest.mark.parametrize("u1, th1, phic, phi1", [(5.0, 50.0, -2.0, -10.0), (2.0, 55.0, 3.0, 4.0)])
def test_pinion_chain_matches_the_geometry_stage(system, u1, th1, phic, phi1):
    """The solver's pinion chain (frames written out for speed, mm) is the geometry
    stage's GeneratedPinion.point_fixed and meshing function (SI).  Both are computed
    independently from the same settings; 1e-12 mm / 1e-14 is round-off of ~150 mm."""
    pin = system.surfaces.pinion
    r_si, n_si = pin.point_fixed(u1 * MM, th1 * DEG, phic * DEG, phi1 * DEG)
    r, n, _ = system.pinion(u1, th1 * DEG, phic * DEG, phi1 * DEG, False)
    np.testing.assert_allclose(r, r_si / MM, rtol=0, atol=1e-12)
    np.testing.assert_allclose(n, n_si, rtol=0, atol=1e-14)
    f = system.meshing_only(u1, th1 * DEG, phic * DEG)
    assert f == pytest.approx(pin.meshing(u1 * MM, th1 * DEG, phic * DEG) / MM, abs=1e-11)


@pytest.mark.parametrize("u2, th2, phi2", [(10.0, -53.0, 8.0), (4.0, -48.0, -3.0)])
def test_gear_chain_matches_the_geometry_stage(system, u2, th2, phi2):
    """Same for the gear: FormateGear.point_fixed (1e-12 mm / 1e-14, round-off)."""
    r_si, n_si = system.surfaces.gear.point_fixed(u2 * MM, th2 * DEG, phi2 * DEG)
    r, n, _ = system.gear(u2, th2 * DEG, phi2 * DEG, False)
    np.testing.assert_allclose(r, r_si / MM, rtol=0, atol=1e-12)
    np.testing.assert_allclose(n, n_si, rtol=0, atol=1e-14)


def test_jacobian_matches_central_differences(system, result):
    """∂F/∂x and ∂F/∂φ1′ of evaluate() against central differences of residual() at the
    mean contact; 1e-6 relative to the largest entry: O(h²) with h = 1e-5 plus round-off
    of F (1e-13) over 2h."""
    cp = result.mean
    x = np.array([*(cp.parameters / [MM, 1, 1, MM, 1]), cp.gear_roll])
    phi = cp.pinion_roll
    f, jm, dphi, *_ = system.evaluate(x, phi)
    # F with and without the derivatives: two code paths, equal to round-off (1e-14 mm)
    np.testing.assert_allclose(f, system.residual(x, phi), rtol=0, atol=1e-14)
    h = 1e-5
    fd = np.column_stack([(system.residual(x + h * e, phi) - system.residual(x - h * e, phi))
                          / (2 * h) for e in np.eye(6)])
    np.testing.assert_allclose(jm, fd, rtol=0, atol=1e-6 * np.max(np.abs(jm)))
    fd_phi = (system.residual(x, phi + h) - system.residual(x, phi - h)) / (2 * h)
    np.testing.assert_allclose(dphi, fd_phi, rtol=0, atol=1e-6 * np.max(np.abs(dphi)))


# -- coast: the convex pinion flank against the concave gear flank ---------------------------
@pytest.fixture(scope="module")
def coast_system(design, coast_settings):
    return ContactSystem(tooth_surfaces(design, side="coast", pinion_settings=coast_settings))


@pytest.mark.parametrize("u1, th1, phic, phi1", [(5.0, 57.0, -2.0, -10.0), (2.0, 60.0, 3.0, 4.0)])
def test_coast_pinion_chain_matches_the_geometry_stage(coast_system, u1, th1, phic, phi1):
    """The inside blade in the solver's chain is the geometry stage's convex flank
    (1e-12 mm / 1e-14, round-off of ~150 mm, as for drive)."""
    pin = coast_system.surfaces.pinion
    assert pin.flank == "convex" and coast_system.pinion_blade_sign == -1.0
    r_si, n_si = pin.point_fixed(u1 * MM, th1 * DEG, phic * DEG, phi1 * DEG)
    r, n, _ = coast_system.pinion(u1, th1 * DEG, phic * DEG, phi1 * DEG, False)
    np.testing.assert_allclose(r, r_si / MM, rtol=0, atol=1e-12)
    np.testing.assert_allclose(n, n_si, rtol=0, atol=1e-14)
    f = coast_system.meshing_only(u1, th1 * DEG, phic * DEG)
    assert f == pytest.approx(pin.meshing(u1 * MM, th1 * DEG, phic * DEG) / MM, abs=1e-11)


def test_coast_gear_chain_matches_the_geometry_stage(coast_system):
    r_si, n_si = coast_system.surfaces.gear.point_fixed(10.0 * MM, -57.0 * DEG, 13.0 * DEG)
    r, n, _ = coast_system.gear(10.0, -57.0 * DEG, 13.0 * DEG, False)
    np.testing.assert_allclose(r, r_si / MM, rtol=0, atol=1e-12)
    np.testing.assert_allclose(n, n_si, rtol=0, atol=1e-14)


def test_coast_jacobian_matches_central_differences(coast_system, coast):
    """As for drive, at the coast mean contact (1e-6 of the largest entry: O(h²))."""
    cp = coast.mean
    x = np.array([*(cp.parameters / [MM, 1, 1, MM, 1]), cp.gear_roll])
    phi = cp.pinion_roll
    f, jm, dphi, *_ = coast_system.evaluate(x, phi)
    np.testing.assert_allclose(f, coast_system.residual(x, phi), rtol=0, atol=1e-14)
    h = 1e-5
    fd = np.column_stack([(coast_system.residual(x + h * e, phi)
                           - coast_system.residual(x - h * e, phi)) / (2 * h)
                          for e in np.eye(6)])
    np.testing.assert_allclose(jm, fd, rtol=0, atol=1e-6 * np.max(np.abs(jm)))
    fd_phi = (coast_system.residual(x, phi + h) - coast_system.residual(x, phi - h)) / (2 * h)
    np.testing.assert_allclose(dphi, fd_phi, rtol=0, atol=1e-6 * np.max(np.abs(dphi)))
