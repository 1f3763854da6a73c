"""Mesh vectors, body frames and lever arms of the effective mesh point."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_exu.mesh import mesh_vectors


def test_mesh_vectors_reference(baseline, linear_ref):
    ref = linear_ref["cheng-lim-2001"]
    mv = mesh_vectors(baseline)
    # reference values printed to 4 decimals (independent prototype, docs/assumptions.md)
    assert np.allclose(mv.h1, ref["h1_physical"], atol=6e-5)
    assert np.allclose(mv.h2, ref["h2_physical"], atol=6e-5)
    assert np.allclose(mv.h_scaled(1), ref["h1_scaled"], atol=6e-5)
    assert np.allclose(mv.h_scaled(2), ref["h2_scaled"], atol=6e-5)
    assert np.allclose(mv.radii1 * 1e3, ref["radii1_mm"], atol=6e-4)
    assert np.allclose(mv.radii2 * 1e3, ref["radii2_mm"], atol=6e-4)
    # centroid positions (A2, A6): pinion foot point + 1.1 mm, gear foot point
    assert np.allclose(mv.pinion_centroid_f, [0.0, 0.14161, 0.0], atol=1e-12)
    assert np.allclose(mv.gear_centroid_f, [-0.04032, 0.0, 0.03175], atol=1e-12)


def test_meshing_ratio_matches_tooth_ratio(baseline):
    # λ₁/λ₂ = N1/N2 within 2 % (the rounding of Table 2's point and normal gives 1.4 %)
    ratio = mesh_vectors(baseline).meshing_ratio()
    assert abs(ratio / (10 / 43) - 1) < 0.02


def test_lever_arms_are_the_torsional_mesh_vector_entries(baseline):
    """λ_l from (P − O_l) × n about the spin axis equals the spin entry of h_l, which
    eq. 13 computes from the centroid offset R⁽ˡ⁾ in the body frame (the centroid lies
    on the axis, so the two agree to round-off)."""
    mv = mesh_vectors(baseline)
    assert mv.lever_arm1 == pytest.approx(mv.h1[4], rel=1e-12)
    assert mv.lever_arm2 == pytest.approx(mv.h2[4], rel=1e-12)
    assert mv.meshing_ratio() == pytest.approx(mv.lever_arm1 / mv.lever_arm2, rel=1e-15)


def test_frames_right_handed(baseline):
    mv = mesh_vectors(baseline)
    for lam in (mv.pinion_frame, mv.gear_frame):
        assert np.allclose(lam.T @ lam, np.eye(3), atol=0)
        assert np.linalg.det(lam) == pytest.approx(1.0)
    # S_2 option a: Y_2 (rotation axis) = +x_f, X_2 = -y_f
    assert np.allclose(mv.gear_frame[:, 1], [1, 0, 0]) and np.allclose(mv.gear_frame[:, 0],
                                                                       [0, -1, 0])


def test_mirrored_normal_zero_offset_is_a_reflection():
    from hypoid_exu.mesh import mirrored_coast_normal

    p, n = np.array([-0.04, 0.14, 0.0]), np.array([-0.17, -0.74, -0.6508])
    n = n / np.linalg.norm(n)
    nc = mirrored_coast_normal(p, n, 0.0)
    t = np.cross([0.0, 1.0, 0.0], p)
    t /= np.linalg.norm(t)
    assert np.linalg.norm(nc) == pytest.approx(1.0)
    assert nc @ t == pytest.approx(-(n @ t))  # circumferential part reversed (outward sign)
    g = p / np.linalg.norm(p)
    assert nc @ g == pytest.approx(-(n @ g))  # and the part along the generatrix
