"""Tension in a linear mesh: the share of a window in which the teeth pull on each other.

The paper's linear mesh is a two-sided spring: it carries a negative normal force (the
teeth pulling on each other) as readily as a positive one.  Real teeth separate instead,
so a linear run whose tooth force (compression positive, −F_δ: docs/conventions.md)
drops below zero is outside the model's validity there,
however regular its numbers look (a 1st harmonic larger than the mean force with contact
loss 0).  Every linear run and sweep reports the share of its analysis window with
tension and, when there is any, a note that says so (:func:`tension_note`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["tension_fraction", "tension_note"]


def tension_fraction(force: ArrayLike) -> float:
    """Share of the samples of the tooth force ``force`` [N] (compression positive, e.g.
    ``TimeResponse.tooth_force``) below zero [-] (0 for an empty window)."""
    f = np.asarray(force, dtype=float)
    return float(np.mean(f < 0.0)) if f.size else 0.0


def tension_note(fraction: float, where: str = "the analysis window") -> str:
    """The note of a linear-law result whose tooth force is below zero over ``fraction``
    of ``where`` ("" when it never is)."""
    if not fraction > 0.0:
        return ""
    return (f"the linear law carries tension (mesh force below zero, the teeth pulling) over"
            f" {100.0 * fraction:.1f} % of {where}: real teeth would separate there, which"
            ' the linear law does not model; use [mesh] law = "contact" (and a preload that'
            " keeps the teeth together) for the separating mesh")
