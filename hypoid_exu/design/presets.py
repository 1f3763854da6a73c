"""Designs shipped inside the package (``hypoid_exu/design/presets/*.toml``)."""

from __future__ import annotations

from importlib import resources

from ..errors import DesignError
from .io import design_from_dict
from .spec import GearSetDesign

__all__ = ["DEFAULT_PRESET", "preset_names", "preset_text", "load_preset"]

#: the paper's baseline, used when no design is named
DEFAULT_PRESET = "cheng-lim-2001"


def _files():
    return resources.files("hypoid_exu.design").joinpath("presets")


def preset_names() -> list[str]:
    """Names of the shipped presets, sorted."""
    return sorted(p.name[:-5] for p in _files().iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """The TOML text of a preset, for a user to copy and edit."""
    names = preset_names()
    if name not in names:
        raise DesignError(f"preset = {name!r}: unknown (expected one of: {', '.join(names)})")
    return _files().joinpath(f"{name}.toml").read_text(encoding="utf-8")


def load_preset(name: str) -> GearSetDesign:
    """The validated design of a shipped preset."""
    import tomllib

    return design_from_dict(tomllib.loads(preset_text(name)))
