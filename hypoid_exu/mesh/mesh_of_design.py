"""The time-domain mesh of a design: its mesh table and force law from the design file.

* ``[mesh] law = "linear"`` — the paper's model: one effective mesh at the mean point
  (explicit, TCA or pitch cone), two-sided, stiffness K_m; the TE is the design's
  mesh-order TE (``te_orders``) or, for ``source = "tca"``, the TCA's unloaded TE.
* a one-sided law (``[mesh] law = "contact"`` or ``"hertz"``; the registry
  :mod:`hypoid_exu.mesh.laws` says which laws are one-sided) — contact per tooth pair
  and flank.  With
  ``source = "tca"`` the tooth pairs follow the TCA path of the drive flank over its whole
  on-tooth range; the coast flank is the TCA of ``[pinion_machine_coast]`` when given,
  else the exact conjugate of the gear's concave flank.  Explicit and pitch-cone designs
  get one pair at the mean point, the coast flank with the mirrored normal.  The pair
  stiffness is ``pair_stiffness_N_per_m`` or calibrated so that the cycle-mean mesh
  stiffness at ``[load] mean_torque_Nm`` equals K_m.

See docs/nonlinear.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..design.spec import GearSetDesign
from ..errors import DesignError
from .excitation import MeshOrderTE
from .force_law import MeshForceLaw
from .laws import law_entry, mesh_damping_factor, pair_law, unused_key_notes
from .loaded import calibrate_pair_stiffness
from .resolve import resolve_mesh_point
from .table import FlankTable, MeshTable, flank_table_from_tca, mean_point_table
from .vectors import mirrored_coast_normal

__all__ = ["check_contact_side", "DesignMesh", "design_mesh", "mesh_damping_factor",
           "refuse_cell_mesh", "tooth_numbers"]

_TE_SAMPLES_PER_PITCH = 720  # the TCA's unloaded TE resampled for the one-row table
#: pinion pitches each way the TCA marches for extended flanks: at the design load of the
#: baseline a pair is loaded out to about ±31° (0.86 pitch) of its path
_EXTEND_REACH = 1.0


@dataclass(frozen=True, kw_only=True)
class DesignMesh:
    """Mesh table and force law of a design, with what was assumed to get them.

    Attributes
    ----------
    table : MeshTable
        Flank paths.
    law : MeshForceLaw
        Force of one pair.
    backlash : float
        Normal backlash B_n [m].
    pair_stiffness_calibrated : bool
        The contact law's pair stiffness was calibrated to K_m (not given).
    notes : tuple of str
        Approximations, in words (reported with the results).
    """

    table: MeshTable
    law: MeshForceLaw
    backlash: float
    pair_stiffness_calibrated: bool
    notes: tuple[str, ...]

    @property
    def pair_stiffness(self) -> float | None:
        """k_p of a one-sided law [N/m^e] (its ``pair_stiffness``), None for a two-sided
        law (one effective mesh of stiffness K_m)."""
        if self.law.two_sided:
            return None
        k = getattr(self.law, "pair_stiffness", None)  # a law of your own may not name one
        return None if k is None else float(k)


def tooth_numbers(design: GearSetDesign, pinion_teeth: int | None = None,
                  gear_teeth: int | None = None) -> tuple[int, int]:
    """(N₁, N₂) from ``[gearset]`` or the arguments (dynamics-only designs).

    Raises
    ------
    DesignError
        Neither is available: a spinning model needs the tooth numbers for its kinematics.
    """
    if design.gearset is not None:
        return design.gearset.pinion_teeth, design.gearset.gear_teeth
    if pinion_teeth is None or gear_teeth is None:
        raise DesignError("[gearset] pinion_teeth, gear_teeth: missing; a spinning model turns"
                          " at the tooth ratio N2/N1 (give the tooth numbers)")
    for name, v in (("pinion_teeth", pinion_teeth), ("gear_teeth", gear_teeth)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise DesignError(f"{name}={v!r}: expected a whole number >= 1")
    return pinion_teeth, gear_teeth


def refuse_cell_mesh(design: GearSetDesign) -> None:
    """The standing driveline's fixed mesh and the harmonic balance have no mesh of loaded
    contact cells (the spinning model has, :mod:`.loaded_kernel`): refuse such a design
    rather than compare their one-point mesh with a linear module built on the cells."""
    if design.mesh.stiffness_source == "ltca":
        raise DesignError('[mesh] stiffness_source = "ltca": the loaded contact\'s mesh is'
                          " the linear module's and the spinning run's (simulate"
                          " --speed-rpm); the standing driveline's harmonic runs and the"
                          " harmonic balance take K_m at one point or tooth-pair contacts:"
                          ' use stiffness_source = "given" for them')


def _tca_envelope_te(result, pitch: float) -> tuple[np.ndarray, np.ndarray]:
    """The TCA's unloaded TE over one pitch around the mean position, uniform grid."""
    x = np.linspace(-0.5 * pitch, 0.5 * pitch, _TE_SAMPLES_PER_PITCH + 1)
    te = np.interp(x, result.te_roll, result.te)
    te[-1] = te[0]
    return x, te


def _mean_point_table(design: GearSetDesign, n1: int, n2: int, *, with_coast: bool,
                      te_from_tca: bool) -> tuple[MeshTable, list[str]]:
    mp = resolve_mesh_point(design)
    m = design.mesh
    notes = []
    coast = (mirrored_coast_normal(mp.position, mp.normal, design.offset)
             if with_coast else None)
    if coast is not None:
        notes.append("coast flank: the drive normal mirrored about the pitch plane at the"
                     " mean point (same pressure angle on both flanks)")
    table = mean_point_table(point=mp.position, normal=mp.normal, coast_normal=coast,
                             offset=design.offset, pinion_teeth=n1, gear_teeth=n2,
                             te=MeshOrderTE(orders=m.te_orders, amplitudes_m=m.te_amplitudes,
                                            phases_rad=m.te_phases_or_zero),
                             coast_model=notes[0] if notes else "")
    if te_from_tca:
        from ..tca import run_tca  # the TCA's unloaded TE as the kinematic excitation

        x, te = _tca_envelope_te(run_tca(design), table.pitch)
        d = table.drive
        n = x.size
        drive = FlankTable(flank="drive", roll=x, point=np.tile(d.point[0], (n, 1)),
                           normal=np.tile(d.normal[0], (n, 1)), te=te,
                           on_tooth=np.ones(n, bool), offset=design.offset, periodic=True)
        table = MeshTable(pinion_teeth=n1, gear_teeth=n2, drive=drive, coast=None,
                          blank_rule="extend", source="mean_point")
        notes.append("TE: the TCA's unloaded transmission error of the flanks, at the mean"
                     " point")
    return table, notes


def _tca_table(design: GearSetDesign, n1: int, n2: int) -> tuple[MeshTable, list[str]]:
    from ..tca import conjugate_coast_path, run_tca

    # extended flanks: the path of a whole pitch each way, as far as a loaded pair can reach
    reach = _EXTEND_REACH if design.mesh.blank_rule == "extend" else None
    drive_result = run_tca(design, reach=reach)
    drive = flank_table_from_tca(drive_result, offset=design.offset)
    notes: list[str] = []
    if design.pinion_machine_coast is not None:
        coast = _coast_from_tca(drive_result, run_tca(design, side="coast", reach=reach),
                                design.offset, design.mesh.blank_rule)
        coast_model = ("coast flank: TCA of the [pinion_machine_coast] settings, placed so"
                       " that at zero backlash it touches at the drive mean position")
    else:
        path = conjugate_coast_path(design, drive_result)
        coast = FlankTable(flank="coast", roll=path.roll, point=path.point,
                           normal=path.normal, te=np.zeros(path.roll.size),
                           on_tooth=path.on_tooth, offset=design.offset)
        coast_model = ("coast flank: APPROXIMATION - the pinion convex flank is the exact"
                       " conjugate of the gear concave flank (no coast machine settings);"
                       " zero TE, contact at mid-face")
    notes.append(coast_model)
    table = MeshTable(pinion_teeth=n1, gear_teeth=n2, drive=drive, coast=coast,
                      blank_rule=design.mesh.blank_rule, source="tca",
                      coast_model=coast_model)
    return table, notes


def _coast_from_tca(drive, coast_result, offset: float, blank_rule: str) -> FlankTable:
    """The coast TCA's path in the drive reference: rolls from the drive mean position φ₁*,
    TE against φ₂*, shifted so that with zero backlash the coast flank touches at the drive
    mean position (the flanks' relative placement is not in the machine settings)."""
    rho = drive.pinion_teeth / drive.gear_teeth
    own = flank_table_from_tca(coast_result, offset=offset)
    dx = coast_result.mean_pinion_roll - drive.mean_pinion_roll
    te = own.te + (coast_result.mean_gear_roll - drive.mean_gear_roll) - rho * dx
    span = None if own.on_tooth_span is None else (own.on_tooth_span[0] + dx,
                                                   own.on_tooth_span[1] + dx)
    shifted = FlankTable(flank="coast", roll=own.roll + dx, point=own.point, normal=own.normal,
                         te=te, on_tooth=own.on_tooth, offset=offset, on_tooth_span=span)
    probe = MeshTable(pinion_teeth=drive.pinion_teeth, gear_teeth=drive.gear_teeth,
                      drive=flank_table_from_tca(drive, offset=offset), coast=shifted,
                      blank_rule=blank_rule)  # type: ignore[arg-type]
    lo, hi = shifted.roll_range(probe.blank_rule)
    xs = [-j * probe.pitch for j in probe.pairs(shifted) if lo <= -j * probe.pitch <= hi]
    if not xs:
        raise DesignError("coast flank: no coast pair lies on the tooth at the drive mean"
                          " position; the coast settings do not mesh with the drive side")
    first = min(float(np.interp(x, shifted.roll, shifted.te)) for x in xs)
    return FlankTable(flank="coast", roll=shifted.roll, point=own.point, normal=own.normal,
                      te=te - first, on_tooth=own.on_tooth, offset=offset, on_tooth_span=span)


def _no_excitation_note(design: GearSetDesign) -> list[str]:
    """A one-row mesh without te_orders has nothing that excites it."""
    m = design.mesh
    if m.source == "tca" or any(a != 0.0 for a in m.te_amplitudes):
        return []
    return ["no transmission-error excitation (no te_orders): the one-pair mesh carries a"
            " constant force, and its AC outputs are round-off"]


def check_contact_side(design: GearSetDesign) -> None:
    """Refuse ``[mesh] side = "coast"`` with a one-sided law (docs/design-file.md): such a
    law models both flanks, so a coast run is a drive design under a negative load
    torque.  Every time-domain run checks this before it starts."""
    m = design.mesh
    if m.side != "drive" and not law_entry(m.law).two_sided:
        raise DesignError(f'[mesh] side = "coast" with law = "{m.law}": the {m.law} law'
                          " models both flanks; keep side = \"drive\" and reverse the load"
                          " torque for coast operation")


def design_mesh(design: GearSetDesign, *, pinion_teeth: int | None = None,
                gear_teeth: int | None = None, load_torque: float | None = None
                ) -> DesignMesh:
    """The time-domain mesh of ``design`` (see the module docstring).

    Parameters
    ----------
    design : GearSetDesign
        The design (stiffness-proportional damping).
    pinion_teeth, gear_teeth : int, optional
        N₁, N₂ for designs without ``[gearset]``.
    load_torque : float, optional
        Torque at which a calibrated pair stiffness gives the mean stiffness K_m [N m];
        default ``[load] mean_torque_Nm``.

    Returns
    -------
    DesignMesh
    """
    if design.mesh.stiffness_source == "ltca":  # the loaded teeth (mesh/loaded_kernel.py)
        return _loaded_design_mesh(design, load_torque=load_torque)
    beta = mesh_damping_factor(design)
    n1, n2 = tooth_numbers(design, pinion_teeth, gear_teeth)
    m = design.mesh
    check_contact_side(design)
    entry = law_entry(m.law)
    if entry.two_sided:
        table, notes = _mean_point_table(design, n1, n2, with_coast=False,
                                         te_from_tca=m.source == "tca")
        notes.extend(unused_key_notes(design))
        notes.extend(_no_excitation_note(design))
        return DesignMesh(table=table, law=pair_law(design), backlash=0.0,
                          pair_stiffness_calibrated=False, notes=tuple(notes))
    if m.source == "tca":
        table, notes = _tca_table(design, n1, n2)
    else:
        table, notes = _mean_point_table(design, n1, n2, with_coast=True, te_from_tca=False)
    notes.extend(unused_key_notes(design))
    torque = design.load.mean_torque if load_torque is None else load_torque
    if not math.isfinite(torque):
        raise DesignError(f"load torque = {torque!r}: expected a finite number [N m]")
    calibrated = m.pair_stiffness is None
    if calibrated:
        k = calibrate_pair_stiffness(table, mesh_stiffness=m.stiffness,
                                     load_torque=abs(torque), exponent=entry.exponent(m),
                                     damping_factor=beta).pair_stiffness
        e = entry.exponent(m)
        unit = "N/m" if e == 1.0 else f"N/m^{e:g}"
        notes.append(f"pair stiffness {k:.4g} {unit}: calibrated so that the"
                     f" cycle-mean mesh stiffness at {abs(torque):g} N m"
                     f"{' (the coast load, on the drive flanks)' if torque < 0 else ''}"
                     f" equals K_m = {m.stiffness:.4g} N/m")
        law = pair_law(design, k)
    else:
        law = pair_law(design)
    notes.extend(_no_excitation_note(design))
    return DesignMesh(table=table, law=law, backlash=m.backlash,
                      pair_stiffness_calibrated=calibrated, notes=tuple(notes))


def _loaded_design_mesh(design: GearSetDesign, *, load_torque: float | None = None
                        ) -> DesignMesh:
    """The spinning mesh of a design with ``[mesh] stiffness_source = "ltca"``: the loaded
    mesh table around the load torque and its law (:mod:`.loaded_table`,
    :mod:`.loaded_kernel`).

    Parameters
    ----------
    design : GearSetDesign
        A TCA design with stiffness-proportional damping.
    load_torque : float, optional
        The run's gear torque [N m] > 0 the analyses are placed around; default ``[load]
        mean_torque_Nm``.
    """
    from .loaded_kernel import LoadedMeshLaw
    from .loaded_table import loaded_mesh_table

    beta = mesh_damping_factor(design)
    torque = design.load.mean_torque if load_torque is None else float(load_torque)
    if not (math.isfinite(torque) and torque > 0.0):
        raise DesignError(f'load torque = {torque:g} N m: the loaded mesh (stiffness_source ='
                          ' "ltca") is of the drive flanks and needs a drive torque > 0;'
                          ' use stiffness_source = "given" for coast loads')
    table = loaded_mesh_table(design, torque=torque)
    return DesignMesh(table=table.table, law=LoadedMeshLaw(table=table, damping_factor=beta),
                      backlash=0.0, pair_stiffness_calibrated=False,
                      notes=tuple(table.notes()))
