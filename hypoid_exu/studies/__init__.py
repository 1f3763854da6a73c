"""Studies built on the stages: the paper's FRF figure sets, mode shapes, parametric studies
(one registry, :data:`STUDIES` of :mod:`.registry`: runner, parameters, report functions),
the Campbell diagram (:mod:`hypoid_exu.studies.campbell_diagram`, ``campbell``), and the
time-domain checks of the Exudyn model against the linear module; the runner of their
independent cases (:mod:`.runner`: local pool, cluster, case cache).

The time-domain studies import exudyn and are therefore not imported here: use
:mod:`hypoid_exu.studies.harmonic` (``run_harmonic``, ``run_harmonic_study``),
:mod:`hypoid_exu.studies.broadband` (``run_broadband``) and
:mod:`hypoid_exu.studies.spinning` (``run_spinning``, the operating runs).
"""

from .frf_figures import (
    FIGURE_SETS,
    MAX_POINTS,
    MESH_FORCE_SET,
    FigureCurves,
    FRFStudy,
    frequency_grid,
    frf_study,
    paper_frf_curves,
)
from .mode_shapes import ModeShapeStudy, mode_shape_study
from .parametric import (
    DEFAULT_ANGLES_DEG,
    SweepCase,
    SweepResult,
    drive_coast_study,
    spiral_angle_study,
)
from .params import StudyParam
from .registry import STUDIES, StudyEntry, run_study, study_entry
from .runner import Case, CasePool, run_cases
from .trends import Trend, TrendValue, parametric_trends

__all__ = ["DEFAULT_ANGLES_DEG", "FIGURE_SETS", "MAX_POINTS", "MESH_FORCE_SET", "STUDIES",
           "Case", "CasePool", "FRFStudy", "FigureCurves", "ModeShapeStudy", "SweepCase",
           "SweepResult", "drive_coast_study", "frequency_grid", "frf_study",
           "mode_shape_study", "paper_frf_curves", "run_cases", "run_study",
           "spiral_angle_study", "Trend", "TrendValue", "parametric_trends", "StudyEntry",
           "StudyParam", "study_entry"]
