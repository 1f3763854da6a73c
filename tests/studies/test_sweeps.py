"""Parametric studies: spiral angle (pitch cone) and drive vs coast."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.errors import DesignError
from hypoid_exu.studies import drive_coast_study, spiral_angle_study

FREQ = np.linspace(20.0, 4000.0, 800)


def test_spiral_angle_46_matches_pitch_cone_reference(baseline, linear_ref):
    r = spiral_angle_study(baseline, FREQ, angles_deg=(46.0,))
    c = r.cases[0]
    # Table 2 row 1 (pitch cone), within the 0.05 mm of the TCA issue
    assert np.allclose(c.mesh_point.position * 1e3, [-40.31, 142.31, 2.532], atol=0.05)
    # dynamics.md 12.3: pitch-cone P, n with I_py = 0.0094 (foot points) gives
    # 206.6 / 352.6 / 798.7 / 1421.7 / 3123.0 Hz; ours has the +1.1 mm offset, which moves
    # modes 12/14 by ~0.3 % (dynamics.md 3.5), so 0.5 % here
    assert np.allclose(c.critical_freq_hz, [206.6, 352.6, 798.7, 1421.7, 3123.0], rtol=5e-3)
    assert c.critical_modes == (2, 4, 8, 12, 14)


def test_spiral_angle_trend_is_monotonic(baseline):
    r = spiral_angle_study(baseline, FREQ)
    f12 = [c.critical_freq_hz[3] for c in r.cases]  # mode 12 softens with β₁ (paper, Fig. 9)
    assert f12[0] > f12[1] > f12[2]
    assert len(r.cases) == 3 and "pitch-cone" in r.note


def test_drive_coast_labelled_approximation(baseline, linear_ref):
    r = drive_coast_study(baseline, FREQ)
    assert "APPROXIMATION" in r.note
    drive, coast = r.cases
    assert np.allclose(drive.critical_freq_hz, linear_ref["cheng-lim-2001"]["freq_hz"], atol=0.2)
    # dynamics.md 12.7: coast modes 8/12/14 at 711.0 / 1618.0 / 2850.7 Hz (fitted optimum,
    # I_py = 0.00941); ours I_py = 0.0094: within 0.2 %
    assert np.allclose(coast.critical_freq_hz[-3:], [711.0, 1618.0, 2850.7], rtol=2e-3)
    # paper Fig. 13: drive higher at the highest resonance
    hi = FREQ > 2500
    assert np.abs(drive.mesh_force_per_um[hi]).max() > np.abs(coast.mesh_force_per_um[hi]).max()


def test_bad_angle(baseline):
    with pytest.raises(DesignError, match="spiral angle"):
        spiral_angle_study(baseline, FREQ, angles_deg=(95.0,))


def test_study_cli(tmp_path, capsys):
    assert main(["study", "spiral-angle", "--out", str(tmp_path), "--points", "200"]) == 0
    assert (tmp_path / "fig9_spiral_angle_mesh_force.png").is_file()
    assert (tmp_path / "fig12_spiral_angle_G1_y-wy.csv").is_file()
    assert main(["study", "drive-coast", "--out", str(tmp_path), "--points", "200",
                 "--json"]) == 0
    assert '"drive_coast"' in capsys.readouterr().out
    assert (tmp_path / "fig13_drive_coast_mesh_force.csv").is_file()
    assert main(["study", "spiral-angle", "--out", str(tmp_path), "--angles", "x"]) == 2
