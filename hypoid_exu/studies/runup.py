"""Run-up: the spinning driveline driven through a speed range, with order tracking.

The speed governor (:mod:`hypoid_exu.mbs.governor`) holds the start speed while the
model settles, then ramps its set point linearly to the end speed over the run-up's
duration, the engine also carrying the torque J·dΩ/dt that accelerates the rigid spin.
The record is analysed as an NVH engineer does on a test rig:

* order tracking: the record is cut into blocks of whole mesh periods of the pinion roll,
  each block's linear trend over the roll is removed (the mean force follows the torque
  that accelerates the load), and each block's order spectrum
  (:func:`hypoid_exu.post.orders.order_spectrum`) gives the amplitudes of the mesh
  orders of the mesh force and of the three pinion bearing
  force components at the block's mean speed;
* a spectrogram of the mesh force (scipy's STFT, after decimation to the band of
  interest), on which the mesh-order lines k·N₁·rpm/60 and the natural frequencies at
  speed (the gyroscopic linear module) are drawn;
* for a design with a TE harmonic at mesh order 1 and the linear law, the linear
  prediction |F_δ/ε|(N₁·rpm/60)·ε₁ at each block's speed (FRF with the gyroscopic matrix
  and the spinning mesh's spin coupling), which a slow run-up follows.

A resonance needs time to build up: the run-up follows the steady response only if it
crosses each half-power band slowly against the mode's decay time 1/(ζω).
:func:`sweep_rate_ratio` gives that ratio; below about 10 the order curves lag and flatten
their peaks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import signal as sps

from ..design.spec import GearSetDesign
from ..errors import DesignError, SimulationError
from ..linear.frf import frequency_response
from ..linear.modal import critical_modes, modal_analysis
from ..linear.system import build_linear_system
from ..mbs.governor import FILTER_FACTOR, SpeedGovernor, SpeedRamp
from ..mbs.model import OperatingPoint, build_model
from ..mbs.simulation import simulate
from ..mesh.mesh_of_design import design_mesh, tooth_numbers
from ..planning import (
    DEFAULT_MAX_STEPS,
    STEPS_PER_SECOND_PYTHON,
    check_run_length,
    decay_settling_time,
)
from ..post.orders import order_spectrum
from ..post.tension import tension_fraction, tension_note
from ..progress import Progress, estimate, report, span, stage
from ..results import Axes, Result
from .campbell_diagram import campbell
from .prechecks import check_run
from .spinning import MIN_STEPS_PER_MESH_PERIOD, largest_step

__all__ = ["segment_rpm", "RunUp", "run_runup", "sweep_rate_ratio", "BLOCK_PERIODS", "ORDERS"]

#: mesh periods per order-tracking block
BLOCK_PERIODS = 20
#: tracked mesh orders
ORDERS = (1, 2, 3)
#: at least this many recorded samples per mesh period at the top speed
SAMPLES_PER_PERIOD = 32
#: the spectrogram shows frequencies up to this multiple of the top mesh frequency ...
SPECTROGRAM_ORDERS = 3.5
#: ... and its window spans about this many mesh periods at the mean speed
SPECTROGRAM_PERIODS = 40
#: speeds of the natural-frequency lines drawn on the spectrogram
CAMPBELL_POINTS = 25
_SETTLE_TOL = 0.02

#: share of the progress taken by the time integration (the rest: the analysis)
_INTEGRATION_SHARE = 0.95

@dataclass(frozen=True, kw_only=True)
class RunUp(Result):
    """Results of a run-up (SI inside; ``to_dict`` gives the JSON keys).

    Parameters
    ----------
    design_name : str
        The design.
    rpm_start, rpm_end : float
        Pinion speeds at the start and the end of the ramp [rpm].
    duration : float
        Length of the ramp [s].
    load_torque : float
        Load torque [N m].
    law : str
        Mesh force law.
    pinion_teeth : int
        N₁.
    orders : tuple of int
        Tracked mesh orders.
    block_rpm : numpy.ndarray
        Mean pinion speed of each order-tracking block [rpm].
    block_time : numpy.ndarray
        Middle of each block [s] (the ramp starts at ``settle_s``).
    block_set_rpm : numpy.ndarray
        The governor's set point at each block's middle [rpm].
    mesh_force_orders : numpy.ndarray
        (n_orders, n_blocks) amplitudes of the mesh force at the mesh orders [N].
    tooth_force_mean : numpy.ndarray
        Mean normal tooth force of each block, compression positive (−F_δ) [N].
    bearing_force_orders : numpy.ndarray
        (3, n_orders, n_blocks) amplitudes of the pinion bearing force components x, y, z
        (frame S_1) at the mesh orders [N].
    linear_order1 : numpy.ndarray or None
        The linear prediction of the order-1 amplitude at each block [N] (None without a
        TE harmonic at order 1 or with the contact law).
    spectrogram_time, spectrogram_hz : numpy.ndarray
        Axes of the spectrogram [s], [Hz].
    spectrogram : numpy.ndarray
        (n_freq, n_time) STFT amplitude of the mesh force [N].
    spectrogram_rpm : numpy.ndarray
        Mean pinion speed at each spectrogram time [rpm].
    campbell_rpm : numpy.ndarray
        Speeds of the natural-frequency lines [rpm].
    campbell_hz : numpy.ndarray
        (n_speeds, n_elastic) natural frequencies at those speeds [Hz]
        (:func:`~hypoid_exu.studies.campbell_diagram.campbell`, with the spinning mesh's spin
        coupling).
    critical_speeds : tuple of dict
        Critical speeds in the range: {"order", "mode", "rpm", "frequency_hz", ...}.
    sweep_rate_ratio : float
        Smallest time to cross a half-power band over the mode's decay time, over the
        modes the order-1 line crosses (:func:`sweep_rate_ratio`).
    step : float
        Time step [s].
    steps : int
        Steps integrated.
    settle_s : float
        Settling at the start speed before the ramp [s].
    wall_s : float
        Solver wall time [s].
    notes : tuple of str
        What the mesh table assumes (:class:`~hypoid_exu.mesh.mesh_of_design.DesignMesh`).
    """

    design_name: str
    rpm_start: float
    rpm_end: float
    duration: float
    load_torque: float
    law: str
    pinion_teeth: int
    orders: tuple[int, ...]
    block_rpm: NDArray[np.float64]
    block_time: NDArray[np.float64]
    block_set_rpm: NDArray[np.float64]
    mesh_force_orders: NDArray[np.float64]
    tooth_force_mean: NDArray[np.float64]
    bearing_force_orders: NDArray[np.float64]
    linear_order1: NDArray[np.float64] | None
    spectrogram_time: NDArray[np.float64]
    spectrogram_hz: NDArray[np.float64]
    spectrogram: NDArray[np.float64]
    spectrogram_rpm: NDArray[np.float64]
    campbell_rpm: NDArray[np.float64]
    campbell_hz: NDArray[np.float64]
    critical_speeds: tuple[dict[str, Any], ...]
    sweep_rate_ratio: float
    step: float
    steps: int
    settle_s: float
    wall_s: float
    notes: tuple[str, ...] = ()

    def peaks(self, order: int = 1) -> list[dict[str, float]]:
        """Local maxima of the order curve: [{"rpm", "frequency_hz", "amplitude_N"}]."""
        k = self.orders.index(order)
        y = self.mesh_force_orders[k]
        idx, _ = sps.find_peaks(y, prominence=0.05 * float(np.max(y)) if y.size else 0.0)
        return [{"rpm": float(self.block_rpm[i]),
                 "frequency_hz": float(order * self.pinion_teeth * self.block_rpm[i] / 60.0),
                 "amplitude_N": float(y[i])} for i in idx]

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``hypoid-exu runup --json`` (order curves, no spectrogram)."""
        comps = "xyz"
        d: dict[str, Any] = {
            "design": self.design_name, "rpm_start": self.rpm_start, "rpm_end": self.rpm_end,
            "duration_s": self.duration, "load_torque_Nm": self.load_torque, "law": self.law,
            "pinion_teeth": self.pinion_teeth, "orders": list(self.orders),
            "rpm": self.block_rpm.tolist(), "time_s": self.block_time.tolist(),
            "set_rpm": self.block_set_rpm.tolist(),
            "mesh_force_orders_N": {str(k): self.mesh_force_orders[i].tolist()
                                    for i, k in enumerate(self.orders)},
            "mesh_force_mean_N": self.tooth_force_mean.tolist(),
            "pinion_bearing_force_orders_N": {
                c: {str(k): self.bearing_force_orders[j, i].tolist()
                    for i, k in enumerate(self.orders)} for j, c in enumerate(comps)},
            "linear_order1_N": (None if self.linear_order1 is None
                                else self.linear_order1.tolist()),
            "peaks": {str(k): self.peaks(k) for k in self.orders},
            "critical_speeds": list(self.critical_speeds),
            "sweep_rate_ratio": (self.sweep_rate_ratio if math.isfinite(self.sweep_rate_ratio)
                                 else None),
            "step_s": self.step, "steps": self.steps, "settle_s": self.settle_s,
            "wall_s": self.wall_s, "notes": list(self.notes),
        }
        return d

    def plot(self, ax: Axes | None = None) -> Axes:
        """Mesh-order amplitudes against speed."""
        from ..plotting.results import plot_runup

        return plot_runup(self, ax=ax)


def _check_rpm(value: float, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            math.isfinite(value) and value > 0.0):
        raise DesignError(f"{name}={value!r}: expected a finite pinion speed > 0 [rpm]")
    return float(value)


def _tension_notes(dm: Any, force: NDArray[np.float64]) -> tuple[str, ...]:
    """The linear law's tension over the recorded run-up, as a note (none if it never
    pulls, or for the contact law)."""
    if not dm.law.two_sided:
        return ()
    note = tension_note(tension_fraction(force), "the recorded run-up")
    return (note,) if note else ()


def segment_rpm(time: NDArray[np.float64], roll: NDArray[np.float64],
                centres: NDArray[np.float64], length: float) -> NDArray[np.float64]:
    """Mean pinion speed [rpm] over segments of ``length`` [s] centred at ``centres`` [s],
    from the pinion roll [rad] at ``time`` [s]: the speed each column of a spectrogram
    sees.  The instantaneous speed carries the torsional vibration, which near a critical
    speed swings it back and forth by more than the ramp gains between two columns (a
    speed axis that is not monotonic, and a step in the picture); over a segment of many
    mesh periods the vibration averages out."""
    half = 0.5 * length
    return ((np.interp(centres + half, time, roll) - np.interp(centres - half, time, roll))
            / length * 30.0 / math.pi)


def sweep_rate_ratio(modal: Any, rpm_start: float, rpm_end: float, duration: float,
                     pinion_teeth: int, order: int = 1) -> float:
    """min over the critical modes (high modal index, those that carry the mesh force) the
    order line crosses of (half-power band / sweep rate)·ζ_r ω_r: how many decay times the
    sweep takes to cross each resonance [-] (inf if it crosses none)."""
    f0 = order * pinion_teeth * min(rpm_start, rpm_end) / 60.0
    f1 = order * pinion_teeth * max(rpm_start, rpm_end) / 60.0
    rate = (f1 - f0) / duration  # [Hz/s]
    crit = np.asarray(critical_modes(modal), int) - 1
    fr, zr = modal.frequencies_hz[crit], modal.damping_ratio[crit]
    inside = (fr > f0) & (fr < f1)
    if not np.any(inside) or rate <= 0.0:
        return math.inf
    band = 2.0 * zr[inside] * fr[inside]  # half-power width [Hz]
    decay = 1.0 / (zr[inside] * 2.0 * math.pi * fr[inside])  # [s]
    return float(np.min(band / rate / decay))


def _blocks(roll: NDArray[np.float64], period: float, per_block: int) -> list[slice]:
    """Slices of whole blocks of ``per_block`` periods of the roll (plus the closing
    sample)."""
    edges = roll[0] + period * per_block * np.arange(
        int((roll[-1] - roll[0]) // (period * per_block)) + 1)
    idx = np.searchsorted(roll, edges)
    return [slice(int(a), int(b) + 1) for a, b in zip(idx[:-1], idx[1:], strict=True)
            if b - a >= 8]


def run_runup(design: GearSetDesign, *, rpm_start: float, rpm_end: float, duration: float,
              load_torque: float | None = None, settle_s: float | None = None,
              step: float | None = None, orders: Sequence[int] = ORDERS,
              block_periods: int = BLOCK_PERIODS, max_steps: int = DEFAULT_MAX_STEPS,
              governor: SpeedGovernor | None = None,
              progress: Progress | None = None) -> RunUp:
    """Ramp the pinion speed from ``rpm_start`` to ``rpm_end`` over ``duration``.

    Parameters
    ----------
    design : GearSetDesign
        The design (its TE: ``[mesh] source = "tca"`` or ``te_orders``).
    rpm_start, rpm_end : float
        Pinion speeds [rpm] > 0 (``rpm_end < rpm_start`` is a run-down).
    duration : float
        Length of the ramp [s] > 0; the record goes on until the smoothed set point has
        reached the end speed (four of the governor filter's time constants, ~0.13 s) and
        one more block of mesh periods at it.
    load_torque : float, optional
        Load torque [N m]; default ``[load] mean_torque_Nm``.
    settle_s : float, optional
        Settling at the start speed before the ramp [s]; default: the elastic modes'
        free transients decay to 2 % (at least 20 mesh periods).
    step : float, optional
        Time step [s]; default 1e-5 s, with at least 8 steps per mesh period at the top
        speed, and for the contact law on a table with flank edges a quarter of the edge
        relief's roll at the top speed.
    orders : sequence of int
        Mesh orders to track.
    block_periods : int
        Mesh periods per order-tracking block.
    max_steps : int
        Refuse longer runs before they start.
    governor : SpeedGovernor, optional
        Governor settings (default :class:`~hypoid_exu.mbs.governor.SpeedGovernor`).
    progress : callable, optional
        Fraction of the integration done.

    Returns
    -------
    RunUp
    """
    a = _check_rpm(rpm_start, "rpm_start")
    b = _check_rpm(rpm_end, "rpm_end")
    if a == b:
        raise DesignError(f"rpm_start = rpm_end = {a:g}: a run-up needs two speeds (use"
                          " simulate --speed-rpm for one)")
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or not (
            math.isfinite(duration) and duration > 0.0):
        raise DesignError(f"duration={duration!r}: expected a finite ramp time > 0 [s]")
    ords = tuple(orders)
    if not ords or any(isinstance(k, bool) or not isinstance(k, int) or k < 1 for k in ords):
        raise DesignError(f"orders={orders!r}: expected whole mesh orders >= 1")
    if isinstance(block_periods, bool) or not isinstance(block_periods, int) or \
            block_periods < 2:
        raise DesignError(f"block_periods={block_periods!r}: expected a whole number >= 2"
                          " [mesh periods]")
    torque = design.load.mean_torque if load_torque is None else load_torque
    if isinstance(torque, bool) or not isinstance(torque, (int, float)) or not math.isfinite(
            torque):
        raise DesignError(f"load_torque={torque!r}: expected a finite number [N m]")
    check_run(design, load_torque=torque)
    n1, n2 = tooth_numbers(design, None, None)
    w0, w1 = a * math.pi / 30.0, b * math.pi / 30.0
    w_top = max(w0, w1)
    dm = design_mesh(design, pinion_teeth=n1, gear_teeth=n2, load_torque=torque)
    edges = not dm.law.two_sided and not dm.table.drive.periodic
    period_top = 2.0 * math.pi / (n1 * w_top)
    h = largest_step(n1, w_top, step=step, edges=edges)
    if step is None:
        h = min(h, period_top / MIN_STEPS_PER_MESH_PERIOD)
    modal = modal_analysis(build_linear_system(design))
    if settle_s is None:
        settle_s = max(decay_settling_time(modal, step=h, transient_tol=_SETTLE_TOL),
                       20.0 * 2.0 * math.pi / (n1 * w0))
    elif not (isinstance(settle_s, (int, float)) and math.isfinite(settle_s)
              and settle_s >= 0.0):
        raise DesignError(f"settle_s={settle_s!r}: expected a finite number >= 0 [s]")
    write_every = max(1, int(period_top / (SAMPLES_PER_PERIOD * h)))
    n_settle = int(math.ceil(settle_s / h))
    # the record holds whole write intervals (Exudyn also writes the last step)
    # the record goes on past the ramp until the smoothed set point has reached the end
    # speed (four filter time constants) and one more block at it
    gov_settings = governor or SpeedGovernor()
    slowest_hz = n1 * min(w0, w1) / (2.0 * math.pi)
    tau = 1.0 / (FILTER_FACTOR * 2.0 * math.pi * gov_settings.bandwidth(slowest_hz))
    tail = 4.0 * tau + block_periods * 2.0 * math.pi / (n1 * w1)
    n_ramp = write_every * int(math.ceil((duration + tail) / (h * write_every)))
    check_run_length(n_settle + n_ramp, what="run-up", max_steps=max_steps,
                     hint="shorten duration= or settle_s=, or raise max_steps=",
                     steps_per_second=STEPS_PER_SECOND_PYTHON)
    ramp = SpeedRamp(end_speed=w1, start=n_settle * h, duration=float(duration))
    model = build_model(design, kinematics="spinning", mesh=dm, operating=OperatingPoint(
        pinion_speed=w0, load_torque=torque, governor=gov_settings, ramp=ramp))
    estimate(progress, (n_settle + n_ramp) / STEPS_PER_SECOND_PYTHON / _INTEGRATION_SHARE)
    stage(progress, "Exudyn time integration")
    resp = simulate(model, step=h, end_time=(n_settle + n_ramp) * h, record_from=n_settle * h,
                    write_every=write_every,
                    progress=span(progress, 0.0, _INTEGRATION_SHARE))
    stage(progress, "order tracking")
    phi1 = resp.pinion_roll
    if np.any(np.diff(phi1) <= 0.0):
        raise SimulationError(f"{design.name}: run-up {a:g}-{b:g} rpm: the pinion roll is not"
                              " monotonic (the driveline reverses); the vibration is larger"
                              " than the spin")
    period = 2.0 * math.pi / n1
    blocks = _blocks(phi1, period, block_periods)
    if len(blocks) < 2:
        raise DesignError(f"duration={duration!r}: the run-up holds {len(blocks)} blocks of"
                          f" {block_periods} mesh periods, expected at least 2; lengthen it")
    t = resp.time
    rpm_b = np.array([(phi1[s][-1] - phi1[s][0]) / (t[s][-1] - t[s][0]) * 30.0 / math.pi
                      for s in blocks])
    force = resp.tooth_force

    def track(x: NDArray[np.float64]) -> NDArray[np.float64]:
        out = np.empty((len(ords), len(blocks)))
        for j, s in enumerate(blocks):
            # the mean force follows the acceleration torque: a trend in the block, which a
            # rectangular window would leak into every order
            r, y = phi1[s], x[s]
            y = y - np.polyval(np.polyfit(r - r[0], y, 1), r - r[0])
            spec = order_spectrum(r, y, period=period)
            for i, k in enumerate(ords):
                out[i, j] = spec.at(k) if k * spec.cycles < spec.amplitude.size else math.nan
        return out

    mesh_orders = track(force)
    means = np.array([float(force[s].mean()) for s in blocks])
    bearing = np.stack([track(resp.pinion_bearing_force[c]) for c in range(3)])
    linear = None
    m = design.mesh
    if design.mesh.law == "linear" and 1 in m.te_orders:
        eps1 = float(m.te_amplitudes[m.te_orders.index(1)])
        spin = build_linear_system(design, spin_consistent=True)
        linear = np.array([abs(complex(frequency_response(
            spin, [n1 * r / 60.0], pinion_speed=r * math.pi / 30.0).mesh_force_per_te[0]))
            for r in rpm_b]) * eps1
    report(progress, _INTEGRATION_SHARE + 0.3 * (1.0 - _INTEGRATION_SHARE))
    stage(progress, "spectrogram")
    # spectrogram of the mesh force, decimated to the band of interest
    fs = 1.0 / (write_every * h)
    f_top = SPECTROGRAM_ORDERS * n1 * w_top / (2.0 * math.pi)
    q = max(1, int(fs / (2.5 * f_top)))
    x = force - force.mean()
    if q > 1:
        x = sps.decimate(x, q, ftype="fir", zero_phase=True)
    fs_d = fs / q
    f_mid = n1 * 0.5 * (w0 + w1) / (2.0 * math.pi)
    nper = int(2 ** round(math.log2(max(64.0, SPECTROGRAM_PERIODS * fs_d / f_mid))))
    nper = min(nper, x.size)
    # each segment's linear trend removed: the mean force follows the acceleration torque
    f_s, t_s, z = sps.stft(x, fs=fs_d, window="hann", nperseg=nper, noverlap=nper * 3 // 4,
                           detrend="linear", boundary=None, padded=False)
    amp = np.abs(z) * 2.0  # single-sided amplitude of a sine under the scaled Hann window
    t_abs = resp.time[0] + t_s
    rpm_t = segment_rpm(t, phi1, t_abs, nper / fs_d)
    keep = f_s <= f_top
    t_mid = np.array([0.5 * (t[s][0] + t[s][-1]) for s in blocks])
    gov = model.handles.governor
    assert gov is not None
    report(progress, _INTEGRATION_SHARE + 0.6 * (1.0 - _INTEGRATION_SHARE))
    stage(progress, "natural frequencies at speed")
    # natural frequencies at speed, for the lines on the spectrogram
    camp = campbell(design, np.linspace(min(a, b), max(a, b), CAMPBELL_POINTS), orders=ords,
                    spin_consistent=True)
    crpm = camp.speed_rpm
    chz = camp.frequencies_hz[:, modal.n_rigid:]
    return RunUp(
        design_name=design.name, rpm_start=a, rpm_end=b, duration=float(duration),
        load_torque=float(torque), law=design.mesh.law, pinion_teeth=n1, orders=ords,
        block_rpm=rpm_b, block_time=t_mid,
        block_set_rpm=np.array([gov.set_speed(float(x)) for x in t_mid]) * 30.0 / math.pi,
        mesh_force_orders=mesh_orders, tooth_force_mean=means,
        bearing_force_orders=bearing, linear_order1=linear, spectrogram_time=t_abs,
        spectrogram_hz=f_s[keep], spectrogram=amp[keep], spectrogram_rpm=rpm_t,
        campbell_rpm=crpm, campbell_hz=chz,
        critical_speeds=tuple(c for c in camp.to_dict()["critical_speeds"]
                              if min(a, b) <= c["rpm"] <= max(a, b)),
        sweep_rate_ratio=sweep_rate_ratio(modal, a, b, duration, n1),
        step=h, steps=resp.steps, settle_s=n_settle * h, wall_s=resp.wall_s,
        notes=tuple(dm.notes) + _tension_notes(dm, force))
