"""The report half of the study registry: the writer, text and report section of each
study of :data:`hypoid_exu.studies.registry.STUDIES`, resolved from their names.

A registry entry names its report functions as ``"module:function"`` (the studies come
before the report, so they cannot import it); this module turns the names into the
functions, for ``hypoid-exu study`` and ``reproduce``.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..errors import HypoidExuError
from ..progress import Progress
from ..studies.registry import STUDIES, StudyEntry

__all__ = ["resolve", "write_study_outputs", "study_text", "study_sections", "REPORT_PACKAGE"]

#: the package every report function of a study lives in
REPORT_PACKAGE = "hypoid_exu.report"


def resolve(reference: str) -> Callable[..., Any]:
    """The function named by ``"hypoid_exu.report.module:function"``."""
    module, _, name = reference.partition(":")
    if not (module == REPORT_PACKAGE or module.startswith(REPORT_PACKAGE + ".")) or not name:
        raise HypoidExuError(f"study report function {reference!r}: expected"
                             f" '{REPORT_PACKAGE}.<module>:<function>'")
    func = getattr(importlib.import_module(module), name, None)
    if not callable(func):
        raise HypoidExuError(f"study report function {reference!r}: {module} has no"
                             f" function {name}")
    return func


def write_study_outputs(entry: StudyEntry, result: Any, out: Path, *,
                        progress: Progress | None = None) -> list[str]:
    """The files of ``result`` of study ``entry`` in ``out``, all or none (its writer)."""
    writer = resolve(entry.writer)
    takes = inspect.signature(writer).parameters
    return list(writer(result, out, **({"progress": progress} if "progress" in takes else {})))


def study_text(entry: StudyEntry, result: Any, design_name: str) -> list[str]:
    """The lines the command line prints about ``result`` for people."""
    return list(resolve(entry.text)(result, design_name))


def study_sections() -> list[Callable[..., str]]:
    """The report sections of the registered studies, each once, in registry order."""
    refs = list(dict.fromkeys(e.section for e in STUDIES.values() if e.section is not None))
    return [resolve(ref) for ref in refs]
