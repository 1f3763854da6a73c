"""The pure mesh force law (no exudyn needed): the split the connector relies on."""

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.excitation import HarmonicTE
from hypoid_exu.mesh.force_law import LinearMeshForceLaw


def test_invalid_inputs():
    with pytest.raises(DesignError, match="stiffness"):
        LinearMeshForceLaw(stiffness=0.0)
    with pytest.raises(DesignError, match="damping"):
        LinearMeshForceLaw(stiffness=1.0, damping=-1.0)


def test_force_closed_form_and_split_on_random_inputs():
    """F_δ = K_m(δ + ε) + C_m(δ̇ + ε̇), and tangent·(δ, δ̇) + residual reproduces it.

    Reference: the closed form of eq. 30 written out here.  Random δ, δ̇, ε, ε̇ of the
    orders met in a run (µm, mm/s); the two sides differ only by the round-off of a few
    products, so 1e-12 relative is far above the ~1e-16 expected.
    """
    rng = np.random.default_rng(7)
    km, cm = 6.1e8, 2.73e3
    law = LinearMeshForceLaw(stiffness=km, damping=cm)
    d, dd, e, ed = (rng.normal(size=200) * s for s in (1e-6, 1e-3, 1e-6, 1e-3))
    force = law.force(d, dd, e, ed)
    np.testing.assert_allclose(force, km * (d + e) + cm * (dd + ed), rtol=1e-12, atol=0)
    split = law.tangent_stiffness * d + law.tangent_damping * dd + law.residual_force(
        d, dd, e, ed)
    np.testing.assert_allclose(split, force, rtol=1e-12, atol=1e-12 * np.abs(force).max())
    # the residual does not depend on δ, δ̇ (the tangent carries all of it)
    np.testing.assert_array_equal(law.residual_force(0 * d, 0 * dd, e, ed),
                                  law.residual_force(d, dd, e, ed))


def test_excitation_residual_one_sine_per_line():
    """The connector's form (one phase-shifted sine per line, scaled by b_i) equals
    scale·(K_m ε + C_m ε̇) from the excitation's value and rate.

    Reference: value/rate of HarmonicTE; the amplitude-phase rewrite is exact, so the
    tolerance (1e-12 of the largest term) only covers round-off.
    """
    law = LinearMeshForceLaw(stiffness=6.1e8, damping=2.73e3)
    exc = HarmonicTE(frequencies_hz=(206.3, 799.8, 3120.8), amplitudes_m=(1e-6, 3e-7, 2e-7),
                     phases_rad=(0.3, -1.2, 2.9))
    t = np.linspace(0.0, 0.01, 1001)
    for scale in (1.0, -0.37):
        got = law.excitation_residual(exc, t, np, scale=scale)
        ref = scale * (law.stiffness * exc.value(t) + law.damping * exc.rate(t))
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
