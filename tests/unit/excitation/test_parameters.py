"""Parameter models of the excitation (tribo_common.excitation.parameters)."""
from __future__ import annotations

import copy
import math

import pytest
from pydantic import ValidationError
from tribosim.config import DEFAULT_CONFIG, load_yaml

from tribo_common.excitation.parameters import (ExcitationParameters, GearParameters, MotorParameters,
                                        RippleParameters)

RPM = 2.0 * math.pi / 60.0


@pytest.fixture(scope="module")
def raw() -> dict:
    return load_yaml(DEFAULT_CONFIG)


def changed(raw: dict, dotted: str, value) -> dict:
    out = copy.deepcopy(raw)
    *parents, leaf = dotted.split(".")
    node = out
    for p in parents:
        node = node[p]
    if value is DELETE:
        del node[leaf]
    else:
        node[leaf] = value
    return out


DELETE = object()


def test_preset_reads_motor_gear_and_speed(raw):
    p = ExcitationParameters.from_config(raw)
    assert p.speed == pytest.approx(12500 * RPM, rel=1e-15)
    assert (p.motor.peak_torque, p.motor.rated_power) == (68.0, 54000.0)
    assert p.motor.max_speed == pytest.approx(21000 * RPM, rel=1e-15)
    assert p.motor.ripple == RippleParameters(pole_pairs=4, harmonic_order=6, amplitude=0.05)
    assert (p.gear.pinion.teeth, p.gear.wheel.teeth) == (17, 51)
    assert p.gear.pinion.pressure_angle == pytest.approx(math.radians(20.0), rel=1e-15)
    assert p.gear.fluctuation_amplitude == 0.10
    assert p.gear.table is None
    assert p.gear.pair().contact_ratio == pytest.approx(1.6364, abs=1e-4)
    # Section constructors alone.
    assert MotorParameters.from_config(raw) == p.motor
    assert GearParameters.from_config(raw) == p.gear


def test_ripple_defaults_when_the_subsection_is_omitted(raw):
    motor = MotorParameters.from_config(changed(raw, "motor.ripple", DELETE))
    assert (motor.ripple.pole_pairs, motor.ripple.harmonic_order, motor.ripple.amplitude,
            motor.ripple.phase) == (4, 6, 0.05, 0.0)


def test_parameters_are_frozen(raw):
    p = ExcitationParameters.from_config(raw)
    with pytest.raises(ValidationError):
        p.speed = 1.0  # type: ignore[misc]


def test_speed_argument_replaces_simulation_speed(raw):
    cfg = changed(raw, "simulation", DELETE)
    p = ExcitationParameters.from_config(cfg, speed=3000 * RPM)
    assert p.speed == pytest.approx(3000 * RPM, rel=1e-15)
    with pytest.raises(ValueError, match=r"^speed = 2303.835 rad/s \(22000.0 rpm\)"):
        ExcitationParameters.from_config(raw, speed=22000 * RPM)


def test_with_speed_revalidates(raw):
    p = ExcitationParameters.from_config(raw)
    assert p.with_speed(1000 * RPM).speed == pytest.approx(1000 * RPM)
    with pytest.raises(ValueError, match=r"^speed = 2303.835 rad/s \(22000.0 rpm\)"):
        p.with_speed(22000 * RPM)


@pytest.mark.parametrize("dotted, value, start", [
    ("motor.peak_torque", -1.0, "motor.peak_torque = -1.0: "),
    ("motor.max_speed", "fast", "motor.max_speed = 'fast': "),
    ("motor.rated_power", 1.0e6, "motor.rated_power = 1000000.0: expected <= peak_torque"),
    ("motor.typo", 1.0, "motor.typo = 1.0: Extra inputs"),
    ("motor.ripple.amplitude", 1.5, "motor.ripple.amplitude = 1.5: "),
    ("motor.ripple.pole_pairs", 0, "motor.ripple.pole_pairs = 0: "),
    ("motor.ripple.harmonic_order", 6.5, "motor.ripple.harmonic_order = 6.5: "),
    ("gear.pinion.tip_diameter", 0.060, "gear.pinion.tip_diameter = 0.06: expected > the pitch"),
    ("gear.wheel.root_diameter", 0.210, "gear.wheel.root_diameter = 0.21: expected < the pitch"),
    ("gear.wheel.module", 0.0041, "gear.wheel.module = 0.0041: expected the pinion's module"),
    ("gear.pinion.teeth", 17.5, "gear.pinion.teeth = 17.5: "),
    ("gear.pinion.pressure_angle", 20.0, "gear.pinion.pressure_angle = 20.0: "),
    ("gear.pinion.helix_angle", 0.2, "gear.pinion.helix_angle = 0.2: expected 0: only spur"),
    ("gear.pinion.width", DELETE, "gear.pinion.width: missing"),
    ("gear.mesh_fluctuation", 1.2, "gear.mesh_fluctuation = 1.2: expected a fraction"),
    ("gear.mesh_fluctuation", "sometimes",
     "gear.mesh_fluctuation = 'sometimes': expected a fraction"),
    ("gear.mesh_phase", math.nan, "gear.mesh_phase = nan: "),
    ("gear.table", {"file": "x.csv", "periodc": True}, "gear.table.periodc = True: Extra"),
    ("simulation.speed", 22000 * RPM,
     "simulation.speed = 2303.835 rad/s (22000.0 rpm): expected 0 <= speed <= max_speed = "
     "2199.115 rad/s (21000.0 rpm)"),
    ("simulation.speed", -5.0, "simulation.speed = -5.0: "),
    ("simulation.speed", DELETE, "simulation.speed: missing"),
    ("motor", DELETE, "motor: missing"),
])
def test_bad_parameters_raise_errors_naming_the_field(raw, dotted, value, start):
    with pytest.raises(ValueError) as info:
        ExcitationParameters.from_config(changed(raw, dotted, value))
    assert not isinstance(info.value, ValidationError)
    assert str(info.value).startswith(start), str(info.value)


def test_all_problems_are_reported_at_once(raw):
    cfg = changed(changed(raw, "motor.peak_torque", 0.0), "gear.pinion.width", -1.0)
    with pytest.raises(ValueError) as info:
        ExcitationParameters.from_config(cfg)
    message = str(info.value)
    assert "motor.peak_torque = 0.0" in message and "gear.pinion.width = -1.0" in message
    assert message.count("; ") == 1


def test_section_constructors_prefix_their_section(raw):
    with pytest.raises(ValueError, match=r"^gear.wheel.tip_diameter = 0.2: "):
        GearParameters.from_config(changed(raw, "gear.wheel.tip_diameter", 0.2))
    with pytest.raises(ValueError, match=r"^motor.ripple.phase = inf: "):
        MotorParameters.from_config(changed(raw, "motor.ripple.phase", math.inf))
    with pytest.raises(ValueError, match="expected a mapping"):
        GearParameters.from_config(["not", "a", "dict"])
