"""Unit conversion factors, used only at the edges (design files, reports).

Multiply a value in the named unit by the factor to get SI: ``x_m = x_mm * MM``.
"""

from __future__ import annotations

import math

__all__ = ["MM", "DEG", "ARCSEC", "UM", "IN_LBF", "HZ_TO_RAD_S"]

MM = 1e-3  #: metre per millimetre
UM = 1e-6  #: metre per micrometre
DEG = math.pi / 180.0  #: radian per degree
ARCSEC = DEG / 3600.0  #: radian per arc second
IN_LBF = 0.112984829  #: newton metre per inch pound-force
HZ_TO_RAD_S = 2.0 * math.pi  #: (rad/s) per Hz
