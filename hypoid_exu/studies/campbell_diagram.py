"""Campbell diagram: natural frequencies of the spinning driveline against pinion speed,
the mesh-order lines and the critical speeds where they meet (docs/linear.md).

At each pinion speed Ω₁ of a grid the undamped gyroscopic problem
λ²M + λG(Ω₁) + K = 0 is solved (:func:`~hypoid_exu.linear.speed.modal_analysis_at_speed`).
Mesh order k excites at f = k·N₁·Ω₁/2π (k·N₁·rpm/60 in Hz).  A critical speed is a pinion
speed where an order line meets a mode of the critical class (the modes with the largest
modal index T_r at rest, :func:`~hypoid_exu.linear.modal.critical_modes`); it is the root
of ω_r(Ω₁) − k·N₁·Ω₁, bracketed on the grid and found by ``scipy.optimize.brentq`` on the
continuous eigen solve.

Modes are tracked by sorted order: mode r at every speed is the r-th lowest frequency, as
in Table 4 at rest.  Where two modes cross, the numbers pass from one mode shape to the
other; such exchanges between neighbouring grid speeds are detected from the mode shapes
and listed (:attr:`CampbellResult.mode_swaps`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike, NDArray

from ..design.spec import GearSetDesign
from ..errors import ConvergenceError, DesignError
from ..linear.modal import ModalResult, critical_modes, modal_analysis
from ..linear.speed import SpeedModalResult, modal_analysis_at_speed
from ..linear.system import LinearSystem, build_linear_system
from ..progress import Progress, report
from ..results import Axes, Result

__all__ = ["CampbellResult", "CriticalSpeed", "ModeSwap", "campbell", "rpm_grid",
           "DEFAULT_ORDERS", "MAX_POINTS"]

#: mesh orders drawn and searched by default
DEFAULT_ORDERS = (1, 2, 3)
#: most speeds of a grid (one 26×26 eigen solve each, ~0.4 ms)
MAX_POINTS = 100_000
_RPM = math.pi / 30.0  # (rad/s) per rpm
# a mode's shape at one grid speed is "the same" as at the next when their mass-weighted
# overlap is the largest of the row; below this overlap with its own number it has passed
# to a neighbour (shapes of a true crossing overlap ~1 with the other number)
_SWAP_OVERLAP = 0.5


@dataclass(frozen=True, kw_only=True)
class CriticalSpeed:
    """A pinion speed where mesh order k meets a critical mode: ω_r(Ω₁) = k·N₁·Ω₁.

    Parameters
    ----------
    order : int
        Mesh order k [-].
    mode : int
        1-based mode number r (sorted order) [-].
    pinion_speed : float
        Ω₁ at the crossing [rad/s].
    omega : float
        ω_r of the mode there (= k·N₁·Ω₁ to the solver's precision) [rad/s].
    whirl_direction : str
        "forward", "backward" or "none" for the mode at that speed.
    """

    order: int
    mode: int
    pinion_speed: float
    omega: float
    whirl_direction: str

    @property
    def speed_rpm(self) -> float:
        """Ω₁ [rpm]."""
        return self.pinion_speed / _RPM

    @property
    def frequency_hz(self) -> float:
        """ω_r/2π [Hz]."""
        return self.omega / (2.0 * math.pi)

    def to_dict(self) -> dict[str, Any]:
        """``{"order", "mode", "rpm", "frequency_hz", "whirl_direction"}``."""
        return {"order": self.order, "mode": self.mode, "rpm": self.speed_rpm,
                "frequency_hz": self.frequency_hz, "whirl_direction": self.whirl_direction}


@dataclass(frozen=True, kw_only=True)
class ModeSwap:
    """Two mode numbers that exchange their mode shapes between two grid speeds.

    Sorted-order tracking then follows a different mode: a crossing of two modes (or a
    steep veering that the grid does not resolve).

    Parameters
    ----------
    modes : tuple of int
        The 1-based mode numbers involved, ascending.
    speed_rpm : tuple of float
        The grid speeds between which the exchange happens [rpm].
    """

    modes: tuple[int, ...]
    speed_rpm: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """``{"modes": [...], "rpm": [lo, hi]}``."""
        return {"modes": list(self.modes), "rpm": list(self.speed_rpm)}


@dataclass(frozen=True, kw_only=True)
class CampbellResult(Result):
    """Natural frequencies over pinion speed and the critical speeds of a design.

    Parameters
    ----------
    design_name : str
        The design.
    speed_rpm : numpy.ndarray
        (n_speed,) pinion speeds of the grid, as given [rpm], ascending.
    omega : numpy.ndarray
        (n_speed, n_modes) natural circular frequencies |Im λ_r| of the undamped
        gyroscopic problem [rad/s], each row ascending (mode 1 the rigid mode, 0).
    whirl : numpy.ndarray
        (n_speed, n_modes) whirl ratio of each mode in [−1, 1] [-]: +1 forward, −1
        backward, 0 no whirl (:class:`~hypoid_exu.linear.speed.SpeedModalResult`).
    orders : tuple of int
        Mesh orders k of the order lines [-].
    pinion_teeth : int
        N₁ [-] (the order lines are f = k·N₁·rpm/60).
    critical_modes : tuple of int
        The critical class: the modes with the largest T_r at rest, 1-based.
    critical_speeds : tuple of CriticalSpeed
        Every crossing of an order line and a critical mode inside the grid, by order,
        then speed.
    mode_swaps : tuple of ModeSwap
        Mode numbers that exchange shapes between neighbouring grid speeds (empty when
        sorted order follows each mode throughout).
    spin_consistent : bool
        True for the mesh coupling of the spinning Exudyn model
        (``build_linear_system(spin_consistent=True)``).
    """

    design_name: str
    speed_rpm: NDArray[np.float64]
    omega: NDArray[np.float64]
    whirl: NDArray[np.float64]
    orders: tuple[int, ...]
    pinion_teeth: int
    critical_modes: tuple[int, ...]
    critical_speeds: tuple[CriticalSpeed, ...]
    mode_swaps: tuple[ModeSwap, ...] = ()
    spin_consistent: bool = False

    @property
    def pinion_speed(self) -> NDArray[np.float64]:
        """(n_speed,) Ω₁ of the grid [rad/s]."""
        return self.speed_rpm * _RPM

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        """(n_speed, n_modes) natural frequencies [Hz]."""
        return self.omega / (2.0 * math.pi)

    def order_line_hz(self, order: int) -> NDArray[np.float64]:
        """(n_speed,) mesh-order line k·N₁·rpm/60 over the grid [Hz]."""
        return order * self.pinion_teeth * self.speed_rpm / 60.0

    def to_dict(self) -> dict[str, Any]:
        """The ``hypoid-exu campbell --json`` object (docs/design-file.md)."""
        return {
            "design": self.design_name,
            "rpm": [float(n) for n in self.speed_rpm],
            "frequencies_hz": [[float(f) for f in row] for row in self.frequencies_hz],
            "critical_speeds": [c.to_dict() for c in self.critical_speeds],
            "orders": list(self.orders),
            "pinion_teeth": self.pinion_teeth,
            "critical_modes": list(self.critical_modes),
            "whirl": [[float(w) for w in row] for row in self.whirl],
            "mode_swaps": [s.to_dict() for s in self.mode_swaps],
            "spin_consistent": self.spin_consistent,
        }

    def plot(self, ax: Axes | None = None) -> Axes:
        """Natural frequencies against speed, with the mesh orders."""
        from ..plotting.results import plot_campbell_result

        return plot_campbell_result(self, ax=ax)


def rpm_grid(rpm_min: float, rpm_max: float, points: int) -> NDArray[np.float64]:
    """A validated, evenly spaced grid of pinion speeds.

    Parameters
    ----------
    rpm_min, rpm_max : float
        First and last speed [rpm], 0 <= rpm_min < rpm_max.
    points : int
        Number of speeds, 2 to :data:`MAX_POINTS`.

    Returns
    -------
    numpy.ndarray
        ``points`` speeds [rpm].

    Raises
    ------
    DesignError
        A bound not finite, out of order or negative, or ``points`` out of range.
    """
    if not (math.isfinite(rpm_min) and math.isfinite(rpm_max) and 0.0 <= rpm_min < rpm_max):
        raise DesignError(f"rpm={rpm_min:g}:{rpm_max:g}: expected 0 <= first < last pinion"
                          " speed [rpm]")
    if isinstance(points, bool) or int(points) != points or not 2 <= points <= MAX_POINTS:
        raise DesignError(f"points={points!r}: expected a whole number from 2 to {MAX_POINTS}")
    return np.linspace(float(rpm_min), float(rpm_max), int(points))


def _check_rpm(rpm: ArrayLike) -> NDArray[np.float64]:
    try:
        grid = np.asarray(rpm, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(f"rpm={rpm!r}: expected pinion speeds [rpm]") from None
    if grid.ndim != 1 or grid.size < 2:
        raise DesignError(f"rpm: {grid.size} value(s) of shape {grid.shape}, expected at least"
                          " 2 pinion speeds in a 1-D sequence [rpm]")
    if grid.size > MAX_POINTS:
        raise DesignError(f"rpm: {grid.size} speeds, expected at most {MAX_POINTS}")
    if not np.all(np.isfinite(grid)):
        raise DesignError(f"rpm: {int((~np.isfinite(grid)).sum())} value(s) not finite,"
                          " expected finite pinion speeds [rpm]")
    if grid[0] < 0.0:
        raise DesignError(f"rpm: first speed {grid[0]:g}, expected speeds >= 0 [rpm] (the"
                          " pinion's drive sense)")
    steps = np.diff(grid)
    if np.any(steps <= 0.0):
        i = int(np.argmax(steps <= 0.0))
        raise DesignError(f"rpm: speed {grid[i + 1]:g} after {grid[i]:g} (index {i + 1}),"
                          " expected strictly increasing speeds [rpm]")
    return grid


def _check_orders(orders: Sequence[int]) -> tuple[int, ...]:
    try:
        values = tuple(orders)
    except TypeError:
        raise DesignError(f"orders={orders!r}: expected a sequence of whole numbers >= 1"
                          ) from None
    ok = bool(values) and all(
        not isinstance(k, (bool, np.bool_)) and isinstance(k, (int, np.integer)) and k >= 1
        for k in values)
    if not ok:
        raise DesignError(f"orders={orders!r}: expected mesh orders as whole numbers >= 1")
    if len(set(values)) != len(values):
        raise DesignError(f"orders={orders!r}: each mesh order once")
    return tuple(sorted(int(k) for k in values))


def _mode_swaps(results: Sequence[SpeedModalResult], mass: NDArray[np.float64],
                grid: NDArray[np.float64]) -> tuple[ModeSwap, ...]:
    """Mode numbers whose shape passes to another number between neighbouring speeds."""
    swaps = []
    r0 = results[0].n_rigid
    for i in range(len(results) - 1):
        a, b = results[i].modes[:, r0:], results[i + 1].modes[:, r0:]
        overlap = np.abs(a.conj().T @ mass @ b) ** 2  # u_aᴴ M u_b, each column M-normalised
        best = np.argmax(overlap, axis=1)
        moved = [r for r in range(overlap.shape[0])
                 if best[r] != r and overlap[r, r] < _SWAP_OVERLAP]
        if moved:
            modes = sorted({r + r0 + 1 for r in moved} | {int(best[r]) + r0 + 1 for r in moved})
            swaps.append(ModeSwap(modes=tuple(modes),
                                  speed_rpm=(float(grid[i]), float(grid[i + 1]))))
    return tuple(swaps)


def campbell(design: GearSetDesign, rpm: ArrayLike, *,
             orders: Sequence[int] = DEFAULT_ORDERS,
             spin_consistent: bool = False,
             tooth_numbers: tuple[int, int] | None = None,
             progress: Progress | None = None) -> CampbellResult:
    """Natural frequencies of ``design`` over a grid of pinion speeds and its critical
    speeds.

    At each speed the undamped gyroscopic problem λ²M + λG(Ω₁) + K = 0 is solved; damping
    is left out, so at 0 rpm the frequencies are those of :func:`modal_analysis`.  Modes
    are tracked by sorted order: mode r is the r-th lowest frequency at every speed.  Where
    two modes cross, the numbers exchange their mode shapes; the grid speeds between which
    that happens are listed in :attr:`CampbellResult.mode_swaps`.

    A critical speed is a root of ω_r(Ω₁) − k·N₁·Ω₁ for an order k and a mode r of the
    critical class (largest T_r at rest, :func:`critical_modes`): bracketed by a change of
    sign between neighbouring grid speeds and found by ``scipy.optimize.brentq`` on the
    continuous eigen solve, to the solver's precision.  Crossings outside the grid, or two
    within one grid interval, are not found.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    rpm : array_like
        Pinion speeds [rpm], finite, >= 0, strictly increasing, at least 2
        (:func:`rpm_grid` makes an even grid); converted to rad/s inside.
    orders : sequence of int
        Mesh orders k >= 1 of the order lines f = k·N₁·rpm/60 (default 1, 2, 3).
    spin_consistent : bool
        The mesh coupling of the spinning Exudyn model (pinion spin coupled by
        (N₁/N₂)λ₂, ``build_linear_system(spin_consistent=True)``); default False, the
        paper's model.
    tooth_numbers : tuple of int, optional
        (N₁, N₂) of a design without ``[gearset]``.
    progress : callable, optional
        Called with the fraction of the speeds solved (:mod:`hypoid_exu.progress`).

    Returns
    -------
    CampbellResult
        Frequencies [rad/s, Hz] and whirl per speed and mode, critical speeds, swaps.

    Raises
    ------
    DesignError
        An invalid ``rpm`` or ``orders``, or no tooth numbers.
    ConvergenceError
        An eigen solve failed.
    """
    grid = _check_rpm(rpm)
    ks = _check_orders(orders)
    system = build_linear_system(design, spin_consistent=bool(spin_consistent),
                                 tooth_numbers=tooth_numbers)
    if system.tooth_numbers is None:
        raise DesignError(f"campbell: design {design.name!r} has no [gearset] table; the order"
                          " lines need the tooth numbers, pass tooth_numbers=(N1, N2)")
    rest = modal_analysis(system)
    _check_top_speed(system, rest, grid)
    results = []
    for i, n in enumerate(grid):
        results.append(modal_analysis_at_speed(system, float(n) * _RPM, modal=rest))
        report(progress, (i + 1) / len(grid))
    omega = np.array([r.omega for r in results])
    n1 = system.tooth_numbers[0]
    critical = critical_modes(rest)
    speeds = _critical_speeds(system, rest, grid, omega, ks, critical, n1)
    return CampbellResult(
        design_name=design.name,
        speed_rpm=grid,
        omega=omega,
        whirl=np.array([r.whirl for r in results]),
        orders=ks,
        pinion_teeth=n1,
        critical_modes=critical,
        critical_speeds=speeds,
        mode_swaps=_mode_swaps(results, system.mass, grid),
        spin_consistent=bool(spin_consistent),
    )


def _check_top_speed(system: LinearSystem, rest: ModalResult,
                     grid: NDArray[np.float64]) -> None:
    """Refuse a speed range whose top the modal solve at speed cannot follow.

    At a high enough spin the gyroscopic terms drive a backward-whirl frequency to zero
    and the mode stops oscillating: the diagram ends there.  The top speed of the grid is
    solved first; if it fails, the speed where the solve stops is found by bisection (in
    log speed, 1 % apart) and named in the message, so the range is refused before the
    grid is computed.
    """
    top = float(grid[-1])
    try:
        modal_analysis_at_speed(system, top * _RPM, modal=rest)
        return
    except ConvergenceError as exc:
        reason = str(exc).split(": ", 1)[-1].split(" at pinion_speed")[0]
    lo, hi = max(float(grid[0]), 1.0), top
    while hi / lo > 1.01:
        mid = math.sqrt(lo * hi)
        try:
            modal_analysis_at_speed(system, mid * _RPM, modal=rest)
            lo = mid
        except ConvergenceError:
            hi = mid
    raise DesignError(f"rpm={grid[0]:g}:{top:g}: at {top:g} rpm the model at speed has"
                      f" {reason}: the gyroscopic terms have stopped a mode oscillating;"
                      f" the Campbell diagram of {system.design_name!r} holds up to about"
                      f" {lo:.4g} rpm, expected a speed range below that")


def _critical_speeds(system: LinearSystem, rest: ModalResult, grid: NDArray[np.float64],
                     omega: NDArray[np.float64], orders: tuple[int, ...],
                     modes: tuple[int, ...], n1: int) -> tuple[CriticalSpeed, ...]:
    """Roots of ω_r(Ω₁) − k·N₁·Ω₁ in every grid interval where it changes sign."""
    speed = grid * _RPM

    def solve(s: float) -> SpeedModalResult:
        return modal_analysis_at_speed(system, s, modal=rest)

    found = []
    for k in orders:
        for r in modes:
            gap = omega[:, r - 1] - k * n1 * speed  # > 0 below the crossing
            roots = [float(s) for s in speed[gap == 0.0]]  # a grid speed hit exactly
            for i in np.flatnonzero(gap[:-1] * gap[1:] < 0.0):
                roots.append(float(scipy.optimize.brentq(
                    lambda s, r=r, k=k: solve(s).omega[r - 1] - k * n1 * s,
                    speed[i], speed[i + 1], xtol=1e-12, rtol=4 * np.finfo(float).eps)))
            for root in roots:
                at = solve(root)
                found.append(CriticalSpeed(order=k, mode=r, pinion_speed=root,
                                           omega=float(at.omega[r - 1]),
                                           whirl_direction=at.whirl_direction[r - 1]))
    found.sort(key=lambda c: (c.order, c.pinion_speed))
    return tuple(found)
