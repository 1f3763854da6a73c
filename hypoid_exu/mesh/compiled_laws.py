"""Compiled forms of the shipped force laws for the spinning kernel's pair loop.

Each law has a numba-compiled scalar function ``pair(p, c, ċ) -> (F, ∂F/∂c, ∂F/∂ċ)`` of
its parameters p (the numbers its ``compiled_form`` returns) and a module-level entry
``evaluate_<law>(blob, mode)`` that runs the generic loop
(:func:`hypoid_exu.mesh.compiled.evaluate` on the views of
:func:`hypoid_exu.mesh.compiled.unpack`) with it.  The entries sit at module level
so that numba caches their machine code (a closure would be compiled again in every
process); the laws import this module lazily, so that numba loads only when a kernel is
compiled.  The formulas are the laws' own: :func:`contact_pair` compiles
:func:`hypoid_exu.mesh.force_law.contact_force`, the function the law itself calls.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

from .compiled import evaluate, unpack
from .contact_force import contact_force

__all__ = ["contact_pair", "evaluate_contact", "evaluate_linear", "linear_pair"]

_contact = numba.njit(cache=True)(contact_force)


@numba.njit(cache=True)
def linear_pair(p: NDArray[np.float64], c: float, cd: float) -> tuple[float, float, float]:
    """:class:`~hypoid_exu.mesh.force_law.LinearMeshLaw` with p = [K_m, C_m]."""
    return p[0] * c + p[1] * cd, p[0], p[1]


@numba.njit(cache=True)
def contact_pair(p: NDArray[np.float64], c: float, cd: float) -> tuple[float, float, float]:
    """:class:`~hypoid_exu.mesh.force_law.ContactLaw` with p = [k_p, c_p, e, s, d]."""
    return _contact(p[0], p[1], p[2], p[3], p[4], c, cd)


@numba.njit(cache=True)
def evaluate_linear(b: NDArray[np.float64], mode: int) -> int:
    """The pair loop of the linear law."""
    inp, data, cells, force, jac, rows, work, relief = unpack(b)
    return evaluate(inp, mode, data, cells, force, jac, rows, work, relief, linear_pair)


@numba.njit(cache=True)
def evaluate_contact(b: NDArray[np.float64], mode: int) -> int:
    """The pair loop of the contact law."""
    inp, data, cells, force, jac, rows, work, relief = unpack(b)
    return evaluate(inp, mode, data, cells, force, jac, rows, work, relief, contact_pair)
