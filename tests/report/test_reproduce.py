"""reproduce: the report holds the paper's values beside ours; output all or nothing."""

from __future__ import annotations

import pytest

from hypoid_exu.report import reproduce as rep


def _table4(text: str, preset: str) -> dict[int, list[str]]:
    """Rows of the Table 4 section of ``preset``: mode -> the cells after the mode."""
    section = text.split(f"### Table 4 — preset `{preset}`", 1)[1].split("###", 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0].isdigit():
            rows[int(cells[0])] = cells[1:]
    return rows


def _percent(cell: str) -> float:
    return float(cell.replace("%", "").strip())


def test_reproduce_linear_report(tmp_path, monkeypatch, linear_ref):
    import os
    import stat

    monkeypatch.setattr(rep, "OPTIONAL_SECTIONS", ())
    old_mask = os.umask(0o022)
    try:
        report = rep.reproduce(tmp_path / "out")
    finally:
        os.umask(old_mask)
    # report.md, CSV and PNG alike: the mode of a plain file (0666 less the umask)
    modes = {f.name: stat.S_IMODE(f.stat().st_mode) for f in (tmp_path / "out").iterdir()}
    assert set(modes.values()) == {0o644} and "report.md" in modes, modes
    assert stat.S_IMODE((tmp_path / "out").stat().st_mode) == 0o755
    text = report.read_text()
    paper = linear_ref["paper_table4"]
    for preset in ("cheng-lim-2001", "cheng-lim-2001-table3"):  # Table 3 taken literally too
        rows = _table4(text, preset)
        assert sorted(rows) == paper["modes"]
        ours_ref = linear_ref[preset]["freq_hz"]  # golden values, given to 0.01 Hz
        for mode, f_paper, t_paper, f_ours in zip(paper["modes"], paper["freq_hz"],
                                                  paper["modal_index"], ours_ref,
                                                  strict=True):
            cells = rows[mode]
            # the paper's columns are copied (printed to 0.1 Hz and 3 decimals)
            assert float(cells[0]) == pytest.approx(f_paper, abs=0.05)
            assert float(cells[3]) == pytest.approx(t_paper, abs=5e-4)
            # ours: printed to 0.01 Hz; the golden values are themselves rounded to 0.01
            assert float(cells[1]) == pytest.approx(f_ours, abs=0.011), (preset, mode)
            # the error column is ours/paper − 1 of the printed values, to its 0.01 %
            err = (float(cells[1]) / float(cells[0]) - 1) * 100
            assert _percent(cells[2]) == pytest.approx(err, abs=0.006), (preset, mode)
            t_ours = float(cells[4])
            assert 0.0 <= t_ours <= 1.0
    rows = _table4(text, "cheng-lim-2001")
    # the five modal indices match the paper to the printed three decimals (± 1 digit);
    # mode 14 is the normalisation T_r = 1
    for mode, t_paper in zip(paper["modes"], paper["modal_index"], strict=True):
        assert float(rows[mode][4]) == pytest.approx(t_paper, abs=1.5e-3), mode
    assert float(rows[14][4]) == 1.0
    for name in ("fig4_mode_shapes.png", "fig5_strain_energy.png", "fig6_G1_per_torsional_te.png",
                 "fig7a_R11_x.png", "fig8c_R11_wz.png", "mesh_force_per_um_te.csv"):
        assert (tmp_path / "out" / name).is_file(), name
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out-")]  # no leftovers
    # the Campbell section: figure, files and the twelve critical speeds of orders 1-3
    section = text.split("## Campbell diagram", 1)[1].split("\n## ", 1)[0]
    assert "![Campbell diagram](campbell.png)" in section
    rows = [line for line in section.splitlines() if line.startswith("| ") and
            line[2].isdigit()]
    assert len(rows) == 12 and rows[0].startswith("| 1 | 2 | 1239.1 | 206.52 |")
    for name in ("campbell.png", "campbell.csv", "campbell.json"):
        assert (tmp_path / "out" / name).is_file(), name


def test_reproduce_writes_nothing_when_a_stage_fails(tmp_path, monkeypatch):
    import sys
    import types

    mod = types.ModuleType("hypoid_exu_failing_section")

    def boom(out, **kwargs):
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
