"""Speed grids: the study's 27 speeds, specs in rpm, radians per second inside."""

import math

import numpy as np
import pytest

from tribosim.config import RPM
from tribosim.sweep.grid import parse_speeds, rpm_label, sweep_speeds


def test_study_grid():
    w = sweep_speeds()
    rpm = w / RPM
    expected = sorted(set(range(1000, 21001, 1000)) | set(range(12000, 14001, 250)))
    np.testing.assert_allclose(rpm, expected, rtol=1e-12)
    assert w.size == 27
    assert w[-1] == pytest.approx(21000 * 2 * math.pi / 60)


def test_specs():
    assert parse_speeds("1000:2000:250").tolist() == [1000, 1250, 1500, 1750, 2000]
    assert parse_speeds("1000:1900:500").tolist() == [1000, 1500]      # stop not on grid
    assert parse_speeds("5000, 1000,5000").tolist() == [1000, 5000]    # sorted, unique
    assert sweep_speeds("1000,2000", "none").size == 2
    assert rpm_label(12250.0 * RPM) == "12250"


@pytest.mark.parametrize("spec", ["a:b:c", "1000:500:100", "1000:2000:0", "0", "-5", "1:2",
                                  "inf"])
def test_bad_specs_name_the_option(spec):
    with pytest.raises(ValueError, match=r"speeds = "):
        parse_speeds(spec)


def test_no_speed_at_all():
    with pytest.raises(ValueError, match="at least one speed"):
        sweep_speeds("none", "none")


def test_cli_defaults_are_the_study_grid():
    from tribosim.commands import sweep as cmd
    from tribosim.sweep import grid

    assert (cmd.STUDY_SPEEDS, cmd.STUDY_REFINE) == (grid.STUDY_SPEEDS, grid.STUDY_REFINE)
