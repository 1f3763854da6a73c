"""What an Exudyn user meets when building the mesh into an own model: the checks of
``mbs.CreateHypoidGearMesh``, the speed governor next to an own pre-step function, the
mesh state in a sensor file, and what the user functions cost the solver.
"""

import dataclasses

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn
import exudyn as exu  # noqa: E402

from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.errors import DesignError  # noqa: E402
from hypoid_exu.mbs.connector import MeshDesignNote  # noqa: E402
from hypoid_exu.mesh.force_law import ContactLaw, LinearMeshLaw  # noqa: E402

from .test_connector import _user_model  # noqa: E402


def _contact(design_name="cheng-lim-2001-tca", **load):
    d = load_preset(design_name)
    d = dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, law="contact"))
    if load:
        d = dataclasses.replace(d, load=dataclasses.replace(d.load, **load))
    return d


def test_the_calibration_torque_is_an_argument_and_a_default_is_said():
    """loadTorque= sets the torque of the pair-stiffness calibration (a lighter load
    calibrates a stiffer pair: fewer pairs share it); without it the design's
    [load] mean_torque_Nm is used and a MeshDesignNote names it, and a design without
    that key says it calibrates at 0 N m."""
    design = _contact()
    sc, mbs, bodies, _ = _user_model(design)
    light = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, sensor=False,
                                     returnDict=True, loadTorque=200.0)
    with pytest.warns(MeshDesignNote, match=r"1355.8 N m: give loadTorque="):
        rated = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, sensor=False,
                                         returnDict=True, name="rated")
    k_light, k_rated = light.kernel.law.pair_stiffness, rated.kernel.law.pair_stiffness
    assert k_rated == pytest.approx(5.305e8, rel=1e-3)  # docs/design-file.md example
    assert k_light > 1.05 * k_rated
    unloaded = _contact(mean_torque=0.0)
    with pytest.warns(MeshDesignNote, match=r"= 0 N m \(the key is absent or 0\)"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=unloaded, sensor=False,
                                 name="unloaded")
    with pytest.raises(DesignError, match=r"loadTorque='1355.8', expected a finite number \[N m\]"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, loadTorque="1355.8")


def test_implausible_si_values_are_refused_with_the_unit():
    """A backlash of 50 (µm meant, metres given) and stiffnesses in N/mm or N/µm are one
    line naming the unit; 50e-6 m and 5.3e8 N/m are accepted."""
    design = load_preset("cheng-lim-2001-tca")
    sc, mbs, bodies, _ = _user_model(design)
    kw = {"bodyNumbers": bodies, "design": design, "sensor": False}
    with pytest.raises(DesignError, match=r"backlash=50 m is not a plausible normal backlash"
                                          r" \(expected 0 to 0.001 m = 1 mm\)"):
        mbs.CreateHypoidGearMesh(backlash=50, **kw)
    with pytest.raises(DesignError, match=r"pair_stiffness=530000 N/m is outside the plausible"
                                          r" range 1e\+06 to 1e\+11 N/m"):
        mbs.CreateHypoidGearMesh(law=ContactLaw(pair_stiffness=5.3e5), **kw)
    with pytest.raises(DesignError, match=r"stiffness=6e\+14 N/m is outside"):
        mbs.CreateHypoidGearMesh(law=LinearMeshLaw(stiffness=6e14), **kw)
    h = mbs.CreateHypoidGearMesh(law=ContactLaw(pair_stiffness=5.3e8), backlash=50e-6,
                                 returnDict=True, **kw)
    assert h.kernel.backlash == 50e-6


def test_drawing_a_mesh_that_cannot_draw_is_refused():
    design = load_preset("cheng-lim-2001")
    sc, mbs, bodies, _ = _user_model(design)
    with pytest.raises(DesignError, match="drawing=True needs kinematics='spinning'"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, kinematics="fixed",
                                 drawing=True)


def _settings(steps, step=1e-5):
    s = exu.SimulationSettings()
    s.timeIntegration.numberOfSteps = steps
    s.timeIntegration.endTime = steps * step
    s.timeIntegration.verboseMode = 0
    s.solution.file.write = False
    s.solution.sensors.writePeriod = step
    return s


def test_mesh_state_is_written_to_a_sensor_file(tmp_path):
    """sensorFile= writes the mesh-state sensor ([t, ΣF, pairs, coast pairs, max
    approach]) in Exudyn's sensor file format, the same numbers as the stored data (the
    file holds Exudyn's printed precision: 1e-6 relative)."""
    design = _contact()
    sc, mbs, bodies, _ = _user_model(design)
    path = tmp_path / "hypoidMesh.txt"
    h = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, returnDict=True,
                                 loadTorque=1355.8, sensorFile=str(path))
    mbs.Assemble()
    previous = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        mbs.SolveDynamic(_settings(50))
    finally:
        exu.config.printToConsole = previous
    stored = np.asarray(mbs.GetSensorStoredData(h.sensor_number))
    written = np.loadtxt(path, comments="#", delimiter=",")
    assert written.shape == stored.shape and stored.shape[1] == 5
    np.testing.assert_allclose(written, stored, rtol=1e-6, atol=1e-12)


def test_the_governor_keeps_an_own_pre_step_function_and_refuses_a_second_one():
    """add_speed_governor chains its step after the pre-step function the system already
    has (both run every step), and a second governor on the same torque load is refused;
    another load gets its own governor."""
    from exudyn.itemInterface import (
        LoadCoordinate,
        MarkerNodeCoordinate,
        Node1D,
        ObjectRotationalMass1D,
    )

    from hypoid_exu.mbs import add_speed_governor

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    engine = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialVelocities=[200.0]))
    mbs.AddObject(ObjectRotationalMass1D(nodeNumber=engine, inertia=0.05))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=engine, coordinate=0))
    torque = mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=0.0))
    other = mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=0.0))
    calls = []

    def own(mbs_, t):
        calls.append(t)
        return True

    mbs.SetPreStepUserFunction(own)
    kw = {"speed": 200.0, "base_torque": 0.0, "pinion_teeth": 10, "inertia": 0.05}
    state = add_speed_governor(mbs, engine_node=engine, engine_load=torque, **kw)
    with pytest.raises(DesignError, match="already has a speed governor on this system"):
        add_speed_governor(mbs, engine_node=engine, engine_load=torque, **kw)
    second = add_speed_governor(mbs, engine_node=engine, engine_load=other, **kw)
    mbs.Assemble()
    mbs.SolveDynamic(_settings(20, 1e-4))
    assert len(calls) == 20
    assert len(state.history()[0]) == 20 and len(second.history()[0]) == 20


@pytest.mark.parametrize("update", ["solver", "contact"])
def test_user_functions_allocate_nothing_and_the_jacobian_update_rule(update):
    """The mesh's user functions add only Exudyn's own two vector allocations per call of
    a Python user function (its arguments; a call per Newton iteration and one per step),
    none of their own.  The Jacobian: "solver" keeps the start-up one while Newton
    converges (the iteration matrix is dominated by M/(βh²), so the stale mesh tangent
    costs 0.15 iterations per step); "contact" renews it after a pair entered or left
    contact (5000 steps at 2000 rpm: 17 mesh periods, at least two changes each)."""
    from hypoid_exu.mbs import OperatingPoint, build_model
    from hypoid_exu.mbs.simulation import _set_initial_state, solver_settings

    model = build_model(_contact(), kinematics="spinning", sensors=False,
                        operating=OperatingPoint(pinion_speed=2000 * np.pi / 30,
                                                 load_torque=1355.8),
                        jacobian_update=update)
    _set_initial_state(model)
    steps = 5000
    s = solver_settings(step=1e-5, start=0.0, end=steps * 1e-5, write_period=1.0)
    previous = exu.config.printToConsole
    exu.config.printToConsole = False
    before = np.array(exu.special.InfoStat(False))
    try:
        model.mbs.SolveDynamic(s)
    finally:
        exu.config.printToConsole = previous
    vectors = (np.array(exu.special.InfoStat(False)) - before)[2]
    it = model.mbs.sys["dynamicSolver"].it
    assert vectors <= 2 * (steps + it.newtonStepsCount) + 100  # 100: the solver's set-up
    if update == "solver":
        assert it.newtonJacobiCount <= 2 and it.newtonStepsCount <= 3.1 * steps
    else:
        assert 34 <= it.newtonJacobiCount <= 1000


def test_an_unknown_jacobian_update_rule_is_refused():
    design = load_preset("cheng-lim-2001-tca")
    sc, mbs, bodies, _ = _user_model(design)
    with pytest.raises(DesignError, match=r"jacobianUpdate='always', expected one of solver,"
                                          r" contact"):
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, jacobianUpdate="always")


def test_a_solver_failure_names_the_time_the_mesh_state_and_the_admissible_step():
    """Generalized-α at 30 times the admissible step of the contact mesh fails at an
    engagement; the one line says when, which pairs touch there, and the step rule
    (1e-5 s at 2000 rpm: the 3.1 kHz mode; the edge relief allows 1.04e-5 s)."""
    from hypoid_exu.errors import SimulationError
    from hypoid_exu.mbs import OperatingPoint, build_model
    from hypoid_exu.mbs.simulation import admissible_step, simulate

    model = build_model(_contact(), kinematics="spinning",
                        operating=OperatingPoint(pinion_speed=2000 * np.pi / 30,
                                                 load_torque=1355.8))
    assert admissible_step(model) == 1e-5
    with pytest.raises(SimulationError, match=r"failed at t = [0-9.]+ s \(fixed step 0.0003 s"
                       r".*mesh there: \d pair\(s\) in contact \(.*\), largest approach"
                       r" [-0-9.e]+ um, net tooth force [-0-9.e]+ N; the admissible step of"
                       r" this mesh is 1e-05 s, and 0.0003 s is above it"):
        simulate(model, step=3e-4, end_time=0.2)


def test_the_fixed_kinematics_reproduce_table_4_and_the_spinning_ones_roll_at_n1_n2():
    """Linearized at rest, the fixed mesh of cheng-lim-2001 gives the linear module's
    (Table 4) 206.52 and 352.31 Hz; the spinning mesh rolls at N₁/N₂ instead of the
    λ₁/λ₂ of Table 2's mean point (1.4 % apart) and gives 206.35 and 351.08 Hz (−0.08 %,
    −0.35 %); 0.01 Hz: the printed digits (docs/exudyn.md)."""
    from hypoid_exu.mbs import build_model, linearize
    from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point

    design = load_preset("cheng-lim-2001")
    f = {}
    for kinematics in ("fixed", "spinning"):
        freqs = np.sort(np.asarray(linearize(build_model(design,
                                                         kinematics=kinematics)).frequencies_hz))
        f[kinematics] = freqs[freqs > 1.0]
    assert f["fixed"][[0, 2]] == pytest.approx([206.52, 352.31], abs=0.01)
    assert f["spinning"][[0, 2]] == pytest.approx([206.35, 351.08], abs=0.01)
    mv = mesh_vectors(design, resolve_mesh_point(design))
    assert mv.lever_arm1 / mv.lever_arm2 == pytest.approx(1.0141 * 10 / 43, rel=1e-4)
