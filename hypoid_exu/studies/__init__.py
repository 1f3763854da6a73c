"""Studies built on the stages: the paper's FRF figure sets, parameter sweeps."""

from .frf_figures import FIGURE_SETS, FigureCurves, paper_frf_curves
from .sweeps import SweepCase, SweepResult, drive_coast_study, spiral_angle_study

__all__ = ["FIGURE_SETS", "FigureCurves", "SweepCase", "SweepResult", "drive_coast_study",
           "paper_frf_curves", "spiral_angle_study"]
