"""The spinning driveline: invariants of the mesh that follows the teeth.

References: the kinematics (Ω₁/Ω₂ = N₂/N₁ exactly, no tooth drift), the torque balance
(mean Σ F·λ₂ = T_L), the linear FRF at speed (gyroscopic terms included, the pinion's
spin coupling λ₂·N₁/N₂ of a spinning mesh), the unloaded TCA TE at a light load and the
conservation of energy without damping.
"""

import dataclasses
import math

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn
import exudyn as exu  # noqa: E402

from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.linear import build_linear_system, frequency_response  # noqa: E402
from hypoid_exu.mbs import OperatingPoint, build_model, simulate  # noqa: E402
from hypoid_exu.studies.spinning import run_spinning  # noqa: E402
from hypoid_exu.units import ARCSEC  # noqa: E402

TL = 1355.8  # [N m] design load


def _with(design, **mesh):
    return dataclasses.replace(design, mesh=dataclasses.replace(design.mesh, **mesh))


def _check_invariants(run):
    """Over 100 mesh cycles: ratio to 1e-6, drift below 0.01 pitch, torque within 0.5 %."""
    assert run.mean_speed_ratio == pytest.approx(4.3, rel=1e-6)
    assert abs(run.tooth_drift_pitches) < 0.01
    assert run.torque_balance == pytest.approx(1.0, abs=5e-3)
    assert run.contact_loss_fraction == 0.0


@pytest.mark.parametrize("preset, rpm, law", [
    ("cheng-lim-2001", 2000.0, "linear"),
    ("cheng-lim-2001-tca", 1000.0, "contact"),
])
def test_speed_ratio_drift_and_torque_balance(preset, rpm, law):
    run = run_spinning(_with(load_preset(preset), law=law), speed_rpm=rpm, settle_s=0.05)
    _check_invariants(run)
    if law == "linear":  # one effective mesh, no TE: steady to round-off
        assert run.mesh_force_rms_ac < 1e-6 * run.tooth_force_mean


@pytest.mark.slow
@pytest.mark.parametrize("rpm", [1000.0, 6000.0])
@pytest.mark.parametrize("preset", ["cheng-lim-2001", "cheng-lim-2001-tca",
                                    "cheng-lim-2001-pitch-cone"])
@pytest.mark.parametrize("law", ["linear", "contact"])
def test_invariants_every_mesh_source(preset, rpm, law):
    run = run_spinning(_with(load_preset(preset), law=law), speed_rpm=rpm, settle_s=0.1)
    _check_invariants(run)


def _linear_limit_error(load_fraction):
    base = load_preset("cheng-lim-2001")
    design = _with(base, te_orders=(1,), te_amplitudes=(1e-7,))
    run = run_spinning(design, speed_rpm=1000.0, settle_s=1.5, cycles=100,
                       load_torque=load_fraction * TL)
    omega = 1000.0 * math.pi / 30.0
    system = build_linear_system(base, spin_consistent=True)
    frf = frequency_response(system, [run.mesh_frequency_hz], pinion_speed=omega)
    expected = abs(frf.mesh_force_per_te[0]) * 1e-7
    # a linear response: no second mesh order from a first-order TE
    assert run.mesh_force_order_amplitudes[1] < 1e-3 * run.mesh_force_order_amplitudes[0]
    return run.mesh_force_order_amplitudes[0] / expected - 1.0


def test_linear_limit_at_speed_is_the_gyroscopic_frf():
    """A 0.1 µm TE at mesh order 1, the linear law, 1000 rpm (f_m = 166.7 Hz, between the
    rigid and the first elastic mode), 10 % of the design load: the mesh-order amplitude
    of the force is the linear FRF |F_δ/ε|(f_m)·ε₁ at that pinion speed, built with the
    spinning mesh's spin coupling (λ₁ → λ₂N₁/N₂) and the gyroscopic matrix, within 0.1 %
    (measured 6e-5: integration warp (ωh)²/12 ≈ 1e-4 at 36 steps per period, the transient
    left after 1.5 s of settling)."""
    assert abs(_linear_limit_error(0.1)) < 1e-3


@pytest.mark.slow
def test_linear_limit_at_the_design_load():
    """At the full design load the exact kinematics add what the linear model leaves out:
    the TE's slope turns the mean force's lever arm, a torque ripple F̄·λ₂·dΔφ₂/dφ₁ in
    quadrature with the linear response, which raises the amplitude by its square
    (measured +0.70 %, against 6e-5 at 10 % load; docs/nonlinear.md).  Within 1 %."""
    assert abs(_linear_limit_error(1.0)) < 0.01


def test_more_pairs_share_as_the_load_rises_and_light_load_te_is_the_tca_te():
    """TCA preset, contact law, flanks extended past the blank (the TCA's own assumption),
    quasi-static (60 rpm: f_m = 10 Hz, far below the first mode): the mean number of
    pairs in contact rises with the load (measured 1.004 / 1.043 / 1.187 at 0.5 / 5 /
    20 % of the design load), the loaded TE falls as the second pair shares (12.27 /
    11.98 / 10.32 arcsec), and at 5 % it is the unloaded TCA TE (12.09 arcsec) within
    5 %."""
    design = _with(load_preset("cheng-lim-2001-tca"), law="contact", blank_rule="extend")
    runs = [run_spinning(design, speed_rpm=60.0, load_torque=f * TL, cycles=3, settle_s=0.01,
                         step=1e-4) for f in (0.005, 0.05, 0.2)]
    pairs = [r.pairs_in_contact_mean for r in runs]
    te = [r.loaded_te_pp / ARCSEC for r in runs]
    assert pairs[0] < pairs[1] < pairs[2]
    assert te[2] < te[1] < te[0]
    assert te[1] == pytest.approx(12.09, rel=0.05)


def test_energy_is_conserved_through_contact_loss():
    """No damping, no TE, no load: the gear rattles between its flanks across a 20 µm
    backlash after a kick of its spin rate.  The total energy ½q̇ᵀMq̇ + ½qᵀK_sq + Σ V(c)
    (V the law's potential, integrated numerically from its force) stays constant to
    2e-3 of itself over 0.05 s with ~30 impacts: the trapezoidal rule conserves the
    energy of the smooth parts exactly and the rounded contact kinks to O(h²)."""
    from scipy.integrate import cumulative_trapezoid

    base = load_preset("cheng-lim-2001")
    design = dataclasses.replace(_with(base, law="contact", backlash=20e-6),
                                 damping=dataclasses.replace(base.damping, beta=0.0))
    model = build_model(design, operating=OperatingPoint())
    q0, v0 = model.initial_state
    v0 = v0.copy()
    v0[13] = 0.05  # [rad/s] gear spin kick
    model = dataclasses.replace(model, initial_state=(q0, v0))
    resp = simulate(model, step=2e-6, end_time=0.05)
    from hypoid_exu.mbs.static import _support_stiffness

    mbs = model.mbs
    idx = model.model_coordinate_indices()
    previous = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        m_all, _, _ = mbs.ComputeLinearizedSystem()
        stiff = _support_stiffness(mbs, idx, model.kernel)  # bearings and shafts
    finally:
        exu.config.printToConsole = previous
    mass = np.asarray(m_all)[np.ix_(idx, idx)]
    law = model.kernel.law
    grid = np.linspace(-1e-4, 1e-4, 400001)
    pot = cumulative_trapezoid([law.force(float(c), 0.0, 0.0, 0.0) for c in grid], grid,
                               initial=0.0)
    q, v = resp.model_coordinates, None
    # velocities in model coordinates: the paper-coordinate map T is invertible
    v = np.linalg.solve(model.handles.paper_from_model, resp.velocities)
    kinetic = 0.5 * np.einsum("in,ij,jn->n", v, mass, v)
    strain = 0.5 * np.einsum("in,ij,jn->n", q, stiff, q)
    mesh = np.interp(resp.mesh_rows.approach, grid, pot).sum(axis=0)
    total = kinetic + strain + mesh
    impacts = np.sum(np.diff((resp.mesh_rows.approach > 0).any(axis=0).astype(int)) != 0)
    assert impacts >= 10
    assert np.ptp(total) < 2e-3 * total.mean()


def test_ctrl_c_during_a_run_is_an_interruption_not_a_solver_failure():
    """Ctrl-C while Exudyn integrates (a Python user function is running) ends the run
    with KeyboardInterrupt, not with a false "Newton did not converge" error.  The signal
    is sent from the first progress report, so that it arrives during the integration
    also on a loaded machine (a timer could fire while the modules are still importing)."""
    import subprocess
    import sys

    code = (
        "import dataclasses, signal, threading, hypoid_exu as hx\n"
        "from hypoid_exu.studies.spinning import run_spinning\n"
        "d = hx.load_preset('cheng-lim-2001')\n"
        "d = dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, law='contact'))\n"
        "sent = []\n"
        "def progress(fraction):\n"
        "    if not sent:\n"
        "        sent.append(fraction)\n"
        "        threading.Timer(0.5, signal.raise_signal, (signal.SIGINT,)).start()\n"
        "try:\n"
        "    run_spinning(d, speed_rpm=2000.0, settle_s=20.0, max_steps=10**8,\n"
        "                 progress=progress)\n"
        "except KeyboardInterrupt:\n"
        "    print('INTERRUPTED')\n"
        "except Exception as exc:\n"
        "    print('OTHER', type(exc).__name__)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.stdout.strip().splitlines()[-1] == "INTERRUPTED", out.stdout + out.stderr


def test_coast_load_starts_from_the_coast_contact_across_the_backlash():
    """−500 N m with 40 µm of backlash: the static start turns the gear through the
    backlash onto the coast flank; the coast flank carries the load (net force = T_L/λ₂
    within 0.5 %, measured −4467 N), and the drive flank never touches."""
    design = _with(load_preset("cheng-lim-2001"), law="contact", backlash=40e-6)
    run = run_spinning(design, speed_rpm=2000.0, load_torque=-500.0, cycles=20, settle_s=0.2)
    assert run.coast_contact_fraction == 1.0 and run.contact_loss_fraction == 0.0
    assert run.tooth_force_mean < 0.0  # the net force: coast pairs push the other way
    assert run.torque_balance == pytest.approx(1.0, abs=5e-3)
    assert run.mean_speed_ratio == pytest.approx(4.3, rel=1e-6)


def test_linear_law_never_separates_and_says_so():
    """The paper's two-sided spring: no contact loss even at zero load (its force only
    crosses zero), one pair always; the run's notes name the contact keys it ignores
    and that without a TE the AC outputs are round-off."""
    design = _with(load_preset("cheng-lim-2001"), backlash=40e-6)
    run = run_spinning(design, speed_rpm=2000.0, load_torque=0.0, cycles=10, settle_s=0.02)
    assert run.contact_loss_fraction == 0.0 and run.pairs_in_contact_mean == 1.0
    notes = " ".join(run.mesh.notes)
    assert "backlash_um" in notes and "not used" in notes
    assert "no transmission-error excitation" in notes


def test_a_step_too_coarse_for_the_mesh_orders_is_refused():
    """2000 rpm: a mesh period of 3 ms needs at least 8 steps (order 3 and its
    neighbours); 1 ms is refused before anything runs, naming the step and the limit."""
    from hypoid_exu.errors import DesignError

    with pytest.raises(DesignError, match=r"step=0\.001 s: .* expected step <= 0\.000375"):
        run_spinning(load_preset("cheng-lim-2001"), speed_rpm=2000.0, step=1e-3, cycles=2,
                     settle_s=0.0)
