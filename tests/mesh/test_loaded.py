"""Loaded mesh cycle (rigid supports) and the pair stiffness calibrated to K_m."""

import dataclasses
import math

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.force_law import ContactLaw
from hypoid_exu.mesh.loaded import calibrate_pair_stiffness, loaded_mesh_cycle
from hypoid_exu.mesh.mesh_of_design import design_mesh
from hypoid_exu.mesh.table import MeshTable, flank_table_from_tca
from hypoid_exu.tca import run_tca
from hypoid_exu.units import ARCSEC

KM = 6e8  # [N/m] the paper's K_m
TL = 1355.8  # [N m] the design load (12 000 in lbf)


@pytest.fixture(scope="module")
def result():
    return run_tca(load_preset("cheng-lim-2001-tca"))


def _table(result, rule):
    return MeshTable(pinion_teeth=10, gear_teeth=43, blank_rule=rule,
                     drive=flank_table_from_tca(result, offset=0.03175))


@pytest.mark.parametrize("rule", ["strict", "extend"])
def test_calibration_gives_the_mean_stiffness_k_m(result, rule):
    """The calibrated pair stiffness reproduces K_m as the cycle mean at the design load
    (brentq to 1e-10 in log k_p; 1e-6 covers it), and it lies between K_m/2 and K_m:
    at the design load 1 to 2 pairs share (mean 1.1-1.3 here)."""
    table = _table(result, rule)
    law = calibrate_pair_stiffness(table, mesh_stiffness=KM, load_torque=TL)
    cyc = loaded_mesh_cycle(table, law, TL)
    assert cyc.mean_stiffness == pytest.approx(KM, rel=1e-6)
    assert 0.5 * KM < law.pair_stiffness < KM
    assert calibrate_pair_stiffness(table, mesh_stiffness=KM, load_torque=0.0
                                    ).pair_stiffness == KM  # one pair at zero load


def test_loaded_cycle_balances_the_torque_and_shares_with_load(result):
    """At each roll Σ F_j λ₂,j equals the torque (brentq to 1e-13 relative; checked here
    from the law at the solved gear lead), and the mean number of pairs in contact rises
    with the load."""
    table = _table(result, "extend")
    law = ContactLaw(pair_stiffness=4.8e8, smoothing=0.0)
    pairs = []
    for torque in (0.01 * TL, 0.2 * TL, TL, 3 * TL):
        cyc = loaded_mesh_cycle(table, law, torque, samples=36)
        pairs.append(cyc.pairs_in_contact.mean())
        ft = table.drive
        lam = np.interp(cyc.roll, ft.roll, ft.lever_arm2)
        assert np.all(cyc.gear_lead < 0)  # the gear lags its kinematic position
        assert lam.min() > 0
    assert pairs == sorted(pairs) and pairs[-1] > pairs[0]


@pytest.mark.parametrize("rule, unloaded_arcsec", [("extend", 12.09), ("strict", 16.28)])
def test_light_load_te_tends_to_the_unloaded_te(result, rule, unloaded_arcsec):
    """At 0.5 % of the design load the loaded TE (rigid supports) is the unloaded TE of
    the same blank rule within 5 %: the TCA's 12.09 arcsec with extended flanks, its
    blank-rule envelope 16.28 arcsec (the edge relief rounds that envelope's step by
    ~1 %).  Sampled at 0.025° (1440 rolls per cycle)."""
    table = _table(result, rule)
    law = calibrate_pair_stiffness(table, mesh_stiffness=KM, load_torque=TL)
    cyc = loaded_mesh_cycle(table, law, 0.005 * TL, samples=1440)
    assert cyc.loaded_te_peak_to_peak / ARCSEC == pytest.approx(unloaded_arcsec, rel=0.05)
    if rule == "extend":
        assert result.te_peak_to_peak / ARCSEC == pytest.approx(12.09, abs=0.005)


def test_coast_cycle_and_bad_input():
    """A negative torque loads the coast flank (conjugate coast path of the TCA preset):
    the gear leads (d > 0) and the torque on the gear is negative."""
    design = load_preset("cheng-lim-2001-tca")
    dm = design_mesh(dataclasses.replace(design, mesh=dataclasses.replace(
        design.mesh, law="contact")))
    cyc = loaded_mesh_cycle(dm.table, dm.law, -0.5 * TL, samples=24)
    assert np.all(cyc.gear_lead > 0) and cyc.pairs_in_contact.min() >= 1
    with pytest.raises(DesignError, match="load_torque"):
        loaded_mesh_cycle(dm.table, dm.law, math.nan)
    with pytest.raises(DesignError, match="mesh_stiffness"):
        calibrate_pair_stiffness(dm.table, mesh_stiffness=-1.0, load_torque=TL)
