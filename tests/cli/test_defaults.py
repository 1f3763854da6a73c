"""The command line's defaults are the library's: a flag left out runs what the Python
call with the argument left out runs.  Some defaults are copied into the command modules
so that ``hypoid-exu --help`` does not import numpy and Exudyn; this ties each copy to its
source."""

from __future__ import annotations

import inspect

import pytest

from hypoid_exu.cli.main import build_parser


def _default(command: str, dest: str):
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices[command].get_default(dest)


def _parameter_default(func, name: str):
    return inspect.signature(func).parameters[name].default


def _ints(text: str) -> tuple[int, ...]:
    return tuple(int(t) for t in text.split(","))


def test_step_budget_is_the_planning_default():
    from hypoid_exu.planning import DEFAULT_MAX_STEPS
    from hypoid_exu.studies.broadband import run_broadband
    from hypoid_exu.studies.harmonic import run_harmonic
    from hypoid_exu.studies.runup import run_runup

    assert _default("simulate", "max_steps") == DEFAULT_MAX_STEPS
    assert float(_default("runup", "max_steps")) == DEFAULT_MAX_STEPS
    for func in (run_harmonic, run_broadband, run_runup):
        assert _parameter_default(func, "max_steps") == DEFAULT_MAX_STEPS, func.__name__


def test_broadband_resolution_is_the_library_default():
    from hypoid_exu.cli import simulate
    from hypoid_exu.studies.broadband import run_broadband

    assert simulate._DEFAULT_RESOLUTION_HZ == _parameter_default(run_broadband,
                                                                  "resolution_hz")


@pytest.mark.parametrize("command, func_path", [
    ("campbell", "hypoid_exu.studies.campbell_diagram:campbell"),
    ("runup", "hypoid_exu.studies.runup:run_runup"),
])
def test_mesh_orders_are_the_library_default(command, func_path):
    import importlib

    module, name = func_path.split(":")
    func = getattr(importlib.import_module(module), name)
    assert _ints(_default(command, "orders")) == tuple(_parameter_default(func, "orders"))


def test_linear_frequency_grid_is_one_grid():
    from hypoid_exu.studies.parametric import DEFAULT_GRID

    grid = (_default("frf", "fmin"), _default("frf", "fmax"), _default("frf", "points"))
    assert grid == DEFAULT_GRID
