"""Report section of ``hypoid-exu reproduce``: the Exudyn model against the linear module.

Runs the eigenfrequency comparison and a quick harmonic check at three critical modes on
the default preset (three Exudyn runs of 3-6 s each, cases of the runner: in parallel on
a pool of processes), writes its PNG files into ``out_dir`` and returns a Markdown
section with the tables.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..progress import Progress, report, span, stage

if TYPE_CHECKING:
    from ..studies.runner import CasePool

__all__ = ["time_domain_section", "QUICK_FREQUENCIES_HZ"]

QUICK_FREQUENCIES_HZ = (799.8, 1419.7, 3120.8)
#: relative eigenfrequency deviation allowed: far above round-off (measured 3e-14), far
#: below any modelling difference (a wrong coordinate map shows at 1e-3 or more)
_EIGEN_TOL = 1e-6
#: harmonic check: |F_δ| within 1 % and its phase within 2° of the linear FRF, the
#: accuracy a planned run reaches with margin (measured ≤ 0.2 %, ≤ 0.14°)
_AMP_TOL, _PHASE_TOL = 0.01, 2.0


def time_domain_section(out_dir: Path, *, progress: Progress | None = None,
                        scheduler: str | CasePool | None = "serial",
                        cache_dir: str | Path | None = None) -> str:
    """Markdown section "Exudyn time domain"; PNGs written into ``out_dir``.

    The harmonic runs are cases of :func:`hypoid_exu.studies.runner.run_cases`, run where
    ``scheduler`` says (default this process), kept in ``cache_dir`` if given.
    """
    from ..design import DEFAULT_PRESET, load_preset
    from ..linear import build_linear_system, modal_analysis
    from ..mbs import build_model, linearize
    from ..mesh.excitation import HarmonicTE
    from ..plotting.figure import figure_title
    from ..plotting.time_domain import plot_eigen_comparison
    from ..studies.harmonic import run_harmonic_study
    from .time_domain_outputs import write_harmonic_outputs

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    design = load_preset(DEFAULT_PRESET)
    system = build_linear_system(design)
    f_lin = modal_analysis(system).frequencies_hz
    te = HarmonicTE(frequencies_hz=(100.0,), amplitudes_m=(1e-6,))
    stage(progress, "Exudyn's eigenfrequencies")
    model = build_model(design, excitation=te, sensors=False)
    f_exu = linearize(model).frequencies_hz
    rel = np.abs(f_exu[1:] / f_lin[1:] - 1.0)
    plot_eigen_comparison(linear_hz=f_lin, exudyn_hz=f_exu,
                          title=figure_title("exudyn_eigenfrequencies", "Exudyn vs linear"
                                             f" module eigenfrequencies ({design.name})"),
                          path=out_dir / "exudyn_eigenfrequencies.png")
    report(progress, 0.05)
    study = run_harmonic_study(design, QUICK_FREQUENCIES_HZ, amplitude=1e-6,
                               scheduler=scheduler, cache_dir=cache_dir,
                               progress=span(progress, 0.05, 0.85))
    stage(progress, "Figs S5a-c (time histories and spectra)")
    files = write_harmonic_outputs(study, system, out_dir)
    report(progress, 1.0)
    lines = [
        "## Exudyn time domain",
        "",
        f"Exudyn {model.form} mesh connector on `{design.name}`; linearization by Exudyn"
        " (`ComputeODE2Eigenvalues`) vs the linear module, and harmonic TE of 1 µm in the"
        " time domain (generalized-α, ρ∞ = 1, coherent FFT) vs the linear FRF.",
        "",
        f"Eigenfrequencies: max relative error over the 13 elastic modes {rel.max():.2e}"
        f" (tolerance {_EIGEN_TOL:g}): **{'pass' if rel.max() < _EIGEN_TOL else 'FAIL'}**."
        " ![eigenfrequencies](exudyn_eigenfrequencies.png)",
        "",
        "| mode | linear [Hz] | Exudyn [Hz] | rel. error |",
        "|---|---|---|---|",
    ]
    lines += [f"| {i + 1} | {a:.3f} | {b:.3f} | "
              + (f"{abs(b / a - 1):.1e} |" if i > 0 else "rigid mode |")
              for i, (a, b) in enumerate(zip(f_lin, f_exu, strict=True))]
    lines += ["", "| f [Hz] | \\|F_δ\\| Exudyn [N] | \\|F_δ\\| FRF [N] | rel. error | phase"
              " error [°] | steps | step [s] | verdict |", "|---|---|---|---|---|---|---|---|"]
    for r in study.runs:
        c = r.comparison.mesh_force
        ok = abs(c.relative_error) <= _AMP_TOL and abs(c.phase_error_deg) <= _PHASE_TOL
        lines.append(f"| {r.comparison.freq_hz:g} | {c.amplitude:.5g} | {c.amplitude_frf:.5g}"
                     f" | {c.relative_error:+.2e} | {c.phase_error_deg:+.3f} |"
                     f" {r.response.steps} | {r.response.step:.3g} |"
                     f" {'pass' if ok else 'FAIL'} |")
    lines += ["", "Tolerances: 1 % in amplitude, 2° in phase. Figures: "
              + ", ".join(f"![{f}]({f})" for f in files if f.endswith(".png")), ""]
    return "\n".join(lines)
