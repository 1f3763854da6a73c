"""Eigenmodes, modal damping, modal index T_r (Table 4) and modal strain energy (Fig. 5)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from ..errors import ConvergenceError
from ..results import Axes, Result
from .describe import describe_mode
from .system import ENERGY_GROUPS, LinearSystem

__all__ = ["ModalResult", "modal_analysis", "critical_modes", "N_CRITICAL"]

#: size of the critical class of Table 4: the modes with the largest modal index T_r
N_CRITICAL = 5
_RIGID_REL = 1e-6  # ω_r below this fraction of ω_max counts as a rigid-body mode
#: the supports hold every translation and tilt, so only the two torsional chains can be
#: free: 1 rigid mode, or 2 when the normal has no torque arm about one axis
_MAX_RIGID = 2


@dataclass(frozen=True, kw_only=True)
class ModalResult(Result):
    """Undamped modes of a :class:`LinearSystem` (columns mass-normalised, ΦᵀMΦ = I).

    Parameters
    ----------
    omega : numpy.ndarray
        (n_modes,) natural circular frequencies ω_r [rad/s], ascending.
    modes : numpy.ndarray
        (n_dof, n_modes) mode shapes in the system's coordinates [1/√kg, 1/(√kg m)].
    damping_ratio : numpy.ndarray
        (n_modes,) ξ_r = φᵀCφ/(2ω_r) [-], 0 for rigid modes.
    mesh_deformation : numpy.ndarray
        (n_modes,) T̃_r = |φ_rᵀ v| [m/√kg].
    modal_index : numpy.ndarray
        (n_modes,) T_r = T̃_r / max over the elastic modes [-] (Table 4).
    strain_energy : numpy.ndarray
        (n_modes, 7) fractions of the strain energy in :data:`ENERGY_GROUPS` [-].
    kinetic_energy : numpy.ndarray
        (n_modes, n_dof) kinetic-energy fractions φ_ir² M_ii / Σ [-].
    descriptions : tuple of str
        Words of Table 4, e.g. "out-of-phase torsion, pinion yaw motion".
    n_rigid : int
        Number of rigid-body modes (1 for the free driveline).
    dof_labels : tuple of str
        Coordinate names.
    energy_groups : tuple of str
        Names of the strain-energy groups.
    design_name : str
        Name of the design.
    """

    omega: NDArray[np.float64]
    modes: NDArray[np.float64]
    damping_ratio: NDArray[np.float64]
    mesh_deformation: NDArray[np.float64]
    modal_index: NDArray[np.float64]
    strain_energy: NDArray[np.float64]
    kinetic_energy: NDArray[np.float64]
    descriptions: tuple[str, ...]
    n_rigid: int
    dof_labels: tuple[str, ...]
    energy_groups: tuple[str, ...] = ENERGY_GROUPS
    design_name: str = ""

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        """Natural frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)

    def to_dict(self) -> dict[str, Any]:
        """The ``hypoid-exu modal --json`` object of docs/design-file.md."""
        return {
            "design": self.design_name,
            "frequencies_hz": [float(f) for f in self.frequencies_hz],
            "modal_index": [float(t) for t in self.modal_index],
            "damping_ratio": [float(z) for z in self.damping_ratio],
            "strain_energy_groups": list(self.energy_groups),
            "strain_energy": [[float(e) for e in row] for row in self.strain_energy],
            "descriptions": list(self.descriptions),
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """Modal index of every elastic mode at its natural frequency."""
        from ..plotting.results import plot_modal

        return plot_modal(self, ax=ax)


def _strain_energy_fractions(system: LinearSystem, phi: NDArray[np.float64],
                             omega: NDArray[np.float64],
                             rigid: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Fractions φ_rᵀ K_g φ_r / ω_r² of the energy groups per mode (0 for rigid modes)."""
    elastic = ~rigid
    energy = np.zeros((len(omega), len(system.energy_group_matrices)))
    for g, kg in enumerate(system.energy_group_matrices):
        energy[:, g] = np.einsum("ir,ij,jr->r", phi, kg, phi)
    energy[elastic] /= (omega[elastic] ** 2)[:, None]
    energy[rigid] = 0.0
    energy = np.clip(energy, 0.0, None)  # K_g are PSD: negatives are round-off
    sums = energy.sum(axis=1, keepdims=True)
    return np.divide(energy, sums, out=np.zeros_like(energy), where=sums > 0)


def modal_analysis(system: LinearSystem) -> ModalResult:
    """Solve K φ = ω² M φ (symmetric generalised problem) and the modal quantities.

    T_r is the modal mesh deformation |φ_rᵀ v| normalised to 1 over the elastic modes
    (correction C21); the strain energy of group g is φ_rᵀ K_g φ_r / ω_r².

    Parameters
    ----------
    system : LinearSystem
        M [kg, kg m²], K [N/m, N m/rad], C and v, either coordinates.

    Returns
    -------
    ModalResult
        Natural frequencies [rad/s, Hz], modes, ξ_r, T_r, energy fractions.
    """
    m, k = system.mass, system.stiffness
    try:
        w2, phi = scipy.linalg.eigh(k, m)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ConvergenceError(f"modal analysis of {system.design_name!r}: eigen solve failed"
                               f" ({exc})") from None
    omega = np.sqrt(np.clip(w2, 0.0, None))
    # deterministic sign: the largest-magnitude entry of each mode is positive
    idx = np.argmax(np.abs(phi), axis=0)
    phi = phi * np.sign(phi[idx, np.arange(phi.shape[1])])
    rigid = omega < _RIGID_REL * omega.max()
    n_rigid = int(rigid.sum())
    elastic = ~rigid
    if n_rigid > _MAX_RIGID or not elastic.any():
        raise ConvergenceError(
            f"modal analysis of {system.design_name!r}: {n_rigid} modes below"
            f" {_RIGID_REL:g} x the highest natural frequency ({omega.max() / (2 * np.pi):.3g}"
            " Hz); the stiffness values span more than double precision can separate from"
            f" the rigid-body mode (at most {_MAX_RIGID} exist) — check the stiffness and"
            " inertia values (units)"
        )

    c = system.damping
    zeta = np.zeros_like(omega)
    cm = np.einsum("ir,ij,jr->r", phi, c, phi)
    zeta[elastic] = cm[elastic] / (2.0 * omega[elastic])

    t_tilde = np.abs(phi.T @ system.v)
    t_tilde[rigid] = 0.0
    t_max = t_tilde[elastic].max() if elastic.any() else 1.0
    modal_index = t_tilde / t_max if t_max > 0 else np.zeros_like(t_tilde)

    energy = _strain_energy_fractions(system, phi, omega, rigid)
    kin = (phi**2 * np.diag(m)[:, None]).T  # (n_modes, n_dof); columns mass-normalised
    kin /= kin.sum(axis=1, keepdims=True)

    descriptions = tuple(
        "rigid-body rotation of the driveline" if rigid[r]
        else describe_mode(kin[r], energy[r], system.dof_labels)
        for r in range(len(omega))
    )
    return ModalResult(
        omega=omega,
        modes=phi,
        damping_ratio=zeta,
        mesh_deformation=t_tilde,
        modal_index=modal_index,
        strain_energy=energy,
        kinetic_energy=kin,
        descriptions=descriptions,
        n_rigid=n_rigid,
        dof_labels=system.dof_labels,
        design_name=system.design_name,
    )


def critical_modes(modal: ModalResult, count: int = N_CRITICAL) -> tuple[int, ...]:
    """The critical modes: the ``count`` modes with the largest modal index T_r.

    Parameters
    ----------
    modal : ModalResult
        Result of :func:`modal_analysis`.
    count : int
        Number of modes.

    Returns
    -------
    tuple of int
        1-based mode numbers, ascending (2, 4, 8, 12, 14 for the paper's baseline).
    """
    order = np.argsort(modal.modal_index)[::-1][:count]
    return tuple(sorted(int(i) + 1 for i in order))
