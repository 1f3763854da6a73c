"""``hypoid-exu`` command line: one module per subcommand, each with ``register``/``run``.

A :class:`~hypoid_exu.errors.HypoidExuError` becomes one line on stderr and exit code 2;
Ctrl-C one line "interrupted" and exit code 130.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from ..errors import HypoidExuError

__all__ = ["main", "build_parser", "SUBCOMMANDS"]

#: subcommand modules of hypoid_exu.cli, in the order of the help text
SUBCOMMANDS = ("designs", "design", "modal", "frf", "modes", "study", "tca", "simulate",
               "reproduce")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hypoid-exu",
        description="Hypoid gear transmission vibration from manufacturing data "
        "(Cheng & Lim, J. Sound Vib. 2001) - linear modal module and Exudyn model.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        try:
            module = importlib.import_module(f"hypoid_exu.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"hypoid_exu.cli.{name}":
                continue  # subcommand not part of this build
            raise
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 1 check failed, 2 bad input/failure)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except HypoidExuError as exc:
        print(f"hypoid-exu {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: one line, the conventional exit code
        print(f"hypoid-exu {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file or folder the user named cannot be read or written
        where = f" {exc.filename!r}" if exc.filename else ""
        print(f"hypoid-exu {args.command}: error:{where} {exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
