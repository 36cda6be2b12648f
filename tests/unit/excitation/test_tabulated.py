"""Tabulated excitation from a CSV file (tribo_common.excitation.tabulated)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tribo_common.excitation.tabulated import ExcitationTable

DATA = Path(__file__).parent / "data"
HEADER = "time [s],force_y [N],force_z [N],torque_x [N m]"


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.fixture
def triangle(tmp_path) -> Path:
    # force_y: 0 -> 100 -> 0 N over 0 .. 2 ms; force_z constant 30 N; torque 40 -> 44 -> 40.
    return write(tmp_path / "triangle.csv",
                 "# a closed cycle\n"
                 f"{HEADER}\n"
                 "0.0,0.0,30.0,40.0\n"
                 "0.001,100.0,30.0,44.0\n"
                 "0.002,0.0,30.0,40.0\n")


def test_linear_interpolation_between_rows(triangle):
    table = ExcitationTable.read_csv(triangle)
    assert table.value(0.0) == (0.0, 30.0, 40.0)
    assert table.value(0.001) == (100.0, 30.0, 44.0)
    assert table.value(0.002) == (0.0, 30.0, 40.0)           # last row itself
    fy, fz, tx = table.value(0.00025)                         # a quarter up the ramp
    assert (fy, fz, tx) == pytest.approx((25.0, 30.0, 41.0), rel=1e-12)
    fy, fz, tx = table.value(0.0015)                          # half-way down
    assert (fy, fz, tx) == pytest.approx((50.0, 30.0, 42.0), rel=1e-12)


def test_non_periodic_table_refuses_to_extrapolate(triangle):
    table = ExcitationTable.read_csv(triangle, periodic=False)
    for t in (-1e-6, 0.0021):
        with pytest.raises(ValueError, match="^time = .*range"):
            table.value(t)
        with pytest.raises(ValueError, match="^time = .*range"):
            table.evaluate([0.0, t])


def test_periodic_table_repeats_with_its_span(triangle):
    table = ExcitationTable.read_csv(triangle, periodic=True)
    assert table.period == pytest.approx(0.002, rel=1e-15)
    t = np.linspace(0.0, 0.002, 37)
    base = np.column_stack(table.evaluate(t))
    for shift in (0.002, 3 * 0.002, -0.002, -5 * 0.002):
        shifted = np.column_stack(table.evaluate(t + shift))
        np.testing.assert_allclose(shifted, base, rtol=0, atol=1e-9)
    assert table.value(0.01 + 0.00025) == pytest.approx((25.0, 30.0, 41.0), abs=1e-9)


def test_explicit_period_interpolates_the_gap_back_to_the_first_row(tmp_path):
    # Open table: rows at 0, 1, 2 ms; period 4 ms: from 2 ms (value 8) back to 0 at 4 ms.
    path = write(tmp_path / "open.csv",
                 f"{HEADER}\n0.0,0.0,0.0,10.0\n0.001,4.0,0.0,10.0\n0.002,8.0,0.0,10.0\n")
    table = ExcitationTable.read_csv(path, periodic=True, period=0.004)
    assert table.value(0.003)[0] == pytest.approx(4.0, rel=1e-12)   # half-way 8 -> 0
    assert table.value(0.0035)[0] == pytest.approx(2.0, rel=1e-12)
    assert table.value(0.005)[0] == pytest.approx(4.0, rel=1e-9)    # next period
    with pytest.raises(ValueError, match="^period = "):
        ExcitationTable.read_csv(path, periodic=True, period=0.001)  # shorter than span
    with pytest.raises(ValueError, match="^period = "):
        ExcitationTable.read_csv(path, periodic=False, period=0.004)


def test_periodic_table_spanning_one_period_must_close(tmp_path):
    path = write(tmp_path / "open.csv",
                 f"{HEADER}\n0.0,0.0,0.0,10.0\n0.001,4.0,0.0,10.0\n0.002,8.0,0.0,10.0\n")
    with pytest.raises(ValueError, match="^force_y = 8.0: .*repeat the first"):
        ExcitationTable.read_csv(path, periodic=True)
    ExcitationTable.read_csv(path, periodic=False)  # fine without periodicity


def test_mean_torque_is_the_time_average_of_the_interpolant(triangle, tmp_path):
    # Triangle 40 -> 44 -> 40: mean 42 N m.
    assert ExcitationTable.read_csv(triangle).mean_torque == pytest.approx(42.0, rel=1e-14)
    # Uneven steps: 10 N m for 1 ms then ramp 10 -> 20 over 3 ms:
    # (10 * 1 + 15 * 3) / 4 = 13.75 N m.
    path = write(tmp_path / "uneven.csv",
                 f"{HEADER}\n0.0,0,0,10\n0.001,0,0,10\n0.004,0,0,20\n")
    assert ExcitationTable.read_csv(path).mean_torque == pytest.approx(13.75, rel=1e-14)


def test_scalar_and_array_paths_give_identical_numbers(triangle):
    rng = np.random.default_rng(4)
    for periodic in (True, False):
        table = ExcitationTable.read_csv(triangle, periodic=periodic)
        t = rng.uniform(-0.01, 0.01, 500) if periodic else rng.uniform(0.0, 0.002, 500)
        t = np.concatenate([t, table.time])
        arrays = np.column_stack(table.evaluate(t))
        scalars = np.array([table.value(float(x)) for x in t])
        np.testing.assert_array_equal(arrays, scalars)


def test_csv_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(1e-6, 1e-5, 50))
    fy, fz, tx = rng.normal(1000, 100, 50), rng.normal(400, 40, 50), rng.normal(40, 2, 50)
    table = ExcitationTable(t, fy, fz, tx)
    back = ExcitationTable.read_csv(table.to_csv(tmp_path / "rt.csv"))
    for name in ("time", "force_y", "force_z", "torque_x"):
        np.testing.assert_array_equal(getattr(back, name), getattr(table, name))
    assert back.periodic is False
    # A periodic table keeps its data through the file (periodicity is a read option).
    closed = ExcitationTable(t, np.r_[fy[:-1], fy[0]], np.r_[fz[:-1], fz[0]],
                             np.r_[tx[:-1], tx[0]], periodic=True)
    again = ExcitationTable.read_csv(closed.to_csv(tmp_path / "closed.csv"), periodic=True)
    np.testing.assert_array_equal(again.force_y, closed.force_y)
    assert again.period == closed.period


def test_extra_columns_are_ignored_and_order_is_free(tmp_path):
    path = write(tmp_path / "reordered.csv",
                 "torque_x [N m],note [-],force_z [N],time [s],force_y [N]\n"
                 "40,1,30,0.0,5\n41,2,31,0.001,6\n")
    table = ExcitationTable.read_csv(path)
    assert table.value(0.0005) == pytest.approx((5.5, 30.5, 40.5), rel=1e-12)


@pytest.mark.parametrize("text, match", [
    ("time [s],force_y [N],force_z [N]\n0,1,2\n1,1,2\n", r"'torque_x \[N m\]' is missing"),
    ("time [ms],force_y [N],force_z [N],torque_x [N m]\n0,1,2,3\n1,1,2,3\n",
     r"'time' has unit 'ms'; expected 's'"),
    ("time,force_y [N],force_z [N],torque_x [N m]\n0,1,2,3\n1,1,2,3\n", r"'time' is not"),
    (f"{HEADER}\n0,1,2,3\n1,x,2,3\n", r"line 3: force_y = 'x'"),
    (f"{HEADER}\n0,1,2,3\n1,1,2\n", r"line 3: 3 values; expected 4"),
    (f"{HEADER}\n0,1,2,3\n0.002,1,2,3\n0.001,1,2,3\n", r"time = 0.001: .*strictly increasing"),
    (f"{HEADER}\n0,1,2,3\n0,1,2,3\n", r"time = 0.0: .*strictly increasing"),
    (f"{HEADER}\n0,1,nan,3\n1,1,2,3\n", r"force_z = nan: .*finite"),
    (f"{HEADER}\n0,1,2,3\n", r"time = \[0.0\]: .*at least 2 rows"),
    ("# only a comment\n", r"no header"),
])
def test_bad_tables_raise_errors_naming_the_problem(tmp_path, text, match):
    path = write(tmp_path / "bad.csv", text)
    with pytest.raises(ValueError, match=match):
        ExcitationTable.read_csv(path)


def test_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        ExcitationTable.read_csv(tmp_path / "nope.csv")


def test_example_table_one_mesh_cycle_at_12500_rpm():
    table = ExcitationTable.read_csv(DATA / "mesh_cycle_12500rpm.csv", periodic=True)
    # One mesh period at 12,500 rpm: 60 / (17 * 12500) s = 282.353 us.
    assert table.period == pytest.approx(60.0 / (17 * 12500), rel=1e-8)
    assert table.mean_torque == pytest.approx(41.25, rel=1e-14)
    # Tangential mean: the 8 rows of the closed cycle average to 1213.3 N (symmetric
    # 10 % sinusoid sampled at 8 points); radial / tangential = tan 20 deg to 1 decimal.
    t = table.time[:-1]
    fy, fz, _ = table.evaluate(t)
    assert fy.mean() == pytest.approx(1213.3, abs=0.02)
    np.testing.assert_allclose(fz / fy, math.tan(math.radians(20.0)), rtol=2e-4)
