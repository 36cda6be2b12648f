"""Rig-mode timing statistics of the bearing node (tribo_bearing_node.rig).

Expected figures are computed by hand from the definitions: percentiles by linear
interpolation between order statistics (position q/100 * (n - 1)), misses as latency
above the period.
"""
from __future__ import annotations

import math
import random

import pytest

from tribo_bearing_node.rig import ERROR, OK, WARN, LatencyStatistics, RigMonitor, RigParameters


def hand_percentile(values, q):
    s = sorted(values)
    pos = q / 100.0 * (len(s) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (pos - lo) * (s[hi] - s[lo])


def test_percentiles_over_the_window_totals_over_all():
    rng = random.Random(4)
    values = [rng.uniform(1e-4, 5e-4) for _ in range(500)]
    s = LatencyStatistics(window=200)
    for v in values:
        s.add(v)
    last = values[-200:]
    assert math.isclose(s.median, hand_percentile(last, 50), rel_tol=1e-12)
    assert math.isclose(s.p99, hand_percentile(last, 99), rel_tol=1e-12)
    assert s.max == max(values) and s.count == 500
    assert math.isclose(s.mean, sum(values) / 500, rel_tol=1e-12)


def test_empty_statistics_are_nan():
    s = LatencyStatistics(window=10)
    assert math.isnan(s.median) and math.isnan(s.max) and math.isnan(s.mean) and s.count == 0


def test_deadline_misses_overrun_and_late_arrivals():
    m = RigMonitor(RigParameters(period=1e-3, late_factor=1.5, error_miss_fraction=0.5))
    arrivals = [0.0, 1e-3, 2e-3, 3e-3, 5e-3, 6e-3]          # one interval of 2 ms > 1.5 ms
    latencies = [2e-4, 1.2e-3, 1.4e-3, 3e-4, 1.0e-3, 1.1e-3]  # 1.0e-3 is on time (not above)
    missed = [m.record(t, t + lat) for t, lat in zip(arrivals, latencies)]
    assert missed == [False, True, True, False, False, True]
    r = m.report()
    assert r.requests == 6 and r.deadline_misses == 3 and r.max_consecutive_misses == 2
    assert math.isclose(r.worst_overrun, 4e-4, rel_tol=1e-9)
    assert r.late_arrivals == 1
    assert math.isclose(r.mean_interval, 6e-3 / 5, rel_tol=1e-12)
    assert math.isclose(r.latency_max, 1.4e-3, rel_tol=1e-12)
    assert r.miss_fraction == 0.5 and r.level == WARN       # 0.5 is not above 0.5


def test_levels():
    ok = RigMonitor(RigParameters(period=1e-3))
    for n in range(100):
        ok.record(n * 1e-3, n * 1e-3 + 1e-4)
    assert ok.report().level == OK and "every answer" in ok.report().message
    bad = RigMonitor(RigParameters(period=1e-3, error_miss_fraction=0.01))
    for n in range(100):
        bad.record(n * 1e-3, n * 1e-3 + (2e-3 if n < 2 else 1e-4))
    assert bad.report().level == ERROR                      # 2 % > 1 %
    assert RigMonitor().report().level == OK and RigMonitor().report().requests == 0


def test_report_content_for_diagnostics():
    m = RigMonitor(RigParameters(period=2e-3))
    m.record(0.0, 5e-4)
    kv = dict(m.report().key_values())
    assert kv["period (s)"] == "2.000000e-03" and kv["requests"] == "1"
    assert kv["latency max (s)"] == "5.000000e-04" and kv["deadline misses"] == "0"
    assert all(isinstance(v, str) for v in kv.values())
    assert "0.500 ms" in m.report().summary_line()


@pytest.mark.parametrize("values, match", [
    ({"period": -1.0}, "rig.period = -1.0"),
    ({"period": float("nan")}, "rig.period = nan"),
    ({"window": 3}, "rig.window = 3"),
    ({"perod": 1e-3}, "rig.perod"),
])
def test_bad_parameters_name_the_field(values, match):
    with pytest.raises(ValueError, match=match):
        RigParameters.from_mapping(values)


def test_bad_times_are_rejected():
    with pytest.raises(ValueError, match="t_done >= t_received"):
        RigMonitor().record(1.0, 0.5)
