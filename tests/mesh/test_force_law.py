"""The pair force laws (no exudyn needed): linear spring and one-sided contact."""

import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.force_law import ContactLaw, LinearMeshLaw, MeshForceLaw

KP, CP = 5.3e8, 2.4e3  # [N/m], [N s/m]: the order of the calibrated baseline pair


def test_invalid_inputs():
    with pytest.raises(DesignError, match="stiffness"):
        LinearMeshLaw(stiffness=0.0)
    with pytest.raises(DesignError, match="damping"):
        LinearMeshLaw(stiffness=1.0, damping=-1.0)
    with pytest.raises(DesignError, match="pair_stiffness"):
        ContactLaw(pair_stiffness=-1.0)
    with pytest.raises(DesignError, match="exponent"):
        ContactLaw(pair_stiffness=1.0, exponent=0.5)
    with pytest.raises(DesignError, match="smoothing"):
        ContactLaw(pair_stiffness=1.0, smoothing=math.nan)


def test_both_laws_satisfy_the_protocol():
    assert isinstance(LinearMeshLaw(stiffness=1.0), MeshForceLaw)
    assert isinstance(ContactLaw(pair_stiffness=1.0), MeshForceLaw)
    assert LinearMeshLaw(stiffness=1.0).two_sided and not ContactLaw(pair_stiffness=1.0).two_sided


def test_linear_law_is_the_paper_spring():
    """F = K_m c + C_m ċ, pulling as well as pushing (closed form written out)."""
    law = LinearMeshLaw(stiffness=6e8, damping=2.7e3)
    for c, cd in ((2e-5, 0.01), (-3e-6, -0.2)):
        assert law.force(c, cd, 0.0, 0.0) == 6e8 * c + 2.7e3 * cd
        assert law.tangent(c, cd, 0.0, 0.0) == (6e8, 2.7e3)


def test_sharp_contact_law_closed_form():
    """smoothing = 0: max(0, k c + c_p ċ) in contact, 0 apart; never pulls."""
    law = ContactLaw(pair_stiffness=KP, pair_damping=CP, smoothing=0.0)
    assert law.force(-1e-6, 1.0, 0.0, 0.0) == 0.0  # apart: no force, however fast
    assert law.force(2e-5, 0.0, 0.0, 0.0) == KP * 2e-5
    assert law.force(2e-5, 0.01, 0.0, 0.0) == KP * 2e-5 + CP * 0.01
    assert law.force(1e-7, -1.0, 0.0, 0.0) == 0.0  # separating fast: damping would pull
    assert law.tangent(2e-5, 0.01, 0.0, 0.0) == (KP, CP)
    assert law.tangent(-1e-6, 0.0, 0.0, 0.0) == (0.0, 0.0)
    hertz = ContactLaw(pair_stiffness=1e13, exponent=1.5, smoothing=0.0)
    assert math.isclose(hertz.force(1e-5, 0.0, 0.0, 0.0), 1e13 * 1e-5 ** 1.5, rel_tol=1e-14)
    assert math.isclose(hertz.tangent(1e-5, 0.0, 0.0, 0.0)[0],
                        1.5 * 1e13 * 1e-5 ** 0.5, rel_tol=1e-14)


def test_smoothed_contact_law_is_close_to_the_sharp_one():
    """Away from the kinks the default smoothing s = 1e-8 m changes the force by ~(s/c)²
    of it (here c >= 1 µm: 1e-4 relative at most), and a pair 1 µm apart, approaching
    at 0.05 m/s, carries less than 0.01 N (H(c)·c_p·ċ with H ≈ (s/2c)²); the force is never
    negative."""
    smooth = ContactLaw(pair_stiffness=KP, pair_damping=CP)
    sharp = ContactLaw(pair_stiffness=KP, pair_damping=CP, smoothing=0.0)
    for c in (1e-6, 5e-6, 2e-5, 1e-4):
        for cd in (-0.05, 0.0, 0.05):
            f0, f1 = sharp.force(c, cd, 0, 0), smooth.force(c, cd, 0, 0)
            assert abs(f1 - f0) <= 1e-4 * abs(f0) + 1e-3, (c, cd)
    for c in (-1e-6, -1e-5):
        assert 0.0 <= smooth.force(c, 0.05, 0, 0) < 1e-2
    rng = np.random.default_rng(5)
    for c, cd in zip(rng.normal(size=200) * 1e-7, rng.normal(size=200) * 0.1, strict=True):
        assert smooth.force(float(c), float(cd), 0, 0) >= 0.0


@pytest.mark.parametrize("exponent", [1.0, 1.5])
def test_contact_tangent_is_the_derivative(exponent):
    """Reference: central differences of force(); relative 1e-6 covers the difference
    error at the steps used (c steps 1e-12 m against the 1e-8 m smoothing scale)."""
    k = KP if exponent == 1.0 else 1e13
    law = ContactLaw(pair_stiffness=k, pair_damping=CP, exponent=exponent)
    for c in (-5e-8, -1e-8, 0.0, 1e-8, 3e-7, 2e-5):
        for cd in (-0.05, 0.0, 0.05):
            kt, dt = law.tangent(c, cd, 0, 0)
            kn = (law.force(c + 1e-12, cd, 0, 0) - law.force(c - 1e-12, cd, 0, 0)) / 2e-12
            dn = (law.force(c, cd + 1e-6, 0, 0) - law.force(c, cd - 1e-6, 0, 0)) / 2e-6
            assert math.isclose(kt, kn, rel_tol=1e-6, abs_tol=1e-6 * k), (c, cd)
            assert math.isclose(dt, dn, rel_tol=1e-6, abs_tol=1e-9 * CP), (c, cd)


def test_contact_damping_builds_up_over_the_first_tenth_of_a_micron():
    """A pair meeting at 2.6 m/s (an edge engagement at 2000 rpm) starts from zero force:
    with the sharp law the force is k·c + ρ(c)·c_p·ċ, ρ = 3u² − 2u³, u = c/d; beyond
    d = 0.1 µm it is the plain spring-damper (closed form written out)."""
    law = ContactLaw(pair_stiffness=KP, pair_damping=CP, smoothing=0.0)
    assert law.damping_depth == 1e-7
    cd = 2.6
    assert law.force(1e-12, cd, 0, 0) == pytest.approx(KP * 1e-12 + 3e-10 * CP * cd, rel=1e-3)
    u = 0.5
    assert law.force(5e-8, cd, 0, 0) == pytest.approx(KP * 5e-8 + u * u * (3 - 2 * u) * CP * cd,
                                                      rel=1e-14)
    assert law.force(2e-7, cd, 0, 0) == KP * 2e-7 + CP * cd
    plain = ContactLaw(pair_stiffness=KP, pair_damping=CP, smoothing=0.0, damping_depth=0.0)
    assert plain.force(1e-12, cd, 0, 0) == pytest.approx(CP * cd)  # the step it avoids
    with pytest.raises(DesignError, match="damping_depth"):
        ContactLaw(pair_stiffness=1.0, damping_depth=-1e-7)


def test_contact_tangent_in_the_damping_build_up():
    """Central differences in the build-up zone at an engagement rate of 2.6 m/s."""
    law = ContactLaw(pair_stiffness=KP, pair_damping=CP)
    for c in (2e-8, 5e-8, 9e-8):
        for cd in (-0.3, 2.6):
            kt, dt = law.tangent(c, cd, 0, 0)
            kn = (law.force(c + 1e-13, cd, 0, 0) - law.force(c - 1e-13, cd, 0, 0)) / 2e-13
            dn = (law.force(c, cd + 1e-6, 0, 0) - law.force(c, cd - 1e-6, 0, 0)) / 2e-6
            assert math.isclose(kt, kn, rel_tol=1e-5, abs_tol=1e-6 * KP), (c, cd)
            assert math.isclose(dt, dn, rel_tol=1e-6, abs_tol=1e-9 * CP), (c, cd)
