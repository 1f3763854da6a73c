"""``hypoid-exu design show NAME``: print a preset as TOML, to copy and edit."""

from __future__ import annotations

import argparse

from ..design import preset_text


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("design", help="show a shipped design as TOML")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    show = actions.add_parser("show", help="print a preset as TOML")
    show.add_argument("name", help="preset name (hypoid-exu designs)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    print(preset_text(args.name), end="")
    return 0
