"""Every public result saves, loads back field for field, summarises and plots itself.

Each result comes from a short real run of its function (a few frequencies, a short
window): what is tested is that every field type of the result survives the JSON file
bit for bit, not the physics (each study's own tests do that).
"""

from __future__ import annotations

import dataclasses
import functools
import json

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.results import Result

TE = 0.3e-6  # [m] TE amplitude of the nonlinear sweeps
LOAD = 50.0  # [N m] light preload: the contact law separates near 1320 Hz


@functools.cache
def _design():
    return load_preset("cheng-lim-2001")


@functools.cache
def _tca_design():
    return load_preset("cheng-lim-2001-tca")


@functools.cache
def _contact():
    d = _design()
    return dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, law="contact",
                                                           backlash=50e-6))


@functools.cache
def _system():
    from hypoid_exu.linear import build_linear_system

    return build_linear_system(_design())


def _modal():
    from hypoid_exu.linear import modal_analysis

    return modal_analysis(_system())


def _frf():
    from hypoid_exu.linear import frequency_response

    return frequency_response(_system(), np.linspace(50.0, 3000.0, 12))


def _speed_modal():
    from hypoid_exu.linear.speed import modal_analysis_at_speed

    return modal_analysis_at_speed(_system(), 300.0)


@functools.cache
def _tca():
    from hypoid_exu.tca import run_tca

    return run_tca(_tca_design())


def _pattern():
    from hypoid_exu.tca.pattern import contact_pattern

    return contact_pattern(_tca_design())


def _ltca():
    from hypoid_exu.ltca.analysis import run_ltca

    return run_ltca(_tca_design(), 100.0, compliance="plate")


def _signal():
    t = np.arange(2000) * 1e-4
    return t, np.sin(2 * np.pi * 250.0 * t) + 0.1 * np.sin(2 * np.pi * 700.0 * t)


def _spectrum():
    from hypoid_exu.post.spectrum import amplitude_spectrum

    return amplitude_spectrum(*_signal())


def _order_spectrum():
    from hypoid_exu.post.orders import order_spectrum

    t, x = _signal()
    return order_spectrum(2 * np.pi * 25.0 * t, x, period=2 * np.pi / 10)


def _frf_estimate():
    from hypoid_exu.post.frf_estimate import estimate_frf

    t, x = _signal()
    return estimate_frf(t, x, 3.0 * x, segment_s=0.04)


def _campbell():
    from hypoid_exu.studies.campbell_diagram import campbell

    return campbell(_design(), [0.0, 2000.0, 4000.0])


def _parametric():
    from hypoid_exu.studies import spiral_angle_study

    return spiral_angle_study(_design(), [400.0, 800.0], angles_deg=(30.0, 40.0))


def _frf_study():
    from hypoid_exu.studies import frf_study

    return frf_study(_design(), np.linspace(100.0, 3000.0, 8))


@functools.cache
def _time_response():
    from hypoid_exu.mbs import build_model, simulate
    from hypoid_exu.mesh.excitation import HarmonicTE

    model = build_model(_design(), excitation=HarmonicTE(frequencies_hz=(800.0,),
                                                         amplitudes_m=(1e-6,)))
    return simulate(model, step=2e-5, end_time=4e-3, record_from=2e-3)


def _linearized():
    from hypoid_exu.mbs import build_model, linearize

    return linearize(build_model(_design()))


@functools.cache
def _spinning():
    from hypoid_exu.studies.spinning import run_spinning

    return run_spinning(_design(), speed_rpm=2000.0, cycles=4, settle_s=0.01)


def _harmonic():
    from hypoid_exu.studies.harmonic import run_harmonic_study

    # a coarse step and a transient decayed to 2 % only: a short run of every field
    return run_harmonic_study(_design(), [800.0], amplitude=1e-6, step=2e-5,
                              transient_tol=0.02)


def _broadband():
    from hypoid_exu.studies.broadband import run_broadband

    return run_broadband(_design(), (600.0, 1000.0), resolution_hz=50.0, step=2e-5,
                         transient_tol=0.5)


@functools.cache
def _hb():
    from hypoid_exu.studies.hb_sweep import hb_sweep

    return hb_sweep(_contact(), [1200.0, 1220.0], amplitude=TE, load_torque=LOAD)


def _hb_speed():
    from hypoid_exu.studies.hb_spinning_sweep import hb_speed_sweep

    return hb_speed_sweep(_tca_design(), [2000.0], direction="up", check_harmonics=False)


def _bearing_stiffness():
    from hypoid_exu.studies.bearing_stiffness import bearing_stiffness_study

    return bearing_stiffness_study(_design(), scales=(0.5, 1.0, 2.0))


def _continuation():
    """The up/down sweep of the harmonic balance (the time-domain one writes the same
    class, with runs of a minute each)."""
    return _hb().sweep


def _runup():
    from hypoid_exu.studies.runup import run_runup

    return run_runup(_design(), rpm_start=5600.0, rpm_end=5800.0, duration=0.02,
                     load_torque=LOAD, settle_s=0.02)


def _assembly():
    from hypoid_exu.studies.assembly_sensitivity import assembly_sensitivity

    return assembly_sensitivity(_tca_design(), keys=("offset_error_mm",))


def _load_backlash():
    from hypoid_exu.studies.load_backlash import load_backlash_study

    return load_backlash_study(_design(), loads=(LOAD,), backlash=(50e-6,),
                               freqs_hz=[1200.0, 1360.0], amplitude=TE, method="hb")


#: result class -> a short run that returns one
RESULTS = {
    "ModalResult": _modal, "FRFResult": _frf, "SpeedModalResult": _speed_modal,
    "TCAResult": _tca, "ContactPattern": _pattern, "LTCAResult": _ltca,
    "Spectrum": _spectrum, "OrderSpectrum": _order_spectrum, "FRFEstimate": _frf_estimate,
    "CampbellResult": _campbell, "SweepResult": _parametric, "FRFStudy": _frf_study,
    "TimeResponse": _time_response, "LinearizedModel": _linearized, "SpinningRun": _spinning,
    "HarmonicStudy": _harmonic,
    "BroadbandRun": _broadband, "ContinuationSweep": _continuation, "HBSweep": _hb,
    "HBSpeedSweep": _hb_speed, "BearingStiffnessStudy": _bearing_stiffness,
    "RunUp": _runup, "AssemblySensitivity": _assembly, "LoadBacklashStudy": _load_backlash,
}


#: results whose shortest run takes tens of seconds: their own modules' tests save and
#: load the result they compute anyway (tests/tca/test_pattern.py,
#: tests/ltca/test_analysis.py, tests/studies/test_assembly_sensitivity.py); the speed
#: sweep by harmonic balance builds the spinning model's equations first
#: (tests/studies/test_hb_spinning.py)
SLOW = {"ContactPattern", "LTCAResult", "AssemblySensitivity", "HBSpeedSweep"}


@pytest.fixture(scope="module", params=[
    pytest.param(name, marks=pytest.mark.slow) if name in SLOW else name
    for name in sorted(RESULTS)])
def result(request):
    res = RESULTS[request.param]()
    assert type(res).__name__ == request.param
    return res


def test_every_result_class_of_the_package_is_covered():
    """Every Result subclass defined in the package is in :data:`RESULTS`."""
    import importlib
    import pkgutil

    import hypoid_exu

    for info in pkgutil.walk_packages(hypoid_exu.__path__, "hypoid_exu."):
        if not info.name.startswith(("hypoid_exu.cli", "hypoid_exu.report")):
            importlib.import_module(info.name)

    def subclasses(cls):
        for sub in cls.__subclasses__():
            yield sub
            yield from subclasses(sub)

    found = {c.__name__ for c in subclasses(Result) if c.__module__.startswith("hypoid_exu.")}
    assert found == set(RESULTS)


def test_round_trip(result, tmp_path, same_result):
    path = result.save(tmp_path / "result.json")
    same_result(result, type(result).load(path))
    assert json.loads(path.read_text())["class"].endswith(f":{type(result).__name__}")


def test_summary_is_the_json_view(result):
    d = result.summary()
    assert d == result.to_dict()
    json.dumps(d, allow_nan=True)  # plain JSON data


def test_plot_returns_an_axes(result):
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    ax = result.plot()
    assert isinstance(ax, Axes) and ax.has_data()
    fig, given = plt.subplots()
    assert result.plot(ax=given) is given
    plt.close("all")
