"""Progress of long runs: callbacks with the fraction done.

Library code prints nothing.  A long run (a time integration, a study, the
reproduction) takes an optional ``progress`` callable and calls it with the fraction
done, a float in [0, 1], now and then; what to show is the caller's business (the
command line draws a bar on a terminal, :mod:`hypoid_exu.cli.progress_bar`).  A run
made of parts hands each part a :func:`span` of its own callback.
"""

from __future__ import annotations

from collections.abc import Callable

__all__ = ["Progress", "span", "report"]

#: a progress callback: called with the fraction done, 0 to 1
Progress = Callable[[float], None]


def span(progress: Progress | None, start: float, stop: float) -> Progress | None:
    """The callback of a part that covers [start, stop] of its parent's progress.

    Parameters
    ----------
    progress : callable or None
        The parent's callback (None: no reporting, and None is returned).
    start, stop : float
        The part's share of the parent's progress, 0 <= start <= stop <= 1.

    Returns
    -------
    callable or None
    """
    if progress is None:
        return None
    width = stop - start

    def part(done: float) -> None:
        progress(start + width * min(1.0, max(0.0, done)))

    return part


def report(progress: Progress | None, done: float) -> None:
    """Call ``progress`` with ``done`` if there is one."""
    if progress is not None:
        progress(done)
