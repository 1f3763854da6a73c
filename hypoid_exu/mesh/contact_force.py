"""The contact law's force at one pair: the spring c⁺^e, the damping built up over a depth,
and the "never pulls" kink, smoothed (:class:`~hypoid_exu.mesh.force_law.ContactLaw`).

A module of its own, with no import of the package, so that the law
(:mod:`.force_law`) and its compiled form (:mod:`.compiled_laws`) share this one
definition without importing each other.
"""

from __future__ import annotations

import math

__all__ = ["contact_force"]


def contact_force(k: float, cp: float, e: float, s: float, d: float, c: float, cd: float
                  ) -> tuple[float, float, float]:
    """(F, ∂F/∂c, ∂F/∂ċ) of :class:`ContactLaw` with k_p = k, c_p = cp, exponent e,
    smoothing s and damping depth d at the approach c [m] and its rate ċ = cd [m/s].

    Plain float arithmetic in one function: the law calls it, and
    :mod:`hypoid_exu.mesh.compiled_laws` compiles this same function for the compiled pair
    loop.
    """
    h = dh = 1.0
    if s == 0.0:
        if c <= 0.0:
            return 0.0, 0.0, 0.0
        x = c
    else:
        root = math.sqrt(c * c + s * s)
        x, h = 0.5 * (c + root), 0.5 * (1.0 + c / root)  # c⁺ and dc⁺/dc
        dh = 0.5 * s * s / root ** 3
    if e == 1.0:
        spring, dspring = k * x, k * h
    else:
        spring, dspring = k * x ** e, e * k * x ** (e - 1.0) * h
    # damping build-up ρ(c⁺) = 3u² − 2u³, u = min(1, c⁺/d)
    if d == 0.0 or x >= d:
        rho, drho = 1.0, 0.0
    elif x <= 0.0:
        rho, drho = 0.0, 0.0
    else:
        u = x / d
        rho, drho = u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u) / d
    damping = cp * rho
    f = spring + damping * cd
    if s == 0.0:
        if f > 0.0:
            return f, dspring + cp * drho * cd, damping
        return 0.0, 0.0, 0.0
    w = k * s  # max(0, f) smoothed over k_p·s: ½(f + √(f² + w²))
    rf = math.sqrt(f * f + w * w)
    f_plus, g = 0.5 * (f + rf), 0.5 * (1.0 + f / rf)
    return h * f_plus, dh * f_plus + h * g * (dspring + cp * drho * h * cd), h * g * damping
