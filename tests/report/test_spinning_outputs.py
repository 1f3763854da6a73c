"""Files of a spinning run: CSV columns, spectrum in mesh orders, PNG, JSON; all or none."""

from __future__ import annotations

import csv
import dataclasses
import json

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn

from hypoid_exu.report import spinning_outputs as so  # noqa: E402

CYCLES = 4


@pytest.fixture(scope="module")
def run():
    """A short contact-law run of the TCA preset (4 mesh periods, about 0.5 s wall)."""
    from hypoid_exu.design import load_preset
    from hypoid_exu.studies.spinning import run_spinning

    d = load_preset("cheng-lim-2001-tca")
    d = dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, law="contact"))
    return run_spinning(d, speed_rpm=2000.0, cycles=CYCLES, settle_s=0.002)


def test_columns(run):
    cols = so.spinning_columns(run)
    n = round(run.window_s / run.step)
    assert {len(v) for v in cols.values()} == {n}
    assert list(cols)[:5] == ["time_s", "pinion_roll_rad", "gear_roll_rad", "gear_lead_rad",
                              "tooth_force_N"]
    rows = run.response.mesh_rows
    pairs = [f"force_{f}_pair{j}_N" for f, j in zip(rows.flank, rows.pair, strict=True)]
    assert "force_drive_pair-1_N" in pairs and "force_coast_pair0_N" in pairs
    assert set(pairs) <= set(cols)
    # the net force: drive pairs minus coast pairs (same samples, round-off only)
    net = sum(cols[p] for p in pairs if "_drive_" in p) - sum(cols[p] for p in pairs
                                                              if "_coast_" in p)
    np.testing.assert_allclose(net, cols["tooth_force_N"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(np.diff(cols["time_s"]), run.step, rtol=1e-9)
    for body in ("pinion", "gear"):
        assert all(f"{body}_bearing_force_{c}_N" in cols for c in "xyz")


def test_spectrum_in_mesh_orders_matches_the_run(run):
    """Order tracking over the window's whole mesh periods: bin k·cycles is order k and
    carries the run's order amplitude."""
    orders, amp = so.mesh_order_spectrum(run)
    assert orders[CYCLES] == pytest.approx(1.0, abs=1e-12)
    got = amp[[CYCLES, 2 * CYCLES, 3 * CYCLES]]
    # the same order tracking as studies.spinning: equal to round-off
    np.testing.assert_allclose(got, run.mesh_force_order_amplitudes, rtol=1e-9)


def test_files(run, tmp_path):
    files = so.write_spinning_outputs(run, tmp_path)
    assert files == list(so.SPINNING_FILES)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(files)  # no staging left
    with open(tmp_path / "simulate_spinning.csv") as fh:
        reader = csv.reader(fh)
        head = next(reader)
        first = next(reader)
    assert head == list(so.spinning_columns(run)) and len(first) == len(head)
    assert (tmp_path / "simulate_spinning.png").read_bytes()[:4] == b"\x89PNG"
    d = json.loads((tmp_path / "simulate_spinning.json").read_text())
    assert d["mode"] == "spinning" and d["law"] == "contact"
    no_png = tmp_path / "no_png"
    assert so.write_spinning_outputs(run, no_png, plots=False) == [
        "simulate_spinning.csv", "simulate_spinning.json"]


@pytest.mark.parametrize("failing", ["plot", "json"])
def test_all_or_nothing(run, tmp_path, monkeypatch, failing):
    """A failure while writing (the figure, or the last file) leaves ``out`` as it was."""
    from hypoid_exu.plotting import time_domain

    def fail(*args, **kwargs):
        raise OSError("disk full")

    if failing == "plot":
        monkeypatch.setattr(time_domain, "plot_spinning_run", fail)
    else:
        monkeypatch.setattr(so, "write_json", fail)
    (tmp_path / "keep.txt").write_text("old")
    with pytest.raises(OSError, match="disk full"):
        so.write_spinning_outputs(run, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]
