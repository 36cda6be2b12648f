"""Envelope extraction on synthetic signals with known extremes and periods, and the
analysis window against hand-computed cage, roller-pass and mesh periods."""

import math

import numpy as np
import pytest

from tribosim.config import RPM
from tribosim.sweep.envelope import (cage_period, cage_speed, chunk_envelopes, envelope,
                                     mesh_period, peak_to_peak, rms_about_mean,
                                     roller_pass_period, window_steps)

D, DM, Z = 0.0088, 0.060, 17


def two_tone(theta):
    """cos(th) + 0.5 cos(2 th): max 1.5 at th = 0; min -0.75 where cos(th) = -1/2
    (d/dth = -sin th (1 + 2 cos th) = 0), computed by hand."""
    return np.cos(theta) + 0.5 * np.cos(2.0 * theta)


def test_envelope_of_two_tone_signal_known_extremes():
    # 3 * 400 samples per period: the sample grid contains th = 0 and th = 2 pi / 3
    theta = 2.0 * np.pi * np.arange(1200 * 5) / 1200
    lo, hi = envelope(3.0 + two_tone(theta))
    assert hi == pytest.approx(3.0 + 1.5, abs=1e-12)
    assert lo == pytest.approx(3.0 - 0.75, abs=1e-12)
    assert peak_to_peak(two_tone(theta)) == pytest.approx(2.25, abs=1e-12)


def test_envelope_ignores_nan_and_empty():
    assert envelope(np.array([np.nan, 1.0, -2.0])) == (-2.0, 1.0)
    assert all(math.isnan(v) for v in envelope(np.array([])))


def test_chunk_envelopes_of_a_periodic_signal_are_all_equal():
    period = 1200
    theta = 2.0 * np.pi * np.arange(period * 6) / period
    env = chunk_envelopes(two_tone(theta), period)
    assert env.shape == (6, 2)
    np.testing.assert_allclose(env[:, 0], -0.75, atol=1e-12)
    np.testing.assert_allclose(env[:, 1], 1.5, atol=1e-12)


def test_chunk_envelopes_window_shorter_than_the_slow_period_misses_the_extremes():
    # a beat: the extremes +-2 are seen only by windows covering the beat period
    n = np.arange(20000)
    x = np.cos(2 * np.pi * n / 100.0) + np.cos(2 * np.pi * n / 104.0)   # beat 2600 samples
    short = chunk_envelopes(x, 500)
    full = chunk_envelopes(x, 2600)
    assert np.min(short[:, 1]) < 1.5               # some short windows miss the peak
    assert np.all(full[:, 1] > 1.99) and np.all(full[:, 0] < -1.9)


def test_rms_about_mean_of_a_sine():
    t = np.arange(4000) / 4000.0
    assert rms_about_mean(5.0 + 3.0 * np.sin(2 * np.pi * 7 * t)) == pytest.approx(
        3.0 / math.sqrt(2.0), rel=1e-12)


def test_periods_by_hand():
    # cage: w_c = w/2 (1 - 8.8/60) = (32/75) w; at 1000 rpm T_c = 60 s / (1000 * 32/75)
    w = 1000.0 * RPM
    assert cage_speed(w, D, DM) == pytest.approx(w * 32.0 / 75.0, rel=1e-12)
    assert cage_period(w, D, DM) == pytest.approx(0.140625, rel=1e-12)
    assert roller_pass_period(w, D, DM, Z) == pytest.approx(0.140625 / 17, rel=1e-12)
    # mesh: 17 teeth at 21,000 rpm, f = 17 * 21000 / 60 = 5950 Hz
    assert 1.0 / mesh_period(21000.0 * RPM, 17) == pytest.approx(5950.0, rel=1e-12)


@pytest.mark.parametrize("rpm", [1000.0, 2750.0, 12250.0, 21000.0])
@pytest.mark.parametrize("min_duration,multiple", [(0.0, 1), (0.02, 4), (0.1, 10)])
def test_window_covers_whole_cage_revolutions_and_the_minimum(rpm, min_duration, multiple):
    h = 5e-6
    w = rpm * RPM
    n = window_steps(w, h, D, DM, min_duration, multiple)
    tc = 60.0 / rpm * 75.0 / 32.0                   # cage period by hand, s
    revs = max(1, math.ceil(min_duration / tc - 1e-9))
    assert n % multiple == 0
    assert n * h >= revs * tc - 1e-12               # whole cage revolutions ...
    assert n * h < revs * tc + (multiple + 1) * h   # ... and not more than needed
    assert n * h >= min_duration - 1e-12
    # a cage revolution holds Z roller passes and many mesh periods
    assert n * h >= Z * roller_pass_period(w, D, DM, Z) - 1e-12
    assert n * h / mesh_period(w, 17) > 30


def test_window_rejects_bad_input():
    with pytest.raises(ValueError, match="speed"):
        window_steps(0.0, 5e-6, D, DM, 0.1)
    with pytest.raises(ValueError, match="chunk"):
        chunk_envelopes(np.ones(3), 0)
