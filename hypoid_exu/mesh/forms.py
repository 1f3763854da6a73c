"""The user-function form of the mesh connector: which one a mesh can have.

One word for one concept: the *form* is how the connector's forces reach Exudyn —
``"symbolic"`` (the paper's linear fixed mesh: constant matrices and the TE as
``exudyn.symbolic`` coordinate loads, C++), ``"python"`` (Python user functions around the
kernel, any mesh) or ``"auto"`` (symbolic when the mesh has it, else python).  Pure
numerics: the choice depends only on the kernel and the TE, so it lives with them; the
Exudyn items that realise a form are in :mod:`hypoid_exu.mbs.connector`.
"""

from __future__ import annotations

from typing import Any

from ..errors import DesignError
from .excitation import SampledTE, TEExcitation
from .fixed_kernel import FixedMeshKernel
from .force_law import LinearMeshLaw
from .kernel_base import MeshKernel

__all__ = ["FORMS", "check_form", "is_linear_fixed", "no_symbolic_form", "resolve_form",
           "symbolic_form_unavailable"]

#: user-function forms: "symbolic" only for the linear fixed mesh, "python" always
FORMS = ("symbolic", "python", "auto")


def resolve_form(form: str, kernel: MeshKernel, excitation: TEExcitation | None,
                 *, argument: str = "form", caller: str = "mesh connector") -> str:
    """The form to build: "symbolic" only for the linear fixed mesh with a recordable TE.

    Parameters
    ----------
    form : str
        One of :data:`FORMS`.
    kernel : MeshKernel
        The mesh physics.
    excitation : TEExcitation or None
        The TE ε(t) [m].
    argument, caller : str
        The name under which the caller took the form and the caller's name, for the
        messages.

    Returns
    -------
    str
        "symbolic" or "python".
    """
    check_form(form, argument=argument, caller=caller)
    linear_fixed = is_linear_fixed(kernel)
    recordable = excitation is None or excitation.symbolic
    if form == "auto":
        return "symbolic" if linear_fixed and recordable else "python"
    if form == "symbolic" and not linear_fixed:
        raise DesignError(no_symbolic_form(argument, caller))
    if form == "symbolic" and not recordable:
        raise DesignError(f"{caller}: {type(excitation).__name__} has no symbolic form;"
                          f" use {argument}='python' (or 'auto')")
    return form


def symbolic_form_unavailable(kernel: MeshKernel, excitation: TEExcitation | None
                              ) -> str | None:
    """Why the faster symbolic form cannot be built for this mesh (None when it can).

    Parameters
    ----------
    kernel : MeshKernel
        The mesh physics.
    excitation : TEExcitation or None
        The TE ε(t) [m].

    Returns
    -------
    str or None
        The reason in words, for the note of a run whose ``"auto"`` form became
        ``"python"``.
    """
    if not is_linear_fixed(kernel):
        return ("the mesh reads all 12 node coordinates (contact law or spinning mesh), which"
                " exudyn's symbolic user functions cannot hold")
    if excitation is not None and not excitation.symbolic:
        what = ("a table sampled on the time-step grid" if isinstance(excitation, SampledTE)
                else f"a {type(excitation).__name__}")
        return f"the TE is {what}, which has no symbolic form"
    return None


def check_form(form: Any, *, argument: str, caller: str) -> None:
    """Refuse a form that is not one of :data:`FORMS`, naming the caller's argument."""
    if not isinstance(form, str) or form not in FORMS:
        raise DesignError(f"{caller}: {argument}={form!r}, expected one of"
                          f" {', '.join(FORMS)}")


def no_symbolic_form(argument: str, caller: str) -> str:
    """The refusal of the symbolic form for a mesh other than the linear fixed one."""
    return (f"{caller}: {argument}='symbolic' exists for the paper's linear fixed mesh"
            " only; the geometric and contact meshes read all 12 node coordinates, which"
            " exudyn 1.13.6's symbolic user functions cannot hold (docs/exudyn.md); use"
            f" {argument}='python' or 'auto'")


def is_linear_fixed(kernel: MeshKernel) -> bool:
    """The paper's linear fixed mesh (one row, linear law): the one with a symbolic form."""
    return (isinstance(kernel, FixedMeshKernel) and isinstance(kernel.law, LinearMeshLaw)
            and len(kernel.rows) == 1)
