"""Loaded tooth contact analysis over the mesh cycle of the TCA preset."""

import math

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.ltca import run_ltca
from hypoid_exu.ltca.contact import solve_contact
from hypoid_exu.units import ARCSEC

DESIGN_TORQUE = 1355.8  # [N m] the preset's [load] mean_torque_Nm (12 000 in lbf)


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


@pytest.fixture(scope="module")
def light(design):
    """1 % of the design torque, plate tooth compliance + half-space."""
    return run_ltca(design, 0.01 * DESIGN_TORQUE, compliance="plate")


@pytest.fixture(scope="module")
def loaded(design):
    """The design torque, plate tooth compliance + half-space."""
    return run_ltca(design, DESIGN_TORQUE, compliance="plate")


def test_bad_input_is_refused(design):
    for bad in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(DesignError, match="torque"):
            run_ltca(design, bad)
    with pytest.raises(DesignError, match="compliance"):
        run_ltca(design, 100.0, compliance="rigid")
    with pytest.raises(DesignError, match="rolls"):
        run_ltca(design, 100.0, rolls=10)
    with pytest.raises(DesignError, match="cells"):
        run_ltca(design, 100.0, cells=(40, 21))


def test_the_result_saves_loads_and_plots_itself(light, round_trip):
    """Field for field through its JSON file (tests/test_result_round_trips.py)."""
    import matplotlib.pyplot as plt

    back = round_trip(light)
    assert back.summary() == light.to_dict()
    assert back.plot().has_data()
    plt.close("all")


def test_light_load_te_is_the_unloaded_te(light):
    """At 1 % of the design torque the loaded TE p-p is the TCA's unloaded TE under the
    same (strict) blank rule within 2 % (the task's bound; measured 0.4 %: the elastic
    approach, ~1 µm, varies little over the cycle)."""
    assert light.blank_rule == "strict"
    assert light.loaded_te_peak_to_peak == pytest.approx(light.unloaded_te_peak_to_peak,
                                                         rel=0.02)
    assert light.unloaded_te_peak_to_peak / ARCSEC == pytest.approx(16.28, abs=0.01)


def test_torque_balance_and_gear_lead(light):
    assert light.max_torque_residual < 1e-6  # Σ f λ2 = T, the task's bound
    for r in light.rolls:
        torque = sum(p.torque for p in r.pairs)
        assert torque == pytest.approx(light.torque, rel=1e-9)
        assert float(np.sum(r.cell_forces * r.cell_lever_arms)) == pytest.approx(
            light.torque, rel=1e-9)
    # the gear lags its unloaded (envelope) position: every loaded pair is compressed
    assert all(p.approach > 0.0 for r in light.rolls for p in r.pairs if p.load > 0.0)
    assert len(light.roll) >= 21 and int(light.uniform.sum()) == 21


def test_stiffness_is_the_torque_derivative(design, light):
    """k(φ1) from the contact set equals a small torque step at the same roll (the cells'
    stiffness sum to the same value, eq. 30a)."""
    r = light.rolls[int(np.argmin(np.abs(light.roll)))]
    lam = light.reference_lever_arm
    w = r.cell_stiffness * r.cell_lever_arms ** 2
    assert float(w.sum()) / lam ** 2 == pytest.approx(r.stiffness, rel=1e-9)
    point, normal, k = r.effective_mesh(lam)
    assert k == pytest.approx(r.stiffness, rel=1e-12)
    assert np.linalg.norm(normal) == pytest.approx(1.0, rel=1e-12)
    assert float(np.linalg.norm(point - r.cell_points.mean(axis=0))) < 0.01  # in the pattern
    m = r.mesh_matrix(np.zeros(3), np.array([0.0, 0.0, 0.03175]))
    np.testing.assert_allclose(m, m.T, atol=1e-6 * np.abs(m).max())
    assert np.linalg.eigvalsh(m).min() > -1e-6 * np.abs(m).max()


def test_cycle_mean_mesh_matrix(loaded):
    """A rigid gear rotation Δ about its drive axis moves every cell by −λ_s Δ along its
    normal, so the eq. 30a matrix gives qᵀ K q = mean k(φ1) λ_ref² Δ² (and a pinion
    rotation, meshing equation, about λ1/λ2 times that)."""
    c1, c2 = np.array([0.0, 0.0095, 0.0]), np.array([0.0, 0.0, 0.03175])
    m = loaded.mean_mesh_matrix(c1, c2)
    q = np.zeros(12)
    q[9:12] = [-1.0, 0.0, 0.0]  # θ2 about the gear's drive axis −x_f
    lam = loaded.reference_lever_arm
    assert float(q @ m @ q) == pytest.approx(loaded.mean_stiffness * lam ** 2, rel=1e-9)
    np.testing.assert_allclose(m, m.T, atol=1e-9 * np.abs(m).max())


def test_contact_solver_step_matches_stiffness():
    """dT/d(−d) of the contact set against a finite torque step on a fixed problem."""
    rng = np.random.default_rng(3)
    n = 12
    a = rng.normal(size=(n, n))
    c = 1e-9 * (a @ a.T / n + np.eye(n))
    lever = 0.1 + 0.01 * rng.random(n)
    r = 1e-6 * rng.random(n)
    s0 = solve_contact([c], lever, r, 50.0)
    s1 = solve_contact([c], lever, r, 50.0 * (1 + 1e-6), active0=s0.active)
    assert 50e-6 / -(s1.rigid - s0.rigid) == pytest.approx(s0.stiffness, rel=1e-6)


def test_design_torque_stiffness_and_sharing(loaded, light):
    """Mean mesh stiffness at the design torque within 3e8–1.2e9 N/m (the task's band
    around the paper's K_m = 6.0e8 of Table 3 and ISO 10300-1's c_γ·b ≈ 8e8; measured
    6.47e8); the contact stiffens and the next pair shares as the load grows."""
    assert 3e8 <= loaded.mean_stiffness <= 1.2e9
    assert loaded.mean_stiffness > 2.0 * light.mean_stiffness  # Hertzian stiffening
    assert loaded.mean_pairs_in_contact > light.mean_pairs_in_contact >= 1.0
    assert loaded.max_torque_residual < 1e-6
    # the strict rule: the next pair takes load only once its contact is on the tooth, so
    # the loaded TE grows with the load here (measured 20.8 against 16.2 arcsec)
    assert loaded.loaded_te_peak_to_peak > light.loaded_te_peak_to_peak
    shared = [r for r in loaded.rolls if r.pairs_in_contact == 2]
    assert shared and all(min(p.load for p in r.pairs) > 0.0 for r in shared)


def test_cells_lie_on_the_tooth(loaded):
    """Under the strict blank rule only cells on the tooth carry load: every loaded cell
    projects inside the tooth (0–100 % of face width and working depth, to round-off)."""
    for r in loaded.rolls:
        assert np.all((r.cell_face_pct > -1e-6) & (r.cell_face_pct < 100 + 1e-6))
        assert np.all((r.cell_depth_pct > -1e-6) & (r.cell_depth_pct < 100 + 1e-6))
        assert np.all(r.cell_forces > 0.0) and np.all(r.cell_pressures > 0.0)
    d = loaded.to_dict()
    assert d["loaded_te_pp_um"] == pytest.approx(
        loaded.loaded_te_peak_to_peak * loaded.reference_lever_arm * 1e6, rel=1e-12)


@pytest.mark.slow
def test_halving_the_cells_changes_little(design, loaded):
    """Half the cell size (81 x 41 grid nodes instead of 41 x 21): loaded TE p-p and mean
    stiffness change by < 2 % (the task's bound; measured in docs/ltca.md)."""
    fine = run_ltca(design, DESIGN_TORQUE, compliance="plate", cells=(81, 41))
    assert fine.loaded_te_peak_to_peak == pytest.approx(loaded.loaded_te_peak_to_peak,
                                                        rel=0.02)
    assert fine.mean_stiffness == pytest.approx(loaded.mean_stiffness, rel=0.02)
