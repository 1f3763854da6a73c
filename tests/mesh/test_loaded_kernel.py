"""The spinning mesh of the loaded teeth (mesh/loaded_table.py, mesh/loaded_kernel.py) on
a synthetic loaded table: the force law, the ramps at the loaded TE's steps, the kernel's
forces, tangent and equilibrium.  The run against the loaded contact itself is in
tests/mbs/test_loaded_spinning.py (slow)."""

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from hypoid_exu.design import load_preset
from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point
from hypoid_exu.mesh.kernel import body_coordinates
from hypoid_exu.mesh.loaded_kernel import LoadedMeshKernel, LoadedMeshLaw
from hypoid_exu.mesh.loaded_table import (
    LoadedMeshTable,
    _node_potential,
    _resample,
    hermite_force,
)
from hypoid_exu.mesh.table import FlankTable, MeshTable

Q = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])  # S_f -> global
LOCAL_FROM_PAPER = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
TORQUES = np.array([500.0, 1000.0, 1500.0])
ROWS = 64


def _node_angles(a):
    return np.array([math.atan2(-a[1, 2], a[2, 2]), math.asin(a[0, 2]),
                     math.atan2(-a[0, 1], a[0, 0])])


@pytest.fixture(scope="module")
def setup():
    design = load_preset("cheng-lim-2001")
    mp = resolve_mesh_point(design)
    mv = mesh_vectors(design, mp)
    bodies = {body: body_coordinates(position=Q @ c, angles=_node_angles(Q @ f @ LOCAL_FROM_PAPER),
                                     body=body, offset=design.offset, global_from_sf=Q)
              for body, f, c in (("pinion", mv.pinion_frame, mv.pinion_centroid_f),
                                 ("gear", mv.gear_frame, mv.gear_centroid_f))}
    pitch = 2 * math.pi / 10
    x = np.linspace(-0.5 * pitch, 0.5 * pitch, ROWS + 1)
    wobble = 1.0 + 0.1 * np.sin(10 * x)  # a roll-dependent stiffness, periodic
    point = mp.position + np.outer(np.sin(10 * x), [1e-3, 0.0, 5e-4])
    normal = np.tile(mp.normal, (x.size, 1))
    d0 = -2e-5 * np.cos(10 * x)  # [rad] unloaded gear lead
    drive = FlankTable(flank="drive", roll=x, point=point, normal=normal, te=d0,
                       on_tooth=np.ones(x.size, bool), offset=design.offset, periodic=True)
    table = MeshTable(pinion_teeth=10, gear_teeth=43, drive=drive, source="ltca")
    lam = drive.lever_arm2
    # F = A(x) c^1.5 at the torques' forces (a Hertz-like law)
    force = np.column_stack([np.zeros(x.size), TORQUES[None, :] / lam[:, None]])
    a = 2e12 * wobble
    c = (force / a[:, None]) ** (2.0 / 3.0)
    slope = np.column_stack([np.zeros(x.size), 1.5 * force[:, 1:] / c[:, 1:]])
    pot = np.array([_node_potential(c[i], force[i], slope[i]) for i in range(x.size)])
    lead = d0[:, None] - c[:, 1:] / lam[:, None]
    lt = LoadedMeshTable(table=table, torques=TORQUES, approach=c, force=force, slope=slope,
                         potential=pot, loaded_gear_lead=lead,
                         reference_lever_arm=float(lam[ROWS // 2]), compliance="plate",
                         limited_slopes=0)
    kernel = LoadedMeshKernel(LoadedMeshLaw(table=lt, damping_factor=1e-5),
                              pinion=bodies["pinion"], gear=bodies["gear"])
    return lt, kernel, bodies


def _state(bodies, x, lead, rng=None, small=0.0):
    q = np.zeros(12)
    if rng is not None:
        q[[0, 1, 2, 6, 7, 8]] = rng.normal(size=6) * small
        q[[3, 4, 9, 10]] = rng.normal(size=4) * small * 10
    p, g = bodies["pinion"], bodies["gear"]
    q[5] = x / p.spin_sign - p.spin_mixing @ q[3:5]
    q[11] = (lead + 10 / 43 * x) / g.spin_sign - g.spin_mixing @ q[9:11]
    return q


def test_the_force_law_is_monotone_c1_and_its_potential_is_its_integral(setup):
    """Between the nodes the Hermite cubic rises monotonically and continuously in slope,
    past the last node it continues with the last slope, below 0 it is 0; the potential
    equals the trapezoidal integral of the force (5e-6 of it on 20001 points)."""
    lt = setup[0]
    i = 7
    nodes = lt.approach[i]
    c = np.linspace(-0.2 * nodes[-1], 1.3 * nodes[-1], 20001)
    vals = np.array([hermite_force(v, nodes, lt.force[i], lt.slope[i], lt.potential[i])
                     for v in c])
    f, k, v = vals[:, 0], vals[:, 1], vals[:, 3]
    assert np.all(f[c <= 0] == 0.0) and np.all(np.diff(f) >= 0.0)
    assert np.max(np.abs(np.diff(k))) < 0.01 * np.max(k)  # C¹: no jump in the slope
    for n, fn in zip(nodes, lt.force[i], strict=True):
        assert hermite_force(n, nodes, lt.force[i], lt.slope[i], lt.potential[i])[0] == \
            pytest.approx(fn, rel=1e-12, abs=1e-9)
    integral = cumulative_trapezoid(f, c, initial=0.0)
    assert np.max(np.abs(v - integral)) < 5e-6 * v[-1]


def test_a_step_of_the_loaded_te_becomes_a_ramp_that_keeps_the_torques_in_order():
    """Two samples 1e-7 rad apart with different values are a step: it becomes a smoothstep
    ramp over the width, centred on the step, with the same weights for every column, so
    a column below another stays below it."""
    pitch = 2 * math.pi / 10
    roll = np.sort(np.concatenate([np.linspace(-0.3, 0.3, 13), [0.05 + 1e-7]]))
    low = np.where(roll > 0.05 + 5e-8, -1.0, -3.0)
    high = np.where(roll > 0.05 + 5e-8, 2.0, 0.0)
    x = np.linspace(-0.5 * pitch, 0.5 * pitch, 4001)
    width = math.radians(0.5)
    out = _resample(roll, np.column_stack([low, high]), pitch, x, width)
    assert np.all(out[:, 0] < out[:, 1])
    ramp = (x > 0.05 - 0.5 * width) & (x < 0.05 + 0.5 * width)
    assert np.all(np.diff(out[ramp, 0]) >= 0.0)
    mid = np.argmin(np.abs(x - 0.05))
    assert out[mid, 0] == pytest.approx(-2.0, abs=0.02)  # the middle of the ramp
    assert np.allclose(out[(x >= -0.3) & (x < 0.05 - 0.5 * width), 0], -3.0, rtol=0, atol=1e-12)
    assert np.allclose(out[(x > 0.05 + 0.5 * width) & (x < 0.3), 0], -1.0, rtol=0, atol=1e-12)


def test_the_kernel_force_is_the_gradient_of_the_potential(setup):
    """Undamped and at rest, the generalised force is −∇V(x(q), c(q)) (central differences,
    within 1e-5 of its size) and the tangent is its derivative (within 1e-3: the
    geometric terms F·∂²c/∂q² are left out, as in the point-contact kernel)."""
    lt, _, bodies = setup
    # unrounded: the rounding of the kink adds (k s)²/4F to the force, not to V
    kernel = LoadedMeshKernel(LoadedMeshLaw(table=lt, smoothing=0.0), pinion=bodies["pinion"],
                              gear=bodies["gear"])
    rng = np.random.default_rng(3)
    zero = np.zeros(12)

    def potential(q):
        rows = kernel.states(q, zero, np.array([0.0]))
        return kernel.law._elastic(rows.roll[0, 0], rows.approach[0, 0])[3]

    for x in (0.013, -0.2, 0.27):
        i = int(round((x - lt.roll[0]) / (lt.roll[1] - lt.roll[0])))
        q = _state(bodies, x, lt.loaded_gear_lead[i, 1], rng, small=1e-6)
        f = np.array(kernel.generalized_force(q, zero, 0.0))
        grad = np.zeros(12)
        for m in range(12):
            e = np.zeros(12)
            e[m] = 1e-9 * (10.0 if m in (3, 4, 5, 9, 10, 11) else 1.0)
            grad[m] = (potential(q + e) - potential(q - e)) / (2 * e[m])
        assert np.max(np.abs(f + grad)) < 1e-5 * np.max(np.abs(f))
        k, _ = kernel.tangent(q, zero, 0.0)
        fd = np.zeros((12, 12))
        for m in range(12):
            e = np.zeros(12)
            e[m] = 1e-10 * (1e3 if m in (3, 4, 5, 9, 10, 11) else 1.0)
            fd[:, m] = -(np.array(kernel.generalized_force(q + e, zero, 0.0))
                         - np.array(kernel.generalized_force(q - e, zero, 0.0))) / (2 * e[m])
        assert np.max(np.abs(k - fd)) < 1e-3 * np.max(np.abs(k))


def test_at_the_tabulated_lead_the_mesh_carries_the_torque_and_separates_above_it(setup):
    """Rigid supports at a table row: the gear lead of torque T gives F·λ_e = T;
    at the unloaded lead and ahead of it the teeth are apart (no force, contact mask 0);
    the damping acts only in contact."""
    lt, kernel, bodies = setup
    zero = np.zeros(12)
    for i in (3, 20, 41):
        for k, torque in enumerate(TORQUES):
            q = _state(bodies, float(lt.roll[i]), float(lt.loaded_gear_lead[i, k]))
            rows = kernel.states(q, zero, np.array([0.0]))
            # the rounded kink adds (k s)²/4F: 2e-5 of F for this stiff synthetic law
            assert rows.force[0, 0] * rows.lever_arm2[0, 0] == pytest.approx(torque, rel=5e-5)
        q = _state(bodies, float(lt.roll[i]), float(lt.unloaded_gear_lead[i]) + 1e-7)
        f, mask = kernel.force_into(q.tolist(), zero.tolist(), 0.0)
        assert mask == 0 and np.all(f == 0.0)
        qd = np.ones(12)
        _, d = kernel.tangent(q, qd, 0.0)
        assert np.all(d == 0.0)
