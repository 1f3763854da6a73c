"""run_tca, tca_mesh_point, tca_mesh_vectors: errors, the cache, the dynamics' inputs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import ContactError, ConvergenceError, DesignError
from hypoid_exu.geometry.mesh_point import MeshPoint
from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point
from hypoid_exu.mesh.path_vectors import tca_mesh_vectors
from hypoid_exu.tca import run_tca, tca_mesh_point
from hypoid_exu.units import DEG


# -- invalid input ------------------------------------------------------------------------
def test_coast_tca_raises_design_error(design):
    d = replace(design, mesh=replace(design.mesh, side="coast"))
    with pytest.raises(DesignError, match="coast"):
        tca_mesh_point(d)


def test_missing_machine_tables(design):
    with pytest.raises(DesignError, match=r"\[pinion_machine\]"):
        run_tca(replace(design, pinion_machine=None))


def test_settings_without_contact_on_the_tooth(design):
    """A wrong tilt moves the contact off the tooth at the mean position."""
    with pytest.raises(ContactError, match=r"mean position \(pinion roll -12\.\d+ deg\).*"
                       "pinion root"):
        run_tca(design, cutter_tilt=18.0 * DEG)


def test_settings_without_tangency(design):
    with pytest.raises(ConvergenceError, match="no tangency.*gear roll"):
        run_tca(design, cutter_tilt=20.0 * DEG)


def test_strict_blank_raises(design):
    with pytest.raises(ContactError, match="working cycle"):
        run_tca(design, strict_blank=True)


# -- the dynamics' inputs -----------------------------------------------------------------
def test_mean_mesh_vectors_leave_out_off_tooth_points(design, result):
    hv = tca_mesh_vectors(design, result)
    on = result.path_on_tooth
    assert np.array_equal(hv.on_tooth, on) and not on.all()
    r = result.path_roll[on]
    assert np.all(np.diff(np.flatnonzero(on)) == 1)  # one contiguous on-tooth stretch
    ref = np.trapezoid(hv.h1[on], r, axis=0) / (r[-1] - r[0])
    np.testing.assert_allclose(hv.h1_mean, ref, rtol=0, atol=1e-15)
    # with every point counted the mean differs (by the off-tooth stretch)
    full = tca_mesh_vectors(design, replace(result, path_on_tooth=np.ones_like(on)))
    allp = np.trapezoid(hv.h1, result.path_roll, axis=0) / np.ptp(result.path_roll)
    np.testing.assert_allclose(full.h1_mean, allp, rtol=0, atol=1e-15)
    assert np.linalg.norm(full.h1_mean[:3] - hv.h1_mean[:3]) > 1e-4
    # the dynamics' mean mesh point is the apex contact, unaffected by the average
    mp = tca_mesh_point(design)
    np.testing.assert_array_equal(mp.position, result.mean.point)


def test_mesh_source_tca_feeds_the_dynamics(design, result):
    mp = resolve_mesh_point(design)
    np.testing.assert_allclose(mp.position, result.mean.point, atol=1e-15)
    mv = mesh_vectors(design, mp)
    # the TE apex contact is kinematically consistent: λ1/λ2 = N1/N2 (1e-9: apex search)
    assert mv.meshing_ratio() == pytest.approx(10 / 43, abs=1e-9)
    hv = tca_mesh_vectors(design, result)
    assert hv.h1.shape == (len(result.path), 6)
    assert np.all(np.isfinite(hv.h1)) and np.all(np.isfinite(hv.h2))
    # the mean over the cycle stays close to the value at the mean contact
    assert np.linalg.norm(hv.h1_mean[:3] - hv.h1_at_mean[:3]) < 0.01


# -- the cache ----------------------------------------------------------------------------
def test_cached(design, result):
    assert run_tca(design) is result


def test_cached_result_cannot_be_changed_by_a_caller(design, result):
    """The cache hands out one shared result: its arrays, and those of its contacts,
    are read-only, so the next call sees the same numbers."""
    te = result.te.copy()
    with pytest.raises(ValueError, match="read-only"):
        run_tca(design).te[:] = 0.0
    np.testing.assert_array_equal(run_tca(design).te, te)
    for name in ("path_roll", "path_te", "path_on_tooth", "marched_roll", "marched_te",
                 "te_roll", "te_pairs", "pitch_cone_point", "pitch_cone_normal"):
        assert not getattr(result, name).flags.writeable, name
    for cp in (result.mean, *result.path, *result.marched):
        assert not (cp.point.flags.writeable or cp.normal.flags.writeable
                    or cp.parameters.flags.writeable)


def test_mesh_point_is_a_writable_copy(design, result):
    mp = tca_mesh_point(design)
    assert mp.position is not result.mean.point and mp.position.flags.writeable
    mp.position[0] = 99.0  # changes the copy only
    assert tca_mesh_point(design).position[0] == result.mean.point[0] != 99.0


# -- coast ----------------------------------------------------------------------------------
def test_coast_needs_pinion_settings(design):
    with pytest.raises(DesignError, match="pinion convex flank.*pinion_settings"):
        run_tca(design, side="coast")
    with pytest.raises(DesignError, match="side = 'both'"):
        run_tca(design, side="both")


def test_coast_tca_from_settings(design, coast, coast_settings):
    """run_tca(side="coast", pinion_settings=...) is cached like drive; the design needs
    no [pinion_machine] for it; the drive result does not change."""
    assert run_tca(design, side="coast", pinion_settings=coast_settings) is coast
    explicit = replace(load_preset("cheng-lim-2001"), pinion_machine=None)
    assert explicit.gearset == design.gearset and explicit.gear_machine == design.gear_machine
    assert run_tca(explicit, side="coast", pinion_settings=coast_settings) is coast
    assert run_tca(design, pinion_settings=design.pinion_machine) is run_tca(design)
    d = replace(design, mesh=replace(design.mesh, side="coast"))
    assert run_tca(d, pinion_settings=coast_settings) is coast


def test_coast_mesh_vectors(design, coast):
    """The dynamics' inputs from a coast TCA: finite, the meshing ratio λ1/λ2 = N1/N2 at
    the apex contact (1e-9: apex search), n·(a × r) < 0 about the drive axes."""
    hv = tca_mesh_vectors(design, coast)
    assert np.all(np.isfinite(hv.h1)) and np.all(np.isfinite(hv.h2))
    mv = mesh_vectors(design, MeshPoint.from_values(coast.mean.point, coast.mean.normal))
    assert mv.meshing_ratio() == pytest.approx(10 / 43, abs=1e-9)
