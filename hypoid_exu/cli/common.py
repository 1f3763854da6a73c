"""Arguments and helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any

from ..design import DEFAULT_PRESET, GearSetDesign, load_design, load_preset
from ..errors import DesignError, OutputError

__all__ = ["add_design_arguments", "design_from_args", "print_json", "prepare_out_dir"]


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
