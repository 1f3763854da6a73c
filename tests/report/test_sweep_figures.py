"""How the parametric studies are drawn: the captions' line styles for the paper's
angles and for drive/coast, the default order otherwise, and notes without assumption
codes."""

from __future__ import annotations

import numpy as np

from hypoid_exu.report.parametric_outputs import case_legend, plain_note
from hypoid_exu.studies import drive_coast_study, spiral_angle_study

FREQ = np.linspace(20.0, 4000.0, 50)


def test_paper_angles_get_the_caption_styles(baseline):
    # Figs 9-12: ·····, 41°; ——, 46°; – – –, 51° (listed here in another order)
    labels, styles = case_legend(spiral_angle_study(baseline, FREQ,
                                                    angles_deg=(51.0, 41.0, 46.0)))
    assert labels == ["$\\beta_1$ = 51°", "$\\beta_1$ = 41°", "$\\beta_1$ = 46°"]
    assert styles == ["--", ":", "-"]


def test_other_angles_default_order(baseline):
    labels, styles = case_legend(spiral_angle_study(baseline, FREQ, angles_deg=(40.0, 46.0)))
    assert labels == ["$\\beta_1$ = 40°", "$\\beta_1$ = 46°"] and styles is None


def test_drive_coast_styles_and_plain_note(baseline):
    r = drive_coast_study(baseline, FREQ)
    assert case_legend(r) == (["drive", "coast"], ["-", "--"])  # Fig. 13: ——, – – –
    assert "(A9)" in r.note
    note = plain_note(r.note)
    assert note.startswith("Coast: APPROXIMATION - drive normal mirrored")
    assert "(A9)" not in note and note.endswith("Table 1.")
    assert plain_note("pitch-cone point (T12); fixed") == "Pitch-cone point; fixed."
