"""Resonance peaks refined between the grid's samples."""

import numpy as np
import pytest

from hypoid_exu.post.peaks import refine_peaks


def _two_modes(f):
    """|H| of two modes, 2 % and 0.5 % damping, at 100 and 103 Hz."""
    f = np.asarray(f, float)
    h = 0j
    for fn, zeta in ((100.0, 0.02), (103.0, 0.005)):
        h = h + 1.0 / (fn ** 2 - f ** 2 + 2j * zeta * fn * f)
    return np.abs(h)


def test_peaks_between_coarse_samples_are_exact():
    """On a 1 Hz grid the 0.5 % mode's peak (half-power width 1 Hz) is under-sampled; the
    refined peaks equal a 1e-5 Hz dense scan to 1e-5 Hz and 1e-7 of the value."""
    grid = np.arange(90.37, 110.0, 1.0)  # no sample on a resonance
    peaks_hz, peaks = refine_peaks(lambda f: float(_two_modes(f)), grid, _two_modes(grid),
                                   candidates_hz=(100.0, 103.0))
    dense = np.arange(90.0, 110.0, 1e-5)
    y = _two_modes(dense)
    ref = [i for i in range(1, y.size - 1) if y[i - 1] < y[i] > y[i + 1]]
    assert len(peaks_hz) == len(ref) == 2
    np.testing.assert_allclose(peaks_hz, dense[ref], atol=1e-5)
    np.testing.assert_allclose(peaks, y[ref], rtol=1e-7)
    assert _two_modes(grid).max() < 0.9 * peaks.max()  # what the grid alone reported


def test_a_candidate_without_a_peak_adds_none():
    grid = np.arange(90.0, 110.0, 0.5)
    peaks_hz, _ = refine_peaks(lambda f: float(_two_modes(f)), grid, _two_modes(grid),
                               candidates_hz=(95.0, 100.0, 103.0, 108.0))
    assert len(peaks_hz) == 2


def test_frf_peaks_of_the_baseline_are_the_dense_maxima():
    """F_δ of cheng-lim-2001 on the default 1 Hz grid: the first peak is 2034.8 N/µm at
    206.513 Hz (the grid's best sample says 1577.7 at 207.0), as a 1 mHz scan finds, and
    every peak equals the scan's within 1e-6."""
    import hypoid_exu as hx
    from hypoid_exu.studies import frequency_grid, frf_study

    design = hx.load_preset("cheng-lim-2001")
    study = frf_study(design, frequency_grid(20.0, 4000.0, 3981))
    assert study.mesh_force_peaks_hz[0] == pytest.approx(206.513, abs=1e-3)
    assert study.mesh_force_peaks_per_te[0] * 1e-6 == pytest.approx(2034.8, rel=1e-4)
    system = hx.build_linear_system(design)
    modal = hx.modal_analysis(system)
    for f0, a0 in zip(study.mesh_force_peaks_hz, study.mesh_force_peaks_per_te, strict=True):
        f = np.linspace(f0 - 0.05, f0 + 0.05, 101)
        y = np.abs(hx.frequency_response(system, f, modal=modal).mesh_force_per_te)
        assert y.max() <= a0 * (1 + 1e-9) and a0 == pytest.approx(y.max(), rel=1e-6)
