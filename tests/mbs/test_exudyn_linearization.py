"""Pinning test: Exudyn's linearization of the built model = the linear module's M, K.

Reference: the independent numpy linear module (hypoid_exu.linear) of the same design.
"""

import json
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn
import exudyn as exu  # noqa: E402

from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.errors import DesignError  # noqa: E402
from hypoid_exu.linear import build_linear_system, modal_analysis  # noqa: E402
from hypoid_exu.mbs import build_model, linearize  # noqa: E402
from hypoid_exu.mesh.excitation import HarmonicTE  # noqa: E402

REF = json.loads((Path(__file__).parents[1] / "data" / "exudyn_reference.json").read_text())
EXC = HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,))


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001")


@pytest.fixture(scope="module")
def linear(design):
    system = build_linear_system(design)
    return system, modal_analysis(system)


def test_modal_damping_refused(design):
    from dataclasses import replace

    from hypoid_exu.design.spec import DampingSpec

    bad = replace(design, damping=DampingSpec(model="modal", ratio=0.02))
    with pytest.raises(DesignError, match="modal damping is linear-module only"):
        build_model(bad, excitation=EXC)


def _reference_connector():
    """benchmarks/reference_connector.py: the spring-damper emulation of the mesh."""
    import importlib.util

    path = Path(__file__).parents[2] / "benchmarks" / "reference_connector.py"
    spec = importlib.util.spec_from_file_location("reference_connector", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("connector", ["symbolic", "python", "reference"])
def test_matrices_and_eigenfrequencies(design, linear, connector):
    """The benchmark's speed reference is checked too: a faithful emulation of K_m, C_m."""
    system, modal = linear
    if connector == "reference":
        model = _reference_connector().build_reference_model(design, excitation=EXC)
    else:
        model = build_model(design, excitation=EXC, form=connector, sensors=False)
    lin = linearize(model)
    # M: both sides hold the same diagonal inertias; only round-off of the mapping T
    np.testing.assert_allclose(lin.mass, system.mass, rtol=0, atol=1e-12 * system.mass.max())
    # K: Exudyn's numerical differentiation (relative epsilon 1e-7) of the bearing
    # connectors is exact for linear springs; measured 1.3e-15 of max|K|
    np.testing.assert_allclose(lin.stiffness, system.stiffness, rtol=0,
                               atol=1e-9 * np.abs(system.stiffness).max())
    # D = βK element by element; the UF connectors' numerically differentiated residual
    # leaves ~3e-10 of max|D| (measured), far below any effect on the response
    np.testing.assert_allclose(lin.damping, system.damping, rtol=0,
                               atol=1e-8 * np.abs(system.damping).max())
    # 1e-6 relative over the 13 elastic modes: far above round-off (measured 3e-14)
    f_lin = modal.frequencies_hz
    rel = np.abs(lin.frequencies_hz[1:] / f_lin[1:] - 1.0)
    assert rel.max() < 1e-6
    # rigid mode: numerically ~1e-4 Hz from Exudyn's eigen solver; excluded by index
    assert lin.frequencies_hz[0] < 0.2


def test_golden_critical_frequencies(design):
    lin = linearize(build_model(design, excitation=EXC, sensors=False))
    ref = REF["linear_golden_frequencies_hz"]
    f = lin.frequencies_hz[np.array(ref["modes"]) - 1]
    # golden values of the independent prototype are given to ±0.2 Hz
    np.testing.assert_allclose(f, ref["values"], atol=0.2)


def test_plugin_hook_and_handles(design):
    """mbs.CreateHypoidGearMesh is bound on import and builds the same fixed mesh as the
    model builder (its mesh vector to the last bit) on a copy of the model's nodes."""
    import hypoid_exu.mbs as hm

    assert hm.PLUGIN_BOUND
    model = build_model(design, excitation=EXC, sensors=False)
    h = model.handles
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    nodes = [mbs.AddNode(exu.itemInterface.NodeRigidBodyRxyz(
        referenceCoordinates=model.mbs.GetNode(n)["referenceCoordinates"]))
        for n in (h.pinion_node, h.gear_node)]
    mh = mbs.CreateHypoidGearMesh(nodeNumbers=nodes, design=design, kinematics="fixed",
                                  excitation=EXC, form="python", sensor=False,
                                  returnDict=True)
    assert mh.form == "python" and mh.keep_alive
    np.testing.assert_array_equal(mh.mesh_vector, h.mesh.mesh_vector)
    for idx in (h.pinion_body, h.gear_body, h.pinion_bearing, h.gear_bearing,
                h.engine_shaft, h.load_shaft, h.mesh.object_number):
        assert int(idx) >= 0


def test_sampled_te_needs_python(design):
    from hypoid_exu.mesh.excitation import SampledTE

    exc = SampledTE(time_step=1e-4, values=np.zeros(10))
    with pytest.raises(DesignError, match="no symbolic form"):
        build_model(design, excitation=exc, form="symbolic", sensors=False)
    model = build_model(design, excitation=exc, form="auto", sensors=False)
    assert model.form == "python"


def test_cached_coordinate_indices_are_read_only(design):
    """The ODE2 index map is cached on the model: a caller cannot corrupt it."""
    model = build_model(design, excitation=EXC, sensors=False)
    idx = model.model_coordinate_indices()
    with pytest.raises(ValueError, match="read-only"):
        idx[0] = 99
    assert model.model_coordinate_indices() is idx and idx[0] != 99
