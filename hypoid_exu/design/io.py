"""Read and write design files (TOML).

The keys are a public contract, listed in docs/design-file.md.  The reader checks the
structure (known tables and keys, required keys present), converts the values to SI and
constructs the dataclasses of :mod:`.spec`, whose ``__post_init__`` validates every value
once.  Every problem is reported as one :class:`~hypoid_exu.errors.DesignError` line
naming the key, the value and what was expected.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import MISSING
from pathlib import Path
from typing import Any

from ..errors import DesignError
from .spec import (
    BodySpec,
    DampingSpec,
    EngineSpec,
    GearMachineSettings,
    GearSetBlank,
    GearSetDesign,
    LoadSpec,
    MeshSpec,
    PinionCoastMachineSettings,
    PinionMachineSettings,
    file_keys,
)

__all__ = ["load_design", "design_from_dict", "design_to_dict", "dumps_toml", "save_design"]

_TOP_KEYS = {"name", "source"}
_SECTIONS: dict[str, type[Any]] = {
    "mesh": MeshSpec,
    "pinion": BodySpec,
    "gear": BodySpec,
    "engine": EngineSpec,
    "load": LoadSpec,
    "damping": DampingSpec,
    "gearset": GearSetBlank,
    "gear_machine": GearMachineSettings,
    "pinion_machine": PinionMachineSettings,
    "pinion_machine_coast": PinionCoastMachineSettings,
}
_REQUIRED_SECTIONS = ("mesh", "pinion", "gear", "engine", "load")
#: a [gearset] table of only this key makes a dynamics-only design (docs/design-file.md)
_OFFSET_KEY = "offset_mm"


def _section_kwargs(name: str, table: Any) -> dict[str, Any]:
    """Constructor arguments (SI, not yet validated) of one table; checks that the keys
    are known and the required ones present."""
    if not isinstance(table, dict):
        raise DesignError(f"[{name}] = {table!r}: expected a table")
    schema = file_keys(_SECTIONS[name])
    for key in table:
        if key not in schema:
            known = ", ".join(schema)
            raise DesignError(f"[{name}] {key} = {table[key]!r}: unknown key (known: {known})")
    kwargs: dict[str, Any] = {}
    for key, (f, file_key) in schema.items():
        if key in table:
            kwargs[f.name] = file_key.to_si(table[key])
        elif f.default is MISSING and f.default_factory is MISSING:
            raise DesignError(f"[{name}] {key}: missing (expected {file_key.check.expected}"
                              f" [{file_key.file_unit}])")
    return kwargs


def _read_section(name: str, table: Any) -> Any:
    """The validated dataclass of one table."""
    kwargs = _section_kwargs(name, table)
    if name in ("pinion", "gear"):
        kwargs["role"] = name
    return _SECTIONS[name](**kwargs)


def _check_damping_keys(damping: DampingSpec, table: dict[str, Any]) -> None:
    """The key its model uses must be given (the dataclass defaults it to 0)."""
    if damping.model == "stiffness_proportional" and "beta_s" not in table:
        raise DesignError('[damping] beta_s: missing, required for model = '
                          '"stiffness_proportional"')
    if damping.model == "modal" and "ratio" not in table:
        raise DesignError('[damping] ratio: missing, required for model = "modal"')


def _check_top_level(data: Any) -> None:
    if not isinstance(data, dict):
        raise DesignError(f"design = {data!r}: expected a TOML table")
    for key in data:
        if key not in _TOP_KEYS and key not in _SECTIONS:
            raise DesignError(
                f"{key} = {data[key]!r}: unknown key or table (known: "
                + ", ".join(sorted(_TOP_KEYS)) + ", " + ", ".join(f"[{s}]" for s in _SECTIONS)
                + ")"
            )
    for sec in _REQUIRED_SECTIONS:
        if sec not in data:
            raise DesignError(f"[{sec}]: missing table")


def _is_offset_only(table: Any) -> bool:
    return isinstance(table, dict) and set(table) <= {_OFFSET_KEY}


def design_from_dict(data: dict[str, Any]) -> GearSetDesign:
    """Build a validated design from the parsed TOML mapping.

    Parameters
    ----------
    data : dict
        The design file as parsed by :mod:`tomllib`: top-level ``name``, ``source`` and
        one table per section, values in the units of the keys (mm, deg, kg, N/m, ...).

    Returns
    -------
    GearSetDesign
        The design in SI units (m, kg, rad, N/m, N m/rad, s).

    Raises
    ------
    DesignError
        One line naming the first bad key, its value and what was expected.
    """
    _check_top_level(data)
    parts: dict[str, Any] = {}
    for sec in _SECTIONS:
        if sec in data and not (sec == "gearset" and _is_offset_only(data[sec])):
            parts[sec] = _read_section(sec, data[sec])
    if "damping" not in parts:
        raise DesignError("[damping]: missing table (model and beta_s or ratio)")
    _check_damping_keys(parts["damping"], data["damping"])
    return GearSetDesign(name=data.get("name", ""), source=data.get("source", ""),
                         offset=_offset(data, parts.get("gearset")), **parts)


def _offset(data: dict[str, Any], gearset: GearSetBlank | None) -> Any:
    """Hypoid offset E [m] (unchecked) from a full or an offset-only [gearset] table."""
    if gearset is not None:
        return gearset.offset
    table = data.get("gearset", {})
    if _OFFSET_KEY not in table:
        raise DesignError("[gearset] offset_mm: missing, the dynamic model needs the offset E")
    return file_keys(GearSetBlank)[_OFFSET_KEY][1].to_si(table[_OFFSET_KEY])


def load_design(path: str | Path) -> GearSetDesign:
    """Read and validate a design file.

    Parameters
    ----------
    path : str or Path
        A UTF-8 TOML design file (keys: docs/design-file.md).

    Returns
    -------
    GearSetDesign
        The design in SI units (m, kg, rad, N/m, N m/rad, s).

    Raises
    ------
    DesignError
        The file cannot be read, is not TOML, or a value is bad (one line).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise DesignError(f"design file {str(p)!r}: cannot be read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise DesignError(f"design file {str(p)!r}: not UTF-8 text") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignError(f"design file {str(p)!r}: not valid TOML ({exc})") from None
    return design_from_dict(data)


def design_to_dict(design: GearSetDesign) -> dict[str, Any]:
    """Design-file mapping of a design; inverse of :func:`design_from_dict`.

    Parameters
    ----------
    design : GearSetDesign
        A design in SI units.

    Returns
    -------
    dict
        Top-level ``name`` (and ``source`` if not empty) and one table per section, with
        the keys and units of the design file (mm, deg, kg, N/m, ...).  A dynamics-only
        design gets a ``[gearset]`` table of ``offset_mm`` only.
    """
    out: dict[str, Any] = {"name": design.name}
    if design.source:
        out["source"] = design.source
    for sec in _SECTIONS:
        part = getattr(design, sec)
        if part is None:
            continue
        table = part.to_dict()
        if sec == "mesh" and design.mesh.point is None:
            table.pop("point_mm", None)
            table.pop("normal", None)
        out[sec] = table
    if design.gearset is None:
        out["gearset"] = {_OFFSET_KEY: float(design.offset) * 1e3}
    return out


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise DesignError(f"cannot write non-finite value {value!r} to TOML")
        return repr(value)  # shortest repr: reads back bit for bit
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise DesignError(f"cannot write {value!r} to TOML")


def dumps_toml(data: dict[str, Any]) -> str:
    """Serialise a design mapping as TOML text.

    Parameters
    ----------
    data : dict
        Top-level values and tables of values (one level), e.g. from
        :func:`design_to_dict`; values in the units of their keys.  Floats are written
        in their shortest repr, so they read back bit for bit.

    Returns
    -------
    str
        TOML text, top-level keys first, ending in a newline.

    Raises
    ------
    DesignError
        A value TOML cannot hold (non-finite float, None, ...).
    """
    lines = [f"{k} = {_toml_value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append("")
            lines.append(f"[{k}]")
            lines.extend(f"{kk} = {_toml_value(vv)}" for kk, vv in v.items())
    return "\n".join(lines) + "\n"


def save_design(design: GearSetDesign, path: str | Path) -> None:
    """Write a design file completely or not at all (temporary file, then rename).

    Parameters
    ----------
    design : GearSetDesign
        The design (SI units); written in the file's units (:func:`design_to_dict`).
    path : str or Path
        The file to write; its folder must exist.
    """
    p = Path(path)
    text = dumps_toml(design_to_dict(design))
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(p)
