"""The law registry, the laws' zero bounds and the Hertz law (no exudyn)."""

import dataclasses
import math

import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.mesh import LAWS, from_design, law_entry
from hypoid_exu.mesh.force_law import ContactLaw, LinearMeshLaw, MeshForceLaw
from hypoid_exu.mesh.hertz_law import HertzLaw, hertz_force
from hypoid_exu.mesh.laws import LAW_KEYS, unused_key_notes, unused_keys
from hypoid_exu.mesh.mesh_of_design import check_contact_side, design_mesh


def _with(design, **mesh):
    return dataclasses.replace(design, mesh=dataclasses.replace(design.mesh, **mesh))


def test_registry_builds_each_law_from_the_design():
    """One entry per design-file law; the fixed-mesh law of each: K_m and C = βK_m for
    the linear law, the pair stiffness (default K_m) for the one-sided ones."""
    design = load_preset("cheng-lim-2001")
    beta, k = design.damping.beta, design.mesh.stiffness
    assert set(LAWS) == {"linear", "contact", "hertz"}
    assert from_design(design) == LinearMeshLaw(stiffness=k, damping=beta * k)
    contact = from_design(_with(design, law="contact", pair_stiffness=4e8))
    assert contact == ContactLaw(pair_stiffness=4e8, pair_damping=beta * 4e8)
    hertz = from_design(_with(design, law="hertz"))
    assert hertz == HertzLaw(stiffness=k, damping_factor=beta)
    for name, entry in LAWS.items():
        assert entry.two_sided == (name == "linear")
        assert isinstance(entry.build(1e8, 1e-5, design.mesh), MeshForceLaw)
    with pytest.raises(DesignError, match="law = 'foo'"):
        law_entry("foo")


def test_key_table_drives_the_unused_key_notes():
    """The keys a law does not read are named when given, with the laws that read them."""
    design = _with(load_preset("cheng-lim-2001"), backlash=50e-6, contact_exponent=1.5)
    assert set(LAW_KEYS) == {"backlash_um", "pair_stiffness_N_per_m", "contact_exponent"}
    assert unused_keys(design) == ["backlash_um", "contact_exponent"]
    (note,) = unused_key_notes(design)
    assert note.startswith('[mesh] backlash_um, contact_exponent: not used by law = "linear"')
    assert 'law = "contact" or law = "hertz" uses them' in note
    assert unused_keys(_with(design, law="contact")) == []
    assert unused_keys(_with(design, law="hertz")) == ["contact_exponent"]
    assert unused_keys(load_preset("cheng-lim-2001")) == []


def test_one_sided_laws_refuse_the_coast_side():
    design = _with(load_preset("cheng-lim-2001"), side="coast")
    check_contact_side(design)  # the linear law takes either side
    with pytest.raises(DesignError, match='side = "coast" with law = "hertz"'):
        check_contact_side(_with(design, law="hertz"))


def test_zero_bounds_of_the_shipped_laws():
    """Each law declares where it is zero; below that bound force and tangent vanish
    (sharp laws exactly; the smoothed contact law to below 1e-4·k·s, its stated bound)."""
    assert LinearMeshLaw(stiffness=1e8).zero_below() == -math.inf
    sharp = ContactLaw(pair_stiffness=1e8, smoothing=0.0)
    smooth = ContactLaw(pair_stiffness=1e8, pair_damping=1e3)
    hertz = HertzLaw(stiffness=1e10, damping_factor=1e-5)
    assert sharp.zero_below() == 0.0 and hertz.zero_below() == 0.0
    assert smooth.zero_below() == pytest.approx(-50.0 * smooth.smoothing)
    for law in (sharp, hertz):
        for c in (-1e-6, -1e-12, 0.0):
            assert law.force(c, 1.0, 0.0, 0.0) == 0.0 and law.tangent(c, 1.0, 0.0, 0.0) == (0, 0)
    c = smooth.zero_below()
    assert 0.0 < smooth.force(c, 0.0, 0.0, 0.0) < 1e-4 * 1e8 * smooth.smoothing


def test_hertz_law_force_tangent_and_damping_rule():
    """F = k c^1.5 + β(dF_s/dc)ċ, never pulling: closed form, tangent by central
    differences (step 1e-4 of c, truncation ~1e-8 relative) and C/K = β at rest."""
    k, beta = 6.5e10, 1e-5
    law = HertzLaw(stiffness=k, damping_factor=beta)
    c, cd = 2.5e-5, 3e-3
    ks = 1.5 * k * math.sqrt(c)
    assert law.force(c, cd, 0.0, 0.0) == pytest.approx(k * c ** 1.5 + beta * ks * cd,
                                                      rel=1e-14)
    kt, dt = law.tangent(c, cd, 0.0, 0.0)
    h = 1e-4 * c
    fd = (law.force(c + h, cd, 0, 0) - law.force(c - h, cd, 0, 0)) / (2 * h)
    assert kt == pytest.approx(fd, rel=1e-7)
    assert dt == pytest.approx(beta * ks, rel=1e-14)
    assert law.tangent(c, 0.0, 0.0, 0.0) == pytest.approx((ks, beta * ks), rel=1e-14)
    assert law.force(c, -10.0, 0.0, 0.0) == 0.0  # ċ < −(2/3)c/β: separating fast, no pull
    assert hertz_force(k, beta, 1e-300, 1.0)[1] < math.inf
    with pytest.raises(DesignError, match="stiffness"):
        HertzLaw(stiffness=-1.0)


def test_design_mesh_of_the_hertz_law_calibrates_its_stiffness():
    """law = "hertz" on the TCA design: tooth-pair paths, calibrated k_h with the
    exponent 1.5 (the loaded cycle's mean stiffness K_m to the calibration's 1e-10)."""
    from hypoid_exu.mesh.loaded import loaded_mesh_cycle

    design = _with(load_preset("cheng-lim-2001-tca"), law="hertz")
    dm = design_mesh(design)
    assert isinstance(dm.law, HertzLaw) and dm.pair_stiffness_calibrated
    assert not dm.table.drive.periodic and dm.table.coast is not None
    assert dm.pair_stiffness == dm.law.stiffness
    assert any("N/m^1.5" in n for n in dm.notes)
    cyc = loaded_mesh_cycle(dm.table, ContactLaw(pair_stiffness=dm.law.stiffness,
                                                 exponent=1.5), design.load.mean_torque)
    assert cyc.mean_stiffness == pytest.approx(design.mesh.stiffness, rel=1e-6)
    # the Hertz law itself has no smoothing: its mean stiffness is within 0.5 % (the
    # calibration's smoothed spring differs by ~0.2 % at these approaches)
    own = loaded_mesh_cycle(dm.table, dm.law, design.load.mean_torque)
    assert own.mean_stiffness == pytest.approx(design.mesh.stiffness, rel=5e-3)
