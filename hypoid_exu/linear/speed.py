"""Modes of the spinning driveline: the quadratic eigenproblem with the gyroscopic matrix.

At a pinion speed Ω₁ the free vibration obeys M q'' + (C + G) q' + K q = 0 with G the
skew-symmetric gyroscopic matrix of :func:`~hypoid_exu.linear.system.gyroscopic_matrix`.
The modes are the eigenpairs of λ²M + λ(C + G) + K, solved in first-order form with
``scipy.linalg.eig`` on the elastic subspace (the rigid spin mode is untouched by G and C,
so it is split off first and reported as mode 1 at 0 Hz, as in :func:`modal_analysis`).
Natural frequencies are |Im λ|/2π, sorted; each mode's tilt orbits say whether it whirls
with the spin (forward) or against it (backward).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from ..errors import ConvergenceError
from ..results import Axes, Result
from .modal import ModalResult, modal_analysis
from .system import LinearSystem, gyroscopic_matrix

__all__ = ["SpeedModalResult", "modal_analysis_at_speed"]

# per body: (tilt about X_l, spin about Y_l, tilt about Z_l) indices in the 14-vector
_TILTS = ((4, 5, 6), (11, 12, 13))
#: |whirl| below this counts as no whirl ("none"): the tilt orbits are then flat lines
#: to within 0.1 % of their size, as at rest or for modes the spin does not couple
WHIRL_MIN = 1e-3
# a mode whose tilts hold less than this fraction of its kinetic energy does not tilt at
# all (round-off of a mass-normalised mode is ~1e-16; tilting modes hold > 1e-8)
_MIN_TILT_SHARE = 1e-12


@dataclass(frozen=True, kw_only=True)
class SpeedModalResult(Result):
    """Modes of a :class:`LinearSystem` spinning at a pinion speed Ω₁.

    Parameters
    ----------
    pinion_speed : float
        Pinion speed Ω₁ [rad/s] in its drive sense (about −y_f).
    spin_rates : tuple of float
        (ω₁, ω₂): pinion and gear spin rates about their own +Y_1, +Y_2 [rad/s].
    eigenvalues : numpy.ndarray
        (n_modes,) complex λ_r [rad/s] with Im λ_r ≥ 0, sorted by Im λ_r; the rigid
        modes first, at λ = 0.
    modes : numpy.ndarray
        (n_dof, n_modes) complex mode shapes in the system's coordinates, normalised to
        u_rᴴ M u_r = 1 with the largest entry real and positive [1/√kg, 1/(√kg m)].
    whirl : numpy.ndarray
        (n_modes,) whirl ratio in [−1, 1] [-]: Σ_l J_p,l ω_l·2 Im(ū_x u_z) over
        Σ_l J_p,l |ω_l| (|u_x|² + |u_z|²), on the tilt coordinates (w_x, w_z) of each body
        in physical coordinates; +1 a circular orbit in the sense of the spin, −1 against
        it, 0 a flat (planar) orbit or a mode whose tilts do not move.  Positive whirl
        is the mode whose frequency rises with speed.
    whirl_direction : tuple of str
        "forward" (whirl ≥ :data:`WHIRL_MIN`), "backward" (≤ −:data:`WHIRL_MIN`) or
        "none" (at rest, rigid modes, modes without tilt coupling).
    n_rigid : int
        Number of rigid-body modes (1 for the free driveline).
    includes_damping : bool
        True if C was kept in the eigenproblem (then |Im λ| is the damped frequency).
    dof_labels : tuple of str
        Coordinate names.
    design_name : str
        Name of the design.
    """

    pinion_speed: float
    spin_rates: tuple[float, float]
    eigenvalues: NDArray[np.complex128]
    modes: NDArray[np.complex128]
    whirl: NDArray[np.float64]
    whirl_direction: tuple[str, ...]
    n_rigid: int
    includes_damping: bool
    dof_labels: tuple[str, ...]
    design_name: str = ""

    @property
    def omega(self) -> NDArray[np.float64]:
        """Natural circular frequencies |Im λ_r| [rad/s], ascending."""
        return np.abs(self.eigenvalues.imag)

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        """Natural frequencies |Im λ_r|/2π [Hz], ascending."""
        return self.omega / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> NDArray[np.float64]:
        """−Re λ_r / |λ_r| [-] (0 for rigid modes and without damping)."""
        mag = np.abs(self.eigenvalues)
        return np.divide(-self.eigenvalues.real, mag, out=np.zeros_like(mag), where=mag > 0)

    def to_dict(self) -> dict[str, Any]:
        """JSON form: speed [rad/s], frequencies [Hz], damping ratios, whirl."""
        return {
            "design": self.design_name,
            "pinion_speed_rad_s": self.pinion_speed,
            "frequencies_hz": [float(f) for f in self.frequencies_hz],
            "damping_ratio": [float(z) for z in self.damping_ratio],
            "whirl": [float(w) for w in self.whirl],
            "whirl_direction": list(self.whirl_direction),
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """Natural frequencies at speed, by whirl direction."""
        from ..plotting.results import plot_speed_modal

        return plot_speed_modal(self, ax=ax)


def _whirl(u_phys: NDArray[np.complex128], inertia: NDArray[np.float64],
           rates: tuple[float, float]) -> NDArray[np.float64]:
    """Gyroscopically weighted whirl ratio of each column of ``u_phys``.

    ``u_phys``: mass-normalised modes in physical coordinates; ``inertia``: the physical
    mass diagonal (J_t on the tilts, J_p on the spins).  0 for modes without tilt.
    """
    num = np.zeros(u_phys.shape[1])
    den = np.zeros(u_phys.shape[1])
    tilt_share = np.zeros(u_phys.shape[1])
    for (ix, iy, iz), rate in zip(_TILTS, rates, strict=True):
        ux, uz = u_phys[ix], u_phys[iz]
        # Im(ū_x u_z) > 0: the tilt (w_x, w_z) turns from X_l toward −Z_l, i.e. about +Y_l
        num += inertia[iy] * rate * 2.0 * np.imag(np.conj(ux) * uz)
        den += inertia[iy] * abs(rate) * (np.abs(ux) ** 2 + np.abs(uz) ** 2)
        tilt_share += inertia[ix] * np.abs(ux) ** 2 + inertia[iz] * np.abs(uz) ** 2
    ok = (den > 0) & (tilt_share >= _MIN_TILT_SHARE)
    return np.divide(num, den, out=np.zeros_like(num), where=ok)


def modal_analysis_at_speed(system: LinearSystem, pinion_speed: float, *,
                            include_damping: bool = False,
                            modal: ModalResult | None = None) -> SpeedModalResult:
    """Complex modes of λ²M + λ(C + G(Ω₁)) + K = 0 at a pinion speed Ω₁.

    The problem is projected on the elastic modes at rest Φ_e (mass-normalised), where it
    reads λ²I + λΦ_eᵀ(C + G)Φ_e + diag(ω_r²); its first-order form (26×26 for the
    baseline) is solved by ``scipy.linalg.eig``.  This is exact: the rigid spin mode is a
    null vector of K, C and G and M-orthogonal to the elastic ones, so no coupling is
    dropped.  At zero speed without damping the frequencies are those of
    :func:`modal_analysis`.

    Parameters
    ----------
    system : LinearSystem
        The system (physical or R-scaled coordinates), with tooth numbers.
    pinion_speed : float
        Pinion speed Ω₁ [rad/s] in its drive sense (about −y_f); the gear spins at
        Ω₁·N₁/N₂ in its drive sense (about −x_f).
    include_damping : bool
        Keep C in the eigenproblem (damped frequencies |Im λ| and ratios −Re λ/|λ|);
        default False: the undamped gyroscopic problem, whose frequencies at zero speed
        are the natural frequencies of :func:`modal_analysis`.
    modal : ModalResult, optional
        Modes of ``system`` at rest, if already computed.

    Returns
    -------
    SpeedModalResult
        Eigenvalues [rad/s], frequencies [Hz], complex modes, whirl ratio and direction.

    Raises
    ------
    DesignError
        ``pinion_speed`` not finite, or the system has no tooth numbers.
    ConvergenceError
        The eigen solve failed, or a mode is overdamped (no oscillating pair).
    """
    rates = system.spin_rates(pinion_speed)  # validates the speed and the tooth numbers
    modal = modal if modal is not None else modal_analysis(system)
    r0 = modal.n_rigid
    phi = modal.modes[:, r0:]  # elastic modes at rest, ΦᵀMΦ = I
    ne = phi.shape[1]
    c = gyroscopic_matrix(system, pinion_speed)
    if include_damping:
        c = c + system.damping
    a = np.block([[np.zeros((ne, ne)), np.eye(ne)],
                  [-np.diag(modal.omega[r0:] ** 2), -(phi.T @ c @ phi)]])
    try:
        lam, vec = scipy.linalg.eig(a)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ConvergenceError(f"modal analysis at speed of {system.design_name!r}: eigen"
                               f" solve failed ({exc})") from None
    # one eigenvalue of each conjugate pair; a real (overdamped) pair has no frequency
    scale = float(np.abs(lam).max())
    keep = lam.imag > 1e-9 * scale
    if int(keep.sum()) != ne:
        raise ConvergenceError(
            f"modal analysis at speed of {system.design_name!r}: {int(keep.sum())}"
            f" oscillating modes, expected {ne} (an overdamped mode?) at"
            f" {pinion_speed=} rad/s"
        )
    lam, vec = lam[keep], vec[:ne, keep]
    order = np.argsort(lam.imag)
    lam, u = lam[order], phi @ vec[:, order]
    u = np.concatenate((modal.modes[:, :r0].astype(np.complex128), u), axis=1)
    lam = np.concatenate((np.zeros(r0, dtype=np.complex128), lam))
    # u_rᴴ M u_r = 1, largest entry real and positive
    norm = np.sqrt(np.einsum("ir,ij,jr->r", u.conj(), system.mass, u).real)
    u = u / norm
    big = u[np.argmax(np.abs(u), axis=0), np.arange(u.shape[1])]
    u = u * (np.abs(big) / big)
    phys = u / system.scaling[:, None] if system.is_scaled else u  # q = S⁻¹ q_s
    inertia = np.diag(system.mass) * (system.scaling**2 if system.is_scaled else 1.0)
    whirl = _whirl(phys, inertia, rates)
    whirl[:r0] = 0.0
    words = tuple("forward" if w >= WHIRL_MIN else "backward" if w <= -WHIRL_MIN else "none"
                  for w in whirl)
    return SpeedModalResult(
        pinion_speed=float(pinion_speed),
        spin_rates=rates,
        eigenvalues=lam,
        modes=u,
        whirl=whirl,
        whirl_direction=words,
        n_rigid=r0,
        includes_damping=include_damping,
        dof_labels=system.dof_labels,
        design_name=system.design_name,
    )
