"""A case of the runner and its key: ``func(**inputs)``, named by a hash of the function,
its inputs in a canonical form and the result-format version."""

from __future__ import annotations

import dataclasses
import enum
import functools
import hashlib
import json
import os
import sys
from collections.abc import Callable, Mapping
from importlib import metadata
from typing import Any

import numpy as np

from ...design.io import design_to_dict
from ...design.spec import GearSetDesign
from ...progress import Progress

__all__ = ["Case", "case_key", "canonical_inputs", "KEY_LENGTH"]

#: hex digits of a case key (80 bits of the sha256)
KEY_LENGTH = 20
@functools.cache
def _package_version() -> str:
    try:
        return metadata.version("hypoid-exu")
    except metadata.PackageNotFoundError:  # run from a source tree that is not installed
        return "unknown"


def _function_name(func: Callable[..., Any]) -> str:
    """``module:qualname`` of a module-level function; raises TypeError for any other."""
    module = getattr(func, "__module__", None)
    qualname = getattr(func, "__qualname__", None)
    if not callable(func) or not module or not qualname or "<" in qualname:
        raise TypeError(f"Case func={func!r}: expected a module-level function (a worker"
                        " imports it by name)")
    found: Any = sys.modules.get(module)
    for part in qualname.split("."):
        found = getattr(found, part, None)
    if found is not func:
        raise TypeError(f"Case func={func!r}: expected a module-level function, found"
                        f" {module}.{qualname} is something else")
    return f"{module}:{qualname}"


def _float_text(x: Any) -> str:
    return repr(float(x))  # shortest text that reads back bit for bit


def _canonical(value: Any, where: str) -> Any:
    """A JSON-able form of ``value`` in which equal values are equal and different values
    differ: numbers exactly (floats by repr), arrays with dtype and shape, designs in
    their design-file form, dataclasses field by field.  Everything that is not a JSON
    string, integer, boolean, null or list is a one-key object naming its type."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return {"float": _float_text(value)}
    if isinstance(value, (complex, np.complexfloating)):
        return {"complex": [_float_text(value.real), _float_text(value.imag)]}
    if isinstance(value, enum.Enum):
        return {"enum": f"{type(value).__module__}:{type(value).__qualname__}.{value.name}"}
    if isinstance(value, np.ndarray):
        return _canonical_array(value, where)
    if isinstance(value, GearSetDesign):
        return {"design": _canonical(design_to_dict(value), where)}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        cls = type(value)
        return {"dataclass": f"{cls.__module__}:{cls.__qualname__}",
                "fields": {f.name: _canonical(getattr(value, f.name), f"{where}.{f.name}")
                           for f in dataclasses.fields(value)}}
    if isinstance(value, Mapping):
        for k in value:
            if not isinstance(k, str):
                raise TypeError(f"{where}: key {k!r} is not a string; a case input's"
                                " mappings need string keys")
        return {"dict": {k: _canonical(v, f"{where}[{k!r}]") for k, v in value.items()}}
    if isinstance(value, (list, tuple)):
        return [_canonical(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, os.PathLike):
        return {"path": os.fspath(value)}
    raise TypeError(f"{where} = {value!r}: a {type(value).__name__} cannot be keyed"
                    " (expected numbers, strings, arrays, designs, dataclasses, lists,"
                    " tuples or dicts of them)")


def _canonical_array(value: np.ndarray, where: str) -> dict[str, Any]:
    kind = value.dtype.kind
    flat = value.ravel().tolist()
    if kind == "f":
        data: list[Any] = [_float_text(x) for x in flat]
    elif kind == "c":
        data = [[_float_text(x.real), _float_text(x.imag)] for x in flat]
    elif kind in "biu":
        data = [int(x) for x in flat]
    else:
        raise TypeError(f"{where}: an array of dtype {value.dtype} cannot be keyed (expected"
                        " numbers)")
    return {"ndarray": {"dtype": value.dtype.name, "shape": list(value.shape), "data": data}}


def canonical_inputs(func: Callable[..., Any], inputs: Mapping[str, Any], *,
                     version: str = "1") -> str:
    """The canonical JSON text that :func:`case_key` hashes.

    Parameters
    ----------
    func : callable
        A module-level function.
    inputs : mapping
        Its keyword inputs.
    version : str
        Version of the result format of ``func``.

    Returns
    -------
    str
        Compact JSON, keys sorted, ASCII only: the function's ``module:qualname``, the
        inputs (:func:`case_key` says how each kind of value is written), ``version``
        and the installed version of hypoid-exu.
    """
    doc = {"function": _function_name(func),
           "inputs": {k: _canonical(v, f"inputs[{k!r}]") for k, v in inputs.items()},
           "version": str(version), "package": _package_version()}
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def case_key(func: Callable[..., Any], inputs: Mapping[str, Any], *,
             version: str = "1") -> str:
    """Key of a case: the first :data:`KEY_LENGTH` hex digits of the sha256 of
    :func:`canonical_inputs`.

    Floats enter by their repr (so 0.1 and 0.1 + 1e-17 differ only if their doubles do),
    numpy arrays by dtype, shape and values, designs by their design-file form
    (:func:`hypoid_exu.design.io.design_to_dict`), other dataclasses field by field;
    lists and tuples alike.  The key is the same in every process and on every machine
    that has the same version of hypoid-exu.

    Parameters
    ----------
    func, inputs, version
        As for :func:`canonical_inputs`.

    Returns
    -------
    str
    """
    text = canonical_inputs(func, inputs, version=version)
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:KEY_LENGTH]


def _short(value: Any) -> str:
    if isinstance(value, GearSetDesign):
        return f"design {value.name!r}"
    if isinstance(value, np.ndarray):
        return f"array of shape {value.shape}"
    if isinstance(value, (float, np.floating)):
        return f"{float(value):g}"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


@dataclasses.dataclass(frozen=True, eq=False)
class Case:
    """One independent computation: ``func(**inputs)``.

    Parameters
    ----------
    func : callable
        A module-level function (a worker process imports it by name); its inputs and
        its result must pickle.
    inputs : mapping
        Keyword inputs of ``func``: numbers, strings, numpy arrays, designs, dataclasses
        and lists, tuples or string-keyed dicts of them (copied).
    label : str
        Name of the case in messages (default: the function and its inputs).
    version : str
        Version of the result format of ``func``: change it when a result computed
        before would be wrong now, and the cache computes anew.
    progress_keyword : str, optional
        Keyword under which ``func`` takes a progress callback
        (:mod:`hypoid_exu.progress`): given when the case is computed in this process,
        so that a serial run reports progress inside each case.  Not part of the key.
    estimate_s : float, optional
        Rough compute time of the case on one core [s], if known: a default local pool
        starts only for cases whose estimates add up to :data:`POOL_PAYS_S` or more
        (:class:`CasePool`).  Not part of the key.

    Attributes
    ----------
    key : str
        :func:`case_key` of the case; cases compare equal when their keys are.

    Raises
    ------
    TypeError
        ``func`` is not a module-level function, or an input cannot be keyed.
    """

    func: Callable[..., Any]
    inputs: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    label: str = ""
    version: str = "1"
    progress_keyword: str | None = None
    estimate_s: float | None = None
    key: str = dataclasses.field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.inputs, Mapping) or not all(isinstance(k, str)
                                                           for k in self.inputs):
            raise TypeError(f"Case inputs={self.inputs!r}: expected a mapping of keyword"
                            " names to values")
        if self.estimate_s is not None and not (isinstance(self.estimate_s, (int, float))
                                                and 0.0 <= self.estimate_s < float("inf")):
            raise TypeError(f"Case estimate_s={self.estimate_s!r}: expected seconds >= 0 or"
                            " None")
        object.__setattr__(self, "inputs", dict(self.inputs))
        object.__setattr__(self, "key", case_key(self.func, self.inputs,
                                                 version=self.version))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Case) and other.key == self.key

    def __hash__(self) -> int:
        return hash(self.key)

    @property
    def name(self) -> str:
        """The case in messages: its label, or the function and its inputs."""
        if self.label:
            return f"case {self.label!r}"
        args = ", ".join(f"{k}={_short(v)}" for k, v in self.inputs.items())
        return f"case {self.func.__qualname__}({args})"

    def compute(self, progress: Progress | None = None) -> Any:
        """``func(**inputs)`` in this process, with ``progress`` if the case takes one."""
        if self.progress_keyword is None or progress is None:
            return self.func(**self.inputs)
        return self.func(**self.inputs, **{self.progress_keyword: progress})
