"""Library messages in command-line terms: parameter names (``step=``) become the flags
(``--step``) of the subcommand that passed them.

The library names the parameters it was given (``max_steps=``, ``verbose=True``); only
the command line knows which flag set a parameter, so each subcommand translates the
messages of the errors it lets through with a small table.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

from ..errors import HypoidExuError

__all__ = ["to_flags", "flag_errors"]


def to_flags(message: str, flags: Mapping[str, str]) -> str:
    """Replace ``name=value`` by ``--flag value`` and a bare ``name=`` by ``--flag``.

    ``name=True`` of a switch becomes the bare flag.  Only names in ``flags`` directly
    followed by ``=`` are touched (``max_steps = 5e+06`` in a sentence stays).
    """
    if not flags:
        return message
    names = "|".join(re.escape(n) for n in sorted(flags, key=len, reverse=True))

    def sub(m: re.Match[str]) -> str:
        flag, value = flags[m.group(1)], m.group(2)
        if not value or value == "True":
            return flag
        return f"{flag} {value}"

    return re.sub(rf"(?<![\w-])({names})=(True\b|[^\s,;:)]*)", sub, message)


@contextmanager
def flag_errors(flags: Mapping[str, str]) -> Iterator[None]:
    """Re-raise a :class:`HypoidExuError` with its message in terms of ``flags``."""
    try:
        yield
    except HypoidExuError as exc:
        text = str(exc)
        new = to_flags(text, flags)
        if new == text:
            raise
        raise type(exc)(new) from exc
