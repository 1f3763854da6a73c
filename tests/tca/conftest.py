"""Fixtures of the TCA tests: the TCA preset and its (cached) TCA."""

from __future__ import annotations

import pytest

from hypoid_exu.design import load_preset
from hypoid_exu.tca import run_tca


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


@pytest.fixture(scope="module")
def result(design):
    return run_tca(design)
