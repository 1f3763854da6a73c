"""MeshPoint: validation, from_values, and its re-export from the mesh stage."""

from __future__ import annotations

import numpy as np
import pytest

import hypoid_exu
from hypoid_exu.errors import DesignError
from hypoid_exu.geometry import MeshPoint
from hypoid_exu.mesh import MeshPoint as MeshPointFromMesh


def test_one_class_under_every_name():
    assert MeshPointFromMesh is MeshPoint is hypoid_exu.MeshPoint


@pytest.mark.parametrize("position, normal, match", [
    ([0.0, 0.1, 0.0], [0.0, 0.0, -1.0], "position"),  # a list: from_values converts
    (np.array([0.0, 0.1]), np.array([0.0, 0.0, -1.0]), "position"),
    (np.array([0.0, np.nan, 0.0]), np.array([0.0, 0.0, -1.0]), "position"),
    (np.array([0.0, 0.1, 0.0]), np.array([0, 0, -1]), "normal"),  # integer array
    (np.array([0.0, 0.1, 0.0]), np.array([0.0, 0.0, -0.9999]), r"\|normal\|"),
])
def test_constructor_only_validates(position, normal, match):
    with pytest.raises(DesignError, match=match):
        MeshPoint(position=position, normal=normal)


def test_constructor_keeps_the_arrays():
    p, n = np.array([-0.04, 0.14, 0.0025]), np.array([0.0, 0.6, -0.8])
    mp = MeshPoint(position=p, normal=n)
    assert mp.position is p and mp.normal is n


def test_from_values_converts_and_normalises():
    n = [-0.1797, -0.7448, -0.6426]  # Table 2 TCA row as printed: |n| = 0.99997
    mp = MeshPoint.from_values([-0.04032, 0.14051, 0.002702], n)
    assert mp.position.dtype == np.float64 and mp.position.shape == (3,)
    # the printed normal divided by its norm, exactly (no other rounding)
    np.testing.assert_array_equal(mp.normal, np.array(n) / np.linalg.norm(n))
    assert np.linalg.norm(mp.normal) == pytest.approx(1.0, abs=1e-15)


def test_from_values_copies():
    p = np.array([-0.04, 0.14, 0.0025])
    mp = MeshPoint.from_values(p, [0.0, 0.0, -1.0])
    p[0] = 1.0
    assert mp.position[0] == -0.04


@pytest.mark.parametrize("position, normal, match", [
    ([0.0, 0.1], [0.0, 0.0, -1.0], "position"),
    ([0.0, 0.1, np.inf], [0.0, 0.0, -1.0], "position"),
    ([0.0, 0.1, 0.0], [0.0, 0.0], "normal"),
    ([0.0, 0.1, 0.0], [0.0, 0.0, -0.99], r"\|normal\|=0.9900"),  # 1e-3 is the limit
])
def test_from_values_rejects(position, normal, match):
    with pytest.raises(DesignError, match=match):
        MeshPoint.from_values(position, normal)
