"""The per-roller states of every bearing as one array (tribo_common.bearing_exchange.
RollerTable): the same values, bearing by bearing and roller by roller, as the
per-bearing samples it stands for, in the layout of the messages' roller table
(docs/design/ros_protocol.md 14.13)."""
from __future__ import annotations

import numpy as np
import pytest

from tribo_common.bearing_exchange import ROLLER_ROWS, RollerStatesSample, RollerTable


def _samples(rng: np.random.Generator, n: int = 3, z: int = 4) -> list[RollerStatesSample]:
    # every row its own scale, so a row read in another one's place shows
    return [RollerStatesSample(b, *(rng.standard_normal(z) * 10.0 ** k
                                    for k in range(len(ROLLER_ROWS))))
            for b in range(n)]


def test_samples_packed_into_a_table_come_back_field_by_field():
    ref = _samples(np.random.default_rng(5))
    table = RollerTable.from_samples(ref)
    assert len(table) == 3 and table.roller_count == 4
    assert table.table.shape == (len(ROLLER_ROWS), 3, 4) and table.table.flags.c_contiguous
    for b, (mine, theirs) in enumerate(zip(table, ref)):
        assert mine.bearing_index == b
        for name in ROLLER_ROWS:
            assert np.array_equal(getattr(mine, name), getattr(theirs, name)), (b, name)


def test_one_roller_is_the_column_of_its_bearing_and_index():
    ref = _samples(np.random.default_rng(6))
    table = RollerTable.from_samples(ref)
    for b in range(3):
        for j in range(4):
            expected = [getattr(ref[b], name)[j] for name in ROLLER_ROWS]
            assert table.roller(b, j).tolist() == expected, (b, j)


def test_indexing_follows_the_sequence_rules():
    table = RollerTable.from_samples(_samples(np.random.default_rng(7)))
    assert table[-1].bearing_index == 2
    assert [s.bearing_index for s in table[1:]] == [1, 2]
    assert bool(table) and not RollerTable(np.empty((len(ROLLER_ROWS), 0, 4)))
    with pytest.raises(IndexError, match="bearing 3: the table has 3 bearings"):
        table[3]
    assert RollerTable.from_samples(table) is table


def test_a_table_of_another_shape_is_refused_with_the_expected_one():
    with pytest.raises(ValueError, match=r"shape \(6, 2, 4\), expected \(7, bearings, rollers\)"):
        RollerTable(np.zeros((6, 2, 4)))
    with pytest.raises(ValueError, match=r"shape \(7, 8\)"):
        RollerTable(np.zeros((7, 8)))


def test_samples_out_of_order_or_of_other_counts_are_refused_by_name():
    ref = _samples(np.random.default_rng(8), n=2, z=5)
    with pytest.raises(ValueError, match=r"rollers\[0\].bearing_index = 1: expected 0"):
        RollerTable.from_samples([ref[1], ref[0]])
    short = RollerStatesSample(1, *(np.ones(4) for _ in ROLLER_ROWS))
    with pytest.raises(ValueError, match=r"rollers\[1\].*expected 5 each"):
        RollerTable.from_samples([ref[0], short])
