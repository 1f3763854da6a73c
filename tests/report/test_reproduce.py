"""reproduce: the report holds the paper's values beside ours; output all or nothing."""

from __future__ import annotations

import pytest

from hypoid_exu.report import reproduce as rep


def test_reproduce_linear_report(tmp_path, monkeypatch):
    monkeypatch.setattr(rep, "OPTIONAL_SECTIONS", ())
    report = rep.reproduce(tmp_path / "out")
    text = report.read_text()
    assert "| 14 | 3120.8 | 3121.12 | +0.01 % | 1.000 | 1.000 |" in text
    assert "| 2 | 206.3 | 206.59 |" in text  # the literal Table 3 set is reported too
    for name in ("fig4_mode_shapes.png", "fig5_strain_energy.png", "fig6_G1_per_torsional_te.png",
                 "fig7a_R11_x.png", "fig8c_R11_wz.png", "mesh_force_per_um_te.csv"):
        assert (tmp_path / "out" / name).is_file(), name
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out-")]  # no leftovers


def test_reproduce_writes_nothing_when_a_stage_fails(tmp_path, monkeypatch):
    import sys
    import types

    mod = types.ModuleType("hypoid_exu_failing_section")

    def boom(out):
        raise RuntimeError("stage failed")

    mod.boom = boom
    monkeypatch.setitem(sys.modules, "hypoid_exu_failing_section", mod)
    monkeypatch.setattr(rep, "OPTIONAL_SECTIONS", (("hypoid_exu_failing_section", "boom"),))
    with pytest.raises(RuntimeError, match="stage failed"):
        rep.reproduce(tmp_path / "out")
    assert not (tmp_path / "out").exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_reproduce_all_stages(tmp_path):
    """The README's main job with every installed stage (TCA, Exudyn time domain)."""
    from hypoid_exu.cli.main import main

    assert main(["reproduce", "--out", str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / "report.md").is_file()
