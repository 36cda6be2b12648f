"""Resonance detection on the analytic response of a damped oscillator excited by the
mesh order, the parabola vertex, peaks and the refinement grid."""

import math

import numpy as np
import pytest

from tribosim.config import RPM
from tribosim.sweep.resonance import (Resonance, detect_resonance, local_peaks,
                                      parabolic_peak, refinement_speeds)

TEETH = 17


def oscillator_acceleration(rpm, fn, zeta):
    """|acceleration| of a unit-mass oscillator (natural frequency fn, Hz) under a unit
    force at the mesh frequency 17 n / 60: w^2 / |wn^2 - w^2 + 2 i zeta wn w|."""
    w = 2 * math.pi * TEETH * np.asarray(rpm) / 60.0
    wn = 2 * math.pi * fn
    return w ** 2 / np.abs(wn ** 2 - w ** 2 + 2j * zeta * wn * w)


def true_peak_rpm(fn, zeta):
    """The acceleration response peaks at w = wn / sqrt(1 - 2 zeta^2) (by hand)."""
    return 60.0 * fn / math.sqrt(1 - 2 * zeta ** 2) / TEETH


@pytest.mark.parametrize("fn", [3480.0, 3570.0, 3700.0])   # peaks at 12,300-13,100 rpm
def test_refined_resonance_of_an_oscillator_on_the_study_grid(fn):
    zeta = 0.05
    rpm = np.array(sorted(set(range(1000, 21001, 1000)) | set(range(12000, 14001, 250))),
                   dtype=float)
    r = detect_resonance(rpm * RPM, oscillator_acceleration(rpm, fn, zeta), TEETH, "m")
    truth = true_peak_rpm(fn, zeta)
    assert 12000 < truth < 13500
    assert r.refined
    # better than the grid point, and well inside the 250 rpm spacing (the half-power
    # width 2 zeta n ~ 1250 rpm spans five grid points, so the parabola is a good fit)
    assert abs(r.rpm - truth) < abs(r.grid_speed / RPM - truth) + 1e-9
    assert abs(r.rpm - truth) < 250.0 / 10
    assert r.mesh_frequency == pytest.approx(TEETH * r.rpm / 60.0)


def test_peak_on_a_coarse_grid_is_not_refined_and_refinement_speeds_fill_it():
    rpm = np.arange(1000.0, 21001.0, 1000.0)
    fn = 3100.0                                     # peak near 10,940 rpm
    r = detect_resonance(rpm * RPM, oscillator_acceleration(rpm, fn, 0.02), TEETH)
    assert not r.refined and r.grid_speed / RPM == pytest.approx(11000.0)
    extra = refinement_speeds(rpm * RPM, r) / RPM
    np.testing.assert_allclose(extra, [10250, 10500, 10750, 11250, 11500, 11750])
    both = np.sort(np.concatenate([rpm, extra]))
    r2 = detect_resonance(both * RPM, oscillator_acceleration(both, fn, 0.02), TEETH)
    assert r2.refined
    # a narrower peak (2 zeta n ~ 440 rpm): the 3-point parabola is cruder, but still
    # better than the grid point and within a quarter of the spacing
    truth = true_peak_rpm(fn, 0.02)
    assert abs(r2.rpm - truth) < abs(r2.grid_speed / RPM - truth)
    assert abs(r2.rpm - truth) < 250.0 / 4


def test_peak_at_the_end_of_the_grid():
    rpm = np.array([1000.0, 2000.0, 3000.0])
    r = detect_resonance(rpm * RPM, np.array([1.0, 2.0, 3.0]), TEETH)
    assert not r.refined and r.rpm == pytest.approx(3000.0)
    assert refinement_speeds(rpm * RPM, r).size == 0


def test_parabolic_peak_non_uniform_spacing():
    x = np.array([-1.0, 0.5, 3.0])
    y = -2.0 * (x - 0.7) ** 2 + 5.0
    xv, yv = parabolic_peak(x, y)
    assert xv == pytest.approx(0.7) and yv == pytest.approx(5.0)
    with pytest.raises(ValueError, match="no maximum"):
        parabolic_peak([0.0, 1.0, 2.0], [0.0, 1.0, 2.0])


def test_local_peaks_and_bad_input():
    assert local_peaks([5.0, 1.0, 2.0, 1.0, 0.5, 0.7]) == [0, 2, 5]
    with pytest.raises(ValueError, match="increasing"):
        detect_resonance([2.0, 1.0], [1.0, 2.0], TEETH)
    r = Resonance("dry", "a", 1.0, 1.0, 1.0, 1.0, True, 0.0)
    assert r.to_dict()["speed_rpm"] == pytest.approx(1.0 / RPM)
