"""Mode shapes and strain energies to show (Figs 4 and 5): the system, its modes and the
chosen mode numbers."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..linear.modal import ModalResult, critical_modes, modal_analysis
from ..linear.system import LinearSystem, build_linear_system

__all__ = ["ModeShapeStudy", "mode_shape_study"]


@dataclass(frozen=True, kw_only=True)
class ModeShapeStudy:
    """The modes of a design chosen for Figs 4-5.

    Parameters
    ----------
    system : LinearSystem
        The design's linear system, physical coordinates.
    modal : ModalResult
        Its modes.
    modes : tuple of int
        Chosen 1-based elastic mode numbers, ascending.
    """

    system: LinearSystem
    modal: ModalResult
    modes: tuple[int, ...]


def mode_shape_study(design: GearSetDesign,
                     modes: Sequence[int] | None = None) -> ModeShapeStudy:
    """Modal analysis of ``design`` and the modes to draw.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    modes : sequence of int, optional
        1-based elastic mode numbers; default the critical modes (largest T_r).

    Returns
    -------
    ModeShapeStudy
    """
    system = build_linear_system(design)
    modal = modal_analysis(system)
    if modes is None:
        return ModeShapeStudy(system=system, modal=modal, modes=critical_modes(modal))
    n = len(modal.omega)
    chosen = list(modes)
    bad = [m for m in chosen if not modal.n_rigid < m <= n]
    if not chosen or bad:
        raise DesignError(f"modes={chosen}: expected elastic mode numbers"
                          f" {modal.n_rigid + 1}..{n}")
    return ModeShapeStudy(system=system, modal=modal, modes=tuple(sorted(set(chosen))))
