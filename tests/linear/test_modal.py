"""Modal analysis: Table 4 of the paper, golden values, invariances and identities."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.linear import build_linear_system, modal_analysis
from hypoid_exu.mesh import MeshPoint, mirrored_coast_normal

CRITICAL = [2, 4, 8, 12, 14]


@pytest.fixture(scope="module")
def base_modal(baseline):
    return modal_analysis(build_linear_system(baseline))


def test_table4_reproduced_within_half_percent(base_modal, linear_ref):
    paper = linear_ref["paper_table4"]
    f = base_modal.frequencies_hz[np.array(paper["modes"]) - 1]
    # 0.5 %: the band an assumption-based reconstruction is held to (docs/assumptions.md)
    assert np.all(np.abs(f / np.array(paper["freq_hz"]) - 1) < 5e-3), f
    t = base_modal.modal_index[np.array(paper["modes"]) - 1]
    # T_r is printed to 3 decimals; +-0.005 for the reconstruction
    assert np.all(np.abs(t - np.array(paper["modal_index"])) <= 5e-3), t
    assert np.all(np.diff(t) > 0)  # ranking T2 < T4 < T8 < T12 < T14


def test_golden_frequencies(base_modal, linear_ref):
    f = base_modal.frequencies_hz[np.array(CRITICAL) - 1]
    # +-0.2 Hz: golden values of the independent prototype, printed to 0.01 Hz
    assert np.allclose(f, linear_ref["cheng-lim-2001"]["freq_hz"], atol=0.2, rtol=0)
    # all 13 elastic modes, printed to 0.1 Hz
    assert np.allclose(base_modal.frequencies_hz[1:], linear_ref["cheng-lim-2001"]["all_freq_hz"],
                       atol=0.06, rtol=0)


def test_rigid_mode_and_count(base_modal):
    assert base_modal.n_rigid == 1
    assert base_modal.frequencies_hz[0] < 1e-3  # free-free driveline, numerically ~1e-5 Hz
    assert base_modal.frequencies_hz[1] > 100.0


def test_table3_literal_golden(table3, linear_ref):
    m = modal_analysis(build_linear_system(table3))
    ref = linear_ref["cheng-lim-2001-table3"]
    idx = np.array(CRITICAL) - 1
    # the prototype's values, to +-0.2 Hz and +-0.002
    assert np.allclose(m.frequencies_hz[idx], ref["freq_hz"], atol=0.2, rtol=0)
    assert np.allclose(m.modal_index[idx], ref["modal_index"], atol=2e-3, rtol=0)


def test_strain_energy_fig5(base_modal, linear_ref):
    e = base_modal.strain_energy[np.array(CRITICAL) - 1]
    # printed to 3 decimals
    assert np.allclose(e, linear_ref["cheng-lim-2001"]["strain_energy_critical"], atol=1.5e-3)
    elastic = base_modal.strain_energy[1:]
    assert np.allclose(elastic.sum(axis=1), 1.0, atol=1e-10)  # identity
    assert np.all(base_modal.strain_energy[0] == 0.0)


def test_mesh_energy_identity(baseline, base_modal):
    # e_mesh,r = K_m T~_r^2 / w_r^2 (docs/linear.md): mesh energy over total modal energy
    w = base_modal.omega[1:]
    km = baseline.mesh.stiffness
    expected = km * base_modal.mesh_deformation[1:] ** 2 / w**2
    assert np.allclose(base_modal.strain_energy[1:, 6], expected, rtol=1e-10, atol=1e-14)


def test_modes_mass_normalised(baseline, base_modal):
    s = build_linear_system(baseline)
    phi = base_modal.modes
    assert np.allclose(phi.T @ s.mass @ phi, np.eye(14), atol=1e-10)
    assert np.allclose(phi.T @ s.stiffness @ phi, np.diag(base_modal.omega**2),
                       atol=1e-6 * base_modal.omega.max() ** 2)


def test_r_scaling_invariance(baseline):
    phys = modal_analysis(build_linear_system(baseline))
    scal = modal_analysis(build_linear_system(baseline, scaled=True))
    # pure change of coordinates: 1e-10 relative (round-off of S⁻¹ A S⁻¹)
    assert np.allclose(scal.frequencies_hz[1:], phys.frequencies_hz[1:], rtol=1e-10, atol=0)
    assert np.allclose(scal.modal_index, phys.modal_index, atol=1e-10)
    assert np.allclose(scal.strain_energy, phys.strain_energy, atol=1e-10)


def test_gear_frame_option_invariance(baseline):
    a = modal_analysis(build_linear_system(baseline, gear_frame_option="a"))
    b = modal_analysis(build_linear_system(baseline, gear_frame_option="b"))
    assert np.allclose(a.frequencies_hz[1:], b.frequencies_hz[1:], rtol=1e-10, atol=0)
    assert np.allclose(a.modal_index, b.modal_index, atol=1e-10)


def test_descriptions_in_table4_words(base_modal):
    d = base_modal.descriptions
    for r in CRITICAL:
        assert d[r - 1].startswith("out-of-phase torsion"), (r, d[r - 1])
    assert "pinion yaw motion" in d[13]
    assert "pinion yaw motion" in d[11] and "pinion axial translation" in d[11]
    assert "gear yaw motion" in d[7] and "pinion vertical translation" in d[7]
    assert "pinion axial translation" in d[3] and "gear transverse motion" in d[3]
    assert "gear axial translation" in d[1]


def test_simple_mesh_drive_equals_coast(baseline, linear_ref):
    drive = build_linear_system(baseline, simple_mesh=True)
    coast_design = replace(baseline, mesh=replace(baseline.mesh, side="coast"))
    coast = build_linear_system(coast_design, simple_mesh=True)
    assert np.allclose(drive.v, -coast.v, atol=0)  # h -> -h
    fd, fc = modal_analysis(drive).frequencies_hz, modal_analysis(coast).frequencies_hz
    assert np.allclose(fd[1:], fc[1:], rtol=1e-10, atol=0)
    # golden list for the fitted-optimum set (I_py = 0.00941), printed to 0.1 Hz
    opt = replace(baseline, pinion=replace(baseline.pinion, polar_inertia=0.00941,
                                           transverse_inertia=0.004705))
    f = modal_analysis(build_linear_system(opt, simple_mesh=True)).frequencies_hz[1:]
    assert np.allclose(f, linear_ref["simple_mesh_fitted_optimum"]["all_freq_hz"], atol=0.06)


def test_mirrored_coast_golden(baseline, linear_ref):
    ref = linear_ref["coast_mirrored_fitted_optimum"]
    p, n = baseline.mesh.point, baseline.mesh.normal
    nc = mirrored_coast_normal(p, n, baseline.offset)
    # printed to 4 decimals; the prototype prints the mirrored vector, we return it signed
    # outward from the pinion convex flank (docs/conventions.md): the same line of action
    assert np.allclose(-nc, ref["normal"], atol=1e-4)
    opt = replace(baseline, pinion=replace(baseline.pinion, polar_inertia=0.00941,
                                           transverse_inertia=0.004705))
    m = modal_analysis(build_linear_system(opt, mesh_point=MeshPoint(position=p, normal=nc)))
    f = m.frequencies_hz[np.array(CRITICAL) - 1]
    assert np.allclose(f, ref["critical_freq_hz"], atol=0.06)  # printed to 0.1 Hz


def test_json_contract(base_modal):
    d = base_modal.to_dict()
    assert set(d) >= {"design", "frequencies_hz", "modal_index", "damping_ratio",
                      "strain_energy_groups", "strain_energy", "descriptions"}
    assert len(d["frequencies_hz"]) == 14 and len(d["strain_energy"]) == 14
    assert d["strain_energy_groups"] == ["pinion_translation", "gear_translation",
                                         "pinion_torsion", "gear_torsion", "pinion_bending",
                                         "gear_bending", "mesh"]
    assert max(d["modal_index"]) == pytest.approx(1.0)


def test_stiffness_proportional_damping_ratio(baseline, base_modal):
    # xi_r = beta w_r / 2 for C = beta K; beta = 4.48e-6 s gives 2 % at 1419.7 Hz
    expected = baseline.damping.beta * base_modal.omega / 2
    assert np.allclose(base_modal.damping_ratio[1:], expected[1:], rtol=1e-9)
    assert base_modal.damping_ratio[11] == pytest.approx(0.02, rel=2e-3)


def test_modal_damping_model(baseline):
    d = replace(baseline, damping=replace(baseline.damping, model="modal", ratio=0.03))
    m = modal_analysis(build_linear_system(d))
    assert np.allclose(m.damping_ratio[1:], 0.03, rtol=1e-8)
    assert m.damping_ratio[0] == 0.0


def test_unresolvable_stiffness_spread_is_reported(baseline):
    from hypoid_exu.errors import ConvergenceError

    d = replace(baseline, mesh=replace(baseline.mesh, stiffness=1e30))
    with pytest.raises(ConvergenceError, match="more than double precision"):
        modal_analysis(build_linear_system(d))
