"""Exception hierarchy of hypoid_exu.

Every error the package raises on purpose derives from :class:`HypoidExuError`; the CLI
turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

__all__ = [
    "HypoidExuError",
    "DesignError",
    "MissingTablesError",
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


class MissingTablesError(DesignError):
    """A design file lacks tables that a computation needs; all of them are named at once.

    Parameters
    ----------
    where : str
        The design, e.g. ``"design file 'x.toml'"``.
    missing : tuple of str
        The missing tables, without brackets (``("pinion", "damping")``).
    user : str
        What needs them, e.g. ``"the dynamic model"`` or ``"hypoid-exu modal"``.
    hint : str
        What the file is enough for, e.g. ``"the TCA needs only [gearset] and
        [gear_machine]"`` (may be empty).
    detail : str
        More about the missing tables, e.g. ``"[gearset] may hold only offset_mm"``.
    """

    def __init__(self, where: str, missing: tuple[str, ...], *, user: str, hint: str = "",
                 detail: str = ""):
        self.where, self.missing, self.user = where, tuple(missing), user
        self.hint, self.detail = hint, detail
        tables = ", ".join(f"[{m}]" for m in self.missing)
        word = "table" if len(self.missing) == 1 else "tables"
        text = f"{where}: {user} needs the {word} {tables} (missing"
        text += f"; {detail})" if detail else ")"
        super().__init__(text + (f"; {hint}" if hint else ""))

    def reworded(self, *, user: str, hint: str | None = None) -> MissingTablesError:
        """The same missing tables, needed by ``user`` (and ``hint`` if given)."""
        return MissingTablesError(self.where, self.missing, user=user,
                                  hint=self.hint if hint is None else hint,
                                  detail=self.detail)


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
