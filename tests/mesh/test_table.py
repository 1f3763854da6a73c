"""Tooth-pair path tables: validation, pair sets, the TCA table and the one-row table."""

import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.mesh.excitation import MeshOrderTE
from hypoid_exu.mesh.table import (
    FlankTable,
    MeshTable,
    flank_table_from_tca,
    lever_arms,
    mean_point_table,
)
from hypoid_exu.tca import run_tca

E = 0.03175  # [m] hypoid offset of the baseline


@pytest.fixture(scope="module")
def tca_design():
    return load_preset("cheng-lim-2001-tca")


@pytest.fixture(scope="module")
def tca_table(tca_design):
    return flank_table_from_tca(run_tca(tca_design), offset=tca_design.offset)


def _flat(n=8, normal=(-0.18, -0.745, -0.643), flank="drive", **kw):
    x = np.linspace(-0.3, 0.3, n)
    nn = np.asarray(normal) / np.linalg.norm(normal)
    args = dict(flank=flank, roll=x, point=np.tile([-0.0403, 0.1405, 0.0027], (n, 1)),
                normal=np.tile(nn, (n, 1)), te=np.zeros(n), on_tooth=np.ones(n, bool),
                offset=E)
    args.update(kw)
    return FlankTable(**args)


def test_flank_table_validation():
    _flat()  # the baseline mean point: valid drive flank
    with pytest.raises(DesignError, match="uniform"):
        _flat(roll=np.array([0.0, 0.1, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]))
    with pytest.raises(DesignError, match="unit"):
        FlankTable(flank="drive", roll=np.linspace(0, 1, 5),
                   point=np.tile([-0.04, 0.14, 0.0027], (5, 1)),
                   normal=np.tile([-0.36, -1.49, -1.29], (5, 1)), te=np.zeros(5),
                   on_tooth=np.ones(5, bool), offset=E)
    with pytest.raises(DesignError, match="no sample lies on the tooth"):
        _flat(on_tooth=np.zeros(8, bool))
    with pytest.raises(DesignError, match="lever arms"):
        _flat(flank="coast")  # the drive normal on a coast table: wrong sign
    with pytest.raises(DesignError, match="shape"):
        _flat(te=np.zeros(3))
    with pytest.raises(DesignError, match="non-finite"):
        _flat(te=np.full(8, math.nan))


def test_table_arrays_are_read_only(tca_table):
    for name in ("roll", "point", "normal", "te", "on_tooth", "lever_arm2"):
        with pytest.raises(ValueError):
            getattr(tca_table, name)[0] = 0


def test_lever_arms_match_the_meshing_equation(tca_table, tca_design):
    """Along the TCA path λ₁/λ₂ = dΦ₂/dφ₁ = N₁/N₂ + dΔφ₂/dφ₁ (the meshing equation of
    conjugate contact).  Reference: a spline derivative of the table's own TE; 1e-7
    absolute covers the spline's derivative error at the 0.5° grid (the TE is a smooth
    parabola of ~6e-5 rad)."""
    rho = 10 / 43
    dte = CubicSpline(tca_table.roll, tca_table.te)(tca_table.roll, 1)
    ratio = tca_table.lever_arm1 / tca_table.lever_arm2
    inner = slice(2, -2)  # the spline derivative is least accurate at the ends
    np.testing.assert_allclose(ratio[inner], rho + dte[inner], rtol=0, atol=1e-7)
    assert np.all(tca_table.lever_arm1 > 0) and np.all(tca_table.lever_arm2 > 0)


def test_tca_table_ranges_and_pairs(tca_table, tca_design):
    """The baseline's path is on the tooth from −15.54° to +25.07° (solved by the TCA's
    on-tooth boundaries); two pairs share that range under the strict rule, three when
    the flanks extend over the marched ±19.5..25.5°."""
    strict = MeshTable(pinion_teeth=10, gear_teeth=43, drive=tca_table, blank_rule="strict")
    extend = MeshTable(pinion_teeth=10, gear_teeth=43, drive=tca_table, blank_rule="extend")
    lo, hi = (math.degrees(v) for v in tca_table.roll_range("strict"))
    assert lo == pytest.approx(-15.54, abs=0.01) and hi == pytest.approx(25.07, abs=0.01)
    assert strict.pairs(tca_table) == (-1, 0)
    assert extend.pairs(tca_table) == (-1, 0, 1)
    # every pinion roll is covered by at least one pair (no gap in the mesh cycle)
    p = strict.pitch
    for phi in np.linspace(-0.5 * p, 0.5 * p, 73):
        xs = [phi - j * p for j in strict.pairs(tca_table)]
        assert any(math.radians(lo) <= x <= math.radians(hi) for x in xs)


def test_mean_point_table_carries_the_mesh_order_te():
    """The one-row table's TE is Σ A_k sin(k N₁ x + φ_k) / λ₂ (displacement along the
    normal turned into a gear angle), exactly at the grid points."""
    n = np.array([-0.1797, -0.7448, -0.6426])
    p = np.array([-0.04032, 0.14051, 0.002702])
    t = mean_point_table(point=p, normal=n, coast_normal=None, offset=E, pinion_teeth=10,
                         gear_teeth=43, te=MeshOrderTE(orders=(1, 3),
                                                       amplitudes_m=(1e-6, 2e-7),
                                                       phases_rad=(0.3, -1.0)))
    d = t.drive
    assert d.periodic and t.pairs(d) == (0,) and t.coast is None
    lam2 = float(lever_arms(p, n / np.linalg.norm(n), E)[1])
    ref = (1e-6 * np.sin(10 * d.roll + 0.3) + 2e-7 * np.sin(30 * d.roll - 1.0)) / lam2
    np.testing.assert_allclose(d.te, ref, rtol=0, atol=1e-18)
    assert d.roll[-1] - d.roll[0] == pytest.approx(2 * math.pi / 10, rel=1e-12)
    with pytest.raises(DesignError, match="equal lengths"):
        MeshOrderTE(orders=(1, 2), amplitudes_m=(1e-6,))


def test_mesh_table_refuses_mixed_tables(tca_table):
    one_row = mean_point_table(point=np.array([-0.04032, 0.14051, 0.002702]),
                               normal=np.array([-0.1797, -0.7448, -0.6426]),
                               coast_normal=np.array([0.46, -0.57, -0.68]) * -1.0,
                               offset=E, pinion_teeth=10, gear_teeth=43)
    assert one_row.coast is not None
    with pytest.raises(DesignError, match="periodic"):
        MeshTable(pinion_teeth=10, gear_teeth=43, drive=tca_table, coast=one_row.coast)
    with pytest.raises(DesignError, match="blank_rule"):
        MeshTable(pinion_teeth=10, gear_teeth=43, drive=tca_table, blank_rule="soft")
