"""The shared base of every public result: saved to JSON, loaded back, summarised, plotted.

A result is a frozen dataclass that derives from :class:`Result`.  The base writes its
constructor fields to a JSON file and reads them back exactly:

* numpy arrays keep their dtype, shape and every bit (the raw little-endian bytes in
  base64), numpy scalars stay numpy scalars;
* complex numbers, non-finite floats, tuples, dicts with any keys, paths and nested
  dataclasses (a result inside a result, a mesh table, a force law) are tagged objects;
* fields the dataclass computes itself (``field(init=False)``) are not written: the
  constructor computes them again on load.

``summary()`` is the lossy, unit-converted view for people and the CLI's ``--json`` (the
result's ``to_dict()`` where it has one, its keys are the public contract of
docs/design-file.md); ``save``/``load`` are the lossless form.  Each result declares its own
``plot(ax=None)``, a lazy import of :mod:`hypoid_exu.plotting` (the numeric core imports no
matplotlib).

Only dataclasses of this package are rebuilt on load, so a result file names no code
outside it.
"""

from __future__ import annotations

import base64
import dataclasses
import enum
import importlib
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Self

import numpy as np

from .errors import OutputError

__all__ = ["Result", "Axes", "FORMAT", "FORMAT_VERSION", "encode", "decode"]

#: the ``format`` entry of a result file, and its version
FORMAT = "hypoid-exu result"
FORMAT_VERSION = 1
#: the packages whose dataclasses a result file may name
TRUSTED_PACKAGES: tuple[str, ...] = (__name__.rpartition(".")[0],)
#: a matplotlib ``Axes`` (the numeric core does not import matplotlib to name its type)
Axes = Any


def _class_name(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def _array(value: np.ndarray, where: str) -> dict[str, Any]:
    if value.dtype.hasobject:
        raise OutputError(f"{where}: an array of Python objects cannot be saved (expected a"
                          " numeric or boolean array)")
    data = np.ascontiguousarray(value).astype(value.dtype.newbyteorder("<"), copy=False)
    return {"__ndarray__": base64.b64encode(data.tobytes()).decode("ascii"),
            "dtype": data.dtype.str, "shape": list(value.shape)}


def encode(value: Any, where: str = "result") -> Any:
    """``value`` as plain JSON data (tagged objects for what JSON lacks).

    Parameters
    ----------
    value : Any
        A result, or any field of one.
    where : str
        The field's path, for the error message (``"SpinningRun.response.time"``).

    Returns
    -------
    Any
        Dicts, lists, strings, finite floats, ints, booleans and None only.

    Raises
    ------
    OutputError
        A value of a type that cannot be rebuilt (a function, an open file, ...).
    """
    if isinstance(value, enum.Enum):  # before str and int: an enum may derive from them
        return {"__enum__": _class_name(type(value)), "name": value.name}
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.generic):
        return {**_array(np.asarray(value), where), "scalar": True}
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else {"__float__": repr(float(value))}
    if isinstance(value, complex):
        return {"__complex__": [encode(value.real, where), encode(value.imag, where)]}
    if isinstance(value, np.ndarray):
        return _array(value, where)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        cls = type(value)
        return {"__dataclass__": _class_name(cls),
                "fields": {f.name: encode(getattr(value, f.name), f"{where}.{f.name}")
                           for f in dataclasses.fields(value) if f.init}}
    if isinstance(value, tuple):
        return {"__tuple__": [encode(v, f"{where}[{i}]") for i, v in enumerate(value)]}
    if isinstance(value, list):
        return [encode(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, (set, frozenset)):
        tag = "__frozenset__" if isinstance(value, frozenset) else "__set__"
        return {tag: [encode(v, f"{where}{{}}") for v in sorted(value, key=repr)]}
    if isinstance(value, dict):
        return {"__dict__": [[encode(k, f"{where} key"), encode(v, f"{where}[{k!r}]")]
                             for k, v in value.items()]}
    if isinstance(value, Path):
        return {"__path__": str(value)}
    raise OutputError(f"{where}: a {type(value).__name__} cannot be saved to a result file"
                      " (expected numbers, strings, arrays, tuples, lists, dicts or"
                      " dataclasses of hypoid_exu)")


def _package_class(name: str, where: str) -> type:
    module, _, qualname = name.partition(":")
    if not any(module == p or module.startswith(f"{p}.") for p in TRUSTED_PACKAGES) or (
            not qualname):
        raise OutputError(f"{where}: class {name!r} is not one of hypoid_exu's")
    try:
        obj: Any = importlib.import_module(module)
        for part in qualname.split("."):
            obj = getattr(obj, part)
    except (ImportError, AttributeError):
        raise OutputError(f"{where}: class {name!r} does not exist in this version of"
                          " hypoid_exu") from None
    if not isinstance(obj, type):
        raise OutputError(f"{where}: {name!r} is not a class")
    return obj


def decode(data: Any, where: str = "result") -> Any:
    """The value :func:`encode` wrote (the inverse of :func:`encode`).

    Raises
    ------
    OutputError
        Data that no :func:`encode` writes, or a class that is not hypoid_exu's.
    """
    if data is None or isinstance(data, (bool, str, int, float)):
        return data
    if isinstance(data, list):
        return [decode(v, f"{where}[{i}]") for i, v in enumerate(data)]
    if not isinstance(data, dict):
        raise OutputError(f"{where}: unexpected {type(data).__name__} in a result file")
    try:
        if "__ndarray__" in data:
            raw = base64.b64decode(data["__ndarray__"], validate=True)
            arr = np.frombuffer(raw, dtype=np.dtype(data["dtype"])).reshape(data["shape"])
            arr = arr.astype(arr.dtype.newbyteorder("="))  # a writable copy, native order
            return arr[()] if data.get("scalar") else arr
        if "__float__" in data:
            return float(data["__float__"])
        if "__complex__" in data:
            re, im = data["__complex__"]
            return complex(decode(re, where), decode(im, where))
        if "__tuple__" in data:
            return tuple(decode(v, f"{where}[{i}]") for i, v in enumerate(data["__tuple__"]))
        if "__set__" in data:
            return {decode(v, where) for v in data["__set__"]}
        if "__frozenset__" in data:
            return frozenset(decode(v, where) for v in data["__frozenset__"])
        if "__dict__" in data:
            return {decode(k, f"{where} key"): decode(v, f"{where}[{k!r}]")
                    for k, v in data["__dict__"]}
        if "__path__" in data:
            return Path(data["__path__"])
        if "__enum__" in data:
            enum_cls: Any = _package_class(data["__enum__"], where)
            return enum_cls[data["name"]]
        if "__dataclass__" in data:
            cls = _package_class(data["__dataclass__"], where)
            if not dataclasses.is_dataclass(cls):
                raise OutputError(f"{where}: {data['__dataclass__']!r} is not a dataclass")
            name = cls.__qualname__
            fields = {k: decode(v, f"{name}.{k}") for k, v in data["fields"].items()}
            return cls(**fields)
    except (KeyError, TypeError, ValueError) as exc:
        raise OutputError(f"{where}: damaged entry in a result file ({exc})") from None
    raise OutputError(f"{where}: unexpected object with keys {sorted(data)} in a result file")


class Result:
    """Base of every public result dataclass: ``save``, ``load`` and ``summary``.

    A subclass is a ``@dataclass(frozen=True, kw_only=True)`` and defines ``plot(ax=None)``
    (a lazy import of :mod:`hypoid_exu.plotting`) and, where the CLI prints it,
    ``to_dict()``.
    """

    def summary(self) -> dict[str, Any]:
        """The unit-converted, lossy view (mm, degrees, µm where the keys say so): the
        result's ``to_dict()``, as the CLI's ``--json`` prints it."""
        to_dict = getattr(self, "to_dict", None)
        if to_dict is None:
            raise NotImplementedError(f"{type(self).__name__} has no summary")
        out: dict[str, Any] = to_dict()
        return out

    def save(self, path: str | Path) -> Path:
        """Write every constructor field to the JSON file ``path`` (completely or not at
        all); :meth:`load` reads it back exactly.

        Returns
        -------
        pathlib.Path
            The file written.

        Raises
        ------
        OutputError
            A field that cannot be saved, or a file that cannot be written.
        """
        path = Path(path)
        text = json.dumps({"format": FORMAT, "version": FORMAT_VERSION,
                           "class": _class_name(type(self)),
                           "result": encode(self, type(self).__name__)}, allow_nan=False)
        try:
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        except OSError as exc:
            raise OutputError(f"{path}: cannot write the result file ({exc.strerror})") from None
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, path)
        except OSError as exc:
            Path(tmp).unlink(missing_ok=True)
            raise OutputError(f"{path}: cannot write the result file ({exc.strerror})") from None
        return path

    @classmethod
    def load(cls, path: str | Path) -> Self:
        """Read a result written by :meth:`save`.

        Raises
        ------
        OutputError
            The file is missing, not a result file, damaged, or holds another result.
        """
        path = Path(path)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise OutputError(f"{path}: cannot read the result file ({exc.strerror})") from None
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise OutputError(f"{path}: not a result file (not JSON: {exc})") from None
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise OutputError(f"{path}: not a result file (expected \"format\": {FORMAT!r})")
        if data.get("version") != FORMAT_VERSION:
            raise OutputError(f"{path}: result file version {data.get('version')!r}, expected"
                              f" {FORMAT_VERSION}")
        result = decode(data.get("result"), str(path))
        if not isinstance(result, cls):
            raise OutputError(f"{path}: holds a {type(result).__name__}, expected a"
                              f" {cls.__name__}")
        return result
