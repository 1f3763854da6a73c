"""Every figure of ``reproduce`` as a reader sees it: titled "Fig. N: plain words" with the
paper's number where it reproduces one of the paper's figures, no internal names or
assumption codes, legends outside the axes, no text cut off at the figure's edge, and
the line styles of the paper's captions.

The figures are read (the ``figure_recorder`` fixture) from one ``reproduce`` run with
a coarse frequency grid and, instead of the Exudyn time-domain runs (about 15 s),
harmonic runs built from the linear FRF: the figures, not their numbers, are checked
here; the numbers have their own tests.
"""

from __future__ import annotations

import re
from types import SimpleNamespace

import numpy as np
import pytest

from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.linear import build_linear_system, frequency_response  # noqa: E402
from hypoid_exu.plotting.figure import FIGURE_NUMBERS  # noqa: E402
from hypoid_exu.report import parametric_section  # noqa: E402
from hypoid_exu.report import reproduce as rep  # noqa: E402

TITLE = re.compile(r"^Fig\. (\d+[a-z]?|S\d+[a-z]?): \S")
#: an assumption or correction code of docs/ (T12, A9, C25)
CODE = re.compile(r"\b[ATC]\d{1,2}\b")
MATH = re.compile(r"\$[^$]*\$")


def _fake_harmonic_study(design_name, freqs_hz, amplitude=1e-6, **kwargs):
    """Harmonic runs as the time-domain section gets them, from the linear FRF: ε(t) and
    F(t) = |F_δ/ε|·|ε| sin over a 6-period window, 40 steps per period."""
    system = build_linear_system(load_preset("cheng-lim-2001"))
    h = frequency_response(system, list(freqs_hz)).mesh_force_per_te
    runs = []
    for f, hf in zip(freqs_hz, h, strict=True):
        t = np.arange(6 * 40) / (40 * f)
        a = abs(hf) * amplitude
        mf = SimpleNamespace(unit="N", amplitude=a * (1 + 1e-5), amplitude_frf=a,
                             relative_error=1e-5, phase_error_deg=-0.1)
        cols = {"time_s": t, "tooth_force_N": a * np.sin(2 * np.pi * f * t + 0.3),
                "te_m": amplitude * np.sin(2 * np.pi * f * t)}
        runs.append(SimpleNamespace(
            comparison=SimpleNamespace(freq_hz=f, te_amplitude=amplitude, mesh_force=mf,
                                       outputs={"mesh_force": mf}),
            response=SimpleNamespace(to_columns=lambda cols=cols: cols, steps=240,
                                     step=float(t[1]), wall_s=0.1),
            plan=SimpleNamespace(window_periods=6, steps_per_period=40), contact=None))
    return SimpleNamespace(design_name="cheng-lim-2001", runs=tuple(runs),
                           to_dict=lambda: {"design": "cheng-lim-2001"})


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory, figure_recorder):
    """Summaries of every figure that ``reproduce`` saved, and the output folder."""
    import hypoid_exu.studies.harmonic as harmonic
    from hypoid_exu.plotting import campbell, figure, linear, nvh, tca, time_domain

    out = tmp_path_factory.mktemp("presentation") / "out"
    records: list[dict] = []
    record_then_save = figure_recorder(figure.save_figure, records)
    with pytest.MonkeyPatch.context() as mp:
        for module in (figure, linear, tca, time_domain, campbell, nvh):
            mp.setattr(module, "save_figure", record_then_save)
        real_grid = rep.frequency_grid
        for module in (rep, parametric_section):
            mp.setattr(module, "frequency_grid", lambda lo, hi, n: real_grid(lo, hi, 400))
        mp.setattr(harmonic, "run_harmonic_study",
                   lambda design, freqs, **kw: _fake_harmonic_study(design.name, freqs, **kw))
        # the nonlinear sweep's figure is checked on its own (tests/plotting/test_nvh.py)
        mp.setattr(rep, "OPTIONAL_SECTIONS", tuple(
            s for s in rep.OPTIONAL_SECTIONS if s[1] != "updown_sweep_section"))
        rep.reproduce(out)
    return records, out


def _kind(stem: str) -> str:
    """The FIGURE_NUMBERS key of a saved file: the stem, or ``simulate_harmonic``."""
    return "simulate_harmonic" if re.fullmatch(r"simulate_\d+p\dHz", stem) else stem


def _plain(text: str) -> str:
    return MATH.sub("", text)


def test_every_figure_is_numbered_as_the_paper(reproduced):
    records, out = reproduced
    stems = [r["path"].stem for r in records]
    # the paper's figures that reproduce draws, each once
    for stem in ("tca_te", "fig4_mode_shapes", "fig5_strain_energy", "fig6_G1_per_torsional_te",
                 "fig7a_R11_x", "fig8c_R11_wz", "fig9_spiral_angle_mesh_force",
                 "fig10_spiral_angle_pinion_axial_bearing_force", "fig11_spiral_angle_G1_x-wy",
                 "fig12_spiral_angle_G1_y-wy", "fig13_drive_coast_mesh_force"):
        assert stems.count(stem) == 1, stem
    harmonic = [r for r in records if _kind(r["path"].stem) == "simulate_harmonic"]
    assert len(harmonic) == 3  # the three quick checks: Fig. S5a, S5b, S5c
    for k, r in enumerate(harmonic):
        assert r["title"].startswith(f"Fig. S5{'abc'[k]}: "), r["title"]
    for r in records:
        title = r["title"]
        assert TITLE.match(title), (r["path"].name, title)
        number = title.split(":", 1)[0].removeprefix("Fig. ")
        assert number.rstrip("abc") == FIGURE_NUMBERS[_kind(r["path"].stem)].rstrip("abc")
    # every figure written is one of those read, and nothing else was left behind
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert pngs == sorted(r["path"].name for r in records)
    assert not [p for p in out.iterdir() if p.name.startswith(".") or ".tmp" in p.name]


def test_no_internal_names_in_titles_labels_and_legends(reproduced):
    records, _ = reproduced
    for r in records:
        name = r["path"].name
        titles = [r["title"]] + [a["title"] for a in r["axes"]]
        for t in titles:
            words = _plain(t.split(":", 1)[1] if TITLE.match(t) else t)
            assert not CODE.search(words), (name, t)
            assert not re.search(r"[_{}]", words), (name, t)  # G(1)_{y-wy}, spiral_angle:
        shown = [t for t, _ in r["texts"]]
        for t in shown:
            assert not re.search(r"\([ATC]\d{1,2}\)", t), (name, t)  # "(T12)" in a caption
            assert "_" not in _plain(t), (name, t)


def test_legends_outside_the_data_area(reproduced):
    records, _ = reproduced
    assert sum(len(r["legends"]) for r in records) >= 20  # Figs 2, 4, 6-13, S1-S5
    for r in records:
        assert r["legend_overlaps"] == [], r["path"].name


def test_no_text_cut_off(reproduced):
    """Titles, axis labels (Fig. 4's z labels were cut), legends and captions whole."""
    records, _ = reproduced
    for r in records:
        assert r["cut_off"] == [], r["path"].name


def _styles(records, stem):
    (r,) = [r for r in records if r["path"].stem == stem]
    return {label: ls for a in r["axes"] for label, ls in a["lines"]
            if not label.startswith("_")}


def test_line_styles_of_the_captions(reproduced):
    records, _ = reproduced
    # Figs 9-12: "·····, 41°; ——, 46°; – – –, 51°"
    for stem in ("fig9_spiral_angle_mesh_force", "fig10_spiral_angle_pinion_axial_bearing_force",
                 "fig11_spiral_angle_G1_x-wy", "fig12_spiral_angle_G1_y-wy"):
        assert _styles(records, stem) == {"$\\beta_1$ = 41°": ":", "$\\beta_1$ = 46°": "-",
                                          "$\\beta_1$ = 51°": "--"}, stem
    # Fig. 13: "——, drive; – – –, coast"
    assert _styles(records, "fig13_drive_coast_mesh_force") == {"drive": "-", "coast": "--"}
    # Fig. 6: ——, – – –, – · –, ····· for x, y, wx, wy; Fig. 7: ——, – – –, ·····
    assert list(_styles(records, "fig6_G1_per_torsional_te").values()) == ["-", "--", "-.",
                                                                           ":"]
    assert list(_styles(records, "fig7b_R11_y").values()) == ["-", "--", ":"]


def test_mode_shapes_grid(reproduced):
    records, _ = reproduced
    (r,) = [r for r in records if r["path"].stem == "fig4_mode_shapes"]
    panels = [a for a in r["axes"] if a["name"] == "3d"]
    # five critical modes in a 2 x 3 grid, the sixth cell holding the key; beside each
    # sketch the bars of its kinetic energy per DOF (the 3-D view alone hid them)
    assert len(panels) == 5 and all(a["geometry"][:2] == (2, 3) for a in panels)
    bars = [a for a in r["axes"] if a["name"] != "3d"]
    assert len(bars) == 5 and all(a["labels"][0] == "kinetic energy [%]" for a in bars)
    w, h = r["size_in"]
    assert w >= 18 and h >= 8  # each cell about 6.6 in x 4 in: sketch and bars
    modes = [int(re.search(r"mode (\d+):", a["title"]).group(1)) for a in panels]
    assert modes == [2, 4, 8, 12, 14]
    assert all("Hz" in a["title"] and "drawn 20 mm" in a["title"] for a in panels)
    assert any("mass-normalised" in t for t, _ in r["texts"])


#: labels of categorical axes, which have no unit (Fig. 5: the strain-energy groups; Fig.
#: S4: the mode numbers)
CATEGORIES = {"group", "mode"}
#: a unit in an axis label: "[Hz]", "[N/µm]", "[-]" (dimensionless), "[%]", "[dB re 1 N]"
UNIT = re.compile(r"\[[^\]]+\]")


def test_every_axis_label_carries_its_unit(reproduced):
    """The x and y labels of every 2-D axes that draws data name their unit (a 3-D
    sketch's coordinates too: z_f [mm])."""
    records, _ = reproduced
    for r in records:
        for a in r["axes"]:
            if not a["has_data"]:
                continue
            for label in a["labels"]:
                if label and label not in CATEGORIES:
                    assert UNIT.search(label), (r["path"].name, label)


def test_line_abscissae_increase_and_jumps_are_breaks(reproduced):
    """Every curve over frequency, speed or roll has increasing abscissae, and no curve
    draws a vertical segment (two points at one abscissa: Fig. 2's blank-rule envelope
    dropped at ±16°); its TE is in arcsec as its title says."""
    records, _ = reproduced
    for r in records:
        if r["path"].stem == "tca_contact_path":
            continue  # a path on the flank: a curve in the plane, not over an abscissa
        for a in r["axes"]:
            for label, style, x, y in a["line_data"]:
                if style == "None":
                    continue  # markers only (the critical speeds): no line is drawn
                ok = np.isfinite(x) & np.isfinite(y)
                if ok.sum() < 3 or np.ptp(x[ok]) == 0.0:
                    continue  # a marker, or a vertical reference line
                runs = np.split(np.arange(x.size), np.flatnonzero(~ok))
                for run in runs:
                    run = run[ok[run]]
                    if run.size > 1:
                        assert np.all(np.diff(x[run]) > 0.0), (r["path"].name, label)
    (fig2,) = [r for r in records if r["path"].stem == "tca_te"]
    assert fig2["axes"][0]["labels"][1] == "transmission error [arcsec]"
    assert "arcsec" in fig2["title"]


def test_marker_labels_do_not_overlap(reproduced):
    """The Campbell diagram labels 14 critical speeds, 6 of them below 1100 rpm where the
    order lines of modes 2 and 4 crowd together: no two labels overlap."""
    records, _ = reproduced
    (camp,) = [r for r in records if r["path"].stem == "campbell"]
    boxes = [(t, b) for a in camp["axes"] for t, b in a["annotations"]]
    assert len(boxes) >= 10
    for i, (ta, a) in enumerate(boxes):
        for tb, b in boxes[i + 1:]:
            overlap = (min(a.x1, b.x1) - max(a.x0, b.x0) > 0.5
                       and min(a.y1, b.y1) - max(a.y0, b.y0) > 0.5)
            assert not overlap, (ta, tb)


def test_scaled_copies_say_so(reproduced):
    """Figs 7b, 7c, 8b, 8c are Figs 7a, 8a scaled (R11 has rank one): their captions and
    the report say so with the factor (8b = 0.701 × 8a, from the FRF data)."""
    records, out = reproduced
    for stem in ("fig7b_R11_y", "fig7c_R11_z", "fig8b_R11_wy", "fig8c_R11_wz"):
        (r,) = [r for r in records if r["path"].stem == stem]
        assert any("times" in t and "one line" in t for t, _ in r["texts"]), stem
    report = (out / "report.md").read_text()
    assert "**Scaled copies.**" in report and "Fig. 8a's times 0.701" in report


def test_csv_columns_carry_their_units(reproduced):
    """Every CSV column of reproduce names its unit (freq_hz, abs_N_per_um(F_delta),
    abs_dimensionless(G(1)_x-wy), te_arcsec ...), or is a label (branch, whirl)."""
    import csv

    _, out = reproduced
    unit = re.compile(r"(_(hz|rpm|deg|rad|arcsec|mm|um|m|s|n|nm|n_per_um|n_per_m|dimensionless"
                      r"|kg|w))(\(|$)|^abs_\w+\(|^phase_deg\(", re.IGNORECASE)
    labels = {"branch", "on_tooth", "n_x", "n_y", "n_z", "mode", "steps"}
    # labels, and ratios whose name says they are dimensionless
    DIMENSIONLESS = ("_whirl", "_fraction", "_relative_error", "_ratio", "_index")
    for path in sorted(out.glob("*.csv")):
        with open(path) as fh:
            head = next(csv.reader(fh))
        for col in head:
                    assert unit.search(col) or col in labels or col.endswith(DIMENSIONLESS), \
                (path.name, col)
