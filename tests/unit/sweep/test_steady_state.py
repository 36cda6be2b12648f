"""Steady-state criterion: a decaying synthetic response is declared steady exactly
when the analytic envelope change falls below the tolerance; a periodic one at once;
a response that keeps changing is not."""

import math

import numpy as np
import pytest

from tribosim.sweep.envelope import envelope
from tribosim.sweep.steady_state import (SteadyStateCriterion, SteadyStateMonitor,
                                         envelope_change, signal_change)

F = 1000.0          # Hz
FS = 200_000.0      # samples/s
CHUNK = 20e-3       # s: 20 periods


def decaying(t, a, b, tau):
    """(B + A exp(-t/tau)) sin(2 pi f t): a steady response plus a decaying transient."""
    return (b + a * np.exp(-t / tau)) * np.sin(2 * np.pi * F * t)


def analytic_change(k, a, b, tau):
    """Envelope change between chunks k-1 and k by hand: the largest positive value of a
    chunk is at its first crest t0 + 1/(4 f) (the amplitude decreases), the most negative
    at the first trough t0 + 3/(4 f); normalised by the previous chunk's largest value."""
    def crest(k, q):
        return b + a * math.exp(-(k * CHUNK + q / (4 * F)) / tau)
    d_max = crest(k - 1, 1) - crest(k, 1)
    d_min = crest(k - 1, 3) - crest(k, 3)
    return max(d_max, d_min) / crest(k - 1, 1)


def run_monitor(x, crit):
    n = int(round(CHUNK * FS))
    mon = SteadyStateMonitor(crit)
    steady_at = None
    for k in range(x.size // n):
        if mon.update({"x": envelope(x[k * n:(k + 1) * n])}) and steady_at is None:
            steady_at = k + 1
            break
    return mon, steady_at


@pytest.mark.parametrize("a,tau,tol,consecutive", [(1.0, 0.03, 0.01, 2), (5.0, 0.05, 0.01, 1),
                                                   (0.5, 0.02, 0.002, 3)])
def test_decaying_response_is_steady_when_the_analytic_change_falls_below_tol(a, tau, tol,
                                                                            consecutive):
    b = 1.0
    t = np.arange(int(1.0 * FS)) / FS
    crit = SteadyStateCriterion(tolerance=tol, consecutive=consecutive, min_window=CHUNK,
                                max_time=1.0)
    mon, steady_at = run_monitor(decaying(t, a, b, tau), crit)
    # expected chunk count from the hand formula
    changes = [analytic_change(k, a, b, tau) for k in range(1, 50)]
    expected = next(k + 1 for k in range(consecutive, 50)
                    if all(c <= tol for c in changes[k - consecutive:k]))
    # guard: the decision is not on a knife edge of the tolerance
    assert min(abs(c - tol) for c in changes) > 1e-3 * tol
    assert steady_at == expected
    np.testing.assert_allclose(mon.changes, changes[:len(mon.changes)], rtol=2e-3)
    # the residual transient at the decision is below tol / (1 - exp(-T/tau)) of the peak
    residual = a * math.exp(-steady_at * CHUNK / tau) / b
    assert residual <= tol / (1 - math.exp(-CHUNK / tau))


def test_periodic_signal_is_steady_at_the_earliest_chunk():
    t = np.arange(int(0.5 * FS)) / FS
    for consecutive in (1, 2, 4):
        crit = SteadyStateCriterion(consecutive=consecutive)
        _, steady_at = run_monitor(np.sin(2 * np.pi * F * t) + 0.2, crit)
        assert steady_at == consecutive + 1


def test_growing_response_never_steady():
    t = np.arange(int(0.3 * FS)) / FS
    x = (1.0 + 2.0 * t) * np.sin(2 * np.pi * F * t)     # grows by > 1 % per chunk
    mon, steady_at = run_monitor(x, SteadyStateCriterion())
    assert steady_at is None and not mon.steady
    assert len(mon.changes) == mon.chunks - 1 and min(mon.changes) > 0.01


def test_signals_outside_the_criterion_only_count_in_the_spread():
    crit = SteadyStateCriterion(consecutive=1)
    mon = SteadyStateMonitor(crit, signals=("y",))
    assert not mon.update({"y": (0.0, 1.0), "jitter": (-1.0, 1.0)})
    assert mon.update({"y": (0.0, 1.0), "jitter": (-1.0, 1.5)})
    assert mon.last_change == 0.0
    assert mon.last_spread == pytest.approx(0.5 / 1.5)


def test_signal_change_normalisation_and_degenerate_cases():
    assert signal_change((2.0, 4.0), (2.0, 4.2)) == pytest.approx(0.2 / 4.2)
    assert signal_change((-4.0, 1.0), (-3.0, 1.0)) == pytest.approx(1.0 / 4.0)
    assert signal_change((0.0, 0.0), (0.0, 0.0)) == 0.0
    assert signal_change((1.0, 2.0), (math.nan, 2.0)) == math.inf
    c, name = envelope_change({"a": (0, 1), "b": (0, 1)}, {"a": (0, 1.1), "b": (0, 1.3)})
    assert name == "b" and c == pytest.approx(0.3 / 1.3)


def test_max_chunks_and_validation():
    crit = SteadyStateCriterion(max_time=1.0, consecutive=2)
    assert crit.max_chunks(0.1) == 10
    assert crit.max_chunks(0.6) == 3            # at least consecutive + 1
    with pytest.raises(ValueError, match=r"steady_state\.tolerance = 0"):
        SteadyStateCriterion.create(tolerance=0.0)
    with pytest.raises(ValueError, match=r"steady_state\.consecutive"):
        SteadyStateCriterion.create(consecutive=0)
    with pytest.raises(ValueError, match="chunk_duration"):
        crit.max_chunks(0.0)
