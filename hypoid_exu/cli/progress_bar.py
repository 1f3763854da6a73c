"""The progress bar of the command line: one line on stderr, redrawn in place.

Drawn only on a terminal (a log or a pipe gets no control characters) and only once a
run has lasted :data:`DELAY_S`, so that quick commands stay silent; ``--quiet`` turns it
off.  The bar is a :mod:`hypoid_exu.progress` callback: the library reports the fraction
done, the bar decides what to draw and when.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

from ..progress import Progress

__all__ = ["ProgressBar", "progress_bar"]

#: seconds a run must last before its bar appears
DELAY_S = 1.0
#: least interval between two redraws [s]
REDRAW_S = 0.1
WIDTH = 30


class ProgressBar:
    """``label [#########.....]  42 %  12 s`` on ``stream``, redrawn in place.

    Parameters
    ----------
    label : str
        What runs (e.g. ``"simulate 2000 rpm"``).
    stream : text stream
        Where to draw (stderr).
    """

    def __init__(self, label: str, stream: TextIO) -> None:
        self.label = label
        self.stream = stream
        self.start = time.monotonic()
        self._last = 0.0
        self._drawn = False

    def __call__(self, done: float) -> None:
        now = time.monotonic()
        if now - self.start < DELAY_S or (now - self._last < REDRAW_S and done < 1.0):
            return
        self._last = now
        done = min(1.0, max(0.0, done))
        full = int(round(done * WIDTH))
        self.stream.write(f"\r{self.label} [{'#' * full}{'.' * (WIDTH - full)}]"
                          f" {100 * done:3.0f} % {now - self.start:5.0f} s")
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        """Erase the bar (the command's own output follows on a clean line)."""
        if self._drawn:
            self.stream.write("\r\033[K")
            self.stream.flush()
            self._drawn = False


@contextmanager
def progress_bar(label: str, *, quiet: bool = False,
                 stream: TextIO | None = None) -> Iterator[Progress | None]:
    """A bar for the run inside the block, or None when quiet or not on a terminal.

    Parameters
    ----------
    label : str
        What runs.
    quiet : bool
        No bar (``--quiet``).
    stream : text stream, optional
        Where to draw (default stderr; drawn only if it is a terminal).
    """
    out = sys.stderr if stream is None else stream
    if quiet or not (hasattr(out, "isatty") and out.isatty()):
        yield None
        return
    bar = ProgressBar(label, out)
    try:
        yield bar
    finally:
        bar.close()
