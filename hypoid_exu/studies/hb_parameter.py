"""Periodic states at one TE frequency against the TE amplitude or the load torque.

The same harmonic balance, continuation and stability as the frequency curve
(:mod:`hypoid_exu.studies.hb_sweep`), with the continuation parameter changed: the
linear part of the approach is affine in both parameters (the TE response scales with
the amplitude, the static deflection with the load torque; the coast row's backlash
stays), so the residual at a parameter value p is the problem's residual at its own
value p₀ shifted by c_lin(p₀) − c_lin(p), and ∂R/∂p = −∂c_lin/∂p exactly.  Where the
curve turns back in the parameter (a fold) a stepped increase of the amplitude or the
load jumps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..progress import Progress
from .arclength import ArclengthResult, continue_curve
from .hb import HBProblem, HBSolution, build_hb_problem, solve_hb
from .hb_stability import Bifurcation, FloquetResult, floquet, multiplier_kind

__all__ = ["ParameterPoint", "ParameterCurve", "hb_parameter_curve", "follow_parameter",
           "PARAMETERS"]

#: continuation parameters and their units at the edges (JSON)
PARAMETERS = {"amplitude": ("te_amplitude_um", 1e6), "load_torque": ("load_torque_Nm", 1.0)}


@dataclass(frozen=True, kw_only=True)
class ParameterPoint:
    """A point of the curve: the parameter [m or N m], the state and its multipliers."""

    value: float
    solution: HBSolution
    floquet: FloquetResult
    dvalue: float  # dp/ds: the curve's direction in the parameter

    def to_dict(self, key: str, factor: float) -> dict[str, Any]:
        return {key: self.value * factor, **self.solution.to_dict(), **self.floquet.to_dict()}


@dataclass(frozen=True, kw_only=True)
class ParameterCurve:
    """Periodic states against a parameter at one frequency, with folds, stability
    changes and grazing (values in the parameter's SI unit)."""

    parameter: str
    freq_hz: float
    points: tuple[ParameterPoint, ...]
    bifurcations: tuple[Bifurcation, ...]
    harmonics_used: int
    stop: str

    def to_dict(self) -> dict[str, Any]:
        key, factor = PARAMETERS[self.parameter]
        return {"parameter": key, "freq_hz": self.freq_hz, "stop": self.stop,
                "harmonics_used": self.harmonics_used,
                "points": [p.to_dict(key, factor) for p in self.points],
                "bifurcations": [{**b.to_dict(), "value": b.value * factor}
                                 for b in self.bifurcations]}


def _events(points: list[ParameterPoint]) -> list[Bifurcation]:
    out = []
    for i, (a, b) in enumerate(zip(points[:-1], points[1:], strict=True)):
        if a.dvalue * b.dvalue < 0.0:
            m = min((a, b), key=lambda p: abs(p.floquet.leading - 1.0)).floquet.leading
            out.append(Bifurcation(kind="fold", value=0.5 * (a.value + b.value),
                                   multiplier=m, segment=0))
        elif a.floquet.stable != b.floquet.stable:
            u = a if not a.floquet.stable else b
            ma, mb = abs(a.floquet.leading), abs(b.floquet.leading)
            w = (1.0 - ma) / (mb - ma) if mb != ma else 0.5
            out.append(Bifurcation(kind=multiplier_kind(u.floquet.leading),
                                   value=a.value + w * (b.value - a.value),
                                   multiplier=u.floquet.leading, segment=0))
        qa, qb = a.solution.min_approach, b.solution.min_approach
        if qa * qb < 0.0:
            # in contact the state is linear in the parameter: extrapolate min c = 0 from
            # the two in-contact points nearest the crossing (exact), else interpolate
            inner = [p for p in (points[i - 1] if i > 0 else None, a, b, points[i + 2]
                                 if i + 2 < len(points) else None)
                     if p is not None and p.solution.min_approach > 0.0]
            near = sorted(inner, key=lambda p: p.solution.min_approach)[:2]
            if len(near) == 2 and near[0].value != near[1].value:
                (p1, p2), (q1, q2) = near, (near[0].solution.min_approach,
                                             near[1].solution.min_approach)
                value = p1.value + q1 / (q1 - q2) * (p2.value - p1.value)
            else:
                value = a.value + qa / (qa - qb) * (b.value - a.value)
            out.append(Bifurcation(kind="grazing", value=value, multiplier=None, segment=0))
    return out


def hb_parameter_curve(design: GearSetDesign, freq_hz: float, *, parameter: str,
                       start: float, stop: float, amplitude: float, load_torque: float,
                       harmonics: int = 16, progress: Progress | None = None
                       ) -> ParameterCurve:
    """Follow the periodic state at ``freq_hz`` from ``parameter`` = ``start`` to ``stop``.

    Parameters
    ----------
    design : GearSetDesign
        The design (``[mesh] law``, ``backlash_um``).
    freq_hz : float
        TE frequency [Hz] > 0.
    parameter : str
        "amplitude" (the TE amplitude [m]) or "load_torque" [N m].
    start, stop : float
        The range of the parameter, both > 0 and different.
    amplitude, load_torque : float
        The other parameter's value (the one continued is taken from ``start``).
    harmonics : int
        H.
    progress : callable, optional
        Fraction of the range covered.

    Returns
    -------
    ParameterCurve
    """
    if parameter not in PARAMETERS:
        raise DesignError(f"parameter={parameter!r}: expected one of {', '.join(PARAMETERS)}")
    if not (math.isfinite(start) and math.isfinite(stop) and start > 0.0 and stop > 0.0
            and start != stop):
        raise DesignError(f"{parameter} range {start!r} to {stop!r}: expected two different"
                          " finite values > 0")
    amp = start if parameter == "amplitude" else amplitude
    torque = start if parameter == "load_torque" else load_torque
    prob = build_hb_problem(design, amplitude=amp, load_torque=torque, harmonics=harmonics)
    with threadpool_limits(limits=1, user_api="blas"):
        res, scale_x, scale_p = follow_parameter(prob, freq_hz, parameter=parameter,
                                                 stop=stop, progress=progress)
        points = []
        for pt in res.points:
            s = prob.solution(pt.y[:-1] * scale_x, freq_hz)
            points.append(ParameterPoint(value=pt.parameter * scale_p, solution=s,
                                         floquet=floquet(prob, s),
                                         dvalue=float(pt.tangent[-1])))
    return ParameterCurve(parameter=parameter, freq_hz=float(freq_hz), points=tuple(points),
                          bifurcations=tuple(_events(points)), harmonics_used=harmonics,
                          stop=res.stop)


def follow_parameter(prob: HBProblem, freq_hz: float, *, parameter: str, stop: float,
                     progress: Progress | None = None
                     ) -> tuple[ArclengthResult, float, float]:
    """Pseudo-arclength continuation of ``prob``'s periodic state at ``freq_hz`` from its
    own amplitude or load torque to ``stop``; returns the result and the scales of the
    coefficients and of the parameter (y = (x/scale_x, p/scale_p))."""
    start = prob.amplitude if parameter == "amplitude" else prob.load_torque
    lin0 = prob.linear_coefficients(freq_hz).ravel()
    static = np.zeros_like(lin0)
    static[::prob.n_coef] = lin0[::prob.n_coef]
    if parameter == "amplitude":
        slope = (lin0 - static) / start  # ∂c_lin/∂A
    else:
        offsets = np.zeros_like(lin0)
        offsets[::prob.n_coef] = prob.offsets
        slope = (static - offsets) / start  # ∂c_lin/∂T
    scale_x = prob.amplitude
    scale_p = abs(stop - start) / 20.0

    def fun(y: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        x, p = y[:-1] * scale_x, float(y[-1]) * scale_p
        r, j = prob.residual(x, freq_hz)
        assert j is not None
        r = r - (p - start) * slope
        return r / scale_x, np.hstack([j, (-slope * scale_p / scale_x)[:, None]])

    lo, hi = sorted((start, stop))
    sol = solve_hb(prob, freq_hz)
    assert sol is not None
    y0 = np.concatenate([sol.coefficients / scale_x, [start / scale_p]])

    def tick(point: Any) -> bool:
        if progress is not None:
            progress(abs(point.parameter * scale_p - start) / abs(stop - start))
        return True

    res = continue_curve(fun, y0, bounds=(lo / scale_p, hi / scale_p), step=0.3,
                         step_min=2e-4, step_max=1.0,
                         direction=1.0 if stop > start else -1.0, tol=1e-9,
                         max_points=3000, on_point=tick)
    return res, scale_x, scale_p
