"""System matrices and mesh vectors: reference numbers, structure, arbitrary designs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hypoid_exu.errors import DesignError
from hypoid_exu.linear import DOF_LABELS, build_linear_system, modal_analysis
from hypoid_exu.mesh import MeshPoint, mesh_vectors


def test_matrix_structure(baseline):
    s = build_linear_system(baseline)
    assert s.dof_labels == DOF_LABELS and s.n_dof == 14
    m, k = s.mass, s.stiffness
    assert np.allclose(m, np.diag(np.diag(m)))
    assert np.diag(m)[0] == 0.0055 and np.diag(m)[5] == 0.0094 and np.diag(m)[12] == 0.5233
    assert np.allclose(k, k.T, atol=0)
    # shaft blocks (C6, C7): only -k coupling, diagonal once
    assert k[0, 5] == -1.0e4 and k[0, 0] == 1.0e4
    assert k[7, 12] == -5.0e5 and k[7, 7] == 5.0e5
    # axial support along each body's own axis (A4); no support of the spin (w_y)
    assert s.support_stiffness_matrix[2, 2] == 1.0e8 and s.support_stiffness_matrix[9, 9] == 1.0e8
    assert s.support_stiffness_matrix[5, 5] == 1.0e4  # only the shaft on w_y1
    assert np.allclose(sum(s.energy_group_matrices), k, rtol=1e-14, atol=1e-6)
    assert np.allclose(s.damping, baseline.damping.beta * k, rtol=1e-14)


def _material_point_displacement(q_body, centroid, frame, point):
    """Small displacement [S_f] of the body point at ``point``: Λ (t + w × R)."""
    r = frame.T @ (point - centroid)
    return frame @ (q_body[:3] + np.cross(q_body[3:], r))


designs = st.fixed_dictionaries({
    "px": st.floats(-0.08, 0.08), "py": st.floats(-0.25, 0.25), "pz": st.floats(-0.05, 0.05),
    "theta": st.floats(0.0, 2 * np.pi), "elev": st.floats(-1.2, 1.2),
    "km": st.floats(1e7, 5e9), "mp": st.floats(1.0, 50.0), "ip": st.floats(1e-3, 0.05),
    "mg": st.floats(5.0, 100.0), "ig": st.floats(0.05, 1.0), "kg": st.floats(1e7, 1e9),
    "off1": st.floats(-0.01, 0.01), "off2": st.floats(-0.01, 0.01),
    "e": st.floats(-0.05, 0.05), "tr": st.floats(0.2, 1.5),
})


def _design_from(baseline, p):
    n = np.array([np.cos(p["elev"]) * np.cos(p["theta"]), np.cos(p["elev"]) * np.sin(p["theta"]),
                  np.sin(p["elev"])])
    mesh = replace(baseline.mesh, point=np.array([p["px"], p["py"], p["pz"]]), normal=n,
                   stiffness=p["km"])
    pin = replace(baseline.pinion, mass=p["mp"], polar_inertia=p["ip"],
                  transverse_inertia=p["ip"] * p["tr"], centroid_axial_offset=p["off1"])
    gear = replace(baseline.gear, centroid_axial_offset=p["off2"], mass=p["mg"],
                   polar_inertia=p["ig"], transverse_inertia=p["ig"] * p["tr"],
                   lateral_stiffness=p["kg"])
    return replace(baseline, mesh=mesh, pinion=pin, gear=gear, gearset=None, offset=p["e"])


@settings(max_examples=40, deadline=None)
@given(designs)
def test_arbitrary_design_mesh_kinematics_and_matrices(baseline, p):
    """For any admissible design: δ = vᵀq equals n·(u2 − u1) at P from rigid-body
    kinematics (independent of eq. 13), K and M symmetric PSD, one rigid mode."""
    d = _design_from(baseline, p)
    # a mesh point on an axis is refused (tested below); keep clear of it here
    assume(np.hypot(p["px"], p["pz"]) > 1e-3 and np.hypot(p["py"], p["pz"] - p["e"]) > 1e-3)
    s = build_linear_system(d)
    mv = s.mesh
    rng = np.random.default_rng(0)
    q = rng.normal(size=14)
    point, n = mv.mesh_point.position, mv.mesh_point.normal
    u1 = _material_point_displacement(q[1:7], mv.pinion_centroid_f, mv.pinion_frame, point)
    u2 = _material_point_displacement(q[8:14], mv.gear_centroid_f, mv.gear_frame, point)
    assert s.v @ q == pytest.approx(n @ (u2 - u1), rel=1e-10, abs=1e-12)
    assert np.allclose(s.stiffness, s.stiffness.T, rtol=0, atol=0)
    ev = np.linalg.eigvalsh(s.stiffness)
    assert ev.min() > -1e-9 * ev.max()
    assert np.all(np.diag(s.mass) > 0)
    m = modal_analysis(s)
    # one rigid mode unless the normal carries (almost) no torque about an axis, which
    # decouples the two torsional chains
    torque_arms = np.abs([mv.h1[4], mv.h2[4]]) / np.array([mv.radii1[1], mv.radii2[1]])
    if torque_arms.min() > 1e-2:
        assert m.n_rigid == 1
    else:
        assert m.n_rigid >= 1
    if torque_arms.min() > 1e-2:
        # FRF level, on well-conditioned designs (both chains geared together): modal sum
        # = direct solve, and F_δ → 0 as ω² below the first elastic mode (free driveline)
        from hypoid_exu.linear import dynamic_compliance, frequency_response

        f1 = m.frequencies_hz[1]
        f = np.array([0.5 * f1, 1.7 * f1, 2000.0])
        hm, hd = dynamic_compliance(s, f), dynamic_compliance(s, f, method="direct")
        # both carry round-off of order cond(K - w²M) * eps; cond <= (f_max/f_1)² here
        cond = (m.frequencies_hz[-1] / f1) ** 2
        assert np.max(np.abs(hm - hd)) <= max(1e-10, 100 * cond * 2.2e-16) * np.abs(hd).max()
        low = frequency_response(s, [1e-3 * f1]).mesh_force_per_te[0]
        assert abs(low) < 1e-4 * s.mesh_stiffness
    assert np.allclose(m.strain_energy[m.n_rigid:].sum(axis=1), 1.0, atol=1e-9)
    assert m.modal_index.max() == pytest.approx(1.0)


def test_rigid_supports_give_torsional_model(baseline):
    """Limiting case: rigid bearings and bending -> 4-DOF torsional chain with the
    torsional mesh stiffness K_m λ_y² (eq. 13 torsional entries)."""
    big = 1e14
    stiff = dict(axial_stiffness=big, lateral_stiffness=big, bending_stiffness=big)
    d = replace(baseline, pinion=replace(baseline.pinion, **stiff),
                gear=replace(baseline.gear, **stiff))
    f = modal_analysis(build_linear_system(d)).frequencies_hz
    mv = mesh_vectors(d)
    l1, l2 = mv.h1[4], mv.h2[4]
    km = d.mesh.stiffness
    k1, k2 = d.pinion.shaft_torsional_stiffness, d.gear.shaft_torsional_stiffness
    vt = np.array([0.0, -l1, 0.0, l2])
    k = km * np.outer(vt, vt)
    k[np.ix_([0, 1], [0, 1])] += k1 * np.array([[1, -1], [-1, 1]])
    k[np.ix_([2, 3], [2, 3])] += k2 * np.array([[1, -1], [-1, 1]])
    m = np.diag([d.engine.inertia, d.pinion.polar_inertia, d.load.inertia, d.gear.polar_inertia])
    import scipy.linalg

    w2 = scipy.linalg.eigh(k, m, eigvals_only=True)
    ft = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    # the three torsional modes are the three lowest; bearing modes are pushed > 1e4 Hz
    assert np.allclose(f[1:4], ft[1:], rtol=1e-4)
    assert f[4] > 1e4


def test_point_on_axis_plane_physical_ok_scaled_rejected(baseline):
    d = replace(baseline, pinion=replace(baseline.pinion, centroid_axial_offset=0.0))
    mp = MeshPoint(position=np.array([-0.04, 0.14, 0.0]), normal=baseline.mesh.normal)
    s = build_linear_system(d, mesh_point=mp)  # physical coordinates need no radius
    assert modal_analysis(s).n_rigid == 1
    with pytest.raises(DesignError, match=r"R-scaling: rotational radius of wx1"):
        build_linear_system(d, mesh_point=mp, scaled=True)


def test_point_on_an_axis_rejected(baseline):
    mp = MeshPoint(position=np.array([0.0, 0.14, 0.0]), normal=baseline.mesh.normal)
    with pytest.raises(DesignError, match="lies on the pinion axis"):
        build_linear_system(baseline, mesh_point=mp)
