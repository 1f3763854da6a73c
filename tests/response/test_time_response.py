"""The sign of the mesh force in the time response: F_δ of the paper, as the FRF's.

Reference: eq. 30 of the paper, F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇), tension positive
(docs/conventions.md, "The sign of the mesh force").
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hypoid_exu.design import load_preset


@pytest.fixture(scope="module")
def linear_run():
    """100 steps of the fixed linear mesh under a 1 µm, 800 Hz TE (about 1 s wall)."""
    from hypoid_exu.linear import build_linear_system
    from hypoid_exu.mbs import build_model, simulate
    from hypoid_exu.mesh.excitation import HarmonicTE

    d = load_preset("cheng-lim-2001")
    model = build_model(d, excitation=HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,)))
    resp = simulate(model, step=2e-5, end_time=4e-3, record_from=2e-3)
    return resp, build_linear_system(d), model.handles.mesh_vectors.v


def test_mesh_force_is_the_papers_f_delta(linear_run):
    """The recorded mesh force is K_m(δ + ε) + C_m(δ̇ + ε̇) with δ = vᵀq (eq. 14, 30) to
    round-off (1e-9 of its amplitude: the kernel and this formula differ only in the
    order of the sums), not its negative."""
    resp, system, v = linear_run
    f_delta = (system.mesh_stiffness * (resp.dte + resp.te)
               + system.mesh_damping * (v @ resp.velocities + resp.te_rate))
    scale = float(np.max(np.abs(f_delta)))
    assert scale > 100.0  # a 1 µm TE at 800 Hz: hundreds of newtons
    np.testing.assert_allclose(resp.mesh_force, f_delta, rtol=0, atol=1e-9 * scale)
    np.testing.assert_array_equal(resp.tooth_force, -resp.mesh_force)


@pytest.fixture(scope="module")
def loaded_run():
    """A short contact-law run of the TCA preset at its design load (4 mesh periods)."""
    from hypoid_exu.studies.spinning import run_spinning

    d = load_preset("cheng-lim-2001-tca")
    d = dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, law="contact"))
    return run_spinning(d, speed_rpm=2000.0, cycles=4, settle_s=0.002)


def test_a_drive_load_presses_the_teeth(loaded_run):
    """Under the drive load the tooth force, Σ F of the drive pairs minus the coast pairs',
    is positive and F_δ negative; the run's mean tooth force carries the load torque
    (torque balance 1 within 5 %: 4 mesh periods after a 2 ms settle still ring)."""
    resp = loaded_run.response
    rows = resp.mesh_rows
    drive = np.array([f == "drive" for f in rows.flank])
    net = rows.force[drive].sum(axis=0) - rows.force[~drive].sum(axis=0)
    np.testing.assert_allclose(resp.tooth_force, net, rtol=1e-12, atol=1e-9)
    assert np.all(resp.tooth_force > 0.0) and np.all(resp.mesh_force < 0.0)
    assert loaded_run.tooth_force_mean > 0.0
    assert loaded_run.to_dict()["mesh_force_mean_N"] == loaded_run.tooth_force_mean
    assert loaded_run.torque_balance == pytest.approx(1.0, abs=0.05)
