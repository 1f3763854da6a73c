"""Stage 3b: loaded tooth contact analysis (LTCA).

The loaded contact of the flanks from their exact unloaded gap and the compliance of the
teeth: contact pattern, load sharing between tooth pairs, loaded transmission error and
mesh stiffness over the mesh cycle (the cells of the paper's eq. 30a).  It reads the
design, the flank geometry and the unloaded TCA, and feeds the mesh stage.
"""

from .analysis import (
    BLANK_RULE,
    COMPLIANCE_MODELS,
    DEFAULT_CELLS,
    DEFAULT_ROLLS,
    PAINT_THICKNESS,
    mean_point_hertz,
    run_ltca,
)
from .contact import CONTACT_METHODS, ContactSolution, solve_contact
from .halfspace import (
    POISSON_STEEL,
    YOUNG_STEEL,
    contact_modulus,
    grid_compliance,
    halfspace_compliance,
    rectangle_displacement,
)
from .hertz import HertzCheck, HertzContact, hertz_check, hertz_contact
from .result import LoadedPair, LoadedRoll, LTCAResult

__all__ = [
    "BLANK_RULE",
    "COMPLIANCE_MODELS",
    "CONTACT_METHODS",
    "DEFAULT_CELLS",
    "DEFAULT_ROLLS",
    "PAINT_THICKNESS",
    "POISSON_STEEL",
    "YOUNG_STEEL",
    "ContactSolution",
    "HertzCheck",
    "HertzContact",
    "LTCAResult",
    "LoadedPair",
    "LoadedRoll",
    "contact_modulus",
    "grid_compliance",
    "halfspace_compliance",
    "hertz_check",
    "hertz_contact",
    "mean_point_hertz",
    "rectangle_displacement",
    "run_ltca",
    "solve_contact",
    # tooth*.py
    "TOOTH_MODELS",
    "FlankGrid",
    "ToothCompliance",
    "flank_grid",
    "tooth_compliance",
]
# the tooth bending and shear compliance of each member (tooth*.py)
from .tooth import ToothCompliance as ToothCompliance
from .tooth_models import TOOTH_MODELS as TOOTH_MODELS
from .tooth_models import tooth_compliance as tooth_compliance
from .tooth_points import FlankGrid as FlankGrid
from .tooth_points import flank_grid as flank_grid
