"""Studies built on the stages: the paper's FRF figure sets, parameter sweeps."""

from .frf_figures import FIGURE_SETS, FigureCurves, paper_frf_curves

__all__ = ["FIGURE_SETS", "FigureCurves", "paper_frf_curves"]
