"""ContactSolver: a single contact solve, its errors, the corrector and its fallback."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_exu.errors import ContactError, ConvergenceError
from hypoid_exu.geometry.blank import OffToothReason
from hypoid_exu.geometry.surfaces import conjugate_tooth_surfaces, tooth_surfaces
from hypoid_exu.tca import ContactSolver, ContactSystem
from hypoid_exu.units import DEG, MM


@pytest.fixture(scope="module")
def solver(design):
    return ContactSolver(ContactSystem(tooth_surfaces(design)))


# -- invalid input ------------------------------------------------------------------------
def test_roll_angle_off_the_blank_names_the_angle(solver, result):
    phi0, x0 = solver.cold_start()
    phi = result.mean_pinion_roll - 30.0 * DEG  # the contact is beyond the gear tip here
    x = x0
    for p in np.linspace(phi0, phi, 40):
        _, x = solver.solve(float(p), x, check_blank=False)
    with pytest.raises(ContactError, match=r"pinion roll -38\.77.* (gear tip|pinion root)"):
        solver.solve(phi, x)


def test_solver_failure_names_the_angle(solver):
    with pytest.raises(ConvergenceError, match="pinion roll 5.0000 deg"):
        solver.solve(5.0 * DEG, np.array([1e4, 0.0, 3.0, -1e4, 0.0, 0.0]))


# -- reference values ---------------------------------------------------------------------
def test_chord_newton_corrector_and_hybr_fallback(solver, result):
    """The path corrector (chord Newton, analytic J) gives hybr's solution; a poor start
    falls back to hybr and still converges."""
    ref = ContactSolver(solver.system, analytic=False)
    cp = result.marched[len(result.marched) // 2 + 3]
    phi = cp.pinion_roll
    x = np.array([*(cp.parameters / [MM, 1, 1, MM, 1]), cp.gear_roll])
    near = solver.correct(phi, x + 1e-6)
    assert near.message.startswith("chord Newton") and near.residual <= 1e-12
    x_ref = ref.correct(phi, x + 1e-6).x
    np.testing.assert_allclose(near.x, x_ref, rtol=0, atol=1e-9)  # RESIDUAL_TOL
    far = result.marched[len(result.marched) // 2 - 6]  # 4.5 deg away: Newton overshoots
    xf = np.array([*(far.parameters / [MM, 1, 1, MM, 1]), far.gear_roll])
    poor = solver.correct(phi, xf)
    assert not poor.message.startswith("chord")  # the hybr fallback ran
    np.testing.assert_allclose(poor.x, x_ref, rtol=0, atol=1e-9)


def test_hybr_fallback_keeps_the_first_converged_iterate(solver, result):
    """MINPACK stops only on its step test; the fallback returns the first iterate with
    max |F| <= ftol (the residual stop) and counts every evaluation hybr made."""
    cp = result.marched[len(result.marched) // 2 + 3]
    far = result.marched[len(result.marched) // 2 - 6]
    xf = np.array([*(far.parameters / [MM, 1, 1, MM, 1]), far.gear_roll])
    poor = solver.correct(cp.pinion_roll, xf)
    assert poor.message == f"max |F| <= ftol = {solver.ftol:g}"
    assert poor.residual <= solver.ftol
    strict = ContactSolver(solver.system, ftol=0.0)  # no residual stop: hybr's own end
    plain = strict.correct(cp.pinion_roll, xf)
    assert plain.nfev >= poor.nfev
    np.testing.assert_allclose(poor.x, plain.x, rtol=0, atol=1e-9)  # RESIDUAL_TOL


# -- properties ---------------------------------------------------------------------------
def test_contact_point_arrays_are_read_only(solver, result):
    cp = result.mean
    for name in ("parameters", "point", "normal", "point_pinion", "normal_pinion",
                 "point_gear", "normal_gear"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(cp, name)[0] = 0.0


def test_off_tooth_reason_is_data(result):
    """The reason is a code plus its numbers; the message joins them."""
    off = result.path[0].off_tooth
    assert off is not None and off.reason is OffToothReason.GEAR_TIP
    assert off.message == f"beyond the gear tip ({off.detail})"
    assert off.detail.startswith("height ") and off.detail.endswith(" mm")
    assert result.mean.off_tooth is None


def test_cold_start_of_a_flank_generated_away_from_the_basic_position(design):
    """The ideal convex mate of the concave gear flank generates the pitch point at a
    cradle angle of about 13.5°: its cutter at the basic position does not reach the
    pitch point.  The cold start then starts from the generated flank itself (f = 0)
    and finds the tangency near the pitch point, not a far point of the contact line
    (within 1 mm: the tangency of line contact is anywhere along the line; measured
    0.1 mm)."""
    surf = conjugate_tooth_surfaces(design, side="coast", blade_shift=15.0 * MM)
    solver = ContactSolver(ContactSystem(surf))
    phi1, x = solver.cold_start()
    assert 5.0 < x[3] < 13.0  # u2 [mm] on the gear flank
    point, *_ = solver.system.pinion(x[0], x[1], x[2], phi1, False)
    assert np.linalg.norm(point - surf.pitch_cone.point / MM) < 1.0
    assert abs(x[2]) > 10.0 * DEG  # generated away from the basic cradle position
