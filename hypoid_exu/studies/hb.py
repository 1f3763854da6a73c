"""Harmonic balance of the standing driveline with a separating mesh: periodic steady states.

The paper's fixed mesh acts through one scalar per flank, the approach c (compression
positive): c_d = −(vᵀq + ε(t)) on the drive flank and, for a one-sided law, c_c =
−(v_cᵀq) − B_n + r_c ε(t) on the coast flank (the mirrored normal, v_c its mesh vector,
r_c = |λ₂,c/λ₂| the coast's share of the TE).  Write the mesh force as the paper's linear
spring-damper minus a correction that is non-zero only while the drive pair is open, and
the coast force as a correction of its own:

    F_d = K_m c_d + C_m ċ_d − F_nl,d,     F_nl,d = K_m c_d + C_m ċ_d − F(c_d, ċ_d)
                                          F_nl,c = −F(c_c, ċ_c)

The linear 14-DOF system of the paper (mesh spring included, preloaded by the load
torque) carries everything except the corrections, which act on the nodes through the
rows' own mesh vectors: the generalised force of row j is −F_nl,j·∂c_j/∂q = −F_nl,j g_j
(g_d = v, g_c = v_c).  With H(Ω) the receptance of the elastic modes, harmonic by
harmonic of the response frequency Ω_b = ω/ν (ν > 1: subharmonics),

    c_j,k = c_j,lin,k + Σ_l h_jl(kΩ_b) F_nl,l,k,      h_jl(Ω) = g_jᵀ H(Ω) g_l

with c_lin the approach of the linear system under the TE and the preload (FRF of
:func:`~hypoid_exu.linear.frf.frequency_response`).  The unknowns are the real Fourier
coefficients of the approach of each row, k = 0 … H; F_nl,k follows by the alternating
frequency–time scheme (the approach and its rate on N samples of a period, the law in
time, the DFT back) and the Jacobian from ∂F_nl/∂c, ∂F_nl/∂ċ sampled in time.  The rigid
mode of the free driveline is not excited: every row's vector is strain-free orthogonal
to it (vᵀφ₀ = v_cᵀφ₀ = 0 for the mean point's λ₁/λ₂), and the mean drive force stays
T_L/|λ₂| whatever the contact does (K_m vᵀK⁺v = 1).

Coefficient layout of a row: [a₀, a₁, b₁, …, a_H, b_H], c(t) = a₀ + Σ a_k cos kΩ_b t +
b_k sin kΩ_b t; complex amplitudes C_k = a_k − i b_k with the e^{iΩt} convention of the
linear module.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import ConvergenceError, DesignError
from ..linear.frf import frequency_response
from ..linear.modal import ModalResult, modal_analysis
from ..linear.system import LinearSystem, build_linear_system
from ..mesh.force_law import MeshForceLaw
from ..mesh.laws import from_design
from ..mesh.mesh_of_design import refuse_cell_mesh
from ..mesh.vectors import MeshPoint, mesh_vectors, mirrored_coast_normal
from .hb_basis import _fourier_basis, law_arrays, samples_for

__all__ = ["HBProblem", "HBSolution", "build_hb_problem", "law_arrays", "solve_hb",
           "DEFAULT_HARMONICS", "samples_for"]

#: harmonics of a first solve, before the convergence rule doubles them
DEFAULT_HARMONICS = 16
#: Newton's tolerance on the residual, relative to the TE amplitude [-]
NEWTON_TOL = 1e-10
NEWTON_MAX_ITER = 40


@dataclass(frozen=True, kw_only=True)
class HBProblem:
    """The condensed HB equations of one design, TE amplitude and preload.

    Parameters
    ----------
    system : LinearSystem
        The paper's linear system (physical coordinates).
    modal : ModalResult
        Its modes.
    law : MeshForceLaw
        The pair's force law.
    rows : tuple of str
        "drive" and, for a one-sided law, "coast".
    vectors : numpy.ndarray
        (n_rows, 14) mesh vectors g_j with ∂c_j/∂q = −g_j [-, m].
    te_factors : numpy.ndarray
        (n_rows,) r_j: c_j contains r_j·ε(t) [-] (−1 drive, |λ₂,c/λ₂| coast).
    offsets : numpy.ndarray
        (n_rows,) constant part of c_j beyond the static deflection [m] (−B_n coast).
    amplitude : float
        TE amplitude A of ε = A sin ωt [m].
    load_torque : float
        Preload on the load [N m].
    static_state : numpy.ndarray
        (14,) static deflection q₀ of the linear system under the preload [m, rad].
    harmonics : int
        H, harmonics 0 … H of the response frequency.
    subharmonic : int
        ν ≥ 1: the response frequency is ω/ν.
    samples : int
        N, time samples per response period of the AFT.
    """

    system: LinearSystem
    modal: ModalResult
    law: MeshForceLaw
    rows: tuple[str, ...]
    vectors: NDArray[np.float64]
    te_factors: NDArray[np.float64]
    offsets: NDArray[np.float64]
    amplitude: float
    load_torque: float
    static_state: NDArray[np.float64]
    harmonics: int
    subharmonic: int = 1
    samples: int = 0
    design_name: str = ""
    _basis: tuple[Any, ...] = field(default=(), repr=False)
    _fine: dict[int, Any] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = self.samples or samples_for(self.harmonics)
        object.__setattr__(self, "samples", n)
        e, de = _fourier_basis(n, self.harmonics)
        w = np.full(2 * self.harmonics + 1, 2.0 / n)
        w[0] = 1.0 / n
        r0 = self.modal.n_rigid
        phi = self.modal.modes[:, r0:]
        p = self.vectors @ phi  # (n_rows, n_el) g_jᵀφ_r
        object.__setattr__(self, "_basis", (e, de, e.T * w[:, None], phi, p,
                                            self.modal.omega[r0:],
                                            self.modal.damping_ratio[r0:]))

    # ---- sizes and layout ------------------------------------------------------------
    @property
    def n_rows(self) -> int:
        """Number of approach rows (1 or 2)."""
        return len(self.rows)

    @property
    def n_coef(self) -> int:
        """Real coefficients per row, 2H + 1."""
        return 2 * self.harmonics + 1

    @property
    def size(self) -> int:
        """Number of unknowns."""
        return self.n_rows * self.n_coef

    def response_omega(self, freq_hz: float) -> float:
        """Ω_b = 2πf/ν [rad/s]."""
        return 2.0 * np.pi * freq_hz / self.subharmonic

    # ---- linear parts ----------------------------------------------------------------
    def receptance(self, omega: Any) -> NDArray[np.complex128]:
        """h_jl(Ω) = g_jᵀH(Ω)g_l, (n_rows, n_rows, n_omega), modal sum over the elastic
        modes (exact for proportional damping; Ω = 0 included) [m/N]."""
        _, _, _, _, p, wr, zr = self._basis
        om = np.asarray(omega, float)[:, None]
        den = wr[None, :] ** 2 - om ** 2 + 2j * zr[None, :] * om * wr[None, :]
        return np.einsum("ir,jr,fr->ijf", p, p, 1.0 / den)

    def linear_coefficients(self, freq_hz: float) -> NDArray[np.float64]:
        """Coefficients of c_lin of every row, (n_rows, 2H+1) [m]: static preload and the
        TE response at harmonic ν."""
        out = np.zeros((self.n_rows, self.n_coef))
        out[:, 0] = -self.vectors @ self.static_state + self.offsets
        s = self.system
        frf = frequency_response(s, [freq_hz], modal=self.modal)
        q = frf.response_per_te[:, 0]  # elastic Q/ε
        eps = -1j * self.amplitude  # A sin ωt = Re(−iA e^{iωt})
        cl = (-(self.vectors @ q) + self.te_factors) * eps
        nu = self.subharmonic
        if nu <= self.harmonics:
            out[:, 2 * nu - 1] = cl.real
            out[:, 2 * nu] = -cl.imag
        return out

    def receptance_matrix(self, freq_hz: float) -> NDArray[np.float64]:
        """The real (size × size) matrix that maps F_nl's coefficients onto c's."""
        nr, nc, hh = self.n_rows, self.n_coef, self.harmonics
        om = self.response_omega(freq_hz) * np.arange(hh + 1)
        h = self.receptance(om)
        m = np.zeros((nr, nc, nr, nc))
        m[:, 0, :, 0] = h[:, :, 0].real
        for k in range(1, hh + 1):
            hr, hi = h[:, :, k].real, h[:, :, k].imag
            a, b = 2 * k - 1, 2 * k
            m[:, a, :, a] = hr
            m[:, a, :, b] = hi
            m[:, b, :, a] = -hi
            m[:, b, :, b] = hr
        return m.reshape(nr * nc, nr * nc)

    # ---- nonlinear part ---------------------------------------------------------------
    def time_series(self, x: NDArray[np.float64], freq_hz: float
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(c, ċ) of every row on the N samples of a period, each (n_rows, N)."""
        e, de, *_ = self._basis
        xr = np.asarray(x, float).reshape(self.n_rows, self.n_coef)
        return xr @ e.T, self.response_omega(freq_hz) * (xr @ de.T)

    def fine_series(self, x: NDArray[np.float64], freq_hz: float, refine: int
                    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(c, ċ) of every row on ``refine``·N samples of a period."""
        basis = self._fine.get(refine)
        if basis is None:
            basis = self._fine[refine] = _fourier_basis(refine * self.samples,
                                                        self.harmonics)
        e, de = basis
        xr = np.asarray(x, float).reshape(self.n_rows, self.n_coef)
        return xr @ e.T, self.response_omega(freq_hz) * (xr @ de.T)

    def row_forces(self, c: NDArray[np.float64], cd: NDArray[np.float64]
                   ) -> tuple[NDArray[np.float64], ...]:
        """Contact force of each row and its tangents, (F, ∂F/∂c, ∂F/∂ċ) each (n_rows, N)."""
        parts = [law_arrays(self.law, c[j], cd[j]) for j in range(self.n_rows)]
        return tuple(np.array([p[i] for p in parts]) for i in range(3))

    def correction(self, x: NDArray[np.float64], freq_hz: float, *, jacobian: bool = True
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """Coefficients of F_nl (size,) and their Jacobian ∂F_nl/∂x (size × size)."""
        e, de, proj, *_ = self._basis
        c, cd = self.time_series(x, freq_hz)
        f, kt, dt = self.row_forces(c, cd)
        km, cm = self.system.mesh_stiffness, self.system.mesh_damping
        lin = np.zeros((self.n_rows, 1))
        lin[0] = 1.0  # the linear system carries K_m c + C_m ċ of the drive row only
        fnl = lin * (km * c + cm * cd) - f
        coef = (fnl @ proj.T).ravel()
        if not jacobian:
            return coef, None
        knl, dnl = lin * km - kt, lin * cm - dt
        ob = self.response_omega(freq_hz)
        nc = self.n_coef
        jac = np.zeros((self.size, self.size))
        for j in range(self.n_rows):
            blk = proj @ (knl[j][:, None] * e + ob * dnl[j][:, None] * de)
            jac[j * nc:(j + 1) * nc, j * nc:(j + 1) * nc] = blk
        return coef, jac

    def residual(self, x: NDArray[np.float64], freq_hz: float, *, jacobian: bool = True
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """R(x) = x − x_lin − 𝐡·F_nl(x) [m] and ∂R/∂x."""
        hm = self.receptance_matrix(freq_hz)
        fnl, jf = self.correction(x, freq_hz, jacobian=jacobian)
        r = x - self.linear_coefficients(freq_hz).ravel() - hm @ fnl
        return r, (None if jf is None else np.eye(self.size) - hm @ jf)

    def with_harmonics(self, harmonics: int) -> HBProblem:
        """The same problem with H harmonics (N from :func:`samples_for`)."""
        return HBProblem(system=self.system, modal=self.modal, law=self.law, rows=self.rows,
                         vectors=self.vectors, te_factors=self.te_factors,
                         offsets=self.offsets, amplitude=self.amplitude,
                         load_torque=self.load_torque, static_state=self.static_state,
                         harmonics=harmonics, subharmonic=self.subharmonic,
                         design_name=self.design_name)

    def resample(self, x: NDArray[np.float64], harmonics: int) -> NDArray[np.float64]:
        """Coefficients ``x`` of this problem truncated or zero-padded to ``harmonics``."""
        xr = np.asarray(x, float).reshape(self.n_rows, self.n_coef)
        out = np.zeros((self.n_rows, 2 * harmonics + 1))
        n = min(self.n_coef, out.shape[1])
        out[:, :n] = xr[:, :n]
        return out.ravel()

    def solution(self, x: NDArray[np.float64], freq_hz: float, *, n_iter: int = 0,
                 residual: float = 0.0) -> HBSolution:
        """The :class:`HBSolution` of coefficients ``x`` at ``freq_hz``."""
        c, cd = self.time_series(x, freq_hz)
        f, _, _ = self.row_forces(c, cd)
        if self.law.two_sided:
            net = f[0]
            loss = 0.0
            tension = float(np.mean(net < 0.0))  # the linear mesh pulls the teeth together
        else:
            sign = np.array([1.0 if r == "drive" else -1.0 for r in self.rows])
            net = sign @ f
            loss = float(np.mean(~(c > 0.0).any(axis=0)))
            tension = 0.0
        spec = np.fft.rfft(net) / net.size
        nu = self.subharmonic
        harm = tuple(float(2.0 * abs(spec[k * nu])) if k * nu < spec.size else 0.0
                     for k in (1, 2, 3))
        coast = float(np.mean(c[1] > 0.0)) if self.n_rows > 1 else 0.0
        return HBSolution(freq_hz=float(freq_hz), coefficients=np.asarray(x, float).copy(),
                          mean_force=float(net.mean()), rms_ac=float(net.std()),
                          harmonics=harm, contact_loss_fraction=loss,
                          coast_contact_fraction=coast, min_approach=float(c[0].min()),
                          max_coast_approach=float(c[1].max()) if self.n_rows > 1 else -math.inf,
                          harmonics_used=self.harmonics, subharmonic=nu, n_iter=n_iter,
                          residual=residual, tension_fraction=tension)

    def state_harmonics(self, x: NDArray[np.float64], freq_hz: float
                        ) -> NDArray[np.complex128]:
        """Complex amplitudes of the 14 coordinates, (14, H+1), q(t) = Re Σ Q_k e^{ikΩ_b t}
        (k = 0 the static part; the rigid mode's position is left at zero)."""
        _, _, _, phi, p, wr, zr = self._basis
        fnl, _ = self.correction(x, freq_hz, jacobian=False)
        fr = fnl.reshape(self.n_rows, self.n_coef)
        fc = np.concatenate([fr[:, :1], fr[:, 1::2] - 1j * fr[:, 2::2]], axis=1)
        om = self.response_omega(freq_hz) * np.arange(self.harmonics + 1)
        den = wr[None, :] ** 2 - om[:, None] ** 2 + 2j * zr[None, :] * om[:, None] * wr[None, :]
        modal_force = -(p.T @ fc)  # (n_el, H+1): generalised force −Σ_j F_nl,j g_j
        q = phi @ (modal_force / den.T)
        q[:, 0] += self.static_state
        nu = self.subharmonic
        if nu <= self.harmonics:
            frf = frequency_response(self.system, [freq_hz], modal=self.modal)
            q[:, nu] += frf.response_per_te[:, 0] * (-1j * self.amplitude)
        return q


@dataclass(frozen=True, kw_only=True)
class HBSolution:
    """One periodic steady state.

    Parameters
    ----------
    freq_hz : float
        TE frequency [Hz].
    coefficients : numpy.ndarray
        The approach coefficients of every row (:class:`HBProblem` layout) [m].
    mean_force, rms_ac : float
        Mean and AC RMS of the net normal tooth force [N].
    harmonics : tuple of float
        Its amplitudes at 1, 2, 3 times the TE frequency [N].
    contact_loss_fraction, coast_contact_fraction : float
        Share of the period with no flank in contact, and with the coast flank in contact.
    min_approach : float
        Smallest drive approach over the period [m] (< 0: the teeth separate).
    max_coast_approach : float
        Largest coast approach [m] (> 0: the coast flank is hit).
    harmonics_used : int
        H.
    subharmonic : int
        ν.
    n_iter : int
        Newton iterations.
    residual : float
        Final residual norm relative to the TE amplitude [-].
    """

    freq_hz: float
    coefficients: NDArray[np.float64]
    mean_force: float
    rms_ac: float
    harmonics: tuple[float, ...]
    contact_loss_fraction: float
    coast_contact_fraction: float
    min_approach: float
    max_coast_approach: float
    harmonics_used: int
    subharmonic: int
    n_iter: int = 0
    residual: float = 0.0
    #: share of the period with the mesh force below zero: a two-sided (linear) mesh that
    #: carries tension, which real teeth cannot (0 for the contact law)
    tension_fraction: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON form (N, µm)."""
        return {"freq_hz": self.freq_hz, "mesh_force_mean_N": self.mean_force,
                "mesh_force_rms_ac_N": self.rms_ac,
                "mesh_force_harmonics_N": list(self.harmonics),
                "contact_loss_fraction": self.contact_loss_fraction,
                "coast_contact_fraction": self.coast_contact_fraction,
                "min_approach_um": self.min_approach * 1e6,
                "tension_fraction": self.tension_fraction,
                "harmonics_used": self.harmonics_used, "subharmonic": self.subharmonic}


def build_hb_problem(design: GearSetDesign, *, amplitude: float, load_torque: float,
                     harmonics: int = DEFAULT_HARMONICS, subharmonic: int = 1,
                     samples: int = 0, law: MeshForceLaw | None = None,
                     system: LinearSystem | None = None) -> HBProblem:
    """The HB problem of the standing driveline under ε = A sin ωt and a load torque.

    Parameters
    ----------
    design : GearSetDesign
        The design (stiffness-proportional damping; ``[mesh] law`` and ``backlash_um``).
    amplitude : float
        TE amplitude A [m] > 0.
    load_torque : float
        Preload on the load [N m] >= 0 (drive flank).
    harmonics : int
        H >= 1.
    subharmonic : int
        ν >= 1: solutions of period ν/f.
    samples : int
        N per response period (0: :func:`samples_for`); at least 4H.
    law : MeshForceLaw, optional
        Overrides the design's law (e.g. without smoothing).
    system : LinearSystem, optional
        The linear system of ``design``, if already built.

    Returns
    -------
    HBProblem
    """
    for name, val in (("harmonics", harmonics), ("subharmonic", subharmonic)):
        if isinstance(val, bool) or not isinstance(val, int) or val < 1:
            raise DesignError(f"harmonic balance: {name}={val!r}, expected a whole number >= 1")
    if isinstance(samples, bool) or not isinstance(samples, int) or (
            samples and samples < 4 * harmonics):
        raise DesignError(f"harmonic balance: samples={samples!r}, expected 0 (automatic) or"
                          f" a whole number >= 4·H = {4 * harmonics}")
    if not (isinstance(amplitude, (int, float)) and math.isfinite(amplitude) and amplitude > 0):
        raise DesignError(f"TE amplitude = {amplitude!r}: expected a finite number > 0 [m]")
    if isinstance(load_torque, bool) or not isinstance(load_torque, (int, float)) or not (
            math.isfinite(load_torque) and load_torque >= 0.0):
        raise DesignError(f"load torque = {load_torque!r}: expected a finite number >= 0"
                          " [N m] (the drive flank)")
    refuse_cell_mesh(design)  # the rows are single-point meshes, like the time domain's
    law = from_design(design) if law is None else law
    sys_ = build_linear_system(design) if system is None else system
    modal = modal_analysis(sys_)
    mv = sys_.mesh
    rows, vecs, te, off = ["drive"], [sys_.v], [-1.0], [0.0]
    if not law.two_sided:
        p, n = mv.mesh_point.position, mv.mesh_point.normal
        nc = mirrored_coast_normal(p, n, design.offset)
        mvc = mesh_vectors(design, MeshPoint.from_values(p, nc))
        rows.append("coast")
        vecs.append(mvc.v)
        te.append(abs(mvc.lever_arm2 / mv.lever_arm2))
        off.append(-design.mesh.backlash)
    q0 = _static_state(sys_, modal, float(load_torque))
    return HBProblem(system=sys_, modal=modal, law=law, rows=tuple(rows),
                     vectors=np.array(vecs), te_factors=np.array(te), offsets=np.array(off),
                     amplitude=float(amplitude), load_torque=float(load_torque),
                     static_state=q0, harmonics=harmonics, subharmonic=subharmonic,
                     samples=samples, design_name=design.name)


def _static_state(system: LinearSystem, modal: ModalResult, load_torque: float
                  ) -> NDArray[np.float64]:
    """Static deflection of the linear system under the balanced engine and load torques:
    the torque pair on w_E, w_o orthogonal to the rigid mode, scaled so that the mesh
    carries T_L/|λ₂| in compression."""
    r0 = modal.n_rigid
    phi = modal.modes[:, r0:]
    pair = np.zeros(system.n_dof)
    rigid = modal.modes[:, 0]
    pair[0], pair[7] = rigid[7], -rigid[0]  # φ₀ᵀ f = 0
    q = phi @ ((phi.T @ pair) / modal.omega[r0:] ** 2)
    c = -float(system.v @ q)
    if load_torque == 0.0 or c == 0.0:
        return np.zeros(system.n_dof)
    force = load_torque / abs(system.mesh.lever_arm2)
    return q * (force / system.mesh_stiffness) / c


def solve_hb(problem: HBProblem, freq_hz: float, *, start: NDArray[np.float64] | None = None,
             tol: float = NEWTON_TOL, max_iter: int = NEWTON_MAX_ITER,
             raise_on_failure: bool = True) -> HBSolution | None:
    """The periodic state at ``freq_hz`` by Newton from ``start`` (default: the linear
    solution), with a backtracking line search on the residual norm.

    Returns None on failure with ``raise_on_failure`` False; else raises
    :class:`~hypoid_exu.errors.ConvergenceError` naming the frequency.
    """
    if not (math.isfinite(freq_hz) and freq_hz > 0.0):
        raise DesignError(f"TE frequency = {freq_hz!r}: expected a finite number > 0 [Hz]")
    x = problem.linear_coefficients(freq_hz).ravel() if start is None else np.array(start, float)
    scale = problem.amplitude
    r, j = problem.residual(x, freq_hz)
    norm = float(np.linalg.norm(r)) / scale
    for it in range(1, max_iter + 1):
        assert j is not None
        try:
            dx = np.linalg.solve(j, -r)
        except np.linalg.LinAlgError:
            break
        step = 1.0
        while step > 1e-4:
            xn = x + step * dx
            rn, jn = problem.residual(xn, freq_hz)
            nn = float(np.linalg.norm(rn)) / scale
            if nn < norm or nn < tol:
                break
            step *= 0.5
        else:
            break
        x, r, j, norm = xn, rn, jn, nn
        if norm < tol:
            return problem.solution(x, freq_hz, n_iter=it, residual=norm)
    if raise_on_failure:
        raise ConvergenceError(f"harmonic balance at {freq_hz:g} Hz: Newton did not converge"
                               f" (residual {norm:.3g} of the TE amplitude)")
    return None
