"""``hypoid-exu`` command line: one module per subcommand, each with ``register``/``run``.

A :class:`~hypoid_exu.errors.HypoidExuError` or a usage error of the arguments becomes one
line on stderr and exit code 2; Ctrl-C one line "interrupted" and exit code 130.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from ..errors import HypoidExuError

__all__ = ["main", "build_parser", "SUBCOMMANDS", "OneLineParser", "version"]

#: subcommand modules of hypoid_exu.cli, in the order of the help text
SUBCOMMANDS = ("designs", "design", "modal", "frf", "modes", "campbell", "study", "tca", "ltca",
               "simulate", "runup", "sweep", "reproduce")


def version() -> str:
    """The installed version of hypoid-exu (the package's own when not installed)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("hypoid-exu")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree
        from .. import __version__

        return __version__


class DefaultsHelpFormatter(argparse.HelpFormatter):
    """Help texts that end with the option's default, ``(default: 4000.0)``, unless the
    text already speaks of it or the option has none (a switch, an optional value)."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        default = action.default
        if (not action.option_strings or "default" in text or default is None
                or default is False or default is argparse.SUPPRESS):
            return text
        return text + " (default: %(default)s)"


#: a command-line word that starts with a minus and a digit is a value ("-10,95", "-1e3"),
#: not an unknown flag: no flag of hypoid-exu starts with a digit
_NEGATIVE_VALUE = re.compile(r"^-\.?\d")


class OneLineParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose usage errors are one line on stderr and exit code 2:
    ``PROG: error: MESSAGE (see PROG --help)``, without the usage block.

    Subcommand parsers are of the same class and report arguments they do not know
    themselves, under their own name (``hypoid-exu simulate: error: unrecognized
    arguments: --bogus``), rather than through the top-level parser.  Help texts show
    the defaults (:class:`DefaultsHelpFormatter`), and a value with a leading minus
    (``--angles -10,95``) is taken as the flag's value.
    """

    def __init__(self, *args: Any, unknown_is_error: bool = False, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", DefaultsHelpFormatter)
        super().__init__(*args, **kwargs)
        self._unknown_is_error = unknown_is_error
        # argparse takes only plain negative numbers ("-10", "-0.5") as values
        self._negative_number_matcher = _NEGATIVE_VALUE

    def error(self, message: str) -> NoReturn:
        text = " ".join(message.split())  # one line whatever argparse composed
        self.exit(2, f"{self.prog}: error: {text} (see {self.prog} --help)\n")

    def exit(self, status: int = 0, message: str | None = None) -> NoReturn:
        from .progress_bar import finish_startup

        finish_startup()  # the start-up bar erased before argparse's line
        super().exit(status, message)

    def add_subparsers(self, **kwargs: Any) -> Any:
        kwargs.setdefault("parser_class", _SubcommandParser)
        return super().add_subparsers(**kwargs)

    def parse_known_args(self, args: Any = None, namespace: Any = None
                         ) -> tuple[Any, list[str]]:
        ns, extras = super().parse_known_args(args, namespace)
        if extras and self._unknown_is_error:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return ns, extras


class _SubcommandParser(OneLineParser):
    """The parser of one subcommand: an argument it does not know is its own error, and
    its positionals may stand between the flags (``study spiral-angle --out st my.toml``),
    as argparse's intermixed parsing allows for a parser without subcommands."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("unknown_is_error", True)
        super().__init__(*args, **kwargs)
        self._intermixed_pass = False

    def _can_intermix(self) -> bool:
        return not any(isinstance(a, argparse._SubParsersAction)
                       or a.nargs in (argparse.REMAINDER, argparse.PARSER)
                       for a in self._actions)

    def parse_known_args(self, args: Any = None, namespace: Any = None
                         ) -> tuple[Any, list[str]]:
        if self._intermixed_pass or not self._can_intermix():
            # the passes of the intermixed parsing, or a parser with subcommands
            return argparse.ArgumentParser.parse_known_args(self, args, namespace)
        self._intermixed_pass = True
        try:
            ns, extras = self.parse_known_intermixed_args(args, namespace)
        finally:
            self._intermixed_pass = False
        if extras:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return ns, extras


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="hypoid-exu",
        description="Hypoid gear transmission vibration from manufacturing data "
        "(Cheng & Lim, J. Sound Vib. 2001) - linear modal module and Exudyn model.",
    )
    parser.add_argument("--version", action="version", version=f"hypoid-exu {version()}",
                        help="print the version and exit")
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


def _commands(parser: argparse.ArgumentParser) -> set[str]:
    """Names of the subcommands the parser holds."""
    return {name for action in parser._actions
            if isinstance(action, argparse._SubParsersAction) for name in action.choices}


def _warnings_in_one_line(command: str) -> None:
    """A warning of a library (numpy, matplotlib, scipy) that reaches the command line is
    one line naming the command, not the library's source line."""
    import warnings

    def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
             file: Any = None, line: str | None = None) -> None:
        print(f"hypoid-exu {command}: warning: {' '.join(str(message).split())}",
              file=sys.stderr)

    warnings.showwarning = show


def _inside(path: str, folder: str) -> bool:
    """True if ``path`` is ``folder`` or lies inside it."""
    import os

    p, f = os.path.abspath(path), os.path.abspath(folder)
    return p == f or p.startswith(f.rstrip(os.sep) + os.sep)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code (0 ok, 1 check failed, 2 bad input/failure)."""
    from .progress_bar import finish_startup, start_startup

    words = list(sys.argv[1:] if argv is None else argv)
    first = next((w for w in words if not w.startswith("-")), "")
    if first in SUBCOMMANDS and not {"-h", "--help", "--quiet", "--version"} & set(words):
        start_startup(f"hypoid-exu {first}")  # drawn from 1 s on, while the imports run
    from .interrupt import interrupt_guard, interrupt_requested

    try:
        with interrupt_guard():
            return _run(argv)
    except KeyboardInterrupt:  # repeated while the command was ending its own way
        interrupt_requested()
        print("hypoid-exu: interrupted", file=sys.stderr)
        return 130
    finally:
        finish_startup()


def _run(argv: Sequence[str] | None) -> int:
    from .interrupt import interrupt_requested
    from .progress_bar import finish_startup

    try:  # the subcommands import numpy, scipy and matplotlib: Ctrl-C may come now
        parser = build_parser()
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    except KeyboardInterrupt:
        interrupt_requested()
        finish_startup()
        print("hypoid-exu: interrupted", file=sys.stderr)
        return 130
    if not getattr(args, "func", None):
        commands = ", ".join(sub for sub in SUBCOMMANDS if sub in _commands(parser))
        print(f"hypoid-exu: error: expected a command ({commands}) (see hypoid-exu --help)",
              file=sys.stderr)
        return 2
    _warnings_in_one_line(args.command)
    try:
        code = int(args.func(args))
        if interrupt_requested():  # Ctrl-C that a library callback swallowed
            raise KeyboardInterrupt
        return code
    except HypoidExuError as exc:
        finish_startup()  # the error line on a line of its own
        if interrupt_requested():  # an error raised while Ctrl-C was stopping the run
            print(f"hypoid-exu {args.command}: interrupted", file=sys.stderr)
            return 130
        print(f"hypoid-exu {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: one line, the conventional exit code
        interrupt_requested()
        finish_startup()
        print(f"hypoid-exu {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. `head`: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file or folder the user named cannot be read or written
        finish_startup()
        where = f" {exc.filename!r}" if exc.filename else ""
        out = getattr(args, "out", None)
        if out and exc.filename and _inside(str(exc.filename), str(out)):
            where = f" --out {str(out)!r}: cannot write{where}:"  # the flag that named it
        print(f"hypoid-exu {args.command}: error:{where} {exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
