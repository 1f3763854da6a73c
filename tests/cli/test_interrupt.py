"""Ctrl-C ends every command with one line and exit 130, even when the interrupt lands in
a callback that swallows it (dask's garbage-collection callback prints "Exception ignored"
and goes on: the run would otherwise finish and exit 0)."""

from __future__ import annotations

import os
import signal
import time

import pytest

import hypoid_exu.cli.designs as designs_command
from hypoid_exu.cli.interrupt import REPEAT_S
from hypoid_exu.cli.main import main


def _swallow_one_interrupt() -> None:
    """What an ignoring callback does: the KeyboardInterrupt is raised and dropped."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)  # the handler runs at the next bytecode boundary
    except KeyboardInterrupt:
        pass


def test_a_swallowed_interrupt_is_raised_again_while_the_command_runs(monkeypatch, capsys):
    reached_end = []

    def long_command(args):
        _swallow_one_interrupt()
        for _ in range(int(10 * REPEAT_S / 0.05)):  # a run of 10 repeat periods
            time.sleep(0.05)
        reached_end.append(True)
        return 0

    monkeypatch.setattr(designs_command, "run", long_command)
    start = time.monotonic()
    assert main(["designs"]) == 130
    # stopped by the repeated interrupt within about one period, not at the run's end
    assert not reached_end and time.monotonic() - start < 5 * REPEAT_S
    err = capsys.readouterr().err
    assert err == "hypoid-exu designs: interrupted\n"


def test_a_command_that_returns_after_a_swallowed_interrupt_exits_130(monkeypatch, capsys):
    def short_command(args):
        _swallow_one_interrupt()
        return 0

    monkeypatch.setattr(designs_command, "run", short_command)
    assert main(["designs"]) == 130
    assert capsys.readouterr().err == "hypoid-exu designs: interrupted\n"


def test_the_guard_leaves_the_signal_handlers_as_it_found_them(monkeypatch):
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGALRM)
    monkeypatch.setattr(designs_command, "run", lambda args: 0)
    assert main(["designs"]) == 0
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGALRM)) == before
    with pytest.raises(KeyboardInterrupt):  # the default again outside a command
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)
