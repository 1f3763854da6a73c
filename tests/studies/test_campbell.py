"""Campbell diagram (studies/campbell.py): frequencies over pinion speed, order lines,
critical speeds, mode tracking; cross-checked against an independent state-space solve
and against Exudyn's linearization of the spinning model."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.design.spec import DampingSpec
from hypoid_exu.errors import DesignError
from hypoid_exu.linear import build_linear_system, modal_analysis, modal_analysis_at_speed
from hypoid_exu.studies.campbell_diagram import campbell, rpm_grid

N1 = 10  # Table 1

# Natural frequencies of the elastic modes 2-14 [Hz] of cheng-lim-2001 at 3000 and 8000
# rpm, from an independent first-order state-space solve of the same M, K and gyroscopic
# matrices: the full 28x28 matrix [[0, I], [-M⁻¹K, -M⁻¹G]] in physical coordinates (rigid
# mode kept) by scipy.linalg.eigvals, with G written out from the polar inertias and the
# spin rates (pinion Ω₁ about -y_f, gear Ω₁N₁/N₂ about -x_f), given to 12 digits.
INDEPENDENT_HZ = {
    3000.0: [206.517255917, 228.360298755, 352.308684739, 395.671002575, 440.836723605,
             450.467618646, 800.018723835, 870.486127832, 892.690782851, 915.67421734,
             1418.9612333, 2319.98744221, 3124.03485104],
    8000.0: [206.51712692, 228.360283336, 352.308025714, 395.670848515, 440.836723605,
             450.467550191, 799.109723328, 853.225281327, 911.735914852, 915.67421734,
             1416.66557604, 2310.92793812, 3141.54657229],
}
# Critical speeds (order, mode, rpm, Hz) of the same independent solve on the 0-8000 rpm
# grid of 81 speeds: modes 2, 4, 8, 12, 14 (largest |φᵀv| at rest), roots of
# f_r(rpm) - k·N₁·rpm/60 by brentq, given to 1e-6 rpm and Hz.
INDEPENDENT_CRITICAL = [
    (1, 2, 1239.103641, 206.517273), (1, 4, 2113.852434, 352.308739),
    (1, 8, 4798.812208, 799.802035), (2, 2, 619.551828, 206.517276),
    (2, 4, 1056.926337, 352.308779), (2, 8, 2400.202143, 800.067381),
    (2, 12, 4255.742038, 1418.580679), (3, 2, 413.034553, 206.517277),
    (3, 4, 704.617573, 352.308787), (3, 8, 1600.229924, 800.114962),
    (3, 12, 2838.001480, 1419.000740), (3, 14, 6267.465491, 3133.732745),
]


@pytest.fixture(scope="module")
def result(baseline):
    return campbell(baseline, rpm_grid(0.0, 8000.0, 81))


@pytest.mark.parametrize("rpm, words", [
    ([0.0], "at least 2"),
    ([[0.0, 1.0], [2.0, 3.0]], "1-D"),
    ([0.0, np.nan, 100.0], "not finite"),
    ([0.0, np.inf], "not finite"),
    ([-10.0, 100.0], ">= 0"),
    ([0.0, 100.0, 100.0], "strictly increasing"),
    ([8000.0, 0.0], "strictly increasing"),
    ("fast", "pinion speeds"),
])
def test_invalid_rpm(baseline, rpm, words):
    with pytest.raises(DesignError, match="rpm") as info:
        campbell(baseline, rpm)
    assert words in str(info.value)


@pytest.mark.parametrize("orders", [(), (0, 1), (1.5,), (True,), (1, 1), ("1",), 3])
def test_invalid_orders(baseline, orders):
    with pytest.raises(DesignError, match="orders"):
        campbell(baseline, [0.0, 100.0], orders=orders)


def test_invalid_grid_bounds():
    with pytest.raises(DesignError, match=r"rpm=8000:0"):
        rpm_grid(8000.0, 0.0, 81)
    with pytest.raises(DesignError, match="rpm="):
        rpm_grid(-1.0, 10.0, 5)
    with pytest.raises(DesignError, match="points=1"):
        rpm_grid(0.0, 10.0, 1)


def test_design_without_tooth_numbers(baseline):
    bare = replace(baseline, gearset=None, gear_machine=None, pinion_machine=None)
    with pytest.raises(DesignError, match="tooth_numbers"):
        campbell(bare, [0.0, 100.0])
    r = campbell(bare, [0.0, 100.0], tooth_numbers=(10, 43))
    assert r.pinion_teeth == 10


def test_at_rest_equals_modal_analysis(baseline, result, linear_ref):
    rest = modal_analysis(build_linear_system(baseline))
    f0 = result.frequencies_hz[0]
    # 1e-9: the projected first-order eig against eigh, both at round-off (~1e-14)
    np.testing.assert_allclose(f0[1:], rest.frequencies_hz[1:], rtol=1e-9, atol=0)
    assert f0[0] == 0.0 and np.all(result.frequencies_hz[:, 0] == 0.0)  # rigid mode
    # modal_analysis reproduces Table 4 (golden values to 0.01 Hz, linear_reference.json)
    np.testing.assert_allclose(f0[np.array([2, 4, 8, 12, 14]) - 1],
                               linear_ref["cheng-lim-2001"]["freq_hz"], atol=0.011)
    assert not np.any(result.whirl[0])
    assert result.critical_modes == (2, 4, 8, 12, 14)  # the critical class of Table 4


@pytest.mark.parametrize("rpm", sorted(INDEPENDENT_HZ))
def test_against_independent_state_space_solve(baseline, rpm):
    r = campbell(baseline, [0.0, rpm])
    # the constants are given to 12 digits; measured agreement 3e-13, so 1e-9 is far
    # inside the 0.05 % asked of the model
    np.testing.assert_allclose(r.frequencies_hz[1, 1:], INDEPENDENT_HZ[rpm], rtol=1e-9, atol=0)
    # the speed is felt: the gear tilt pair splits by 58 Hz at 8000 rpm
    assert np.abs(r.frequencies_hz[1, 1:] / r.frequencies_hz[0, 1:] - 1).max() > 5e-3


def test_critical_speeds(baseline, result):
    system = build_linear_system(baseline)
    got = [(c.order, c.mode) for c in result.critical_speeds]
    assert got == [(k, r) for k, r, _, _ in INDEPENDENT_CRITICAL]
    for c, (_, _, rpm, f) in zip(result.critical_speeds, INDEPENDENT_CRITICAL, strict=True):
        # independent constants to 1e-6 rpm/Hz; brentq here to ~1e-12 rpm
        assert c.speed_rpm == pytest.approx(rpm, abs=2e-6)
        assert c.frequency_hz == pytest.approx(f, abs=2e-6)
        # a fresh eigen solve at the returned speed lies on the order line to 1e-6
        # (measured ~1e-15: brentq runs to the solver's precision)
        f_r = modal_analysis_at_speed(system, c.pinion_speed).frequencies_hz[c.mode - 1]
        assert f_r / (c.order * N1 * c.speed_rpm / 60.0) - 1 == pytest.approx(0.0, abs=1e-6)
        assert 0.0 < c.speed_rpm < 8000.0
    # every sign change of f_r - k·N1·rpm/60 on the grid gave one crossing
    count = 0
    for k in result.orders:
        for r in result.critical_modes:
            gap = result.frequencies_hz[:, r - 1] - result.order_line_hz(k)
            count += int(np.sum(gap[:-1] * gap[1:] < 0))
    assert count == len(result.critical_speeds) == 12
    # mode 14 whirls forward (its frequency rises with speed), the others backward
    assert [c.whirl_direction for c in result.critical_speeds if c.mode == 14] == ["forward"]


def test_orders_subset_and_grid_independence(baseline, result):
    coarse = campbell(baseline, np.linspace(0.0, 8000.0, 9), orders=[3])
    fine = [c for c in result.critical_speeds if c.order == 3]
    # the roots come from the continuous solve, not the grid: same to brentq's precision
    assert len(coarse.critical_speeds) == len(fine)
    for a, b in zip(coarse.critical_speeds, fine, strict=True):
        assert (a.mode, a.order) == (b.mode, b.order)
        assert a.speed_rpm == pytest.approx(b.speed_rpm, rel=1e-10)


def test_mode_swaps(baseline, result):
    assert result.mode_swaps == ()  # sorted order follows every mode up to 8000 rpm
    # above 9000 rpm the forward gear-tilt mode 10 rises through mode 11 (915.67 Hz, no
    # tilt, untouched by the spin): the two numbers exchange their shapes
    wide = campbell(baseline, np.linspace(0.0, 20000.0, 101), orders=[1])
    assert [(s.modes, s.speed_rpm) for s in wide.mode_swaps] == [((10, 11), (9000.0, 9200.0))]
    f = wide.frequencies_hz
    assert f[45, 10] == pytest.approx(915.674217, abs=1e-5)  # mode 11 at 9000 rpm
    assert f[46, 9] == pytest.approx(915.674217, abs=1e-5)  # now mode 10, at 9200 rpm


def test_spin_consistent_and_progress(baseline):
    seen = []
    r = campbell(baseline, [0.0, 1000.0, 2000.0], spin_consistent=True, progress=seen.append)
    rest = modal_analysis(build_linear_system(baseline, spin_consistent=True))
    np.testing.assert_allclose(r.frequencies_hz[0, 1:], rest.frequencies_hz[1:], rtol=1e-9)
    assert r.spin_consistent and seen == pytest.approx([1 / 3, 2 / 3, 1.0])


def test_to_dict(result):
    d = json.loads(json.dumps(result.to_dict(), allow_nan=False))
    assert d["rpm"] == pytest.approx(list(np.linspace(0.0, 8000.0, 81)))
    assert len(d["frequencies_hz"]) == 81 and all(len(row) == 14 for row in d["frequencies_hz"])
    assert d["orders"] == [1, 2, 3] and d["pinion_teeth"] == 10
    assert d["critical_modes"] == [2, 4, 8, 12, 14] and d["mode_swaps"] == []
    assert len(d["whirl"]) == 81 and len(d["whirl"][0]) == 14
    first = d["critical_speeds"][0]
    assert set(first) == {"order", "mode", "rpm", "frequency_hz", "whirl_direction"}
    assert (first["order"], first["mode"]) == (1, 2)
    assert first["rpm"] == pytest.approx(1239.103641, abs=2e-6)


@pytest.mark.exudyn
@pytest.mark.parametrize("rpm", [3000.0, 8000.0])
def test_against_exudyn_linearization_at_speed(baseline, rpm):
    """Exudyn's linearization of the spinning model about its spinning state: D holds
    the gyroscopic terms (Exudyn's own rigid-body equations), and its complex eigenvalues
    give the Campbell frequencies of the spin-consistent mesh coupling."""
    from hypoid_exu.linear import gyroscopic_matrix
    from hypoid_exu.mbs import build_model, linearize
    from hypoid_exu.mbs.model import OperatingPoint
    from hypoid_exu.mesh.mesh_of_design import design_mesh

    undamped = replace(baseline, damping=DampingSpec(model="stiffness_proportional", beta=0.0))
    omega = rpm * np.pi / 30.0

    def spinning_model():
        return build_model(undamped, kinematics="spinning", sensors=False,
                           mesh=design_mesh(undamped, load_torque=0.0),
                           operating=OperatingPoint(pinion_speed=omega, load_torque=0.0,
                                                    governor=None))

    lin = linearize(spinning_model(), at_speed=True)
    system = build_linear_system(undamped, spin_consistent=True)
    g = gyroscopic_matrix(system, omega)
    # D = G and K the spin-consistent K: measured 1.4e-16 and 3e-19 of the largest entry
    assert np.abs(lin.damping - g).max() < 1e-12 * np.abs(g).max()
    assert np.abs(lin.stiffness - system.stiffness).max() < 1e-12 * np.abs(system.stiffness).max()
    ref = campbell(undamped, [0.0, rpm], spin_consistent=True).frequencies_hz[1]
    # 0.1 % asked; measured 7e-15 on the 13 elastic modes
    rel = np.abs(lin.damped_frequencies_hz[1:] / ref[1:] - 1.0)
    assert rel.max() < 1e-3 and rel.max() < 1e-9
    assert lin.damped_frequencies_hz[0] < 1e-3  # the rigid mode (Exudyn's round-off)
    # about the configuration as built (at rest) Exudyn sees no speed: D ~ 0 and the
    # frequencies miss the gyroscopic splitting by up to 1.1 % (3000) / 3.2 % (8000 rpm)
    still = linearize(spinning_model())
    assert np.abs(still.damping).max() < 1e-30 * np.abs(g).max()  # 8e-44: round-off
    assert np.abs(still.damped_frequencies_hz[1:] / ref[1:] - 1.0).max() > 5e-3
