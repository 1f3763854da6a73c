"""The speed governor: a drive motor on the engine that holds the mean speed.

References: the kinematics (the mean of θ over a whole mesh period is Ω·T for any mesh
order), the power balance (without the governor the driveline slows down; with it the
mean speed stays and the governor supplies the dissipated power), and the linear limit
of tests/mbs/test_spinning.py, which runs with the governor on.
"""

import dataclasses
import math

import numpy as np
import pytest

from hypoid_exu.errors import DesignError
from hypoid_exu.mbs.governor import GovernorState, SpeedGovernor

pytestmark = pytest.mark.exudyn
pytest.importorskip("exudyn")

from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.mbs import OperatingPoint  # noqa: E402
from hypoid_exu.studies.spinning import run_spinning  # noqa: E402


def test_settings_are_checked():
    with pytest.raises(DesignError, match="bandwidth_hz"):
        SpeedGovernor(bandwidth_hz=-1.0)
    with pytest.raises(DesignError, match="average_periods"):
        SpeedGovernor(average_periods=0)
    with pytest.raises(DesignError, match="pinion_speed > 0"):
        OperatingPoint(pinion_speed=0.0, governor=SpeedGovernor())
    with pytest.raises(DesignError, match="governor"):
        OperatingPoint(pinion_speed=1.0, governor="on")
    assert SpeedGovernor().bandwidth(333.3) == 1.0  # min(1 Hz, f_m/100)
    assert SpeedGovernor().bandwidth(10.0) == pytest.approx(0.1)


def test_the_speed_average_does_not_see_the_mesh_orders():
    """θ = Ωt + Σ a_k sin(2πk f_m t): the mean over the last mesh period is Ω exactly
    (to round-off) at every step once a period is recorded, whatever the mesh orders."""
    omega, f_m, h = 200.0, 320.0, 1.0 / (320.0 * 50)
    state = GovernorState(speed=omega, base_torque=0.0, gain_p=1.0, gain_i=1.0,
                          average_time=1.0 / f_m, filter_time=0.1, _sign=1.0, _node=None,
                          _load=None)
    t = np.arange(1, 400) * h
    theta = omega * t + 1e-3 * np.sin(2 * np.pi * f_m * t) + 4e-4 * np.cos(6 * np.pi * f_m * t)
    means = [state._mean_speed(float(tt), float(a)) for tt, a in zip(t, theta, strict=True)]
    assert np.max(np.abs(np.array(means[60:]) - omega)) < 1e-9 * omega


def _vibrating(law="linear"):
    """The explicit baseline with a 10 µm TE at mesh order 1: the vibration dissipates."""
    d = load_preset("cheng-lim-2001")
    return dataclasses.replace(d, mesh=dataclasses.replace(
        d.mesh, law=law, te_orders=(1,), te_amplitudes=(1e-5,)))


def test_governor_holds_the_speed_that_constant_torques_lose():
    """2000 rpm, design load, 0.39 s: with constant torques the mean speed over the window
    falls (measured by 2.0e-4); the governor holds it within 2e-5 (measured −3.9e-6) and
    supplies a mean torque whose power is the dissipated power (measured 1.07 W)."""
    design = _vibrating()
    held = run_spinning(design, speed_rpm=2000.0, settle_s=0.3, cycles=30)
    free = run_spinning(design, speed_rpm=2000.0, settle_s=0.3, cycles=30, governor=None)
    omega = 2000.0 * math.pi / 30.0
    assert held.pinion_speed_mean == pytest.approx(omega, rel=2e-5)
    assert free.pinion_speed_mean < omega * (1 - 1e-4)
    assert held.governor_torque > 0.0 and math.isnan(free.governor_torque)
    d = held.to_dict()
    assert d["speed_control"] == "governor" and d["dissipated_power_W"] > 0.0
    assert free.to_dict()["speed_control"] == "constant torques"
    assert free.to_dict()["governor_torque_Nm"] is None
