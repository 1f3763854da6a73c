"""The study registry: one entry per study of ``hypoid-exu study``, the report and the API.

An entry (:class:`StudyEntry`) says everything a caller needs to run a study and show it:

* ``runner``: the library function, called as ``runner(design, **inputs)`` plus the run
  options it takes (``scheduler``, ``cache_dir``, ``progress``);
* ``params``: the study's parameters (:class:`StudyParam`: library keyword, unit,
  default, command-line flag), from which ``hypoid-exu study`` builds its flags, refuses
  the flags of other studies and fills in the defaults;
* ``writer``, ``text`` and ``section``: the functions of :mod:`hypoid_exu.report` that
  write the study's files, describe its result in a few lines for people and give its
  section of ``report.md``.

The last three are named as ``"module:function"`` references, not imported: the report
layer comes after the studies (tests/test_architecture.py), so a study must not import
it, yet one entry should hold the whole study.  The references are resolved only by the
report and the command line (:func:`hypoid_exu.report.study_outputs.resolve`), and a
test checks that each one names a function of :mod:`hypoid_exu.report`.  This is the
pattern of a package's entry points: the name of a later stage's function, not an import.

Adding a study is its module (the runner and its result), its report module (writer, text
and section) and one entry in :data:`STUDIES`.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ..design.spec import GearSetDesign
from ..errors import DesignError
from .bearing_stiffness import BEARING_STIFFNESS_PARAMS, bearing_stiffness_study
from .load_backlash import LOAD_BACKLASH_PARAMS, load_backlash_study
from .parametric import (
    DRIVE_COAST_PARAMS,
    SPIRAL_ANGLE_PARAMS,
    drive_coast_study,
    frequency_inputs,
    spiral_angle_study,
)
from .params import StudyParam

__all__ = ["StudyEntry", "StudyParam", "STUDIES", "study_entry", "run_study", "RUN_OPTIONS"]

#: keywords a runner may take that are not study parameters: where and how it runs
RUN_OPTIONS = ("scheduler", "cache_dir", "progress")


@dataclass(frozen=True, kw_only=True)
class StudyEntry:
    """One study: its runner, parameters and the report functions that show it.

    Parameters
    ----------
    name : str
        Command-line name (``spiral-angle``); the library name has ``_`` for ``-``.
    help : str
        What the study is, in one line (``hypoid-exu study --help``).
    runner : callable
        ``runner(design, **inputs, [scheduler, cache_dir, progress])`` -> result with
        ``to_dict()``.
    params : tuple of StudyParam
        The study's parameters, in the order of the help text.
    writer : str
        ``"module:function"`` of :mod:`hypoid_exu.report`: ``writer(result, out,
        progress=...) -> list of file names``.
    text : str
        ``"module:function"``: ``text(result, design_name) -> list of lines`` (the
        command's output for people).
    section : str or None
        ``"module:function"`` of the study's section of ``report.md``, None: not in the
        report (a study of minutes).  Studies may share one section.
    inputs : callable, optional
        Turns the parameter values (by :attr:`StudyParam.name`, SI) into the runner's
        keywords (e.g. three grid values into one frequency array); default: as they are.
    run_share : float
        Share of the progress bar the run takes; the files take the rest.
    """

    name: str
    help: str
    runner: Callable[..., Any]
    params: tuple[StudyParam, ...]
    writer: str
    text: str
    section: str | None = None
    inputs: Callable[[Mapping[str, Any]], dict[str, Any]] | None = None
    run_share: float = 0.5

    @property
    def key(self) -> str:
        """The library name of the study (``spiral_angle``)."""
        return self.name.replace("-", "_")

    def runner_inputs(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The runner's keywords from parameter values; missing ones take the defaults."""
        full = {p.name: values.get(p.name, p.default) for p in self.params}
        unknown = sorted(set(values) - set(full))
        if unknown:
            raise DesignError(f"study {self.name}: {', '.join(unknown)} not a parameter,"
                              f" expected {', '.join(full) or 'none'}")
        return dict(self.inputs(full)) if self.inputs is not None else full

    def run(self, design: GearSetDesign, values: Mapping[str, Any], **options: Any) -> Any:
        """Run the study on ``design`` with the parameter ``values`` and the run options
        the runner takes (:data:`RUN_OPTIONS`)."""
        takes = inspect.signature(self.runner).parameters
        given = {k: v for k, v in options.items() if k in RUN_OPTIONS and k in takes}
        return self.runner(design, **self.runner_inputs(values), **given)


#: every study, by command-line name, in the order of ``hypoid-exu study --help``
STUDIES: dict[str, StudyEntry] = {e.name: e for e in (
    StudyEntry(name="spiral-angle", help="the pitch-cone mesh at each of --angles (Figs 9-12)",
               runner=spiral_angle_study, params=SPIRAL_ANGLE_PARAMS, inputs=frequency_inputs,
               writer="hypoid_exu.report.parametric_outputs:write_parametric_outputs",
               text="hypoid_exu.report.parametric_outputs:parametric_text",
               section="hypoid_exu.report.parametric_section:studies_section"),
    StudyEntry(name="drive-coast", help="the drive mesh and its coast counterpart (Fig. 13)",
               runner=drive_coast_study, params=DRIVE_COAST_PARAMS, inputs=frequency_inputs,
               writer="hypoid_exu.report.parametric_outputs:write_parametric_outputs",
               text="hypoid_exu.report.parametric_outputs:parametric_text",
               section="hypoid_exu.report.parametric_section:studies_section"),
    StudyEntry(name="load-backlash",
               help="up/down sweeps of a harmonic TE with the contact law at each of"
                    " --loads-Nm x --backlash-um (where the jumps begin)",
               runner=load_backlash_study, params=LOAD_BACKLASH_PARAMS, run_share=0.95,
               writer="hypoid_exu.report.nvh_outputs:write_load_backlash_outputs",
               text="hypoid_exu.report.nvh_outputs:load_backlash_text"),
    StudyEntry(name="bearing-stiffness",
               help="a bearing's radial stiffness scaled by each of --scales: how the"
                    " critical modes of Table 4 move (linear model, fast)",
               runner=bearing_stiffness_study, params=BEARING_STIFFNESS_PARAMS,
               writer="hypoid_exu.report.bearing_stiffness_outputs:write_bearing_stiffness_outputs",
               text="hypoid_exu.report.bearing_stiffness_outputs:bearing_stiffness_text",
               section="hypoid_exu.report.bearing_stiffness_outputs:bearing_stiffness_section"),
)}


def study_entry(name: str) -> StudyEntry:
    """The entry of study ``name`` (command-line ``spiral-angle`` or library
    ``spiral_angle`` spelling)."""
    entry = STUDIES.get(name.replace("_", "-"))
    if entry is None:
        raise DesignError(f"study={name!r}: expected one of {', '.join(STUDIES)}")
    return entry


def run_study(design: GearSetDesign, name: str, /, **inputs: Any) -> Any:
    """Run the study ``name`` of :data:`STUDIES` on ``design``.

    Parameters
    ----------
    design : GearSetDesign
        The design.
    name : str
        A study of :data:`STUDIES` (``spiral_angle`` or ``spiral-angle``).
    **inputs
        The runner's keywords (e.g. ``freq_hz``, ``angles_deg`` of
        :func:`~.parametric.spiral_angle_study`), including the run options it takes
        (``scheduler``, ``cache_dir``, ``progress``).

    Returns
    -------
    The runner's result.
    """
    entry = study_entry(name)
    takes = inspect.signature(entry.runner).parameters
    unknown = sorted(k for k in inputs if k not in takes or k == "design")
    if unknown:
        raise DesignError(f"study {entry.name}: {', '.join(unknown)} not a keyword of"
                          f" {entry.runner.__name__}")
    return entry.runner(design, **inputs)
