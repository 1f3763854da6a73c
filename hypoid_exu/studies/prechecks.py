"""Checks of a run's operating point before it starts: inputs the time integration cannot
follow are refused in one line that names them, instead of a solver failure later.

* **Load against the mesh stiffness.** Under a load torque T on the gear the mesh
  deflects statically by δ_s = T / (|λ₂|·K_m) (λ₂ the gear's lever arm of the mesh
  normal, K_m the mesh stiffness): 20 µm for the baseline at 1355.8 N m.  A tooth
  deflects elastically by micrometres to tens of micrometres; beyond
  :data:`MAX_STATIC_DEFLECTION` (1 mm, a tenth of the baseline's whole depth) the load
  is outside the stiffness the mesh was given for, and the small-rotation model with it.
* **TE amplitude against the static deflection.** A transmission error is the error of
  the teeth's position, of the order of the static deflection.  An amplitude above
  :data:`TE_DEFLECTION_FACTOR` times the static deflection at the design load (and above
  :data:`MAX_TE_FLOOR`, for designs without a load) is taken for a unit mistake.

The checks are made by the studies (harmonic, broadband, spinning, sweeps, run-up) with
the names of their parameters, or by the command line with its flags.
"""

from __future__ import annotations

import math

import numpy as np

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..units import UM

__all__ = ["check_run", "gear_lever_arm", "static_deflection", "check_load_torque",
           "check_te_amplitude", "MAX_STATIC_DEFLECTION", "TE_DEFLECTION_FACTOR", "MAX_TE_FLOOR"]

#: the largest static mesh deflection a load may cause [m]
MAX_STATIC_DEFLECTION = 1e-3
#: a TE amplitude above this many static deflections (at the design load) is refused
TE_DEFLECTION_FACTOR = 10.0
#: ... and above this floor [m], which applies to designs without a load torque
MAX_TE_FLOOR = 100e-6


def _named(label: str, value: float, unit: str) -> str:
    """``--flag 5``, ``name=5 N m`` (a parameter, which the command line translates into
    its flag) or ``[table] key = 5 N m``."""
    if label.startswith("--"):
        return f"{label} {value:g}"
    if label.isidentifier():
        return f"{label}={value:g} {unit}"
    return f"{label} = {value:g} {unit}"


def gear_lever_arm(design: GearSetDesign) -> float:
    """|λ₂| of the design's mean mesh point [m] (at least 1 µm)."""
    from ..mesh.resolve import resolve_mesh_point

    mp = resolve_mesh_point(design)
    arm = np.cross(mp.position - np.array([0.0, 0.0, design.offset]), mp.normal)[0]
    return max(abs(float(arm)), 1e-6)


def static_deflection(design: GearSetDesign, load_torque: float) -> float:
    """δ_s = |T| / (|λ₂|·K_m) [m] under the load torque T [N m]."""
    return abs(load_torque) / (gear_lever_arm(design) * design.mesh.stiffness)


def check_load_torque(design: GearSetDesign, load_torque: float, *,
                      label: str = "load_torque") -> None:
    """Refuse a load torque [N m] under which the mesh deflects more than
    :data:`MAX_STATIC_DEFLECTION`; ``label`` names the input (a flag, a key)."""
    if not math.isfinite(load_torque) or load_torque == 0.0:
        return  # non-finite values are refused by the callers, with their own words
    arm = gear_lever_arm(design)
    d = abs(load_torque) / (arm * design.mesh.stiffness)
    if d > MAX_STATIC_DEFLECTION:
        t_max = MAX_STATIC_DEFLECTION * arm * design.mesh.stiffness
        raise DesignError(
            f"{_named(label, load_torque, 'N m')}: the mesh would deflect {d / UM:.3g} µm under it"
            f" (K_m = {design.mesh.stiffness:.4g} N/m, gear lever arm {arm * 1e3:.4g} mm);"
            f" expected a load within the mesh's elastic range, static deflection <="
            f" {MAX_STATIC_DEFLECTION / UM:g} µm, i.e. |torque| <= {t_max:.4g} N m")


def check_te_amplitude(design: GearSetDesign, amplitude: float, *,
                       label: str = "TE amplitude", load_torque: float | None = None) -> None:
    """Refuse a TE amplitude [m] far above the static deflection (module docstring).

    ``load_torque`` [N m] is the run's preload, compared with ``[load] mean_torque_Nm``:
    the larger gives the static deflection.
    """
    if not (math.isfinite(amplitude) and amplitude > 0.0):
        return
    torque = max(abs(design.load.mean_torque), abs(load_torque or 0.0))
    ds = static_deflection(design, torque) if torque > 0.0 else 0.0
    limit = max(TE_DEFLECTION_FACTOR * ds, MAX_TE_FLOOR)
    if amplitude > limit:
        ref = (f"{amplitude / ds:.3g} times the static mesh deflection {ds / UM:.3g} µm at"
               f" {torque:g} N m" if ds > 0.0 else "far above a tooth's elastic deflection")
        raise DesignError(
            f"{_named(label, amplitude / UM, 'µm')}: a transmission error of {ref}; expected at"
            f" most {limit / UM:.4g} µm (a transmission error is micrometres: is the value in µm?)")


def check_run(design: GearSetDesign, *, load_torque: float | None = None,
              amplitude: float | None = None, load_label: str = "load_torque",
              amplitude_label: str = "TE amplitude") -> None:
    """The checks of a time-domain run before it starts: the flank pair of the contact law
    (:func:`~hypoid_exu.mesh.mesh_of_design.check_contact_side`), ``[load] mean_torque_Nm``
    and the run's load torque [N m] against the mesh stiffness, and the TE amplitude [m]
    against the static deflection.  ``load_label``, ``amplitude_label`` name the inputs
    in the messages (the command line passes its flags)."""
    from ..mesh.mesh_of_design import check_contact_side

    check_contact_side(design)
    check_load_torque(design, design.load.mean_torque, label="[load] mean_torque_Nm")
    if load_torque is not None:
        check_load_torque(design, load_torque, label=load_label)
    if amplitude is not None:
        check_te_amplitude(design, amplitude, label=amplitude_label, load_torque=load_torque)
