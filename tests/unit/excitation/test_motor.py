"""Motor torque-speed curve and torque ripple (tribo_common.excitation.motor)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tribo_common.excitation.motor import TorqueRipple, TorqueSpeedCurve

RPM = 2.0 * math.pi / 60.0
PRESET = TorqueSpeedCurve(peak_torque=68.0, rated_power=54000.0, max_speed=21000 * RPM)


def test_base_speed_is_power_over_peak_torque():
    # 54000 W / 68 N m = 794.1176 rad/s = 7583.26 rpm, by hand.
    assert PRESET.base_speed == pytest.approx(794.1176, rel=1e-6)
    assert PRESET.base_speed / RPM == pytest.approx(7583.26, rel=1e-6)


@pytest.mark.parametrize("rpm", [0.0, 1000.0, 5000.0, 7500.0])
def test_peak_torque_below_base_speed(rpm):
    assert PRESET.mean_torque(rpm * RPM) == 68.0


def test_torque_at_base_speed_is_peak_torque():
    # Both branches meet at the base speed: continuity of the curve.
    wb = PRESET.base_speed
    assert PRESET.mean_torque(wb) == pytest.approx(68.0, rel=1e-14)
    assert PRESET.mean_torque(wb * (1.0 + 1e-9)) == pytest.approx(68.0, rel=1e-8)


@pytest.mark.parametrize("rpm, torque", [
    (21000.0, 24.5553),   # 54000 / (21000 * 2 pi / 60) = 54000 / 2199.115
    (12500.0, 41.2530),   # 54000 / 1308.997
    (10000.0, 51.5662),   # 54000 / 1047.198
])
def test_constant_power_above_base_speed(rpm, torque):
    assert PRESET.mean_torque(rpm * RPM) == pytest.approx(torque, abs=1e-4)
    assert PRESET.power(rpm * RPM) == pytest.approx(54000.0, rel=1e-12)


def test_curve_is_non_increasing_and_vectorised():
    w = np.linspace(0.0, PRESET.max_speed, 501)
    t = PRESET.mean_torque(w)
    assert isinstance(t, np.ndarray) and t.shape == w.shape
    assert np.all(np.diff(t) <= 0.0)
    np.testing.assert_array_equal(t, [PRESET.mean_torque(float(x)) for x in w])
    np.testing.assert_allclose(PRESET.power(w), np.minimum(68.0 * w, 54000.0), rtol=1e-12)


def test_speed_at_maximum_accepted_computed_any_way():
    # 21,000 rpm computed differently (one ulp apart) is still the maximum speed.
    assert PRESET.mean_torque(21000.0 / 60.0 * 2.0 * math.pi) == pytest.approx(24.5553, abs=1e-4)


def test_speed_beyond_maximum_is_an_error_naming_speed_in_rad_s_and_rpm():
    with pytest.raises(ValueError) as info:
        PRESET.mean_torque(22000 * RPM)
    message = str(info.value)
    assert message.startswith("speed = ")
    assert "2303.835 rad/s" in message and "22000.0 rpm" in message
    assert "21000.0 rpm" in message
    with pytest.raises(ValueError, match="speed"):
        PRESET.mean_torque(np.array([1000.0, 22000.0]) * RPM)


@pytest.mark.parametrize("speed", [-1.0, math.nan, math.inf])
def test_negative_or_non_finite_speed_is_an_error(speed):
    with pytest.raises(ValueError, match="^speed = "):
        PRESET.mean_torque(speed)


@pytest.mark.parametrize("kwargs, field", [
    ({"peak_torque": 0.0}, "peak_torque"),
    ({"rated_power": -1.0}, "rated_power"),
    ({"max_speed": math.nan}, "max_speed"),
    # 68 N m * 1000 rad/s = 68 kW < 200 kW: rated power never reached.
    ({"rated_power": 200000.0, "max_speed": 1000.0}, "rated_power"),
])
def test_bad_curve_parameters_name_the_field(kwargs, field):
    values = {"peak_torque": 68.0, "rated_power": 54000.0, "max_speed": 2199.0, **kwargs}
    with pytest.raises(ValueError, match=f"^{field} = "):
        TorqueSpeedCurve(**values)


def test_ripple_frequency_is_harmonic_order_times_pole_pairs_times_shaft_frequency():
    ripple = TorqueRipple(pole_pairs=4, harmonic_order=6, amplitude=0.05)
    assert ripple.order == 24
    # 24 * 12500 / 60 = 5000 Hz; 24 * 21000 / 60 = 8400 Hz.
    assert ripple.frequency(12500 * RPM) == pytest.approx(5000.0, rel=1e-14)
    assert ripple.frequency(21000 * RPM) == pytest.approx(8400.0, rel=1e-14)


def test_ripple_factor_extremes_mean_and_phase():
    a, phase = 0.05, 0.7
    ripple = TorqueRipple(4, 6, a, phase)
    # One ripple period (2 pi / 24 of shaft angle) sampled uniformly: mean exactly 1.
    theta = np.arange(240) * (2.0 * math.pi / 24.0) / 240
    f = ripple.factor(theta)
    assert f.mean() == pytest.approx(1.0, abs=1e-14)
    # Extremes at k p theta + phase = pi/2 and 3 pi/2.
    assert ripple.factor((math.pi / 2 - phase) / 24.0) == pytest.approx(1.0 + a, rel=1e-15)
    assert ripple.factor((3 * math.pi / 2 - phase) / 24.0) == pytest.approx(1.0 - a, rel=1e-15)
    assert 1.0 - a <= f.min() and f.max() <= 1.0 + a
    # The phase shifts the wave by phase / 24 of shaft angle.
    no_phase = TorqueRipple(4, 6, a, 0.0)
    np.testing.assert_allclose(f, no_phase.factor(theta + phase / 24.0), rtol=0, atol=1e-14)
    # Scalar path equals the array path.
    assert ripple.factor(float(theta[7])) == f[7]


def test_ripple_defaults_are_documented_values():
    ripple = TorqueRipple()
    assert (ripple.pole_pairs, ripple.harmonic_order, ripple.amplitude, ripple.phase) == \
        (4, 6, 0.05, 0.0)


@pytest.mark.parametrize("kwargs, field", [
    ({"pole_pairs": 0}, "pole_pairs"),
    ({"harmonic_order": 2.5}, "harmonic_order"),
    ({"amplitude": 1.0}, "amplitude"),
    ({"amplitude": -0.01}, "amplitude"),
    ({"phase": math.inf}, "phase"),
])
def test_bad_ripple_parameters_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=f"^{field} = "):
        TorqueRipple(**kwargs)


def test_curve_plot_writes_an_image(tmp_path):
    path = PRESET.plot(tmp_path / "curve.png", points=50)
    assert path.is_file() and path.stat().st_size > 1000
