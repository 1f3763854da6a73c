"""``hypoid-exu study STUDY``: the studies of the study registry
(:data:`hypoid_exu.studies.registry.STUDIES`) — the paper's Figs 9-13, the nonlinear
load × backlash study, the bearing stiffness against the critical modes.

Flags, defaults, the refusal of another study's flags, the run, the files and the lines
printed all come from the registry entry: a new study needs no change here.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import DesignError
from ..progress import report, span
from ..studies.params import StudyParam
from ..studies.registry import STUDIES, StudyEntry
from .common import (
    CASE_FLAGS,
    add_case_arguments,
    add_design_arguments,
    case_cache,
    case_pool,
    design_from_args,
    prepare_out_dir,
    print_json,
)
from .flags import flag_errors
from .frf import FLAGS as FRF_FLAGS
from .progress_bar import progress_bar
from .ranges import parse_grid, parse_number

__all__ = ["register", "run", "study_flags"]


def _joined(names: list[str]) -> str:
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def study_flags() -> dict[str, tuple[StudyParam, list[str]]]:
    """flag -> (its parameter, the studies that take it), in registry order.  A flag
    shared by several studies is one parameter of theirs (same name, kind, default)."""
    flags: dict[str, tuple[StudyParam, list[str]]] = {}
    for entry in STUDIES.values():
        for param in entry.params:
            if param.flag in flags:
                known, users = flags[param.flag]
                if known != param:
                    raise RuntimeError(f"{param.flag}: studies {', '.join(users)} and"
                                       f" {entry.name} declare it differently")
                users.append(entry.name)
            else:
                flags[param.flag] = (param, [entry.name])
    return flags


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("study", help="parametric studies: " + "; ".join(
        f"{e.name}" for e in STUDIES.values()))
    p.add_argument("which", metavar="STUDY", choices=tuple(STUDIES),
                   help="; ".join(f"{k}: {e.help}" for k, e in STUDIES.items()))
    add_design_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the study's files")
    for flag, (param, users) in study_flags().items():
        kw: dict[str, Any] = {"default": None,
                              "help": f"{param.help} of {_joined(users)} (default"
                                      f" {param.shown_default()})"}
        if param.kind == "float":
            kw["type"] = float
        elif param.kind == "int":
            kw["type"] = int
        elif param.kind == "choice":
            kw["choices"] = param.choices
        if param.metavar:
            kw["metavar"] = param.metavar
        p.add_argument(flag, **kw)
    p.add_argument("--json", action="store_true",
                   help="print the study and the files written as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar (drawn on a terminal)")
    add_case_arguments(p)
    p.set_defaults(func=run)


def _dest(flag: str) -> str:
    return flag.lstrip("-").replace("-", "_")


def _numbers(flag: str, text: str, unit: str) -> tuple[float, ...]:
    try:
        values = tuple(float(t) for t in text.split(",") if t.strip())
    except ValueError:
        values = ()
    if not values:
        raise DesignError(f"{flag} {text!r}: expected comma-separated numbers"
                          f"{f' [{unit}]' if unit else ''}")
    return values


def _value(param: StudyParam, given: Any) -> Any:
    """The flag's value in the runner's units, checked as the flag's text."""
    unit = param.unit or "-"
    if param.kind in ("float", "int", "choice"):
        value = given
    elif param.kind == "number":
        value = parse_number(param.flag, given, unit=unit, low=param.low)
    elif param.kind == "grid":
        value = parse_grid(param.flag, given, unit, param.example)
    else:
        value = _numbers(param.flag, given, param.unit)
        if param.low is not None and any(not v > param.low for v in value):
            raise DesignError(f"{param.flag} {given}: expected values > {param.low:g}"
                              f" [{unit}]")
    if param.check is not None:
        param.check(param.flag, str(given), value)
    if param.scale == 1.0 or param.kind in ("choice",):
        return value
    if isinstance(value, tuple):
        return tuple(v * param.scale for v in value)
    return value * param.scale


def _refuse_foreign(args: argparse.Namespace, entry: StudyEntry) -> None:
    """Flags of the other studies are refused: nothing is silently ignored."""
    own = {p.flag for p in entry.params}
    for flag in study_flags():
        if flag not in own and getattr(args, _dest(flag)) is not None:
            raise DesignError(f"{flag} does not apply to study {entry.name}")


def _library_flags(entry: StudyEntry) -> dict[str, str]:
    """library parameter -> flag for messages (parameters in the flag's own unit only)."""
    own = {p.name: p.flag for p in entry.params if p.scale == 1.0}
    return {**FRF_FLAGS, **own, **CASE_FLAGS}


def run(args: argparse.Namespace) -> int:
    from ..report.study_outputs import study_text, write_study_outputs

    entry = STUDIES[args.which]
    _refuse_foreign(args, entry)
    flags = _library_flags(entry)
    with flag_errors(flags):  # every flag before the design is read and anything written
        values = {p.name: _value(p, getattr(args, _dest(p.flag))) for p in entry.params
                  if getattr(args, _dest(p.flag)) is not None}
        entry.runner_inputs(values)  # the runner's own checks of the combined inputs
    out = prepare_out_dir(args.out)  # before computing: a bad folder fails at once
    design = design_from_args(args)
    share = entry.run_share
    with progress_bar(f"study {entry.name}", quiet=args.quiet) as bar:
        report(bar, 0.0)
        with flag_errors(flags), case_pool(args) as pool:
            result = entry.run(design, values, scheduler=pool,
                               cache_dir=case_cache(args, out),
                               progress=span(bar, 0.0, share))
        report(bar, share)
        files = write_study_outputs(entry, result, out, progress=span(bar, share, 1.0))
        report(bar, 1.0)
    if args.json:
        print_json({**result.to_dict(), "files": files})
        return 0
    for line in study_text(entry, result, design.name):
        print(line)
    print(f"  wrote {len(files)} files to {out}")
    return 0
