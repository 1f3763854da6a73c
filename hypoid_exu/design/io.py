"""Read, validate and write design files (TOML).

The keys are the public contract of ``shared/spec/design-file.md`` / ``docs/design-file.md``.
Every problem is reported as one :class:`~hypoid_exu.errors.DesignError` line naming the
key, the value and what was expected.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import fields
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
    PinionMachineSettings,
    check_field,
)

__all__ = ["load_design", "design_from_dict", "design_to_dict", "dumps_toml", "save_design"]

_TOP_KEYS = {"name", "source"}
_SECTIONS: dict[str, type] = {
    "mesh": MeshSpec,
    "pinion": BodySpec,
    "gear": BodySpec,
    "engine": EngineSpec,
    "load": LoadSpec,
    "damping": DampingSpec,
    "gearset": GearSetBlank,
    "gear_machine": GearMachineSettings,
    "pinion_machine": PinionMachineSettings,
}
_REQUIRED_SECTIONS = ("mesh", "pinion", "gear", "engine", "load")


def _schema(cls: type) -> dict[str, Any]:
    """TOML key -> dataclass field of a section class."""
    return {f.metadata["toml"]: f for f in fields(cls) if "toml" in f.metadata}


def _read_section(name: str, table: Any) -> dict[str, Any]:
    """Check one table: keys known, required present, values valid; return SI kwargs."""
    cls = _SECTIONS[name]
    if not isinstance(table, dict):
        raise DesignError(f"[{name}] = {table!r}: expected a table")
    schema = _schema(cls)
    for key in table:
        if key not in schema:
            known = ", ".join(schema)
            raise DesignError(f"[{name}] {key} = {table[key]!r}: unknown key (known: {known})")
    kwargs: dict[str, Any] = {}
    for key, f in schema.items():
        optional = f.metadata.get("has_default") or (
            name == "mesh" and key in ("point_mm", "normal")
        )
        if key not in table:
            if optional:
                continue
            raise DesignError(f"[{name}] {key}: missing (expected {f.metadata['kind']} "
                              f"[{f.metadata['unit']}])")
        value = check_field(name, key, f.metadata["kind"], table[key])
        factor = f.metadata["factor"]
        if factor != 1.0:
            value = value * factor
        kwargs[f.name] = value
    if name == "mesh" and kwargs.get("source", "explicit") == "explicit":
        for key in ("point_mm", "normal"):
            if key not in table:
                raise DesignError(f'[mesh] {key}: missing, required when source = "explicit"')
    if name == "damping":
        model = kwargs.get("model", "stiffness_proportional")
        if model == "stiffness_proportional" and "beta_s" not in table:
            raise DesignError('[damping] beta_s: missing, required for model = '
                              '"stiffness_proportional"')
        if model == "modal" and "ratio" not in table:
            raise DesignError('[damping] ratio: missing, required for model = "modal"')
    return kwargs


def design_from_dict(data: dict[str, Any]) -> GearSetDesign:
    """Build a validated :class:`GearSetDesign` from the parsed TOML mapping."""
    if not isinstance(data, dict):
        raise DesignError(f"design = {data!r}: expected a TOML table")
    for key in data:
        if key not in _TOP_KEYS and key not in _SECTIONS:
            raise DesignError(
                f"{key} = {data[key]!r}: unknown key or table (known: "
                + ", ".join(sorted(_TOP_KEYS)) + ", " + ", ".join(f"[{s}]" for s in _SECTIONS)
                + ")"
            )
    name = check_field("", "name", "str", data.get("name", ""))
    source = data.get("source", "")
    if not isinstance(source, str):
        raise DesignError(f"source = {source!r}: expected a string")
    for sec in _REQUIRED_SECTIONS:
        if sec not in data:
            raise DesignError(f"[{sec}]: missing table")
    parts: dict[str, Any] = {}
    offset = None
    for sec in _SECTIONS:
        if sec not in data:
            continue
        table = data[sec]
        if sec == "gearset" and isinstance(table, dict) and set(table) <= {"offset_mm"}:
            # only the offset: enough for the dynamics (design-file.md)
            if "offset_mm" in table:
                offset = check_field("gearset", "offset_mm", "finite", table["offset_mm"]) * 1e-3
            continue
        kwargs = _read_section(sec, table)
        if sec in ("pinion", "gear"):
            kwargs["role"] = sec
        parts[sec] = _SECTIONS[sec](**kwargs)
    if "damping" not in parts:
        raise DesignError("[damping]: missing table (model and beta_s or ratio)")
    return GearSetDesign(name=name, source=source, offset=offset, **parts)


def load_design(path: str | Path) -> GearSetDesign:
    """Read and validate a design file."""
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
    """Design-file mapping (file units) of a design; inverse of :func:`design_from_dict`."""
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
        out["gearset"] = {"offset_mm": design.offset_m * 1e3}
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
    """Serialise a design mapping (one level of tables) as TOML text."""
    lines = [f"{k} = {_toml_value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for k, v in data.items():
        if isinstance(v, dict):
            lines.append("")
            lines.append(f"[{k}]")
            lines.extend(f"{kk} = {_toml_value(vv)}" for kk, vv in v.items())
    return "\n".join(lines) + "\n"


def save_design(design: GearSetDesign, path: str | Path) -> None:
    """Write a design file completely or not at all (temporary file, then rename)."""
    p = Path(path)
    text = dumps_toml(design_to_dict(design))
    tmp = p.with_name(p.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(p)
