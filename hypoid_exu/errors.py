"""Exception hierarchy of hypoid_exu.

Every error the package raises on purpose derives from :class:`HypoidExuError`; the CLI
turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

__all__ = [
    "HypoidExuError",
    "DesignError",
    "ConvergenceError",
    "ContactError",
    "SimulationError",
    "OutputError",
    "ClusterError",
]


class HypoidExuError(Exception):
    """Base class of all errors raised deliberately by hypoid_exu."""


class DesignError(HypoidExuError, ValueError):
    """A design value is missing, of the wrong type, or outside its admissible range."""


class ConvergenceError(HypoidExuError, RuntimeError):
    """An iterative solver (TCA contact solve, eigen solve) did not converge."""


class ContactError(HypoidExuError, RuntimeError):
    """The tooth contact left the tooth blank or no contact exists."""


class SimulationError(HypoidExuError, RuntimeError):
    """A time integration failed or its settings cannot give a valid result."""


class OutputError(HypoidExuError, OSError):
    """An output file or folder cannot be created or written (exists as a file, no
    permission, ...)."""


class ClusterError(HypoidExuError, RuntimeError):
    """The processes that run independent cases cannot be had or were lost: a bad worker
    count, a dask scheduler that does not answer, a case whose workers kept dying."""
