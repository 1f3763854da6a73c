"""Ctrl-C that always ends the command: one line "interrupted" and exit code 130.

Python turns SIGINT into a KeyboardInterrupt in whatever code the main thread runs at
that moment.  When that is a callback whose exceptions are ignored (a garbage-collection
callback of the dask pool prints "Exception ignored in ..." and goes on), the interrupt is
lost and the run would finish as if nothing had happened.  :func:`interrupt_guard`
therefore remembers the request, raises the interrupt again every :data:`REPEAT_S`
seconds until the command has ended, and :func:`interrupt_requested` lets the command
line answer 130 even when the command returned normally after a lost interrupt.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["REPEAT_S", "interrupt_guard", "interrupt_requested"]

#: seconds between the repeated interrupts after Ctrl-C, until the command has ended
REPEAT_S = 1.0

_requested = False


def _on_interrupt(signum: int, frame: Any) -> None:
    global _requested
    _requested = True
    signal.setitimer(signal.ITIMER_REAL, REPEAT_S, REPEAT_S)
    raise KeyboardInterrupt


def _on_repeat(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def interrupt_requested() -> bool:
    """True once Ctrl-C was pressed; stops the repeated interrupts."""
    if hasattr(signal, "setitimer"):
        signal.setitimer(signal.ITIMER_REAL, 0.0)
    return _requested


@contextmanager
def interrupt_guard() -> Iterator[None]:
    """Within the block, Ctrl-C is remembered and repeated until the block ends (main
    thread on a system with interval timers; elsewhere the default behaviour)."""
    global _requested
    if threading.current_thread() is not threading.main_thread() or not hasattr(
            signal, "setitimer"):
        yield
        return
    _requested = False
    old_int = signal.signal(signal.SIGINT, _on_interrupt)
    old_alarm = signal.signal(signal.SIGALRM, _on_repeat)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old_alarm)
        signal.signal(signal.SIGINT, old_int)
