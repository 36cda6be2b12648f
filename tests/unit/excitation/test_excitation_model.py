"""The excitation at the pinion node (tribo_common.excitation.excitation_model)."""
from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import pytest
from tribosim.config import DEFAULT_CONFIG, load_yaml

from tribo_common.excitation.excitation_model import Excitation
from tribo_common.excitation_exchange import ExcitationProvider, ExcitationSample
from tribo_common.excitation.parameters import ExcitationParameters
from tribo_common.excitation.series import ExcitationSeries
from tribo_common.excitation.tabulated import ExcitationTable

RPM = 2.0 * math.pi / 60.0
TAN20 = math.tan(math.radians(20.0))
RP = 0.034  # pinion pitch radius, m


@pytest.fixture(scope="module")
def raw() -> dict:
    return load_yaml(DEFAULT_CONFIG)


def configured(raw: dict, **changes) -> dict:
    """A copy of the preset with dotted-path changes, e.g. {"motor.ripple.amplitude": 0}."""
    out = copy.deepcopy(raw)
    for dotted, value in changes.items():
        *parents, leaf = dotted.split(".")
        node = out
        for p in parents:
            node = node[p]
        node[leaf] = value
    return out


def revolution_record(speed: float, revolutions: int, per_revolution: int) -> np.ndarray:
    """Sample times of a whole number of shaft revolutions (exact FFT bins per order)."""
    n = revolutions * per_revolution
    return np.arange(n) * (2.0 * math.pi / speed) / per_revolution


def amplitude_spectrum(x: np.ndarray) -> np.ndarray:
    a = np.abs(np.fft.rfft(x)) / x.size
    a[1:] *= 2.0
    return a


def test_fft_recovers_mesh_and_ripple_amplitudes_and_frequencies(raw):
    excitation = Excitation.from_config(raw)            # 12,500 rpm, a = 0.05, b = 0.10
    speed = 12500 * RPM
    assert excitation.speed == pytest.approx(speed, rel=1e-15)
    revolutions, per_rev = 4, 256
    t = revolution_record(speed, revolutions, per_rev)
    series = excitation.evaluate(t)
    f = np.fft.rfftfreq(t.size, d=t[1] - t[0])
    fy = amplitude_spectrum(series.force_y)
    tx = amplitude_spectrum(series.torque_x)
    t_mean = 54000.0 / speed                             # 41.253 N m, constant power
    f_mean = t_mean / RP                                 # 1213.32 N
    # Orders per revolution: mesh 17 (3541.667 Hz), ripple 6 * 4 = 24 (5000 Hz),
    # sidebands of the modulation (1 + a s_r)(1 + b s_m) at 24 -/+ 17 = 7 and 41.
    mesh_bin, ripple_bin = 17 * revolutions, 24 * revolutions
    assert f[mesh_bin] == pytest.approx(17 * 12500 / 60, rel=1e-12)
    assert f[ripple_bin] == pytest.approx(5000.0, rel=1e-12)
    assert fy[0] == pytest.approx(f_mean, rel=1e-12)
    assert fy[mesh_bin] == pytest.approx(0.10 * f_mean, rel=1e-10)
    assert fy[ripple_bin] == pytest.approx(0.05 * f_mean, rel=1e-10)
    for order in (7, 41):
        assert fy[order * revolutions] == pytest.approx(0.05 * 0.10 / 2 * f_mean, rel=1e-9)
    others = np.delete(fy, [0, mesh_bin, ripple_bin, 7 * revolutions, 41 * revolutions])
    assert others.max() < 1e-10 * f_mean
    # The largest fluctuation is the mesh line.
    assert np.argmax(fy[1:]) + 1 == mesh_bin
    # The torque carries the ripple only.
    assert tx[0] == pytest.approx(t_mean, rel=1e-12)
    assert tx[ripple_bin] == pytest.approx(0.05 * t_mean, rel=1e-10)
    assert np.delete(tx, [0, ripple_bin]).max() < 1e-10 * t_mean
    # Radial = tangential * tan(alpha) at every instant.
    np.testing.assert_allclose(series.force_z, series.force_y * TAN20, rtol=1e-15)


def test_series_spectrum_matches_a_direct_fft(raw):
    excitation = Excitation.from_config(raw)
    t = revolution_record(excitation.speed, 2, 128)
    series = excitation.evaluate(t)
    freq, amp = series.spectrum("force_y")
    np.testing.assert_allclose(freq, np.fft.rfftfreq(t.size, t[1] - t[0]), rtol=1e-15)
    direct = amplitude_spectrum(series.force_y)
    direct[-1] /= 2.0  # Nyquist bin of an even record is not doubled
    np.testing.assert_allclose(amp, direct, rtol=1e-14, atol=1e-12)


def test_mean_forces_without_fluctuation_are_torque_over_pitch_radius(raw):
    cfg = configured(raw, **{"motor.ripple.amplitude": 0.0, "gear.mesh_fluctuation": 0.0})
    for rpm in (3000.0, 12500.0, 21000.0):
        excitation = Excitation.from_config(cfg, speed=rpm * RPM)
        series = excitation.evaluate(np.linspace(0.0, 1e-3, 11))
        torque = min(68.0, 54000.0 / (rpm * RPM))
        np.testing.assert_allclose(series.torque_x, torque, rtol=1e-15)
        np.testing.assert_allclose(series.force_y, torque / RP, rtol=1e-14)
        np.testing.assert_allclose(series.force_z, torque / RP * TAN20, rtol=1e-14)
    # By hand at 3000 rpm (below base speed): 68 / 0.034 = 2000 N, 2000 tan 20 = 727.94 N.
    s = Excitation.from_config(cfg, speed=3000 * RPM).sample(0, 0.0)
    assert (s.force_y, s.force_z) == pytest.approx((2000.0, 727.9405), abs=1e-4)


def test_sample_gives_exactly_the_numbers_of_evaluate(raw):
    rng = np.random.default_rng(7)
    dt = 5.0e-6
    steps = np.sort(rng.integers(0, 400_000, 300))
    for cfg in (raw, configured(raw, **{"motor.ripple.phase": 0.3, "gear.mesh_phase": -1.1})):
        excitation = Excitation.from_config(cfg)
        t = steps * dt
        series = excitation.evaluate(t, step=steps)
        for i in range(0, steps.size, 7):
            assert excitation.sample(int(steps[i]), float(t[i])) == series.sample(i)


def test_sample_fields_and_conventions(raw):
    excitation = Excitation.from_config(raw)
    s = excitation.sample(12, 12 * 5e-6)
    assert isinstance(s, ExcitationSample)
    assert s.step == 12 and s.time == 12 * 5e-6
    assert s.shaft_speed == excitation.speed
    assert s.shaft_angle == excitation.speed * s.time
    assert s.motor_torque_mean == pytest.approx(54000.0 / (12500 * RPM), rel=1e-14)
    assert (s.force_y, s.force_z, s.torque_x) == \
        (s.mesh_force_tangential, s.mesh_force_radial, s.motor_torque)
    assert s.force_y > 0.0 and s.force_z > 0.0 and s.torque_x > 0.0
    # Motor torque with ripple: T_mean (1 + 0.05 sin(24 theta)); forces from it.
    theta = s.shaft_angle
    torque = s.motor_torque_mean * (1 + 0.05 * math.sin(24 * theta))
    assert s.motor_torque == pytest.approx(torque, rel=1e-14)
    assert s.force_y == pytest.approx(torque / RP * (1 + 0.10 * math.sin(17 * theta)), rel=1e-14)
    provider: ExcitationProvider = excitation   # satisfies the exchange protocol
    assert provider.sample(0, 0.0).time == 0.0


def test_speed_beyond_the_motor_maximum_is_an_error(raw):
    params = ExcitationParameters.from_config(raw)
    with pytest.raises(ValueError, match=r"^speed = 2303.835 rad/s \(22000.0 rpm\)"):
        Excitation(params, speed=22000 * RPM)
    with pytest.raises(ValueError, match=r"^speed = "):
        Excitation.from_config(raw, speed=-1.0)
    Excitation(params, speed=21000 * RPM)      # the maximum itself is allowed


def test_contact_ratio_option_sets_the_mesh_amplitude(raw):
    excitation = Excitation.from_config(configured(raw, **{"gear.mesh_fluctuation":
                                                           "contact_ratio",
                                                           "motor.ripple.amplitude": 0.0}))
    t = revolution_record(excitation.speed, 1, 128)
    fy = amplitude_spectrum(excitation.evaluate(t).force_y)
    # eps = 1.63645 -> b = 2 sin(pi 0.63645) / (pi 1.63645) = 0.35383 (test_mesh_stiffness).
    assert fy[17] / fy[0] == pytest.approx(0.35383, abs=2e-5)


def test_evaluate_input_checks(raw):
    excitation = Excitation.from_config(raw)
    assert len(excitation.evaluate(0.001)) == 1
    assert excitation(np.array([0.0, 1e-3])).time.tolist() == [0.0, 1e-3]
    with pytest.raises(ValueError, match="^time = "):
        excitation.evaluate([0.0, math.nan])
    with pytest.raises(ValueError, match="^time = "):
        excitation.evaluate(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="^step = "):
        excitation.evaluate([0.0, 1e-3], step=[0])
    with pytest.raises(ValueError, match="^step = "):
        excitation.evaluate([0.0, 1e-3], step=[0.0, 1.0])


def test_tabulated_source_reproduces_an_analytic_run_through_csv(raw, tmp_path):
    analytic = Excitation.from_config(raw)
    # One shaft revolution of 17 mesh cycles, closed (last row = first one revolution on).
    t = np.arange(1025) * (2 * math.pi / analytic.speed) / 1024
    series = analytic.evaluate(t)
    path = series.to_csv(tmp_path / "analytic.csv")
    cfg = configured(raw, **{"gear.table": {"file": "analytic.csv", "periodic": False}})
    tabulated = Excitation.from_config(cfg, base_dir=tmp_path)
    assert tabulated.kind == "tabulated" and analytic.kind == "analytic"
    back = tabulated.evaluate(t)
    for name in ("force_y", "force_z", "torque_x", "shaft_angle", "shaft_speed"):
        np.testing.assert_array_equal(getattr(back, name), getattr(series, name))
    # Between the rows: linear interpolation, error <= h^2/8 max|F''|, h = 1/1024 rev.
    # F = F0 (1 + a s_r)(1 + b s_m): |F''| <= F0 [a (24w)^2 (1+b) + b (17w)^2 (1+a)
    # + 2 a b (24w)(17w)] = 66.1 w^2 F0 <= 1.2 (17^2 b + 24^2 a) w^2 F0 = 69.2 w^2 F0.
    mid = 0.5 * (t[1:] + t[:-1])
    exact = analytic.evaluate(mid).force_y
    h = t[1] - t[0]
    w = analytic.speed
    bound = h**2 / 8 * ((17 * w) ** 2 * 0.10 + (24 * w) ** 2 * 0.05) * 1.2 * 1213.3
    assert np.max(np.abs(tabulated.evaluate(mid).force_y - exact)) < bound
    # Mean torque: the table's time average (trapezoid over the closed cycle).
    assert tabulated.mean_torque == pytest.approx(analytic.mean_torque, rel=1e-6)
    # Per-step sample equals evaluate for the tabulated source too.
    for i in (0, 3, 500, 1024):
        assert tabulated.sample(i, float(t[i])) == back.sample(i)
    # An absolute path, read as a periodic table (the rows close one revolution).
    periodic = Excitation.from_config(
        configured(raw, **{"gear.table": {"file": str(path), "periodic": True}}))
    np.testing.assert_allclose(periodic.evaluate(t + 3 * t[-1]).force_y, series.force_y,
                               rtol=1e-9)
    with pytest.raises(ValueError, match="^time = "):
        tabulated.sample(0, float(t[-1]) * 1.5)


def test_tabulated_excitation_without_parameters(tmp_path):
    table = ExcitationTable([0.0, 1.0e-3], [10.0, 20.0], [1.0, 2.0], [5.0, 5.0])
    excitation = Excitation.tabulated(table, speed=100.0)
    s = excitation.sample(1, 0.5e-3)
    assert (s.force_y, s.force_z, s.torque_x) == pytest.approx((15.0, 1.5, 5.0), rel=1e-14)
    assert s.shaft_angle == pytest.approx(0.05, rel=1e-15)
    assert excitation.mesh_frequency is None and excitation.mean_torque == 5.0
    with pytest.raises(ValueError, match="^speed = "):
        Excitation.tabulated(table, speed=math.inf)


def test_table_errors_name_the_config_field(raw, tmp_path):
    with pytest.raises(ValueError, match="^gear.table.file = 'missing.csv': "):
        Excitation.from_config(configured(raw, **{"gear.table": {"file": "missing.csv"}}),
                               base_dir=tmp_path)
    (tmp_path / "bad.csv").write_text("time [ms],force_y [N],force_z [N],torque_x [N m]\n")
    with pytest.raises(ValueError, match="^gear.table.file = 'bad.csv': .*'ms'"):
        Excitation.from_config(configured(raw, **{"gear.table": {"file": "bad.csv"}}),
                               base_dir=tmp_path)


def test_series_csv_round_trip_and_plot(raw, tmp_path):
    excitation = Excitation.from_config(raw)
    series = excitation.evaluate(np.arange(64) * 5e-6)
    back = ExcitationSeries.read_csv(series.to_csv(tmp_path / "series.csv"))
    for field in dataclasses.fields(ExcitationSample):
        np.testing.assert_array_equal(getattr(back, field.name), getattr(series, field.name))
    assert back.step.dtype == np.int64
    path = series.plot(tmp_path / "series.png")
    assert path.is_file() and path.stat().st_size > 1000
    (tmp_path / "other.csv").write_text("a [s],b [N]\n1,2\n")
    with pytest.raises(ValueError, match="header"):
        ExcitationSeries.read_csv(tmp_path / "other.csv")
