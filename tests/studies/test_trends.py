"""The paper's claims on Figs 9-13 checked on a study's numbers (studies/trends.py).

The numbers of each Trend are recomputed here from the study's own arrays (the critical
frequencies, the curves on a dense frequency grid), the verdicts from the rules of the
module docstring applied to those numbers; synthetic studies with one resonance per mode
and known rates check that the verdicts follow the numbers both ways.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.vectors import MeshPoint
from hypoid_exu.report.trend_text import trend_lines
from hypoid_exu.studies import drive_coast_study, spiral_angle_study
from hypoid_exu.studies.parametric import SweepCase, SweepResult
from hypoid_exu.studies.trends import (
    NOT_REPRODUCED,
    PARTLY,
    REPRODUCED,
    parametric_trends,
    peak_near,
)

FREQ = np.linspace(20.0, 4000.0, 3981)  # the grid of reproduce
FIELDS = {"9": "mesh_force_per_te", "10": "pinion_axial_bearing_force_per_te",
          "11": "g1_x_wy", "12": "g1_y_wy"}


@pytest.fixture(scope="module")
def spiral(baseline):
    return spiral_angle_study(baseline, FREQ)


@pytest.fixture(scope="module")
def spiral_trends(spiral):
    return {(t.figure, t.kind): t for t in parametric_trends(spiral)}


@pytest.fixture(scope="module")
def dense_peaks(baseline, spiral):
    """Peak of every curve at every critical mode and angle, as the maximum over a grid
    of 0.005 % of the natural frequency within ±1.5 % of it (no refinement)."""
    peaks = {}
    for i, case in enumerate(spiral.cases):
        for k, r in enumerate(case.critical_modes):
            f0 = case.critical_freq_hz[k]
            grid = np.linspace(0.985 * f0, 1.015 * f0, 601)
            dense = spiral_angle_study(baseline, grid, angles_deg=(41.0 + 5 * i,)).cases[0]
            for fig, field in FIELDS.items():
                peaks[fig, r, i] = float(np.abs(getattr(dense, field)).max())
    return peaks


def test_fig9_frequencies_per_5_degrees(spiral, spiral_trends):
    t = spiral_trends["9", "frequencies"]
    f = np.array([c.critical_freq_hz for c in spiral.cases])  # rows 41°, 46°, 51°
    assert [v.label for v in t.values] == ["mode 2", "mode 4", "mode 8", "mode 12", "mode 14"]
    for k, v in enumerate(t.values):
        # compound rate over 10°, per 5°: (f51 / f41) ** 0.5 − 1
        assert v.change == pytest.approx((f[2, k] / f[0, k]) ** 0.5 - 1.0, rel=1e-12)
        assert v.values == pytest.approx(tuple(f[:, k]), rel=1e-15)
        lowered = bool(np.all(np.diff(f[:, k]) < 0))
        assert v.direction == lowered
        # "approximately 10 %": within 7.5-12.5 % per 5°
        assert v.follows == (lowered and 0.075 <= -v.change <= 0.125)
    # the numbers the report prints (table: 1495.9 / 1339.2 Hz and 3023.3 / 3226.4 Hz)
    assert t.values[3].change == pytest.approx(-0.0538, abs=5e-4)
    assert t.values[4].change == pytest.approx(+0.0330, abs=5e-4)
    # modes 2, 4, 12 lowered but by 1.5-5.4 %, modes 8 and 14 raised: partly
    assert [v.direction for v in t.values] == [True, True, False, True, False]
    assert not any(v.follows for v in t.values) and t.verdict == PARTLY


def _tolerance(mode: int) -> float:
    # the refinement between 1 Hz samples: within 1.5 % of the dense peak at mode 2
    # (0.3 % damping at 206 Hz, half-power width 1.2 Hz, mode 3 at 228 Hz; measured
    # 0.9 %), 0.2 % above (measured ≤ 0.14 % at mode 4, ≤ 1e-5 from mode 8 up)
    return 0.015 if mode == 2 else 0.002


def test_peaks_against_a_dense_grid(spiral_trends, dense_peaks):
    for key, fig in ((("9", "opposing_peaks"), "9"), (("10", "broad"), "10"),
                     (("11", "broad"), "11"), (("12", "similar"), "12")):
        for v in spiral_trends[key].values:
            r = int(v.label.removeprefix("mode "))
            dense = [dense_peaks[fig, r, i] for i in range(3)]
            assert v.values == pytest.approx(dense, rel=_tolerance(r)), (fig, r)
            assert v.change == pytest.approx((v.values[2] / v.values[0]) ** 0.5 - 1,
                                             rel=1e-12)


def test_fig9_peaks_of_modes_12_and_14(spiral_trends, dense_peaks):
    """Paper: mode 12's F_δ peak falls with β₁, mode 14's rises; ours does both."""
    t = spiral_trends["9", "opposing_peaks"]
    m12, m14 = t.values
    assert (m12.label, m12.expected, m14.label, m14.expected) == ("mode 12", -1, "mode 14", 1)
    d12 = [dense_peaks["9", 12, i] for i in range(3)]
    d14 = [dense_peaks["9", 14, i] for i in range(3)]
    assert d12[0] > d12[1] > d12[2] and d14[0] < d14[1] < d14[2]  # the dense grid agrees
    # per µm TE: 5399 / 5319 / 5216 N and 3769 / 3787 / 3797 N (the report, ±1 N)
    assert np.array(m12.values) * 1e-6 == pytest.approx([5399.3, 5318.5, 5215.9], abs=1.0)
    assert np.array(m14.values) * 1e-6 == pytest.approx([3769.4, 3787.2, 3796.7], abs=1.0)
    assert m12.follows and m14.follows and t.verdict == REPRODUCED


def test_broad_band_claims_and_shares(spiral, spiral_trends, dense_peaks):
    for fig, expected in (("10", +1), ("11", -1)):
        t = spiral_trends[fig, "broad"]
        mag = np.abs(np.array([getattr(c, FIELDS[fig]) for c in spiral.cases]))
        if expected > 0:
            share = np.mean((mag[0] < mag[1]) & (mag[1] < mag[2]))
        else:
            share = np.mean((mag[0] > mag[1]) & (mag[1] > mag[2]))
        assert t.share == pytest.approx(share, abs=1e-15)
        for v in t.values:
            r = int(v.label.removeprefix("mode "))
            d = [dense_peaks[fig, r, i] for i in range(3)]
            assert v.direction == (expected * (d[1] - d[0]) > 0 and expected * (d[2] - d[1]) > 0)
        every = all(v.follows for v in t.values) and t.share >= 0.75
        assert t.verdict == (REPRODUCED if every else PARTLY)
    # Fig. 10: every peak rises, but the force rises at only 48 % of the grid: partly
    assert spiral_trends["10", "broad"].share == pytest.approx(0.482, abs=1e-3)
    assert spiral_trends["10", "broad"].verdict == PARTLY
    # Fig. 11: every peak falls, and the curve at 79 % of the grid: reproduced
    assert spiral_trends["11", "broad"].share == pytest.approx(0.791, abs=1e-3)
    assert spiral_trends["11", "broad"].verdict == REPRODUCED


def test_fig12_follows_our_mesh_force(spiral_trends, dense_peaks):
    t = spiral_trends["12", "similar"]
    for v in t.values:
        r = int(v.label.removeprefix("mode "))
        fd = [dense_peaks["9", r, i] for i in range(3)]
        g = [dense_peaks["12", r, i] for i in range(3)]
        way = 1 if fd[0] < fd[1] < fd[2] else (-1 if fd[0] > fd[1] > fd[2] else 0)
        assert v.expected == way
        assert v.follows == (way != 0 and way * (g[1] - g[0]) > 0 and way * (g[2] - g[1]) > 0)
    # mode 14: F_δ rises, G_y-wy goes 3.048 / 3.055 / 2.972
    assert [v.follows for v in t.values] == [True, True, True, True, False]
    assert t.verdict == PARTLY


def test_fig13_drive_against_coast(baseline):
    r = drive_coast_study(baseline, FREQ)
    (t,) = parametric_trends(r)
    drive, coast = r.cases
    assert [v.label for v in t.values] == ["mode 4", "mode 8", "mode 12", "mode 14"]
    for v in t.values:
        m = int(v.label.removeprefix("mode "))
        fd = drive.critical_freq_hz[drive.critical_modes.index(m)]
        fc = coast.critical_freq_hz[coast.critical_modes.index(m)]
        pd = peak_near(FREQ, drive.mesh_force_per_te, fd)
        pc = peak_near(FREQ, coast.mesh_force_per_te, fc)
        assert v.values == (pd, pc) and v.change == pytest.approx(pd / pc - 1, rel=1e-12)
        assert v.expected == (1 if m == 14 else -1)
        assert v.follows == (v.expected * (pd - pc) > 0)
    # drive above coast at mode 14 (+4.6 %), below at 8 and 12, but above at 4 (+35.8 %)
    assert [100 * v.change for v in t.values] == pytest.approx([35.9, -30.0, -2.2, 4.6],
                                                              abs=0.1)
    assert t.verdict == PARTLY


def test_drive_peaks_match_the_solver_refined_peaks(baseline):
    """The refined grid peaks of the drive case against frf_study's peaks, refined with
    the solver itself (docs: FRF peaks to 1e-7 of the frequency)."""
    from hypoid_exu.studies import frf_study

    fs = frf_study(baseline, FREQ)
    drive = drive_coast_study(baseline, FREQ).cases[0]
    for r, f0 in zip(drive.critical_modes, drive.critical_freq_hz, strict=True):
        k = int(np.argmin(np.abs(fs.mesh_force_peaks_hz - f0)))
        ours = peak_near(FREQ, drive.mesh_force_per_te, f0)
        assert ours == pytest.approx(fs.mesh_force_peaks_per_te[k], rel=_tolerance(r)), r


# --- synthetic studies: one resonance per mode, known rates ----------------------------

ZETA = 0.003


def _resonances(freq, modes_hz, heights):
    """Σ of single-mode curves of damping ZETA with the given peak heights."""
    y = np.zeros_like(freq, dtype=complex)
    for fr, a in zip(modes_hz, heights, strict=True):
        y += a * 2 * ZETA / (1 - (freq / fr) ** 2 + 2j * ZETA * freq / fr)
    return y


def _synthetic_spiral(freq_rates, peak_rates, angles=(41.0, 46.0, 51.0)):
    """Modes 2 and 4 at 300 / 1500 Hz for 41°, moving by ``freq_rates`` per 5°; their
    peak heights 100 / 50 moving by ``peak_rates`` per 5°; every curve the same."""
    freq = np.linspace(20.0, 4000.0, 3981)
    mp = MeshPoint.from_values(np.array([-0.04, 0.14, 0.0025]), np.array([0.0, 0.0, -1.0]))
    cases = []
    for beta in angles:
        n = (beta - angles[0]) / 5.0
        fr = [f0 * (1 + q) ** n for f0, q in zip((300.0, 1500.0), freq_rates, strict=True)]
        a = [a0 * (1 + q) ** n for a0, q in zip((100.0, 50.0), peak_rates, strict=True)]
        y = _resonances(freq, fr, a)
        cases.append(SweepCase(
            label=f"beta1 = {beta:g} deg", mesh_point=mp, critical_modes=(2, 4),
            critical_freq_hz=np.array(fr), critical_modal_index=np.array([0.4, 1.0]),
            mesh_force_per_te=y, pinion_axial_bearing_force_per_te=y, g1_x_wy=y, g1_y_wy=y,
            pinion_spiral_angle=math.radians(beta)))
    return SweepResult(name="spiral_angle", freq_hz=freq, cases=tuple(cases), note="synthetic")


def test_peak_refinement_on_a_single_resonance():
    """1 Hz samples of a 0.3 % resonance at 206.3 Hz: the grid maximum misses the peak
    by 5 % or more; refined (a parabola in f², exact for one resonance), the closed form
    1/(2ζ√(1−ζ²)) to round-off."""
    freq = np.linspace(20.0, 4000.0, 3981)
    y = 1 / (1 - (freq / 206.3) ** 2 + 2j * ZETA * freq / 206.3)
    exact = 1 / (2 * ZETA * math.sqrt(1 - ZETA**2))
    assert np.abs(y).max() < 0.95 * exact
    assert peak_near(freq, y, 206.3) == pytest.approx(exact, rel=1e-9)
    with pytest.raises(DesignError, match="no frequency of the grid"):
        peak_near(freq, y, 5000.0)


@pytest.mark.parametrize(("freq_rates", "verdict"), [
    ((-0.10, -0.09), REPRODUCED),  # both lowered about 10 % per 5°
    ((-0.10, -0.02), PARTLY),  # both lowered, one by 2 %
    ((-0.10, +0.02), PARTLY),  # one raised
    ((+0.01, +0.02), NOT_REPRODUCED),  # none lowered
])
def test_frequency_verdict_follows_the_rates(freq_rates, verdict):
    (t, *_) = parametric_trends(_synthetic_spiral(freq_rates, (0.0, 0.0)))
    assert [v.change for v in t.values] == pytest.approx(list(freq_rates), rel=1e-12)
    assert t.verdict == verdict


@pytest.mark.parametrize(("peak_rates", "verdict", "fig11"), [
    ((-0.05, +0.05), REPRODUCED, PARTLY),  # mode 2 (lower T_r pair member) falls, 4 rises
    ((+0.05, +0.05), PARTLY, NOT_REPRODUCED),  # Fig. 11: no peak and no frequency falls
    ((+0.05, -0.05), NOT_REPRODUCED, PARTLY),
    ((-0.05, -0.05), PARTLY, REPRODUCED),  # Fig. 11: every peak and nearly all the grid
])
def test_peak_verdicts_follow_the_peaks(peak_rates, verdict, fig11):
    trends = {(t.figure, t.kind): t for t in parametric_trends(_synthetic_spiral((0.0, 0.0),
                                                                            peak_rates))}
    t = trends["9", "opposing_peaks"]
    # the refined peaks carry the synthetic rates (to the 0.1 % of the refinement)
    assert [v.change for v in t.values] == pytest.approx(list(peak_rates), abs=1e-3)
    assert t.verdict == verdict
    assert trends["11", "broad"].verdict == fig11
    # Fig. 12 against our F_δ: the same curves, so they always move alike
    assert trends["12", "similar"].verdict == REPRODUCED


def test_fewer_than_two_angles_no_claims(baseline):
    assert parametric_trends(spiral_angle_study(baseline, FREQ[:200], angles_deg=(46.0,))) == ()


def test_report_words_carry_the_numbers(spiral, spiral_trends):
    text = "\n".join(trend_lines(spiral, parametric_trends(spiral)))
    t = spiral_trends["9", "frequencies"]
    assert f"**Fig. 9, critical natural frequencies: {t.verdict}.**" in text
    for v in t.values:
        assert f"{100 * v.change:+.1f} % ({v.label})" in text  # e.g. "-5.4 % (mode 12)"
    assert "-5.4 % (mode 12)" in text and "+3.3 % (mode 14)" in text
    assert "at 48 % of the frequencies" in text
    synthetic = _synthetic_spiral((-0.10, -0.09), (0.0, 0.0))
    words = "\n".join(trend_lines(synthetic, parametric_trends(synthetic)))
    assert "**Fig. 9, critical natural frequencies: reproduced.**" in words
    assert "-10.0 % (mode 2), -9.0 % (mode 4)" in words
