"""Shared fixtures: reference data, presets, and the Agg backend for matplotlib."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def linear_ref() -> dict:
    return json.loads((DATA / "linear_reference.json").read_text())


@pytest.fixture(scope="session")
def baseline():
    from hypoid_exu.design import load_preset

    return load_preset("cheng-lim-2001")


@pytest.fixture(scope="session")
def table3():
    from hypoid_exu.design import load_preset

    return load_preset("cheng-lim-2001-table3")
