"""Design-file keys: how a dataclass field is written in the design file.

Every field that is a design-file key carries a :class:`FileKey` in its metadata: the
TOML key (with the unit in its name), the validator of its admissible values
(:mod:`.validators`) and the factor from the file's unit to SI.  ``__post_init__`` of
:class:`_Spec`, the base of every section dataclass, runs each field's validator once, on
the value converted back to the file's units, so a bad value is reported with its
design-file key whether it came from a file (the reader converts to SI and constructs) or
from Python (direct construction, ``dataclasses.replace``).
"""

from __future__ import annotations

from dataclasses import MISSING, Field, dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from .validators import Number, NumberList, Validator, Vector3, WholeNumber, is_number

__all__ = ["FileKey", "file_keys"]


def _as_typed(x: float) -> float:
    """``x_file * factor / factor`` may differ from ``x_file`` in the last bit; 15
    significant digits give back the number as it was typed in the file."""
    return float(f"{x:.15g}")


@dataclass(frozen=True)
class FileKey:
    """How one dataclass field is written in the design file.

    Parameters
    ----------
    name : str
        The TOML key; a dimensional key carries its unit in its name (``face_width_mm``).
    check : Validator
        Admissible values, in the file's units.
    factor : float
        SI value = file value * ``factor`` (``MM``, ``DEG``, or 1).
    file_unit : str
        Unit of the value in the file, for messages (``"mm"``, ``"-"``).
    """

    name: str
    check: Validator
    factor: float = 1.0
    file_unit: str = "-"

    def to_si(self, value: Any) -> Any:
        """The value of the file in SI (floats for numbers, a list for a vector).

        A value of the wrong kind is returned unchanged: the dataclass's validator
        reports it with the key.
        """
        if isinstance(self.check, Number) and is_number(value):
            return float(value) * self.factor
        if (isinstance(self.check, Vector3) and isinstance(value, (list, tuple))
                and all(is_number(v) for v in value)):
            return [float(v) * self.factor for v in value]
        if (isinstance(self.check, NumberList) and isinstance(value, (list, tuple))
                and all(is_number(v) for v in value)):
            if isinstance(self.check.element, WholeNumber):
                return tuple(value)  # orders stay whole numbers (checked by the validator)
            return tuple(float(v) * self.factor for v in value)
        return value

    def in_file_units(self, value: Any) -> Any:
        """An SI field value in the file's units as typed (what validators and messages
        see): the inverse of :meth:`to_si`; values of the wrong kind are unchanged."""
        if isinstance(self.check, Number) and is_number(value):
            return self._scalar_in_file_units(value)
        if isinstance(self.check, Vector3):
            items = value.tolist() if isinstance(value, np.ndarray) and value.ndim == 1 else value
            if isinstance(items, (list, tuple)) and all(is_number(v) for v in items):
                return [self._scalar_in_file_units(v) for v in items]
        if isinstance(self.check, NumberList) and isinstance(value, (list, tuple)):
            if isinstance(self.check.element, WholeNumber):
                return list(value)
            return [self._scalar_in_file_units(v) if is_number(v) else v for v in value]
        return value

    def _scalar_in_file_units(self, value: int | float | np.integer | np.floating) -> Any:
        if self.factor == 1.0:
            return value
        return _as_typed(float(value) / self.factor)

    def to_file(self, value: Any) -> Any:
        """An SI field value as written to the file (exact division, no rounding)."""
        if isinstance(value, np.ndarray):
            return [float(v) / self.factor for v in value]
        if isinstance(self.check, NumberList):
            if isinstance(self.check.element, WholeNumber):
                return [int(v) for v in value]
            return [float(v) / self.factor for v in value]
        if isinstance(self.check, WholeNumber) and is_number(value):
            return int(value)
        if isinstance(self.check, Number) and is_number(value):
            return float(value) / self.factor
        return value


def _key(toml: str, check: Validator, factor: float = 1.0, *, file_unit: str = "-",
         default: Any = MISSING) -> Any:
    """A dataclass field that is the design-file key ``toml`` (optional if ``default``)."""
    return field(default=default, metadata={"key": FileKey(toml, check, factor, file_unit)})


def file_keys(cls: Any) -> dict[str, tuple[Field[Any], FileKey]]:
    """TOML key -> (dataclass field, FileKey) of a spec class, in field order."""
    return {f.metadata["key"].name: (f, f.metadata["key"]) for f in fields(cls)
            if "key" in f.metadata}


class _Spec:
    """Shared behaviour of the section dataclasses: validation and the file form."""

    __dataclass_fields__: ClassVar[dict[str, Field[Any]]]
    #: the design-file table, used in messages
    _section: ClassVar[str] = ""

    @property
    def _where(self) -> str:
        return self._section

    def __post_init__(self) -> None:
        self._check_fields()

    def _check_fields(self) -> None:
        """Run each key's validator once; ``None`` (an absent optional key) is skipped."""
        for f, key in file_keys(self).values():
            value = getattr(self, f.name)
            if value is None and f.default is None:
                continue
            key.check(f"[{self._where}] {key.name}", key.in_file_units(value), key.file_unit)

    def to_dict(self) -> dict[str, Any]:
        """Design-file form: TOML keys and units of the file."""
        return {key.name: key.to_file(getattr(self, f.name))
                for f, key in file_keys(self).values()}
