"""Harmonic balance of the spinning driveline at a held pinion speed: mesh-order spectra.

At a pinion speed Ω held constant, the spinning mesh (:class:`~hypoid_exu.mesh.
SpinningMeshKernel` on the design's tooth-pair table) is periodic in the mesh period
T_m = 2π/(N₁Ω): pair j at roll φ₁ is pair 0 at φ₁ − j·p₁.  The rigid spin is prescribed,
the rest is periodic (ν·T_m with the subharmonic option ν):

    q(t) = Ω t u + x(t),   x(t + ν T_m) = x(t)

on the 14 coordinates of the Exudyn model (engine, pinion node, load, gear node), u the
rigid spin per unit pinion speed (gear and load at N₁/N₂).  The equations are those the
time integration solves, linearised in the small coordinates about the spinning state:

    M ẍ + (C + G(Ω)) ẋ + K x = f_mesh(q, q̇) + f_ext + ΔT_E e_E

with M, K, C = βK of the bearings, shafts and bodies and G the gyroscopic terms from
Exudyn's own linearisation of the built model (the mesh's tangent taken out), f_mesh the
kernel's generalised force (exact in the spins, first order in the small coordinates),
f_ext the balanced engine and load torques, and ΔT_E the engine torque that holds the
speed: the speed governor's mean correction (it averages the speed over whole mesh
periods, so no mesh order reaches it).  The mean of the pinion spin's deviation is set
to zero (the phase of the periodic state), which makes the rigid mode's mean equation
the one that determines ΔT_E.

The unknowns are the real Fourier coefficients of x, k = 0 … H of the response frequency
N₁Ω/ν (mesh order k/ν).  The mesh force follows by the alternating frequency-time scheme:
x and ẋ on N samples of a period, the kernel at every sample, the DFT back; the Jacobian
is the same transform of the kernel's tangent (∂f/∂q, ∂f/∂q̇ sampled in time; it leaves
out the kernel's small geometric term, so Newton converges linearly at about 1e-4 per
iteration); its LU factors are kept while each iteration cuts the residual tenfold.
Coefficient layout: X[l, i], l = 0 (mean), 2k − 1 (cos kω_b t), 2k (sin).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import ConvergenceError, DesignError
from ..mbs import OperatingPoint, build_model, linearize
from ..mesh import DesignMesh, SpinningMeshKernel, design_mesh
from ..mesh.kernel import EDGE_RELIEF_ROLL
from ..mesh.mesh_of_design import tooth_numbers
from ..post.orders import order_spectrum
from .hb import _fourier_basis
from .prechecks import check_run

__all__ = ["SpinningHBSystem", "SpinningHBPoint", "spinning_hb_system", "solve_spinning_hb",
           "default_harmonics", "ORDERS"]

#: node coordinates of the 14 model coordinates (the mesh acts on these 12)
_NODES = np.r_[1:7, 8:14]
_BLOCKS = (slice(1, 7), slice(8, 14))
_ENGINE, _PINION_SPIN = 0, 6  # model indices: engine rotation, pinion node's spin angle
#: mesh orders of the reported amplitudes (those of ``simulate --speed-rpm``)
ORDERS = (1, 2, 3)
SPECTRUM_ORDERS = 12
#: Newton's tolerance on the residual, relative to the mean mesh force T_L/|λ₂| [-]
NEWTON_TOL = 1e-9
NEWTON_MAX_ITER = 60
#: the Jacobian's factors are kept while each iteration cuts the residual below this share
_REUSE = 0.1
#: the harmonics reach this multiple of the highest elastic natural frequency
_COVER = 1.6
_MIN_HARMONICS = 12
#: samples of the force per mesh order of the outputs (the fine evaluation)
_OUTPUT_REFINE = 4


@dataclass(frozen=True, kw_only=True)
class SpinningHBSystem:
    """The spinning driveline's equations in the Exudyn model's 14 coordinates.

    Parameters
    ----------
    design_name : str
        The design.
    mass, stiffness, damping : numpy.ndarray
        (14, 14) M, K, C of bodies, bearings and shafts without the mesh [kg, N/m, N s/m
        and the rotational units].
    gyroscopic : numpy.ndarray
        (14, 14) G per unit pinion speed [N m s²/rad²]: G(Ω) = Ω·gyroscopic.
    kernel : SpinningMeshKernel
        The mesh of the time-domain model (same table, law, node maps).
    rigid : numpy.ndarray
        (14,) u: model-coordinate rates of the rigid spin per unit pinion speed [-].
    external : numpy.ndarray
        (14,) f_ext: the balanced engine and load torques [N m].
    static_state : numpy.ndarray
        (14,) the quasi-static loaded state [m, rad] (the first guess).
    pinion_teeth, gear_teeth : int
        N₁, N₂.
    load_torque : float
        T_L [N m].
    force_scale : float
        T_L/|λ₂,ref|, the mean mesh force [N] (Newton's residual scale).
    mesh : DesignMesh
        Table and law.
    natural_frequencies_hz : numpy.ndarray
        Undamped natural frequencies of the linearised model [Hz] (for the harmonics).
    """

    design_name: str
    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    gyroscopic: NDArray[np.float64]
    kernel: SpinningMeshKernel = field(repr=False)
    rigid: NDArray[np.float64]
    external: NDArray[np.float64]
    static_state: NDArray[np.float64]
    pinion_teeth: int
    gear_teeth: int
    load_torque: float
    force_scale: float
    mesh: DesignMesh = field(repr=False)
    natural_frequencies_hz: NDArray[np.float64]


def spinning_hb_system(design: GearSetDesign, *, load_torque: float | None = None,
                       mesh: DesignMesh | None = None) -> SpinningHBSystem:
    """The equations of :func:`~hypoid_exu.studies.spinning.run_spinning`'s model.

    The Exudyn model is built as the spinning run builds it (same mesh table, law,
    backlash, torques, quasi-static state) and linearised at rest and at a reference
    speed; the mesh kernel's own tangent is taken out of both, the difference of the
    damping matrices is the gyroscopic part (linear in the speed).
    """
    torque = design.load.mean_torque if load_torque is None else load_torque
    if isinstance(torque, bool) or not isinstance(torque, (int, float)) or not math.isfinite(
            torque):
        raise DesignError(f"load_torque={torque!r}: expected a finite number [N m]")
    check_run(design, load_torque=torque)
    n1, n2 = tooth_numbers(design, None, None)
    dm = mesh if mesh is not None else design_mesh(design, pinion_teeth=n1, gear_teeth=n2,
                                                  load_torque=torque)
    omega_ref = 100.0  # [rad/s] any speed: the gyroscopic terms are linear in it
    model = build_model(design, kinematics="spinning", mesh=dm,
                        operating=OperatingPoint(pinion_speed=omega_ref, load_torque=torque))
    kernel = model.kernel
    assert isinstance(kernel, SpinningMeshKernel)
    q0, v0 = model.initial_state
    t = model.handles.paper_from_model  # q_paper = T q_model: A_model = Tᵀ A_paper T
    rest, spin = linearize(model), linearize(model, at_speed=True)
    k0, d0 = kernel.tangent([0.0] * 12, [0.0] * 12, 0.0)
    k1, d1 = kernel.tangent(q0[_NODES].tolist(), v0[_NODES].tolist(), 0.0)

    def structure(a: NDArray[np.float64], mesh_part: NDArray[np.float64]
                  ) -> NDArray[np.float64]:
        out = t.T @ a @ t
        out[np.ix_(_NODES, _NODES)] -= mesh_part
        return out

    stiffness = structure(rest.stiffness, k0)
    damping = structure(rest.damping, d0)
    gyro = (structure(spin.damping, d1) - damping) / omega_ref
    external = np.zeros(14)
    external[[0, 7]] = model.handles.model_torques
    lam = abs(kernel.reference_lever_arm2)
    return SpinningHBSystem(
        design_name=design.name, mass=t.T @ rest.mass @ t, stiffness=stiffness,
        damping=damping, gyroscopic=gyro, kernel=kernel, rigid=v0 / omega_ref,
        external=external, static_state=q0.copy(), pinion_teeth=n1, gear_teeth=n2,
        load_torque=float(torque), force_scale=max(abs(torque) / lam, 1.0), mesh=dm,
        natural_frequencies_hz=rest.frequencies_hz)


def default_harmonics(system: SpinningHBSystem, speed_rpm: float, subharmonic: int = 1) -> int:
    """H that reaches :data:`_COVER` times the highest natural frequency, at least
    :data:`_MIN_HARMONICS` mesh orders' worth."""
    f_m = system.pinion_teeth * speed_rpm / 60.0 / subharmonic
    top = float(np.max(system.natural_frequencies_hz))
    return max(_MIN_HARMONICS * subharmonic, math.ceil(_COVER * top / f_m))


def _samples(system: SpinningHBSystem, harmonics: int, subharmonic: int) -> int:
    """AFT samples per period: the power of two >= 8·H and >= 512 per mesh period (the
    TCA's TE envelope has kinks at the transfer points: with 256 the orders 1-3 move by
    0.1 %, with 512 by 1e-4 against 1024, TCA preset at 2000 rpm); where pairs engage at
    a flank edge (the contact law on a table with edges) also >= 8 per edge-relief roll,
    within which such a pair takes its load (1024 per period for ten teeth: orders 1-3
    within 0.2 % of 2048 samples)."""
    n = max(8 * harmonics, 512 * subharmonic)
    table = system.mesh.table
    if not system.mesh.law.two_sided and not table.drive.periodic:
        n = max(n, math.ceil(8 * subharmonic * table.pitch / EDGE_RELIEF_ROLL))
    return 1 << math.ceil(math.log2(n))


@dataclass(frozen=True, kw_only=True)
class SpinningHBPoint:
    """One periodic steady state of the spinning driveline.

    Parameters
    ----------
    speed_rpm : float
        Held pinion speed [rpm].
    mesh_frequency_hz : float
        N₁Ω/2π [Hz].
    coefficients : numpy.ndarray
        (2H + 1, 14) Fourier coefficients of x [m, rad] (module layout; the pinion spin's
        mean is zero).
    governor_torque : float
        ΔT_E, the engine torque beyond the balanced one that holds the speed, drive sense
        [N m] (times Ω: the power the driveline dissipates).
    tooth_force_mean, mesh_force_rms_ac : float
        Mean and AC RMS of the net normal tooth force [N].
    mesh_force_order_amplitudes : tuple of float
        Amplitudes at mesh orders 1, 2, 3 [N].
    mesh_force_orders : tuple of float
        Amplitudes at mesh orders 1 … 12 (those the harmonics reach) [N]; these and the
        orders 1-3 by order tracking over the pinion roll, as ``simulate --speed-rpm``.
    mesh_force_time_harmonics : tuple of float
        The same orders as harmonics in time of the held speed [N] (they differ from
        the tracked ones by the pinion's torsional vibration, which warps its roll).
    contact_loss_fraction, coast_contact_fraction : float
        Share of the period with no flank / a coast flank in contact [-].
    pairs_in_contact_mean : float
        Mean number of pairs in contact [-].
    harmonics_used, subharmonic, samples : int
        H, ν and the AFT's samples per period.
    n_iter : int
        Newton iterations.
    residual : float
        Final residual, max |R| over the mean mesh force [-].
    wall_s : float
        Solver wall time [s].
    """

    speed_rpm: float
    mesh_frequency_hz: float
    coefficients: NDArray[np.float64] = field(repr=False)
    governor_torque: float
    tooth_force_mean: float
    mesh_force_rms_ac: float
    mesh_force_order_amplitudes: tuple[float, ...]
    mesh_force_orders: tuple[float, ...]
    mesh_force_time_harmonics: tuple[float, ...]
    contact_loss_fraction: float
    coast_contact_fraction: float
    pairs_in_contact_mean: float
    harmonics_used: int
    subharmonic: int
    samples: int
    n_iter: int
    residual: float
    wall_s: float

    def to_dict(self) -> dict[str, Any]:
        """JSON form (N, N m, rpm, Hz)."""
        return {"pinion_speed_rpm": self.speed_rpm, "mesh_frequency_hz": self.mesh_frequency_hz,
                "mesh_force_mean_N": self.tooth_force_mean,
                "mesh_force_rms_ac_N": self.mesh_force_rms_ac,
                "mesh_force_order_amplitudes_N": list(self.mesh_force_order_amplitudes),
                "mesh_force_orders_N": list(self.mesh_force_orders),
                "mesh_force_time_harmonics_N": list(self.mesh_force_time_harmonics),
                "governor_torque_Nm": self.governor_torque,
                "contact_loss_fraction": self.contact_loss_fraction,
                "coast_contact_fraction": self.coast_contact_fraction,
                "pairs_in_contact_mean": self.pairs_in_contact_mean,
                "harmonics_used": self.harmonics_used, "subharmonic": self.subharmonic,
                "samples": self.samples, "n_iter": self.n_iter, "residual": self.residual,
                "wall_s": self.wall_s}


class _AFT:
    """The sampled period of one speed, harmonics and samples: states, forces, Jacobian."""

    def __init__(self, system: SpinningHBSystem, omega: float, harmonics: int,
                 subharmonic: int, samples: int) -> None:
        self.sys, self.omega, self.h, self.nu, self.n = (system, omega, harmonics,
                                                         subharmonic, samples)
        self.w_b = system.pinion_teeth * omega / subharmonic  # response frequency [rad/s]
        self.period = 2.0 * math.pi / self.w_b
        self.t = self.period * np.arange(samples) / samples
        e, de = _fourier_basis(samples, harmonics)
        self.e, self.ed = e, de * self.w_b  # x(t_n) = E X, ẋ(t_n) = E_d X
        w = np.full(2 * harmonics + 1, 2.0 / samples)
        w[0] = 1.0 / samples
        self.p = e.T * w[:, None]  # F = P f(t_n)
        # the Jacobian from every stride-th sample: the tangent's harmonics up to 2H need
        # no more than 8H of them (a Newton direction, the residual stays exact)
        self.stride = max(1, samples // max(256, 1 << math.ceil(math.log2(8 * harmonics))))
        while samples % self.stride:
            self.stride -= 1
        self.pj = e[::self.stride].T * (w[:, None] * self.stride)
        self.linear = self._linear_operator()

    def _linear_operator(self) -> NDArray[np.float64]:
        s, nl = self.sys, 2 * self.h + 1
        c = s.damping + self.omega * s.gyroscopic
        op = np.zeros((nl, 14, nl, 14))
        op[0, :, 0, :] = s.stiffness
        for k in range(1, self.h + 1):
            wk = k * self.w_b
            dyn = s.stiffness - wk * wk * s.mass
            a, b = 2 * k - 1, 2 * k
            op[a, :, a, :], op[a, :, b, :] = dyn, wk * c
            op[b, :, b, :], op[b, :, a, :] = dyn, -wk * c
        return op.reshape(nl * 14, nl * 14)

    def states(self, x: NDArray[np.float64], e: NDArray[np.float64], ed: NDArray[np.float64],
               t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(q, q̇) (n, 14) at the times ``t`` from the coefficients ``x`` (2H + 1, 14)."""
        u = self.sys.rigid * self.omega
        return t[:, None] * u[None, :] + e @ x, u[None, :] + ed @ x

    def residual(self, x: NDArray[np.float64], torque: float, jacobian: bool
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """R (flat, (2H + 1)·14) and, if asked, dR/dX (the pinion spin's mean replaced by
        ΔT_E)."""
        q, qd = self.states(x, self.e, self.ed, self.t)
        kernel = self.sys.kernel
        f = np.zeros((self.n, 14))
        nj = len(range(0, self.n, self.stride))
        if jacobian:
            kt = np.empty((nj, 12, 12))
            dt = np.empty((nj, 12, 12))
        for i in range(self.n):
            qi, qdi, ti = q[i, _NODES].tolist(), qd[i, _NODES].tolist(), float(self.t[i])
            f[i, _NODES] = kernel.generalized_force(qi, qdi, ti)
            if jacobian and i % self.stride == 0:
                kt[i // self.stride], dt[i // self.stride] = kernel.tangent(qi, qdi, ti)
        fc = self.p @ f
        fc[0] += self.sys.external  # M ẍ + C ẋ + K x = f_mesh + f_ext + ΔT_E e_E
        fc[0, _ENGINE] += torque
        r = (self.linear @ x.ravel()) - fc.ravel()
        if not jacobian:
            return r, None
        nl = 2 * self.h + 1
        # d f(t_n)/dX = −K_t(t_n) E[n] − D_t(t_n) E_d[n]  (the kernel's f = −Σ F ∇c)
        e, ed = self.e[::self.stride], self.ed[::self.stride]
        w = kt[:, :, :, None] * e[:, None, None, :] + dt[:, :, :, None] * ed[:, None, None, :]
        dfc = (self.pj @ w.reshape(nj, -1)).reshape(nl, 12, 12, nl)
        blocks = self.linear.reshape(nl, 14, nl, 14).copy()
        dfc = dfc.transpose(0, 1, 3, 2)  # (k, a, l, b)
        for ia, sa in enumerate(_BLOCKS):  # the two nodes' contiguous coordinate ranges
            for ib, sb in enumerate(_BLOCKS):
                blocks[:, sa, :, sb] += dfc[:, 6 * ia:6 * ia + 6, :, 6 * ib:6 * ib + 6]
        jac = blocks.reshape(nl * 14, nl * 14)
        jac[:, _PINION_SPIN] = 0.0  # the unknown in this slot is ΔT_E, not the spin's mean
        jac[_ENGINE, _PINION_SPIN] = -1.0
        return r, jac


def _unpack(y: NDArray[np.float64], nl: int) -> tuple[NDArray[np.float64], float]:
    x = y.reshape(nl, 14).copy()
    torque = float(x[0, _PINION_SPIN])
    x[0, _PINION_SPIN] = 0.0
    return x, torque


def solve_spinning_hb(system: SpinningHBSystem, speed_rpm: float, *,
                      harmonics: int | None = None, subharmonic: int = 1,
                      start: SpinningHBPoint | None = None,
                      samples: int | None = None) -> SpinningHBPoint:
    """The periodic steady state at the held pinion speed ``speed_rpm``.

    Parameters
    ----------
    system : SpinningHBSystem
        From :func:`spinning_hb_system`.
    speed_rpm : float
        Pinion speed [rpm] > 0.
    harmonics : int, optional
        H >= 1 (default :func:`default_harmonics`).
    subharmonic : int
        ν >= 1: the response repeats every ν mesh periods (mesh orders k/ν).
    start : SpinningHBPoint, optional
        First guess (e.g. the previous speed of a sweep, same H and ν); default the
        quasi-static loaded state.
    samples : int, optional
        AFT samples per period (default: 8·H, 512 per mesh period, 8 per edge-relief roll
        where pairs engage at flank edges; the power of two above).

    Raises
    ------
    DesignError
        Invalid speed, H or ν.
    ConvergenceError
        Newton does not converge; the message names the speed.
    """
    if isinstance(speed_rpm, bool) or not isinstance(speed_rpm, (int, float)) or not (
            math.isfinite(speed_rpm) and speed_rpm > 0.0):
        raise DesignError(f"speed_rpm={speed_rpm!r}: expected a finite pinion speed > 0 [rpm]")
    for name, val in (("harmonics", harmonics), ("subharmonic", subharmonic)):
        if val is not None and (isinstance(val, bool) or not isinstance(val, int) or val < 1):
            raise DesignError(f"{name}={val!r}: expected a whole number >= 1")
    h = default_harmonics(system, speed_rpm, subharmonic) if harmonics is None else harmonics
    n = _samples(system, h, subharmonic) if samples is None else samples
    if n < 4 * h:
        raise DesignError(f"samples={n!r}: expected at least 4·H = {4 * h}")
    omega = speed_rpm * math.pi / 30.0
    aft = _AFT(system, omega, h, subharmonic, n)
    nl = 2 * h + 1
    guess = np.zeros((nl, 14))
    if start is not None and start.subharmonic == subharmonic:
        m = min(start.coefficients.shape[0], nl)
        guess[:m] = start.coefficients[:m]
        guess[0, _PINION_SPIN] = start.governor_torque * math.copysign(
            1.0, system.rigid[_ENGINE])
    else:
        guess[0] = system.static_state
        guess[0, _PINION_SPIN] = 0.0
    y = guess.ravel()
    t0 = time.perf_counter()
    scale = system.force_scale
    r, jac = aft.residual(*_unpack(y, nl), jacobian=True)
    norm = float(np.linalg.norm(r))
    n_iter = 0
    lu = None
    while float(np.max(np.abs(r))) > NEWTON_TOL * scale:
        if n_iter >= NEWTON_MAX_ITER:
            raise ConvergenceError(
                f"spinning harmonic balance at {speed_rpm:g} rpm: Newton did not converge in"
                f" {NEWTON_MAX_ITER} iterations (residual {np.max(np.abs(r)) / scale:.3g} of"
                f" the mean mesh force, H = {h})")
        if lu is None:
            assert jac is not None
            lu = scipy.linalg.lu_factor(jac, check_finite=False)
        dy = scipy.linalg.lu_solve(lu, -r, check_finite=False)
        step = 1.0
        for _ in range(20):  # backtracking: a pair entering contact kinks the residual
            trial = y + step * dy
            r_t, _ = aft.residual(*_unpack(trial, nl), jacobian=False)
            if float(np.linalg.norm(r_t)) < norm or step < 1e-3:
                break
            step *= 0.5
        y, n_iter = trial, n_iter + 1
        slow = float(np.linalg.norm(r_t)) > _REUSE * norm
        r, norm = r_t, float(np.linalg.norm(r_t))
        if not math.isfinite(norm):
            raise ConvergenceError(f"spinning harmonic balance at {speed_rpm:g} rpm: the"
                                   " residual is not finite")
        if slow:  # the tangent has moved on: a new Jacobian at the new state
            r, jac = aft.residual(*_unpack(y, nl), jacobian=True)
            lu = None
    x, torque = _unpack(y, nl)
    torque *= math.copysign(1.0, system.rigid[_ENGINE])  # model sign -> drive sense
    return _outputs(aft, x, torque, speed_rpm=float(speed_rpm), n_iter=n_iter,
                    residual=float(np.max(np.abs(r))) / scale,
                    wall_s=time.perf_counter() - t0)


def _outputs(aft: _AFT, x: NDArray[np.float64], torque: float, *, speed_rpm: float,
             n_iter: int, residual: float, wall_s: float) -> SpinningHBPoint:
    """Force statistics of the periodic state on a finer grid of two periods.

    The mesh orders are tracked over the pinion roll as the time-domain runs track them
    (:func:`~hypoid_exu.post.orders.order_spectrum`): the pinion's own torsional
    vibration warps the roll against time, and where a pair takes its load at an edge
    within a fraction of a degree that moves the orders (TCA preset, contact law,
    2000 rpm: order 3 is 415 N over time and 284 N over the roll); the harmonics in time
    are kept as well.
    """
    nf = _OUTPUT_REFINE * aft.n
    e, de = _fourier_basis(nf, aft.h)
    t = aft.period * np.arange(2 * nf) / nf
    e, de = np.vstack([e, e]), np.vstack([de, de])
    q, qd = aft.states(x, e, de * aft.w_b, t)
    kernel = aft.sys.kernel
    rows = kernel.states(q[:nf, _NODES].T, qd[:nf, _NODES].T, t[:nf])
    force = rows.total_force()
    amp = np.abs(np.fft.rfft(force)) * 2.0 / nf
    roll = np.array([kernel.rolls(qi)[0] for qi in q[:, _NODES]])
    nu = aft.nu
    spec = order_spectrum(roll, np.concatenate([force, force]), period=kernel.pitch)
    top = min(SPECTRUM_ORDERS, aft.h // nu)
    on = rows.in_contact
    coast = np.array([f == "coast" for f in rows.flank])[:, None]
    return SpinningHBPoint(
        speed_rpm=speed_rpm, mesh_frequency_hz=aft.sys.pinion_teeth * aft.omega / (2 * math.pi),
        coefficients=x, governor_torque=torque, tooth_force_mean=float(force.mean()),
        mesh_force_rms_ac=float(force.std()),
        mesh_force_order_amplitudes=tuple(spec.at(k) for k in ORDERS),
        mesh_force_orders=tuple(spec.at(k) for k in range(1, top + 1)),
        mesh_force_time_harmonics=tuple(float(amp[k * nu]) for k in range(1, top + 1)),
        contact_loss_fraction=float(np.mean(~on.any(axis=0))),
        coast_contact_fraction=float(np.mean((on & coast).any(axis=0))),
        pairs_in_contact_mean=float(on.sum(axis=0).mean()), harmonics_used=aft.h,
        subharmonic=nu, samples=aft.n, n_iter=n_iter, residual=residual, wall_s=wall_s)
