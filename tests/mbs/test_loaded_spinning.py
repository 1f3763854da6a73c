"""The spinning run of the loaded teeth (``[mesh] stiffness_source = "ltca"``) against
the loaded contact itself, on the TCA preset at its design torque.  Slow: the loaded
mesh table runs six loaded contact analyses (2-3 min on 2 cores), then the runs."""

import dataclasses

import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.ltca import run_ltca
from hypoid_exu.mesh import design_mesh
from hypoid_exu.studies.spinning import run_spinning

pytestmark = pytest.mark.slow
TL = 1355.8  # [N m] the preset's design torque


@pytest.fixture(scope="module")
def loaded():
    base = load_preset("cheng-lim-2001-tca")
    design = dataclasses.replace(base, mesh=dataclasses.replace(base.mesh,
                                                                stiffness_source="ltca"))
    return design, design_mesh(design)


def _rigid(design, factor=1e3):
    """The supports 1000 times stiffer: the loaded contact's rigid supports."""
    def stiff(b):
        return dataclasses.replace(b, axial_stiffness=b.axial_stiffness * factor,
                                   lateral_stiffness=b.lateral_stiffness * factor,
                                   bending_stiffness=b.bending_stiffness * factor)
    return dataclasses.replace(design, pinion=stiff(design.pinion), gear=stiff(design.gear))


def test_slow_runs_on_rigid_supports_give_the_loaded_contacts_te(loaded):
    """The loaded TE p-p of the loaded contact at the design torque (20.80 arcsec) against
    quasi-static spinning runs on rigid supports: 10 rpm +1.4 % (within 5 %); 60 rpm
    +9.2 %: the steps of the loaded TE are ramps of 0.5° of roll, 1.4 ms at 60 rpm, and
    the 1.2 kHz mesh mode rings after each of them (within 12 %, and above)."""
    design, dm = loaded
    ltca_pp = run_ltca(design, TL).loaded_te_peak_to_peak
    rigid = _rigid(design)
    pp = {rpm: run_spinning(rigid, speed_rpm=rpm, load_torque=TL, cycles=3, settle_s=0.01,
                            step=1e-4, mesh=dm).loaded_te_pp for rpm in (10.0, 60.0)}
    assert pp[10.0] == pytest.approx(ltca_pp, rel=0.05)
    assert ltca_pp < pp[60.0] < 1.12 * ltca_pp


def test_at_2000_rpm_the_kinematic_checks_hold_and_the_force_ripple_is_below_the_point_contacts(
        loaded):
    """``simulate --speed-rpm 2000`` of the loaded teeth with the design's bearings:
    Ω₁/Ω₂ = 4.3 within 1e-5 (measured 4.3000007), drift below 0.01 pitch (1.6e-5), mean
    Σ Fλ₂ / T_L within 0.5 % (1 − 1.4e-6), all twelve mesh orders reported; the AC RMS of
    the mesh force is 29.5 % of its mean against 40 % for the rigid point-contact pairs
    (docs/nonlinear.md), below 35 %."""
    design, dm = loaded
    run = run_spinning(design, speed_rpm=2000.0, load_torque=TL, mesh=dm)
    assert run.mean_speed_ratio == pytest.approx(4.3, rel=1e-5)
    assert abs(run.tooth_drift_pitches) < 0.01
    assert run.torque_balance == pytest.approx(1.0, abs=5e-3)
    assert len(run.mesh_force_orders) == 12
    assert run.mesh_force_rms_ac / run.tooth_force_mean < 0.35
    assert run.to_dict()["mesh_table"]["source"] == "ltca"
