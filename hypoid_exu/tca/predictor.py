"""The predictor of the path continuation: cubic Hermite through two solutions.

Along a path of contact the start value of the next corrector solve is extrapolated from
the last two solutions and their tangents dx/dφ1′ (docs/tca.md, step 4).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["hermite_predict"]


def hermite_predict(phi_a: float, x_a: NDArray, dx_a: NDArray, phi_b: float, x_b: NDArray,
                    dx_b: NDArray, phi: float) -> NDArray[np.float64]:
    """Cubic Hermite extrapolation of x(φ) from two solutions with their tangents.

    Parameters
    ----------
    phi_a, phi_b : float
        Roll angles of the two solutions [rad].
    x_a, x_b : ndarray
        The solutions (any units).
    dx_a, dx_b : ndarray
        Their tangents dx/dφ [unit of x per rad].
    phi : float
        Where to predict [rad].

    Returns
    -------
    ndarray
        The predicted x(φ) [unit of x].
    """
    h = phi_b - phi_a
    t = (phi - phi_a) / h
    h00 = 2 * t**3 - 3 * t**2 + 1
    h10 = t**3 - 2 * t**2 + t
    h01 = -2 * t**3 + 3 * t**2
    h11 = t**3 - t**2
    return h00 * x_a + h10 * h * dx_a + h01 * x_b + h11 * h * dx_b
