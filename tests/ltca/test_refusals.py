"""Inputs the loaded contact refuses, each in one line that names the cause."""

from __future__ import annotations

import pytest

from hypoid_exu.cli.main import main
from hypoid_exu.design import load_preset
from hypoid_exu.errors import DesignError
from hypoid_exu.ltca import run_ltca


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


def test_a_paint_layer_in_the_wrong_unit_is_refused(design):
    with pytest.raises(DesignError, match=r"paint=6.35 \[m\] is a layer of 6350 mm"):
        run_ltca(design, 500.0, paint=6.35)


def test_a_torque_no_elastic_contact_can_carry_is_refused(design):
    # 1e7 N m presses the mean pair ~6 mm into its mate (measured), far past the 0.5 mm
    # of any elastic tooth contact; the design torque gives ~20 um
    with pytest.raises(DesignError, match=r"presses the teeth .* mm into each other"):
        run_ltca(design, 1e7)


@pytest.mark.parametrize("argv, text", [
    (["--torque-Nm", "500,500"], "500 is given more than once"),
    (["--torque-Nm", "inf"], "is not a finite torque > 0"),
    (["--no-plots"], "--no-plots: applies to the files of --out"),
])
def test_command_line_refusals(argv, text, capsys, tmp_path):
    code = main(["ltca", "--preset", "cheng-lim-2001-tca", *argv])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and text in err, err
