"""The linear mesh from the loaded contact (``[mesh] stiffness_source = "ltca"``)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.linear import build_linear_system, modal_analysis, single_point_effect
from hypoid_exu.mesh import design_mesh, ltca_cell_coupling


@pytest.fixture(scope="module")
def design():
    d = load_preset("cheng-lim-2001-tca")
    return dataclasses.replace(d, mesh=dataclasses.replace(d.mesh, stiffness_source="ltca"))


@pytest.fixture(scope="module")
def cells(design):
    return ltca_cell_coupling(design)  # one loaded contact at 1355.8 N m, cached


def test_cell_mesh_stiffness_is_of_the_papers_magnitude(cells):
    # the paper's Table 3 gives 6.0e8 N/m for this set, ISO 10300-1 about 8e8: the cells
    # of the loaded contact (plate tooth model) must land in the same band
    assert 3e8 < cells.stiffness < 1.2e9
    assert cells.n_cells > 100


def test_the_rolling_driveline_stays_free(design, cells):
    """Each cell's pinion spin is taken at the tooth ratio: the rigid mode is at 0 Hz
    (with the cells' own lever arms it would be held at about 3 Hz)."""
    modal = modal_analysis(build_linear_system(design))
    assert modal.frequencies_hz[0] < 1e-3 * modal.frequencies_hz[1]
    assert 190.0 < modal.frequencies_hz[1] < 220.0  # the first elastic mode, ~206 Hz


def test_linear_system_takes_the_cells(design, cells):
    system = build_linear_system(design)
    np.testing.assert_allclose(system.mesh_stiffness_matrix, cells.matrix, rtol=0, atol=0)
    assert system.mesh_stiffness == cells.stiffness


def test_single_point_effect_on_the_critical_modes(design, cells):
    """The paper's single point (eq. 30a) against the cells: the cost is below 2 % on
    every critical mode of the TCA preset (measured: 0.06-0.6 %), smaller than what the
    loaded contact changes in K_m and in the effective point (up to 7 % at 3.1 kHz)."""
    effect = single_point_effect(design, cells=cells)
    assert effect.modes == (2, 4, 8, 12, 14)  # Table 4's critical modes
    cells_hz, single_hz = np.array(effect.cells_hz), np.array(effect.single_point_hz)
    assert np.all(np.abs(single_hz / cells_hz - 1.0) < 0.02)
    assert np.all(cells_hz >= single_hz * (1 - 1e-9))  # spreading only adds stiffness
    given_hz = np.array(effect.given_hz)
    assert np.max(np.abs(single_hz / given_hz - 1.0)) > np.max(np.abs(single_hz / cells_hz - 1))
    d = effect.to_dict()
    assert d["point_shift_mm"] > 0.0 and len(d["single_point_error_pct"]) == 5


def test_the_spinning_mesh_of_the_loaded_teeth_refuses_a_coast_load(design):
    """The loaded mesh is of the drive flanks (mesh/loaded_kernel.py): a coast load is
    refused with one line before any analysis runs."""
    with pytest.raises(DesignError, match=r"^load torque = -500 N m: the loaded mesh"):
        design_mesh(design, load_torque=-500.0)


def test_a_changed_mesh_point_is_refused_with_the_cells(design):
    with pytest.raises(DesignError, match="stiffness_source = \"ltca\""):
        build_linear_system(design, simple_mesh=True)


def test_the_exudyn_model_refuses_the_cell_mesh(design):
    """A harmonic run would otherwise compare a one-point Exudyn mesh with a linear
    module built on the cells (a 24 % difference at 1400 Hz)."""
    from hypoid_exu.mbs import build_model

    with pytest.raises(DesignError, match=r'^\[mesh\] stiffness_source = "ltca": the loaded'):
        build_model(design)
