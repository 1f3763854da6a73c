"""Arguments and helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from ..design import DEFAULT_PRESET, GearSetDesign, load_design, load_preset

__all__ = ["add_design_arguments", "design_from_args", "print_json", "atomic_write_text",
           "prepare_out_dir"]


def add_design_arguments(parser: argparse.ArgumentParser) -> None:
    """``DESIGN.toml`` positional or ``--preset NAME`` (default: the paper's baseline)."""
    parser.add_argument("design", nargs="?", metavar="DESIGN.toml",
                        help="design file (see docs/design-file.md)")
    parser.add_argument("--preset", metavar="NAME",
                        help=f"a shipped design (hypoid-exu designs); default {DEFAULT_PRESET}")


def design_from_args(args: argparse.Namespace) -> GearSetDesign:
    """Load the design named on the command line (file, preset, or the default preset)."""
    if args.design and args.preset:
        from ..errors import DesignError

        raise DesignError(f"design = {args.design!r} and --preset {args.preset!r}: give one")
    if args.design:
        return load_design(args.design)
    return load_preset(args.preset or DEFAULT_PRESET)


def print_json(obj: Any) -> None:
    """One JSON object on stdout."""
    print(json.dumps(obj, indent=1, allow_nan=False))


def atomic_write_text(path: Path, text: str) -> None:
    """Write a text file completely or not at all."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def prepare_out_dir(path: str | Path) -> Path:
    """Create the output folder (parents included) and return it."""
    out = Path(path)
    out.mkdir(parents=True, exist_ok=True)
    return out
