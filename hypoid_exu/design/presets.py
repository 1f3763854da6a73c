"""Designs shipped inside the package (``hypoid_exu/design/presets/*.toml``)."""

from __future__ import annotations

import tomllib
from importlib import resources
from importlib.resources.abc import Traversable

from ..errors import DesignError
from .io import design_from_dict
from .spec import GearSetDesign

__all__ = ["DEFAULT_PRESET", "preset_names", "preset_text", "load_preset"]

#: the paper's baseline, used when no design is named
DEFAULT_PRESET = "cheng-lim-2001"


def _files() -> Traversable:
    return resources.files("hypoid_exu.design").joinpath("presets")


def preset_names() -> list[str]:
    """Names of the shipped presets.

    Returns
    -------
    list of str
        Preset names (file names without ``.toml``), sorted.
    """
    return sorted(p.name[:-5] for p in _files().iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """The TOML text of a preset, for a user to copy and edit.

    Parameters
    ----------
    name : str
        One of :func:`preset_names`.

    Returns
    -------
    str
        The shipped file as it is, comments included (values in the units of the keys).

    Raises
    ------
    DesignError
        ``name`` is not a shipped preset.
    """
    names = preset_names()
    if name not in names:
        raise DesignError(f"preset = {name!r}: unknown (expected one of: {', '.join(names)})")
    return _files().joinpath(f"{name}.toml").read_text(encoding="utf-8")


def load_preset(name: str) -> GearSetDesign:
    """The validated design of a shipped preset.

    Parameters
    ----------
    name : str
        One of :func:`preset_names`, e.g. :data:`DEFAULT_PRESET`.

    Returns
    -------
    GearSetDesign
        The design in SI units (m, kg, rad, N/m, N m/rad, s).

    Raises
    ------
    DesignError
        ``name`` is not a shipped preset.
    """
    return design_from_dict(tomllib.loads(preset_text(name)))
