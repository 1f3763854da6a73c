"""Output sets of the linear module and the studies are written all or none: a failure
or a Ctrl-C while writing leaves the folder as it was."""

from __future__ import annotations

import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.report.linear_outputs import write_frf_outputs, write_modes_outputs
from hypoid_exu.report.parametric_outputs import write_parametric_outputs
from hypoid_exu.studies import frequency_grid, frf_study, mode_shape_study, run_study


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


def _interrupt_after(monkeypatch, name, calls=1):
    """Let ``calls`` figures of hypoid_exu.plotting.linear.<name> through, then Ctrl-C."""
    from hypoid_exu.plotting import linear

    real, seen = getattr(linear, name), [0]

    def plot(*args, **kwargs):
        seen[0] += 1
        if seen[0] > calls:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(linear, name, plot)


def test_frf_set_is_all_or_none(design, tmp_path, monkeypatch):
    study = frf_study(design, frequency_grid(20.0, 4000.0, 200))
    seen = []
    files = write_frf_outputs(study, tmp_path / "whole", progress=seen.append)
    assert sorted(p.name for p in (tmp_path / "whole").iterdir()) == sorted(files)
    assert len(files) == 2 * len(study.sets) and seen[-1] == 1.0
    _interrupt_after(monkeypatch, "plot_frf_curves", calls=3)
    out = tmp_path / "cut"
    out.mkdir()
    with pytest.raises(KeyboardInterrupt):
        write_frf_outputs(study, out)
    assert list(out.iterdir()) == []


def test_modes_set_is_all_or_none(design, tmp_path, monkeypatch):
    _interrupt_after(monkeypatch, "plot_mode_shapes", calls=0)
    with pytest.raises(KeyboardInterrupt):
        write_modes_outputs(mode_shape_study(design), tmp_path)
    assert list(tmp_path.iterdir()) == []  # Fig. 5 was drawn first, and is gone too


def test_sweep_set_is_all_or_none(design, tmp_path, monkeypatch):
    result = run_study(design, "spiral_angle", freq_hz=frequency_grid(20.0, 4000.0, 100),
                       angles_deg=(41.0, 46.0))
    _interrupt_after(monkeypatch, "plot_frf_curves", calls=2)
    with pytest.raises(KeyboardInterrupt):
        write_parametric_outputs(result, tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_campbell_set_is_all_or_none(design, tmp_path, monkeypatch):
    from hypoid_exu.plotting import campbell as campbell_plot
    from hypoid_exu.report.campbell_outputs import write_campbell_outputs
    from hypoid_exu.studies.campbell_diagram import campbell

    result = campbell(design, [0.0, 2000.0, 4000.0])
    seen = []
    files = write_campbell_outputs(result, tmp_path / "whole", progress=seen.append)
    assert files == ["campbell.csv", "campbell.png", "campbell.json"] and seen[-1] == 1.0
    assert sorted(p.name for p in (tmp_path / "whole").iterdir()) == sorted(files)
    assert write_campbell_outputs(result, tmp_path / "np", plots=False) == [
        "campbell.csv", "campbell.json"]

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(campbell_plot, "plot_campbell", interrupted)
    out = tmp_path / "cut"
    out.mkdir()
    with pytest.raises(KeyboardInterrupt):  # the CSV was written first, and is gone too
        write_campbell_outputs(result, out)
    assert list(out.iterdir()) == []
