"""Forced response: dynamic compliance H(ω) (eq. 26), mesh/bearing transfer matrices
G, R, G_b, R_b (eqs 27-29 as corrected), dynamic mesh force F_δ and dynamic TE (eq. 31).

Everything is vectorised over frequency.  Array layout: ``(n_out, n_in, n_freq)``.
Coordinates are those of the :class:`~hypoid_exu.linear.system.LinearSystem` given
(physical, or R-scaled for the paper's normalised figures).

Sign conventions (docs/conventions.md): the TE excitation enters as F_int = −D_m ε v
(from the mesh energy ½K_m(δ + ε)²); the mesh force on body 1 is +F_δ h̄1, on body 2
−F_δ h̄2; the bearing force is the force of the supports (and shafts) on the body,
−D_b q.

At a pinion speed Ω₁ (``pinion_speed``, rad/s) the gyroscopic matrix G of
:func:`~hypoid_exu.linear.system.gyroscopic_matrix` enters the dynamic stiffness
Z = K − ω²M + iω(C + G); Z is then not symmetric and the modal sum of eq. 26 does not
apply, so the compliance comes from the direct solve.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import DesignError
from ..results import Axes, Result
from .modal import ModalResult, modal_analysis
from .system import LinearSystem, gyroscopic_matrix

__all__ = [
    "kinematic_te_motion",
    "FRFResult",
    "TransferMatrices",
    "dynamic_compliance",
    "frequency_response",
    "transfer_matrices",
]

_METHODS = ("modal", "direct")


def _check_method(method: str | None, pinion_speed: float) -> str:
    """The compliance method: the modal sum at rest, the direct solve at speed."""
    if not np.isfinite(pinion_speed):
        raise DesignError(f"{pinion_speed=}: expected a finite pinion speed [rad/s]")
    if method is None:
        return "modal" if pinion_speed == 0.0 else "direct"
    if method not in _METHODS:
        raise DesignError(f"method = {method!r}: expected one of {', '.join(_METHODS)}")
    if method == "modal" and pinion_speed != 0.0:
        raise DesignError(
            f"method = 'modal' with {pinion_speed=} rad/s: the modal sum (eq. 26) assumes"
            " symmetric matrices and the gyroscopic matrix is skew; use method='direct'"
            " (the default at speed)"
        )
    return method


def _check_freq(freq_hz: Any) -> NDArray[np.float64]:
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0.0):
        raise DesignError(f"freq_hz = {freq_hz!r}: expected finite frequencies > 0 [Hz]")
    return f


def _element_dynamic_stiffness(system: LinearSystem, omega: NDArray[np.float64],
                               matrix: NDArray[np.float64]) -> NDArray[np.complex128]:
    """Dynamic stiffness D = K + iωC of an element matrix (mesh or supports); (n, n, n_freq).

    With stiffness-proportional damping C = βK element by element; with modal damping
    the elements carry no damping of their own (it acts through H).
    """
    factor = np.asarray(1.0 + 1j * omega * system.beta, dtype=np.complex128)
    out: NDArray[np.complex128] = matrix[:, :, None] * factor[None, None, :]
    return out


def dynamic_compliance(system: LinearSystem, freq_hz: Any, *, method: str | None = None,
                       modal: ModalResult | None = None,
                       pinion_speed: float = 0.0) -> NDArray[np.complex128]:
    """H(ω) of the elastic modes, (n_dof, n_dof, n_freq) [m/N ...].

    ``modal``: Σ_{elastic r} φ_r φ_rᵀ / (ω_r² − ω² + 2iξ_r ω ω_r) (eq. 26), valid for
    proportional damping.  ``direct``: Pᵀ (K − ω²M + iω(C + G))⁻¹ P with P = I − M Φ_0 Φ_0ᵀ
    removing the rigid-body modes Φ_0 — the same quantity without the modal assumption.
    At speed (G ≠ 0) only ``direct`` applies; H is then not symmetric but
    H(Ω₁)ᵀ = H(−Ω₁), since G(−Ω₁) = G(Ω₁)ᵀ.

    Parameters
    ----------
    system : LinearSystem
        The system (physical or R-scaled coordinates).
    freq_hz : array_like
        Frequencies [Hz], finite and > 0.
    method : str, optional
        "modal" (eq. 26) or "direct"; default "modal" at zero speed, "direct" at speed
        ("modal" at speed is refused).
    modal : ModalResult, optional
        Modes of ``system`` (at rest), if already computed.
    pinion_speed : float
        Pinion speed Ω₁ [rad/s] in its drive sense (about −y_f); 0 for the paper's
        non-spinning model.  Needs the system's tooth numbers when not 0.

    Returns
    -------
    numpy.ndarray
        H, (n_dof, n_dof, n_freq) complex [m/N, rad/(N m), ...].
    """
    method = _check_method(method, pinion_speed)
    f = _check_freq(freq_hz)
    omega = 2.0 * np.pi * f
    modal = modal if modal is not None else modal_analysis(system)
    r0 = modal.n_rigid
    phi = modal.modes[:, r0:]
    if method == "modal":
        wr, zr = modal.omega[r0:], modal.damping_ratio[r0:]
        om = omega[:, None]
        den = wr[None, :] ** 2 - om**2 + 2j * zr[None, :] * om * wr[None, :]
        n = system.n_dof
        outer = (phi.T[:, :, None] * phi.T[:, None, :]).reshape(len(wr), n * n)  # φ_r φ_rᵀ
        hf = ((1.0 / den) @ outer).reshape(len(f), n, n)  # one BLAS call over frequency
        return np.moveaxis(hf.astype(np.complex128, copy=False), 0, -1)
    m, k, c = system.mass, system.stiffness, system.damping
    if pinion_speed != 0.0:
        c = c + gyroscopic_matrix(system, pinion_speed)  # rigid modes: G Φ_0 = 0, Φ_0ᵀG = 0
    z = (k[None] - omega[:, None, None] ** 2 * m[None] + 1j * omega[:, None, None] * c[None])
    inv = np.linalg.inv(z)  # batched over frequency
    phi0 = modal.modes[:, :r0]
    proj = np.eye(system.n_dof) - m @ phi0 @ phi0.T
    return np.moveaxis((proj.T @ inv @ proj).astype(np.complex128, copy=False), 0, -1)


@dataclass(frozen=True, kw_only=True)
class TransferMatrices:
    """Mesh and bearing transfer matrices of one body pair (eqs 27-29), each (7, 7, n_freq).

    Index l = 1 pinion block (w_E, x1 … w_z1), l = 2 gear block (w_o, x2 … w_z2).

    Parameters
    ----------
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    g : tuple of numpy.ndarray
        ``g[l-1]`` = G⁽ˡ⁾: mesh force on body l per unit torsional TE of body 1 [N/m ...].
    r : tuple of tuple of numpy.ndarray
        ``r[l-1][k-1]`` = R⁽ˡᵏ⁾: mesh force on body l per unit motion of body k [N/m ...].
    gb : tuple of numpy.ndarray
        ``gb[l-1]`` = G_b⁽ˡ⁾: bearing force of body l per unit torsional TE [N/m ...].
    rb : tuple of tuple of numpy.ndarray
        ``rb[l-1][k-1]`` = R_b⁽ˡᵏ⁾: bearing force of body l per unit motion of body k.
    block_labels : tuple of tuple of str
        Coordinate names of the two 7-DOF blocks.

    The units are those of the system's coordinates (N/m, N, N m/rad ... physical; the
    R-scaled forms are N/m throughout).
    """

    freq_hz: NDArray[np.float64]
    g: tuple[NDArray[np.complex128], NDArray[np.complex128]]
    r: tuple[tuple[NDArray[np.complex128], ...], ...]
    gb: tuple[NDArray[np.complex128], NDArray[np.complex128]]
    rb: tuple[tuple[NDArray[np.complex128], ...], ...]
    block_labels: tuple[tuple[str, ...], tuple[str, ...]]

    def component(self, name: str, body: int, out: str, inp: str,
                  source: int = 1) -> NDArray[np.complex128]:
        """One component, e.g. ``component("g", 1, "x", "wy")`` = G⁽¹⁾_{x−wy}.

        ``out``/``inp`` are local labels without the body digit: x, y, z, wx, wy, wz and
        "w" for the engine/load coordinate.  ``source`` is k for R and R_b.
        """
        labels = ("w", "x", "y", "z", "wx", "wy", "wz")
        for what, lab in (("out", out), ("inp", inp)):
            if lab not in labels:
                raise DesignError(f"{what} = {lab!r}: expected one of {', '.join(labels)}")
        i, j = labels.index(out), labels.index(inp)
        if name in ("g", "gb"):
            return getattr(self, name)[body - 1][i, j]
        if name in ("r", "rb"):
            return getattr(self, name)[body - 1][source - 1][i, j]
        raise DesignError(f"name = {name!r}: expected g, r, gb or rb")


def transfer_matrices(system: LinearSystem, freq_hz: Any, *,
                      h: NDArray[np.complex128] | None = None,
                      modal: ModalResult | None = None,
                      pinion_speed: float = 0.0) -> TransferMatrices:
    """G⁽ˡ⁾, R⁽ˡᵏ⁾, G_b⁽ˡ⁾, R_b⁽ˡᵏ⁾ for l, k = 1, 2 (eqs 28-29 as corrected, C13-C19).

    The products use H as it is (no symmetry assumed), so they hold at speed too.

    Parameters
    ----------
    system : LinearSystem
        The system (physical or R-scaled coordinates).
    freq_hz : array_like
        Frequencies [Hz], finite and > 0.
    h : numpy.ndarray, optional
        H of :func:`dynamic_compliance` at ``freq_hz`` (and at ``pinion_speed``), if
        already computed.
    modal : ModalResult, optional
        Modes of ``system`` (at rest), if already computed.
    pinion_speed : float
        Pinion speed Ω₁ [rad/s] in its drive sense, used when H is computed here (direct
        solve at speed).

    Returns
    -------
    TransferMatrices
        Each matrix (7, 7, n_freq), complex.
    """
    f = _check_freq(freq_hz)
    omega = 2.0 * np.pi * f
    if h is None:
        h = dynamic_compliance(system, f, modal=modal, pinion_speed=pinion_speed)
    # The mesh is the single spring K_e = K_m v vᵀ (eq. 30), so with D = (1 + iωβ) K the
    # products of eqs 28-29 collapse to outer products with w = vᵀH (docs/linear.md):
    #   D_l1 H1k + D_l2 H2k = D_m v_l w_kᵀ,  G(l) = (F_δ/ε) v_l v_1ᵀ,
    #   H_l1 D11 + H_l2 D21 = D_m (H v)_l v_1ᵀ.
    hf = np.moveaxis(h, -1, 0)  # (n_freq, 14, 14)
    v, km = system.v, system.mesh_stiffness
    fac = 1.0 + 1j * omega * system.beta
    d_m = km * fac  # D_m with C_m = β K_m (zero element damping for the modal model)
    hv = np.tensordot(hf, v, axes=([2], [0]))  # H v, (n_freq, 14)
    w = v @ hf  # vᵀH, (n_freq, 14); equal to H v only at rest (H symmetric)
    fd = d_m * (1.0 - d_m * np.einsum("fi,i->f", w, v))  # F_δ/ε, eq. 31
    kb = system.support_stiffness_matrix
    b = system.body_slices()
    back = lambda x: np.moveaxis(x, 0, -1)  # noqa: E731  (n_freq, 7, 7) -> (7, 7, n_freq)
    outer = lambda a, c: a[:, :, None] * c[:, None, :]  # noqa: E731  per-frequency a cᵀ
    # K_b H per frequency, no symmetry of H assumed (G makes it non-symmetric at speed):
    # the real K_b acts on the real and imaginary parts at once through a float view
    hc = np.ascontiguousarray(hf)
    kbh = np.matmul(kb, hc.view(np.float64)).view(np.complex128)
    g, r, gb, rb = [], [], [], []
    v1 = v[b[0]]
    for l_ in range(2):
        vl = d_m[:, None] * v[b[l_]][None, :]
        g.append(back(fd[:, None, None] * np.outer(v[b[l_]], v1)[None]))  # eq. 28e (C18)
        r.append((back(-outer(vl, w[:, b[0]])), back(-outer(vl, w[:, b[1]]))))  # 28b/c
        kbl = kb[b[l_], b[l_]]
        dbhd = (fac * d_m)[:, None] * (hv[:, b[l_]] @ kbl.T)  # D_bl (H_l1 D11 + H_l2 D21)/v1ᵀ
        gb.append(back(-outer(dbhd, np.broadcast_to(v1, dbhd.shape))))  # eq. 29 (C19)
        rb.append(tuple(back(-fac[:, None, None] * kbh[:, b[l_], b[k]]) for k in range(2)))
    labels = system.dof_labels
    return TransferMatrices(freq_hz=f, g=(g[0], g[1]), r=tuple(r), gb=(gb[0], gb[1]),
                            rb=tuple(rb), block_labels=(labels[b[0]], labels[b[1]]))


@dataclass(frozen=True, kw_only=True)
class FRFResult(Result):
    """Response to a transmission-error excitation ε(ω) of unit amplitude.

    Parameters
    ----------
    freq_hz : numpy.ndarray
        Frequencies [Hz].
    mesh_force_per_te : numpy.ndarray
        F_δ/ε (n_freq,) [N/m] (eq. 31).
    dte_per_te : numpy.ndarray
        δ_d/ε (n_freq,) [-].
    response_per_te : numpy.ndarray
        Q/ε (n_dof, n_freq) [-, rad/m] in the system's coordinates.
    bearing_force_per_te : numpy.ndarray
        −D_b Q/ε (n_dof, n_freq): force [N/m] or moment [N m/m] of the supports and
        shafts on each coordinate.
    compliance : numpy.ndarray
        H (n_dof, n_dof, n_freq) [m/N ...].
    dof_labels : tuple of str
        Coordinate names.
    is_scaled : bool
        True in R-scaled coordinates.
    mesh_stiffness : float
        K_m [N/m].
    pinion_speed : float
        Pinion speed Ω₁ [rad/s] in its drive sense the response was computed at (0: at
        rest, the paper's model).
    """

    freq_hz: NDArray[np.float64]
    mesh_force_per_te: NDArray[np.complex128]
    dte_per_te: NDArray[np.complex128]
    response_per_te: NDArray[np.complex128]
    bearing_force_per_te: NDArray[np.complex128]
    compliance: NDArray[np.complex128]
    dof_labels: tuple[str, ...]
    is_scaled: bool
    mesh_stiffness: float
    pinion_speed: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON form; |F_δ| per µm TE [N/µm], as the paper plots it; speed [rad/s]."""
        return {
            "pinion_speed_rad_s": self.pinion_speed,
            "freq_hz": self.freq_hz.tolist(),
            "mesh_force_per_um_te_N_abs": (np.abs(self.mesh_force_per_te) * 1e-6).tolist(),
            "mesh_force_per_te_phase_deg": np.degrees(np.angle(self.mesh_force_per_te)).tolist(),
            "dte_per_te_abs": np.abs(self.dte_per_te).tolist(),
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """|F_δ| per µm of TE over frequency."""
        from ..plotting.results import plot_frf

        return plot_frf(self, ax=ax)


def kinematic_te_motion(system: LinearSystem) -> NDArray[np.float64]:
    """q_k per unit TE: the strain-free motion that takes up ε (vᵀq_k = −1, K_b q_k = 0).

    The pinion chain (w_E and w_y1 together) turns against the gear chain; if the mesh
    normal has no torque arm about the pinion axis the gear chain turns instead.  Any
    other choice differs by the rigid-body mode, which K and C do not see.

    Parameters
    ----------
    system : LinearSystem
        The system (physical or R-scaled coordinates).

    Returns
    -------
    numpy.ndarray
        q_k (n_dof,) per metre of TE [rad/m, or m/m for R-scaled rotations].
    """
    e = np.zeros(system.n_dof)
    # lever arm λ₁ of n about the pinion axis relative to the point's radius [-]
    relative_arm1 = abs(system.mesh.h1[4]) / max(system.mesh.radii1[1], 1e-30)
    idx = (0, 5) if relative_arm1 > 1e-6 else (7, 12)
    e[list(idx)] = 1.0
    if system.is_scaled:
        e = system.scaling * e  # q_s = S q
    return -e / (system.v @ e)


def frequency_response(system: LinearSystem, freq_hz: Any, *, method: str | None = None,
                       modal: ModalResult | None = None,
                       pinion_speed: float = 0.0) -> FRFResult:
    """F_δ/ε, δ_d/ε, the response and the bearing forces per unit TE (eq. 31).

    The TE is a kinematic offset: with q_k the strain-free motion that takes it up
    (:func:`kinematic_te_motion`), the excitation is F_int = (K + iωC) q_k and the
    damping acts on the elastic deformation q − q_k only.  For stiffness-proportional
    damping this is the plain excitation −D_m ε v (eq. 23, corrected), so
    F_δ/ε = D_m [1 − D_m vᵀH v] and δ_d/ε = −D_m vᵀH v (eq. 31), D_m = K_m + iωC_m.
    With modal damping (C_m = 0) it keeps F_δ → 0 as ω² for ω → 0, instead of the O(ω)
    floor that −K_m ε v alone leaves when C is not proportional to the mesh stiffness.

    At a pinion speed Ω₁ the dynamic stiffness is Z = K − ω²M + iω(C + G) and H comes
    from the direct solve (:func:`dynamic_compliance`).  The excitation is unchanged:
    q_k is a pure spin motion, on which G has no term.

    Parameters
    ----------
    system : LinearSystem
        The system (physical or R-scaled coordinates).
    freq_hz : array_like
        Frequencies [Hz], finite and > 0.
    method : str, optional
        Compliance method of :func:`dynamic_compliance`, "modal" or "direct"; default
        "modal" at zero speed, "direct" at speed.
    modal : ModalResult, optional
        Modes of ``system`` (at rest), if already computed.
    pinion_speed : float
        Pinion speed Ω₁ [rad/s] in its drive sense (about −y_f); 0 (default) for the
        paper's non-spinning model.  Needs the system's tooth numbers when not 0.

    Returns
    -------
    FRFResult
        Responses per unit TE [N/m, -, ...] over ``freq_hz``.
    """
    f = _check_freq(freq_hz)
    omega = 2.0 * np.pi * f
    h = dynamic_compliance(system, f, method=method, modal=modal, pinion_speed=pinion_speed)
    v = system.v
    d_m = system.mesh_stiffness + 1j * omega * system.mesh_damping
    qk = kinematic_te_motion(system)
    f_int = (system.stiffness @ qk)[:, None] + 1j * omega[None, :] * (system.damping @ qk)[:, None]
    q = np.einsum("ijf,jf->if", h, f_int)  # Q/ε (elastic part)
    dte = v @ q
    d_b = _element_dynamic_stiffness(system, omega, system.support_stiffness_matrix)
    fb = -np.einsum("ijf,jf->if", d_b, q)
    return FRFResult(
        freq_hz=f,
        mesh_force_per_te=d_m * (1.0 + dte),
        dte_per_te=dte,
        response_per_te=q,
        bearing_force_per_te=fb,
        compliance=h,
        dof_labels=system.dof_labels,
        is_scaled=system.is_scaled,
        mesh_stiffness=system.mesh_stiffness,
        pinion_speed=float(pinion_speed),
    )
