"""Every figure of plotting.figure/linear/time_domain writes a PNG (Agg backend) with the
expected content: axes and drawn lines counted on the figure just before it is saved."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_exu.linear import build_linear_system, modal_analysis  # noqa: E402
from hypoid_exu.plotting import figure, linear, time_domain  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def saved(monkeypatch):
    """Record, for each saved figure, its axes and their line and bar counts."""
    records = []
    original = figure.save_figure

    def record_then_save(fig, path):
        records.append({"path": path, "axes": [
            {"lines": len(ax.lines), "bars": len(ax.patches), "yscale": ax.get_yscale(),
             "name": ax.name} for ax in fig.axes]})
        original(fig, path)

    for module in (figure, linear, time_domain):
        monkeypatch.setattr(module, "save_figure", record_then_save)
    return records


def _check_png(path):
    data = path.read_bytes()
    assert len(data) > 1000 and data[:8] == PNG_SIGNATURE, path
    assert not list(path.parent.glob("*.tmp.png"))  # the temporary file was renamed


@pytest.fixture(scope="module")
def system(baseline):
    return build_linear_system(baseline)


def test_frf_curves(tmp_path, saved):
    f = np.linspace(10.0, 1000.0, 200)
    curves = {"a": 1 / (1 + 1j * f / 100), "b": 2 / (1 + 1j * f / 300), "zero": 0 * f}
    linear.plot_frf_curves(f, curves, title="t\nsecond line", ylabel="|y|",
                           path=tmp_path / "frf.png", markers=(206.3, 799.8))
    _check_png(tmp_path / "frf.png")
    (ax,) = saved[0]["axes"]
    # three curves (the identically zero one as an empty legend entry) + two markers
    assert ax["lines"] == 5 and ax["yscale"] == "log"


def test_strain_energy_bars(tmp_path, saved, system):
    modal = modal_analysis(system)
    linear.plot_strain_energy(modal, [2, 14], tmp_path / "se.png", paper_freq={2: 206.3})
    _check_png(tmp_path / "se.png")
    axes = saved[0]["axes"]
    assert len(axes) == 2 and all(a["bars"] == 7 for a in axes)  # 7 energy groups


def test_mode_shapes(tmp_path, saved, system):
    modal = modal_analysis(system)
    linear.plot_mode_shapes(system, modal, [2, 8, 14], tmp_path / "modes.png")
    _check_png(tmp_path / "modes.png")
    axes = saved[0]["axes"]
    # per mode: 2 bodies x (axis, spoke) x (original, deflected) + the line of action,
    # and beside it the kinetic energy of its 14 DOFs as bars summing to 100 %
    sketches = [a for a in axes if a["name"] == "3d"]
    bars = [a for a in axes if a["name"] != "3d"]
    assert len(sketches) == 3 and all(a["lines"] == 9 for a in sketches)
    assert len(bars) == 3 and all(a["bars"] == 14 for a in bars)


def test_mode_shape_energy_bars_are_the_kinetic_energy_shares(tmp_path, monkeypatch,
                                                             system):
    """Mode 14 (3121 Hz, the pinion yaw mode of Table 4): its bars are φ_i·(Mφ)_i / φᵀMφ
    per DOF, summing to 100 %, the pinion's θz (yaw about its own z) the largest (80 %)."""
    figs = []
    real_save = linear.save_figure
    monkeypatch.setattr(linear, "save_figure",
                        lambda fig, path: (figs.append(fig), real_save(fig, path)))
    modal = modal_analysis(system)
    linear.plot_mode_shapes(system, modal, [14], tmp_path / "m.png")
    (bars,) = [a for a in figs[0].axes if a.name != "3d"]
    widths = np.array([p.get_width() for p in bars.patches])
    phi = modal.modes[:, 13]
    e = phi * (system.mass @ phi)
    np.testing.assert_allclose(widths, 100.0 * e / e.sum(), rtol=1e-12)
    labels = [t.get_text() for t in bars.get_yticklabels()]
    assert labels[int(np.argmax(widths))] == "pinion θz" and widths.max() > 75.0


def _rigid_displacements(frame, q, local):
    """Independent of the plotting code: small-motion displacement u = t + θ × p of the
    body points ``local`` (body frame), in S_f [per unit modal coordinate]."""
    return np.array([frame @ (q[:3] + np.cross(q[3:], p)) for p in local])


def test_mode_shape_deflection_scale(tmp_path, monkeypatch, system):
    """Fig. 4: a 2 x 3 grid for the five critical modes; in each panel the largest drawn
    deflection is 20 mm, and the title gives the mass-normalised shape's largest
    deflection, computed here from the mode vector and the drawn points."""
    figs = []
    real_save = linear.save_figure

    def keep(fig, path):
        figs.append(fig)
        real_save(fig, path)

    monkeypatch.setattr(linear, "save_figure", keep)
    modal = modal_analysis(system)
    modes = [2, 4, 8, 12, 14]
    linear.plot_mode_shapes(system, modal, modes, tmp_path / "modes.png")
    (fig,) = figs
    panels = [a for a in fig.axes if a.name == "3d"]
    assert [a.get_subplotspec().get_topmost_subplotspec().get_geometry()[:2]
            for a in panels] == [(2, 3)] * 5
    assert tuple(fig.get_size_inches()) == pytest.approx((19.8, 8.9))  # 6.6 x 4 in a cell
    mv = system.mesh
    local = [np.array([0.0, -0.04, 0.0]), np.array([0.0, 0.04, 0.0]), np.zeros(3)]
    for ax, r, tag in zip(panels, modes, "abcde", strict=True):
        phi = modal.modes[:, r - 1]
        largest = 0.0
        for frame, q, arm in ((mv.pinion_frame, phi[1:7], mv.r1),
                              (mv.gear_frame, phi[8:14], mv.r2)):
            u = _rigid_displacements(frame, q, [*local, arm])
            largest = max(largest, float(np.linalg.norm(u, axis=1).max()))
        title = ax.get_title()
        assert title.startswith(f"({tag}) mode {r}: {modal.frequencies_hz[r - 1]:.1f} Hz")
        # the title's number is the shape's largest deflection [mm/√kg], printed to 1
        shown = float(title.split("largest deflection ")[1].split(" mm")[0])
        assert shown == pytest.approx(largest * 1e3, abs=0.5)
        # drawn: solid (original) and dashed (deflected) lines pair up; the largest gap
        # between them is the stated 20 mm
        solid = [ln for ln in ax.lines if ln.get_linestyle() == "-" and ln.get_linewidth() == 2]
        dashed = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
        gaps = [np.linalg.norm(np.array(d.get_data_3d()) - np.array(s.get_data_3d()), axis=0)
                for s, d in zip(solid, dashed, strict=True)]
        assert len(gaps) == 4 and max(g.max() for g in gaps) == pytest.approx(20.0, rel=1e-9)


def test_legend_and_cut_off_checks_can_fail(tmp_path, figure_summary):
    """The checks of the report's figures find a legend over the data and a cut text."""
    plt = figure.pyplot()
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1], label="inside")
    ax.legend(loc="center")
    fig.text(0.9, 0.5, "a caption running past the right edge")
    s = figure_summary(fig, tmp_path / "x.png")
    plt.close(fig)
    assert s["legend_overlaps"] == [["inside"]]
    assert s["cut_off"] == ["a caption running past the right edge"]


def test_time_domain_legends_outside(tmp_path, monkeypatch, figure_recorder):
    """The time-domain figures put their legends outside: the time history's right of
    it (clear of the twin axis of ε(t)), the spectrum's below it."""
    records: list[dict] = []
    record = figure_recorder(figure.save_figure, records)
    for module in (figure, time_domain):
        monkeypatch.setattr(module, "save_figure", record)
    f0, h = 800.0, 1.0 / (800.0 * 40)
    t = h * np.arange(40 * 20)
    time_domain.plot_harmonic_run(
        time=t, tooth_force=1500.0 * np.sin(2 * np.pi * f0 * t), te=1e-6 * np.sin(2 * np.pi
                                                                                 * f0 * t),
        spectrum_freq_hz=np.fft.rfftfreq(t.size, h), spectrum_amplitude=np.ones(t.size // 2
                                                                                + 1),
        frf_freq_hz=np.linspace(10.0, 4000.0, 300), frf_amplitude=np.linspace(1e3, 5e3, 300),
        freq_hz=f0, amplitude_td=1500.0, amplitude_frf=1501.0,
        title="Fig. S5: a harmonic run", path=tmp_path / "run.png")
    time_domain.plot_eigen_comparison(linear_hz=np.arange(1.0, 15.0),
                                      exudyn_hz=np.arange(1.0, 15.0) * (1 + 1e-14),
                                      title="Fig. S4: eig", path=tmp_path / "eig.png")
    run, eig = records
    assert len(run["legends"]) == 2 and len(eig["legends"]) == 1
    for r in records:
        assert r["legend_overlaps"] == [] and r["cut_off"] == [], r["path"].name


def test_harmonic_run(tmp_path, saved):
    f0, h = 800.0, 1.0 / (800.0 * 40)
    t = h * np.arange(40 * 20)
    te = 1e-6 * np.sin(2 * np.pi * f0 * t)
    force = 1500.0 * np.sin(2 * np.pi * f0 * t + 0.2)
    spec_f = np.fft.rfftfreq(t.size, h)
    spec_a = np.abs(np.fft.rfft(force)) * 2 / t.size
    frf_f = np.linspace(10.0, 4000.0, 300)
    time_domain.plot_harmonic_run(
        time=t, tooth_force=force, te=te, spectrum_freq_hz=spec_f, spectrum_amplitude=spec_a,
        frf_freq_hz=frf_f, frf_amplitude=1e3 + frf_f, freq_hz=f0, amplitude_td=1500.0,
        amplitude_frf=1501.0, title="run", path=tmp_path / "run.png")
    _check_png(tmp_path / "run.png")
    top, spectrum, twin = saved[0]["axes"]
    # F_δ(t) and ε(t) (twin axis); FRF curve, spectrum, FRF marker, Exudyn marker
    assert top["lines"] == 1 and twin["lines"] == 1 and spectrum["lines"] == 4
    assert spectrum["yscale"] == "log"



def test_spinning_run(tmp_path, saved):
    """Tooth forces (total + the pairs that carry load), loaded TE vs roll, order spectrum."""
    f_m, per, cycles = 333.3, 60, 20
    t = np.arange(per * cycles) / (f_m * per)
    x = 2 * np.pi * f_m * t
    pair0 = np.clip(12e3 + 3e3 * np.cos(x), 0, None)
    pairs = {"drive pair -1": np.where(np.sin(x) > 0.9, 500.0, 0.0),
             "drive pair 0": pair0, "coast pair 0": np.zeros_like(t)}
    total = sum(pairs.values())
    spec = np.abs(np.fft.rfft(total - total.mean())) * 2 / t.size
    orders = np.fft.rfftfreq(t.size, t[1]) / f_m
    time_domain.plot_spinning_run(
        time=t, tooth_force=total, pair_forces=pairs, pinion_roll=x / 10,
        gear_lead=1e-5 * np.sin(x), mesh_frequency_hz=f_m, spectrum_order=orders,
        spectrum_amplitude=spec, order_amplitudes=spec[[cycles, 2 * cycles, 3 * cycles]],
        title="spin", path=tmp_path / "spin.png")
    _check_png(tmp_path / "spin.png")
    forces, te, spectrum = saved[0]["axes"]
    # total + the two loaded pairs (the coast pair carries nothing and is not drawn)
    assert forces["lines"] == 3 and te["lines"] == 1
    assert spectrum["lines"] == 2 and spectrum["yscale"] == "log"  # spectrum + orders 1-3

def test_frf_estimate(tmp_path, saved):
    f = np.arange(50.0, 400.0)
    ref = 6e8 / (1 - (f / 206.0) ** 2 + 0.01j)
    time_domain.plot_frf_estimate(freq_hz=f, estimate=ref * 1.001, reference=ref,
                                  peaks_hz=[206.0, 352.0], title="bb",
                                  path=tmp_path / "bb.png")
    _check_png(tmp_path / "bb.png")
    (ax,) = saved[0]["axes"]
    assert ax["lines"] == 4 and ax["yscale"] == "log"  # reference, estimate, 2 peaks


def test_eigen_comparison(tmp_path, saved, system):
    f = modal_analysis(system).frequencies_hz
    time_domain.plot_eigen_comparison(linear_hz=f, exudyn_hz=f * (1 + 1e-14), title="eig",
                                      path=tmp_path / "eig.png")
    _check_png(tmp_path / "eig.png")
    (ax,) = saved[0]["axes"]
    assert ax["lines"] == 2 and ax["yscale"] == "log"  # deviations + the 1e-6 limit


def test_campbell_diagram(tmp_path, monkeypatch, baseline):
    from hypoid_exu.plotting import campbell as campbell_plot
    from hypoid_exu.studies.campbell_diagram import campbell

    seen = {}
    original = campbell_plot.save_figure

    def record_then_save(fig, path):
        (ax,) = fig.axes
        fig.canvas.draw()
        legend = ax.get_legend()
        seen.update(lines=ax.get_lines(), texts=ax.texts, title=ax.get_title(),
                    xlabel=ax.get_xlabel(), ylabel=ax.get_ylabel(),
                    legend=[t.get_text() for t in legend.get_texts()],
                    legend_x0=legend.get_window_extent().x0,
                    axes_x1=ax.get_window_extent().x1)
        original(fig, path)

    monkeypatch.setattr(campbell_plot, "save_figure", record_then_save)
    result = campbell(baseline, np.linspace(0.0, 8000.0, 41))
    campbell_plot.plot_campbell(result, tmp_path / "campbell.png")
    _check_png(tmp_path / "campbell.png")
    # 13 elastic modes, 3 order lines, the critical-speed markers
    assert len(seen["lines"]) == 13 + 3 + 1
    dashed = [ln for ln in seen["lines"] if ln.get_label().startswith("mesh order")]
    assert len(dashed) == 3 and all(ln.get_linestyle() == "--" for ln in dashed)
    assert len(seen["texts"]) == len(result.critical_speeds) == 12  # each one labelled
    assert seen["title"].startswith("Fig. S8: Campbell diagram: natural frequencies against"
                                    " pinion speed")
    assert seen["xlabel"] == "pinion speed [rpm]" and seen["ylabel"] == "natural frequency [Hz]"
    # one entry per critical mode, one for the other modes, one per order, the markers
    assert len(seen["legend"]) == 5 + 1 + 3 + 1 and seen["legend"][5] == "other modes"
    assert seen["legend_x0"] > seen["axes_x1"]  # the legend sits outside the data


def test_save_figure_all_or_nothing(tmp_path):
    """A failing save leaves neither the target nor the temporary file."""
    plt = figure.pyplot()
    fig, _ = plt.subplots()
    with pytest.raises(ValueError):
        figure.save_figure(fig, tmp_path / "bad.unknownformat")
    assert list(tmp_path.iterdir()) == []
    fig, ax = plt.subplots()
    ax.plot([1, 2], [3, 4], label="x")
    figure.finish_and_save(fig, ax, title="ok", path=tmp_path / "sub" / "ok.png")
    _check_png(tmp_path / "sub" / "ok.png")
