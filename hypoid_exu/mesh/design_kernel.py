"""The mesh kernel of a design or of an explicit table and law, for the mesh builders.

:func:`kernel_for` is what ``CreateHypoidGearMesh`` builds on: the design's mesh table,
law and backlash (:mod:`hypoid_exu.mesh.mesh_of_design`) unless given, on the spinning or
the fixed kinematics.  Pure numerics; the Exudyn items are in
:mod:`hypoid_exu.mbs.connector`.
"""

from __future__ import annotations

import numpy as np

from ..design.spec import GearSetDesign
from ..errors import DesignError
from .coordinates import BodyCoordinates
from .excitation import TEExcitation
from .fixed_kernel import fixed_kernel
from .force_law import MeshForceLaw
from .kernel import SpinningMeshKernel
from .kernel_base import MeshKernel
from .laws import DEFAULT_LAW, as_law, from_design, law_entry
from .loaded_kernel import LoadedMeshKernel, LoadedMeshLaw
from .mesh_of_design import design_mesh
from .table import MeshTable

__all__ = ["MeshDesignNote", "kernel_for", "spinning_kernel", "steps_over_edges"]


class MeshDesignNote(UserWarning):
    """A default that ``CreateHypoidGearMesh`` took from the design (e.g. the torque at
    which the contact law's pair stiffness is calibrated)."""


def kernel_for(*, design: GearSetDesign | None, table: MeshTable | None,
                law: MeshForceLaw | None, backlash: float | None,
                excitation: TEExcitation | None, kinematics: str, offset: float,
                pinion: BodyCoordinates, gear: BodyCoordinates,
                load_torque: float | None = None) -> MeshKernel:
    """The kernel of a design or of an explicit table and law (``load_torque`` [N m]: the
    calibration torque of a calibrated pair stiffness, default the design's)."""
    if design is not None and kinematics == "fixed" and law is None:
        law = from_design(design)
    if design is not None and (table is None or law is None):
        import dataclasses

        if law is not None:
            # the table follows the law given: tooth-pair paths for a one-sided law, the
            # one effective mesh for a two-sided one (the registry's sidedness)
            law = as_law(law, "CreateHypoidGearMesh")
            if law_entry(design.mesh.law).two_sided != law.two_sided:
                design = dataclasses.replace(design, mesh=dataclasses.replace(
                    design.mesh, law=DEFAULT_LAW[law.two_sided]))
        dm = design_mesh(design, load_torque=load_torque)
        if dm.pair_stiffness_calibrated and load_torque is None and law is None:
            import warnings

            torque = design.load.mean_torque
            note = next((n for n in dm.notes if n.startswith("pair stiffness")), "")
            warnings.warn(
                f"CreateHypoidGearMesh: {note}; the torque is the design's [load]"
                f" mean_torque_Nm = {torque:g} N m"
                + (" (the key is absent or 0)" if torque == 0.0 else "")
                + ": give loadTorque= for your operating load", MeshDesignNote, stacklevel=3)
        table = dm.table if table is None else table
        law = dm.law if law is None else law
        backlash = dm.backlash if backlash is None else backlash
    if table is None or law is None:
        raise DesignError("CreateHypoidGearMesh: a meshTable needs a law")
    b = 0.0 if backlash is None else float(backlash)
    if kinematics == "spinning":
        return spinning_kernel(table, law, pinion=pinion, gear=gear, backlash=b,
                               excitation=excitation)
    i0 = int(np.argmin(np.abs(table.drive.roll)))
    return fixed_kernel(point=table.drive.point[i0], normal=table.drive.normal[i0],
                        pinion=pinion, gear=gear, offset=offset, law=law, backlash=b,
                        excitation=excitation)


def spinning_kernel(table: MeshTable, law: MeshForceLaw, *, pinion: BodyCoordinates,
                    gear: BodyCoordinates, backlash: float = 0.0,
                    excitation: TEExcitation | None = None) -> SpinningMeshKernel:
    """The mesh that follows the teeth: the loaded teeth's one effective contact for the
    law of a ``stiffness_source = "ltca"`` design, the tooth-pair paths otherwise."""
    if isinstance(law, LoadedMeshLaw):
        return LoadedMeshKernel(law, pinion=pinion, gear=gear, excitation=excitation)
    return SpinningMeshKernel(table, law, pinion=pinion, gear=gear, backlash=backlash,
                              excitation=excitation)


def steps_over_edges(table: MeshTable, law: MeshForceLaw) -> bool:
    """True when the spinning mesh takes or sheds load within the 0.5° edge relief, so
    that the time step must resolve that roll: a one-sided law on tooth-pair paths that
    end at the blank, or the loaded teeth, whose TE steps are ramped over the same roll."""
    return table.source == "ltca" or (not law.two_sided and not table.drive.periodic)
