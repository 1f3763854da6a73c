"""Stage 2: tooth contact analysis (TCA) from machine settings (docs/tca.md)."""

from .analysis import (
    STEPS_PER_PITCH,
    March,
    OffToothPoint,
    TCAResult,
    march_contact,
    run_tca_surfaces,
)
from .api import run_tca, tca_mesh_point
from .coast import CoastPath, conjugate_coast_path
from .conjugate import ConjugateCheck, conjugate_self_test
from .contact_point import ContactPoint, SolvedContact
from .corrector import FTOL, RESIDUAL_TOL, XTOL, CorrectorResult
from .gap import (
    GapField,
    RelativeCurvature,
    gap_field,
    relative_curvature,
    relative_curvature_from_gap,
)
from .on_tooth import OnToothBoundary, OnToothRange, on_tooth_intervals
from .solve import ContactSolver
from .system import ContactSystem
from .transmission_error import (
    SIDE_SENSE,
    SinglePairTE,
    StrictEnvelope,
    strict_envelope,
    te_envelope,
    transfer_point,
)

__all__ = [
    "FTOL",
    "RESIDUAL_TOL",
    "SIDE_SENSE",
    "STEPS_PER_PITCH",
    "XTOL",
    "CoastPath",
    "ConjugateCheck",
    "ContactPoint",
    "ContactSolver",
    "ContactSystem",
    "CorrectorResult",
    "GapField",
    "March",
    "OffToothPoint",
    "OnToothBoundary",
    "OnToothRange",
    "RelativeCurvature",
    "SinglePairTE",
    "SolvedContact",
    "StrictEnvelope",
    "TCAResult",
    "conjugate_coast_path",
    "conjugate_self_test",
    "gap_field",
    "march_contact",
    "on_tooth_intervals",
    "relative_curvature",
    "relative_curvature_from_gap",
    "run_tca",
    "run_tca_surfaces",
    "strict_envelope",
    "tca_mesh_point",
    "te_envelope",
    "transfer_point",
]
