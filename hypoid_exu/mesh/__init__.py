"""Stage 3: mesh coupling — mesh vectors h (eqs 12-14), the effective mesh point, the
tooth-pair path tables, the mesh force laws, the mesh kernel (approach of every pair and
the forces on the bodies) and the transmission-error excitation."""

from .cells import CellCoupling, cell_coupling, cell_mesh_vectors
from .excitation import (
    HarmonicTE,
    MeshOrderTE,
    SampledTE,
    TEExcitation,
    UserTE,
    multisine_lines,
    multisine_te,
    sampled_on_grid,
)
from .force_law import CompiledMeshLaw, ContactLaw, LinearMeshLaw, MeshForceLaw
from .kernel import BodyCoordinates, FixedMeshKernel, MeshRows, SpinningMeshKernel
from .laws import LAWS, LawEntry, as_law, from_design, law_entry
from .loaded import LoadedMeshCycle, calibrate_pair_stiffness, loaded_mesh_cycle
from .loaded_contact import LTCA_COMPLIANCE, ltca_cell_coupling, uses_ltca_stiffness
from .mesh_of_design import DesignMesh, design_mesh
from .resolve import resolve_mesh_point
from .table import FlankTable, MeshTable, flank_table_from_tca, mean_point_table
from .vectors import (
    GEAR_FRAMES,
    MeshPoint,
    MeshVectors,
    gear_frame,
    mesh_vectors,
    mirrored_coast_normal,
    simple_mesh_normal,
)

__all__ = [
    "GEAR_FRAMES",
    "HarmonicTE",
    "LTCA_COMPLIANCE",
    "MeshOrderTE",
    "BodyCoordinates",
    "CellCoupling",
    "CompiledMeshLaw",
    "ContactLaw",
    "DesignMesh",
    "FixedMeshKernel",
    "FlankTable",
    "LAWS",
    "LawEntry",
    "LinearMeshLaw",
    "LoadedMeshCycle",
    "MeshForceLaw",
    "MeshRows",
    "MeshTable",
    "SpinningMeshKernel",
    "as_law",
    "calibrate_pair_stiffness",
    "from_design",
    "law_entry",
    "cell_coupling",
    "cell_mesh_vectors",
    "design_mesh",
    "flank_table_from_tca",
    "loaded_mesh_cycle",
    "ltca_cell_coupling",
    "uses_ltca_stiffness",
    "mean_point_table",
    "SampledTE",
    "TEExcitation",
    "UserTE",
    "multisine_lines",
    "multisine_te",
    "sampled_on_grid",
    "MeshPoint",
    "MeshVectors",
    "gear_frame",
    "mesh_vectors",
    "mirrored_coast_normal",
    "resolve_mesh_point",
    "simple_mesh_normal",
]
