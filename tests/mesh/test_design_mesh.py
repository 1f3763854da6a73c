"""The time-domain mesh of a design file: which table, which law, what is refused."""

import dataclasses

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.force_law import ContactLaw, LinearMeshLaw
from hypoid_exu.mesh.mesh_of_design import design_mesh, tooth_numbers


def _with(design, **mesh):
    return dataclasses.replace(design, mesh=dataclasses.replace(design.mesh, **mesh))


def test_linear_law_is_one_effective_mesh():
    d = load_preset("cheng-lim-2001")
    dm = design_mesh(d)
    assert isinstance(dm.law, LinearMeshLaw) and dm.law.stiffness == d.mesh.stiffness
    assert dm.law.damping == pytest.approx(d.damping.beta * d.mesh.stiffness, rel=1e-15)
    assert dm.table.drive.periodic and dm.table.coast is None and dm.backlash == 0.0
    np.testing.assert_allclose(dm.table.drive.point[0], d.mesh.point, rtol=0, atol=1e-15)


def test_linear_law_of_a_tca_design_carries_the_unloaded_te():
    """One row at the TCA mean point, with the TCA's unloaded TE (12.09 arcsec p-p) as
    the kinematic excitation over one pitch."""
    dm = design_mesh(load_preset("cheng-lim-2001-tca"))
    te = dm.table.drive.te
    assert np.ptp(te) / 4.8481368e-6 == pytest.approx(12.09, abs=0.02)
    assert any("unloaded transmission error" in n for n in dm.notes)


def test_contact_law_of_a_tca_design_follows_the_tooth_pairs():
    dm = design_mesh(_with(load_preset("cheng-lim-2001-tca"), law="contact",
                           backlash=40e-6))
    assert isinstance(dm.law, ContactLaw) and dm.pair_stiffness_calibrated
    assert dm.table.source == "tca" and not dm.table.drive.periodic
    assert dm.table.coast is not None and "conjugate" in dm.table.coast_model
    assert np.all(dm.table.coast.lever_arm2 < 0)
    assert dm.backlash == 40e-6
    assert dm.law.pair_damping == pytest.approx(4.48e-6 * dm.law.pair_stiffness, rel=1e-12)


def test_contact_law_of_an_explicit_design_has_the_mirrored_coast():
    dm = design_mesh(_with(load_preset("cheng-lim-2001"), law="contact",
                           pair_stiffness=4e8, te_orders=(1,), te_amplitudes=(1e-6,)))
    assert dm.law.pair_stiffness == 4e8 and not dm.pair_stiffness_calibrated
    assert dm.table.coast is not None and "mirrored" in dm.table.coast_model
    assert np.ptp(dm.table.drive.te * dm.table.drive.lever_arm2) == pytest.approx(2e-6,
                                                                                  rel=1e-3)


def test_refusals():
    tca = load_preset("cheng-lim-2001-tca")
    with pytest.raises(DesignError, match="te_orders"):
        design_mesh(_with(tca, law="contact", te_orders=(1,), te_amplitudes=(1e-6,)))
    with pytest.raises(DesignError, match="side"):
        design_mesh(_with(load_preset("cheng-lim-2001"), law="contact", side="coast"))
    modal = dataclasses.replace(tca, damping=dataclasses.replace(tca.damping, model="modal",
                                                                 ratio=0.02))
    with pytest.raises(DesignError, match="stiffness_proportional"):
        design_mesh(modal)
    dyn_only = dataclasses.replace(load_preset("cheng-lim-2001"), gearset=None,
                                   gear_machine=None, pinion_machine=None)
    with pytest.raises(DesignError, match="tooth ratio"):
        tooth_numbers(dyn_only)
    assert tooth_numbers(dyn_only, 10, 43) == (10, 43)
