"""The quasi-static loaded state of a built model: the start of every time-domain run.

Newton's method on K_s q − f_mesh(q) = f_ext over the 14 model coordinates (bearings and
shafts from Exudyn's linearization, the mesh from its kernel), from the linear solution
with K_m along the mean-point mesh vector; then the rigid spin at the pinion speed.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import ConvergenceError
from ..mesh.force_law import LinearMeshLaw
from ..mesh.kernel import MeshKernel, SpinningMeshKernel
from .connector import fixed_kernel

if TYPE_CHECKING:
    from .model import ExudynModel

__all__ = ["fixed_law_linear", "quasi_static_state"]


#: model coordinates of the two nodes in the 14-vector (the mesh acts on these 12)
_NODE_COORDINATES = np.r_[1:7, 8:14]
_PINION_SPIN = 6  # model index of the pinion node's spin angle (fixed in the static solve)
_LOAD_COORDINATE, _GEAR_SPIN = 7, 13  # model indices of the load rotation and the gear spin
_STATIC_TOL = 1e-10  # residual / external force scale at convergence
_STATIC_MAX_ITER = 60


def _support_stiffness(mbs: Any, idx: NDArray[np.int_], kernel: MeshKernel) -> NDArray:
    """K of bearings and shafts on the 14 model coordinates: Exudyn's linearization at
    the reference state minus the mesh's own tangent there."""
    _, k_all, _ = mbs.ComputeLinearizedSystem()
    k = np.asarray(k_all)[np.ix_(idx, idx)]
    k_mesh, _ = kernel.tangent([0.0] * 12, [0.0] * 12, 0.0)
    k[np.ix_(_NODE_COORDINATES, _NODE_COORDINATES)] -= k_mesh
    return k


def quasi_static_state(model: ExudynModel, *, pinion_speed: float | None = None
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The loaded equilibrium at the mean position and the rigid spin at the pinion speed.

    Solves K_s q − f_mesh(q) = f_ext on the 14 model coordinates by Newton's method with
    the pinion spin held at the mean position (the rigid mode is free), starting from the
    linear solution with K_m along the mean-point mesh vector; then sets every spin
    coordinate to its rigid speed (N₁/N₂ for the gear side).

    Parameters
    ----------
    model : ExudynModel
        An assembled model; its operating torques are the external load.
    pinion_speed : float, optional
        Ω₁ [rad/s]; default the model's operating point.

    Returns
    -------
    (q0, qd0) : tuple of ndarray, shape (14,)
        Model coordinates [m, rad] and rates [m/s, rad/s].
    """
    h = model.handles
    kernel = model.kernel
    idx = model.model_coordinate_indices()
    f_ext = np.zeros(14)
    f_ext[0], f_ext[7] = h.model_torques
    omega = h.operating.pinion_speed if pinion_speed is None else pinion_speed
    q = np.zeros(14)
    if np.any(f_ext != 0.0):
        q = _static_solve(model, kernel, _support_stiffness(model.mbs, idx, kernel), f_ext)
    qd = np.zeros(14)
    if omega > 0.0:
        s1, s2 = h.body_coordinates["pinion"].spin_sign, h.body_coordinates["gear"].spin_sign
        ratio = kernel.speed_ratio if isinstance(kernel, SpinningMeshKernel) else 0.0
        qd[[0, _PINION_SPIN]] = s1 * omega
        qd[[7, 13]] = s2 * omega * ratio
    return q, qd


def _static_solve(model: ExudynModel, kernel: MeshKernel, k_support: NDArray,
                  f_ext: NDArray) -> NDArray[np.float64]:
    free = np.array([i for i in range(14) if i != _PINION_SPIN])
    zeros12 = [0.0] * 12
    b = -np.asarray(fixed_kernel(point=model.handles.mesh_vectors.mesh_point.position,
                                 normal=model.handles.mesh_vectors.mesh_point.normal,
                                 pinion=model.handles.body_coordinates["pinion"],
                                 gear=model.handles.body_coordinates["gear"],
                                 offset=model.design.offset,
                                 law=fixed_law_linear(model.design)).gradients[0])
    b14 = np.zeros(14)
    b14[_NODE_COORDINATES] = b
    k_lin = k_support + model.design.mesh.stiffness * np.outer(b14, b14)
    q = np.zeros(14)
    q[free] = np.linalg.solve(k_lin[np.ix_(free, free)], f_ext[free])
    if model.handles.operating.load_torque < 0.0:
        q = _close_coast_gap(kernel, q)
    scale = float(np.max(np.abs(f_ext)))

    def residual(qq: NDArray) -> NDArray:
        f = np.zeros(14)
        f[_NODE_COORDINATES] = kernel.generalized_force(qq[_NODE_COORDINATES].tolist(),
                                                        zeros12, 0.0)
        return k_support @ qq - f - f_ext

    r = residual(q)
    for _ in range(_STATIC_MAX_ITER):
        if np.max(np.abs(r[free])) <= _STATIC_TOL * scale:
            return q
        k_mesh, _ = kernel.tangent(q[_NODE_COORDINATES].tolist(), zeros12, 0.0)
        jac = k_support.copy()
        jac[np.ix_(_NODE_COORDINATES, _NODE_COORDINATES)] += k_mesh
        try:
            dq = np.linalg.solve(jac[np.ix_(free, free)], -r[free])
        except np.linalg.LinAlgError:
            break
        step = 1.0
        for _ in range(30):  # backtracking: contact-set changes make the residual kinked
            trial = q.copy()
            trial[free] += step * dq
            r_trial = residual(trial)
            if np.linalg.norm(r_trial[free]) < np.linalg.norm(r[free]):
                break
            step *= 0.5
        q, r = trial, r_trial
    raise ConvergenceError(
        f"quasi-static loaded state at load torque {model.handles.operating.load_torque:g}"
        f" N m: Newton did not converge (residual {np.max(np.abs(r[free])):.3g} N against"
        f" model loads of {scale:.3g} N m); the mesh may not carry the load torque (no pair"
        " in contact at the mean position?)")


def _close_coast_gap(kernel: MeshKernel, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """First guess of a coast-loaded state: the gear side turned through the backlash.

    The linear guess loads the drive flank in tension; a one-sided law with backlash has
    no pair in contact there and a singular tangent.  Turning the gear and load shafts
    forward until the nearest coast pair just touches gives Newton a contact to start
    from.
    """
    coast = [i for i, (flank, _) in enumerate(kernel.rows) if flank == "coast"]
    if not coast:
        return q
    zeros = np.zeros((12, 1))

    def coast_approach(qq: NDArray) -> NDArray:
        rows = kernel.states(qq[_NODE_COORDINATES][:, None], zeros, np.zeros(1))
        c = rows.approach[coast, 0]
        return np.where(rows.in_range[coast, 0], c, -np.inf)

    c0 = coast_approach(q)
    j = int(np.argmax(c0))
    if not math.isfinite(c0[j]) or c0[j] > 0.0:
        return q
    turn = np.zeros(14)
    turn[[_LOAD_COORDINATE, _GEAR_SPIN]] = 1e-6  # [rad]
    slope = (coast_approach(q + turn)[j] - c0[j]) / 1e-6
    if not (math.isfinite(slope) and slope != 0.0):
        return q
    return q + turn * (-c0[j] / slope / 1e-6)


def fixed_law_linear(design: GearSetDesign) -> LinearMeshLaw:
    """The two-sided K_m law of the linear first guess of the static solve (whatever the
    design's law: only its mesh vector and K_m are used)."""
    return LinearMeshLaw(stiffness=design.mesh.stiffness)
