"""``hypoid-exu reproduce``: the main job — every stage on the paper's baseline."""

from __future__ import annotations

import argparse

from ..report.reproduce import reproduce
from .common import prepare_out_dir
from .progress_bar import progress_bar


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("reproduce", help="run every stage on the paper's baseline, write report.md")
    p.add_argument("--out", default="reproduce-out", metavar="DIR",
                   help="output folder (default reproduce-out)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (drawn on a terminal)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    prepare_out_dir(args.out)  # a bad folder fails before the stages run
    with progress_bar("reproduce", quiet=args.quiet) as bar:
        report = reproduce(args.out, progress=bar)
    print(f"wrote {report} and its figures")
    return 0
