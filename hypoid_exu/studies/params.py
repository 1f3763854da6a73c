"""A study's parameter: the library keyword, its unit and default, and its command-line flag.

:class:`StudyParam` is what a study module declares about each of its inputs; the study
registry (:mod:`.registry`) collects them and ``hypoid-exu study`` builds its flags from
them.  The default is the library's own (SI), so the command line cannot drift from it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = ["StudyParam", "PARAM_KINDS"]

#: how a flag's text is read: one number (``float``, ``int``, ``number``: a finite number
#: above ``low``), comma-separated numbers (``list``), a grid ``A:B:STEP`` (``grid``) or
#: one of ``choices`` (``choice``)
PARAM_KINDS = ("float", "int", "number", "list", "grid", "choice")


@dataclass(frozen=True, kw_only=True)
class StudyParam:
    """One input of a study.

    Parameters
    ----------
    name : str
        Keyword of the study's runner (its value in SI units).
    flag : str
        Command-line flag (``--loads-Nm``); its values are in ``unit``.
    unit : str
        Unit of the flag's values (``"Hz"``, ``"um"``, ``""`` for none).
    default : object
        The runner's default (SI), used when the flag is absent.
    help : str
        What the parameter is, with its unit; the studies it belongs to and the default
        are added by the command line.
    kind : str
        One of :data:`PARAM_KINDS`.
    scale : float
        Factor from the flag's unit to the runner's (1e-6 for µm to m).
    low : float, optional
        Every value must be above this (``number`` and ``list``), in the flag's unit.
    choices : tuple of str
        The allowed values of a ``choice``.
    example : str
        A valid flag value, for messages (``grid``).
    default_text : str, optional
        The default as the flag writes it, where it is not ``default / scale`` (e.g. a
        grid built by the runner).
    check : callable, optional
        ``check(flag, text, value)`` raises DesignError for a value the runner would
        refuse, in the flag's words.
    metavar : str, optional
        What the help shows for the value.
    """

    name: str
    flag: str
    unit: str
    default: Any
    help: str
    kind: str = "float"
    scale: float = 1.0
    low: float | None = None
    choices: tuple[str, ...] = ()
    example: str = ""
    default_text: str | None = None
    check: Callable[[str, str, Any], None] | None = field(default=None, compare=False)
    metavar: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in PARAM_KINDS:
            raise ValueError(f"parameter {self.name}: kind={self.kind!r}, expected one of"
                             f" {', '.join(PARAM_KINDS)}")
        if self.kind == "choice" and self.default not in self.choices:
            raise ValueError(f"parameter {self.name}: default {self.default!r} not in"
                             f" {self.choices}")

    def shown_default(self) -> str:
        """The default as the flag would be written (``41,46,51``, ``4000``, ``time``)."""
        if self.default_text is not None:
            return self.default_text
        value = self.default
        if isinstance(value, str):
            return value
        if isinstance(value, tuple | list):
            return ",".join(f"{v / self.scale:g}" for v in value)
        if isinstance(value, int) and self.scale == 1.0:
            return str(value)
        return f"{value / self.scale:g}"
