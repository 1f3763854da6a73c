"""Arguments and helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any

from ..design import DEFAULT_PRESET, GearSetDesign, load_design, load_preset
from ..errors import DesignError, OutputError

__all__ = ["add_design_arguments", "design_from_args", "print_json", "prepare_out_dir",
           "add_case_arguments", "case_pool", "case_cache", "CASE_CACHE", "CASE_FLAGS"]

#: folder of the case cache inside the output folder (docs/running.md)
CASE_CACHE = "cases"
#: library parameter -> flag of the case arguments, for error messages
CASE_FLAGS = {"workers": "--workers", "scheduler": "--scheduler"}


def add_design_arguments(parser: argparse.ArgumentParser) -> None:
    """``DESIGN.toml`` positional or ``--preset NAME`` (default: the paper's baseline)."""
    parser.add_argument("design", nargs="?", metavar="DESIGN.toml",
                        help="design file (see docs/design-file.md)")
    parser.add_argument("--preset", metavar="NAME",
                        help=f"a shipped design (hypoid-exu designs); default {DEFAULT_PRESET}")


def design_from_args(args: argparse.Namespace) -> GearSetDesign:
    """Load the design named on the command line (file, preset, or the default preset)."""
    if args.design and args.preset:
        raise DesignError(f"design = {args.design!r} and --preset {args.preset!r}: give one")
    if args.design:
        return load_design(args.design)
    return load_preset(args.preset or DEFAULT_PRESET)


def print_json(obj: Any) -> None:
    """One JSON object on stdout."""
    print(json.dumps(obj, indent=1, allow_nan=False))


def prepare_out_dir(path: str | Path) -> Path:
    """Create the output folder (parents included) and return it; a path that cannot
    be a folder raises OutputError (one clear error line), before any computing."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise OutputError(f"--out {str(out)!r}: exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"--out {str(out)!r}: cannot create the folder ({exc.strerror})")\
            from None
    if not os.access(out, os.W_OK):
        raise OutputError(f"--out {str(out)!r}: the folder is not writable")
    return out


def add_case_arguments(parser: argparse.ArgumentParser) -> None:
    """``--workers N``, ``--scheduler ADDRESS`` and ``--no-cache``: where the independent
    cases of a run go and whether ``OUT/cases/`` keeps them (docs/running.md)."""
    parser.add_argument("--workers", type=int, metavar="N",
                        help="worker processes of the local pool (default: all cores, if"
                             " the cases' estimated work pays for starting them; 1: compute"
                             " in this process)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="address of a running dask.distributed scheduler, e.g."
                             " tcp://HOST:8786 (default: a local pool of --workers processes)")
    parser.add_argument("--no-cache", action="store_true",
                        help=f"compute every case anew (default: reuse the finished cases"
                             f" kept in OUT/{CASE_CACHE}/)")


def case_pool(args: argparse.Namespace) -> Any:
    """The :class:`~hypoid_exu.studies.runner.CasePool` the case arguments name (a
    context manager; bad values raise ClusterError)."""
    from ..studies.runner import CasePool

    return CasePool(args.scheduler, workers=args.workers)


def case_cache(args: argparse.Namespace, out: Path) -> Path | None:
    """The case cache folder ``OUT/cases`` (None with ``--no-cache``)."""
    return None if args.no_cache else Path(out) / CASE_CACHE
