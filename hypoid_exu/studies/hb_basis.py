"""The alternating frequency-time pieces of the harmonic balance (:mod:`.hb`): the time
samples of a period, the real Fourier basis on them and a force law evaluated on sampled
arrays of approach and rate."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..mesh.force_law import ContactLaw, LinearMeshLaw, MeshForceLaw

__all__ = ["samples_for", "law_arrays"]

def samples_for(harmonics: int) -> int:
    """Time samples per period of the AFT: the power of two ≥ 16·H (≥ 64); the contact
    law's kinks alias less than 1e-4 of the AC RMS at this density (measured: 24
    harmonics on 512 samples against 1024)."""
    return max(64, 1 << math.ceil(math.log2(16 * harmonics)))


def law_arrays(law: MeshForceLaw, c: NDArray[np.float64], cd: NDArray[np.float64]
               ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(F, ∂F/∂c, ∂F/∂ċ) of a force law on arrays of approach c [m] and rate ċ [m/s].

    :class:`~hypoid_exu.mesh.force_law.ContactLaw` and
    :class:`~hypoid_exu.mesh.force_law.LinearMeshLaw` in numpy (the same formulas as
    their scalar methods, smoothing and damping build-up included); any other law through
    its own ``force``/``tangent`` sample by sample.
    """
    if isinstance(law, LinearMeshLaw):
        return (law.stiffness * c + law.damping * cd, np.full_like(c, law.stiffness),
                np.full_like(c, law.damping))
    if not isinstance(law, ContactLaw):
        f = np.array([law.force(a, b, 0.0, 0.0) for a, b in zip(c, cd, strict=True)])
        kd = np.array([law.tangent(a, b, 0.0, 0.0) for a, b in zip(c, cd, strict=True)])
        return f, kd[:, 0], kd[:, 1]
    k, e, s, d = law.pair_stiffness, law.exponent, law.smoothing, law.damping_depth
    if s > 0.0:
        root = np.sqrt(c * c + s * s)
        cp, h, dh = 0.5 * (c + root), 0.5 * (1.0 + c / root), 0.5 * s * s / root ** 3
    else:
        cp, h, dh = np.maximum(c, 0.0), (c > 0.0).astype(float), np.zeros_like(c)
    spring = k * cp ** e
    dspring = e * k * np.maximum(cp, 0.0) ** (e - 1.0) * h
    if d > 0.0:
        u = np.clip(cp / d, 0.0, 1.0)
        rho = u * u * (3.0 - 2.0 * u)
        drho = np.where(u < 1.0, 6.0 * u * (1.0 - u) / d, 0.0)
    else:
        rho, drho = (cp > 0.0).astype(float) if s == 0.0 else np.ones_like(c), np.zeros_like(c)
    damping = law.pair_damping * rho
    f = spring + damping * cd
    if s > 0.0:
        ks = k * s
        rf = np.sqrt(f * f + ks * ks)
        fp, g = 0.5 * (f + rf), 0.5 * (1.0 + f / rf)
    else:
        fp, g = np.maximum(f, 0.0), (f > 0.0).astype(float)
    return (h * fp, dh * fp + h * g * (dspring + law.pair_damping * drho * h * cd),
            h * g * damping)


def _fourier_basis(samples: int, harmonics: int
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(E, dE/dθ) on ``samples`` points of a period: c(θ_n) = E[n]·x, (samples, 2H+1)."""
    theta = 2.0 * np.pi * np.arange(samples) / samples
    k = np.arange(1, harmonics + 1)
    e = np.empty((samples, 2 * harmonics + 1))
    de = np.zeros_like(e)
    e[:, 0] = 1.0
    e[:, 1::2] = np.cos(np.outer(theta, k))
    e[:, 2::2] = np.sin(np.outer(theta, k))
    de[:, 1::2] = -k * e[:, 2::2]
    de[:, 2::2] = k * e[:, 1::2]
    return e, de
