"""The one check that a design has the tables a geometry or TCA computation needs."""

from __future__ import annotations

from ..design.spec import GeometryDesign
from ..errors import DesignError

__all__: list[str] = []


def _table_list(names: tuple[str, ...]) -> str:
    tables = [f"[{n}]" for n in names]
    return tables[0] if len(tables) == 1 else ", ".join(tables[:-1]) + " and " + tables[-1]


def _require_tables(design: GeometryDesign, names: tuple[str, ...], *, user: str,
                    needs: str | None = None) -> None:
    """Raise DesignError naming every table of ``names`` the design lacks.

    ``user`` names the computation in the message ("TCA", "pitch cone"); ``needs``
    says what it needs (default: the list of ``names``).
    """
    missing = tuple(n for n in names if getattr(design, n) is None)
    if missing:
        raise DesignError(
            f"{user}: the design has no {', '.join(f'[{m}]' for m in missing)} table"
            f" (the {user} needs {needs or _table_list(names)})"
        )
