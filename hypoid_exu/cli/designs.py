"""``hypoid-exu designs``: list the shipped presets."""

from __future__ import annotations

import argparse

from ..design import DEFAULT_PRESET, load_preset, preset_names


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("designs", help="list the shipped design presets")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    for name in preset_names():
        design = load_preset(name)
        mark = " (default)" if name == DEFAULT_PRESET else ""
        print(f"{name}{mark}: {design.source}")
    return 0
