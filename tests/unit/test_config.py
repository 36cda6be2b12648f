"""The one typed run configuration (issue 13, item 3): ``tribosim.config.Config`` composes
every section model, validated once at load, all errors together; overrides give a new
validated Config; the ``simulation`` section has one model, shared by the shaft master
and tribosim."""
from __future__ import annotations

import argparse
import copy
import pickle

import pytest
import yaml

from tribo_common.excitation.parameters import ExcitationParameters
from shaft_dynamics_node.parameters import IntegratorParameters, ShaftParameters
from tribo_bearing_node.parameters import BearingParameters
from tribo_common.simulation import SimulationParameters
from tribosim.config import RPM, Config, as_config, load_config, load_yaml


@pytest.fixture(scope="module")
def preset():
    return load_yaml()


def _error(fn, *args, **kw) -> str:
    with pytest.raises(ValueError) as info:
        fn(*args, **kw)
    return str(info.value)


def test_config_composes_every_section_model(preset):
    cfg = load_config()
    assert isinstance(cfg.simulation, SimulationParameters)
    assert isinstance(cfg.shaft, ShaftParameters)
    assert isinstance(cfg.integrator, IntegratorParameters)
    assert isinstance(cfg.bearing, BearingParameters)
    assert isinstance(cfg.excitation, ExcitationParameters)
    # each model equals what its package builds from the same sections
    assert cfg.simulation == SimulationParameters(**preset["simulation"])
    assert cfg.shaft == ShaftParameters.from_config(preset)
    assert cfg.integrator == IntegratorParameters.from_config(preset)
    assert cfg.bearing == BearingParameters.from_config(preset)
    assert cfg.excitation == ExcitationParameters.from_config(preset)
    assert cfg.excitation.speed == cfg.simulation.speed         # at simulation.speed
    assert cfg.shaft.pinion.teeth == preset["gear"]["pinion"]["teeth"]
    assert cfg.raw == preset and cfg.base_dir == cfg.path.parent
    with pytest.raises(AttributeError):       # frozen: a change is a new, validated Config
        cfg.simulation = cfg.simulation


def test_errors_of_two_sections_are_reported_together_one_line_each(preset, tmp_path):
    raw = copy.deepcopy(preset)
    raw["shaft"]["density"] = -1.0
    raw["lubricant"]["dynamic_viscosity"] = "thick"
    raw["integrator"]["newmark_beta"] = 0.7
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    lines = _error(load_config, path).splitlines()
    assert len(lines) == 3, lines
    assert lines[0].startswith("shaft.density = -1.0: ") and "greater than 0" in lines[0]
    assert lines[1].startswith("integrator.newmark_beta = 0.7: "), lines
    assert lines[2].startswith("lubricant.dynamic_viscosity = 'thick': "), lines


def test_a_field_two_models_read_is_named_once(preset):
    raw = copy.deepcopy(preset)
    raw["gear"]["pinion"]["teeth"] = 2         # shaft (pinion disk) and excitation read it
    raw["simulation"]["speed"] = -1.0          # simulation and the motor's speed range
    lines = _error(Config, raw).splitlines()
    named = [ln.split(" = ")[0] for ln in lines]
    assert named.count("gear.pinion.teeth") == 1 and named.count("simulation.speed") == 1, lines


def test_overrides_revalidate_and_name_the_section_field(preset):
    cfg = load_config()
    fast = cfg.with_overrides(speed=15000 * RPM, model="dry", duration=0.01)
    assert (fast.simulation.speed, fast.simulation.model, fast.simulation.duration) == (
        15000 * RPM, "dry", 0.01)
    assert fast.excitation.speed == 15000 * RPM              # the excitation follows
    assert cfg.simulation.speed == preset["simulation"]["speed"]   # the original unchanged
    assert cfg.with_overrides(speed=None) is cfg
    assert fast.path == cfg.path
    # above the motor's maximum speed (21,000 rpm): named as the configuration field
    msg = _error(cfg.with_overrides, speed=25000 * RPM)
    assert msg.startswith("simulation.speed = ") and "rpm" in msg, msg
    msg = _error(cfg.with_overrides, speed=-1.0)
    assert msg.startswith("simulation.speed = -1.0: ") and "greater than 0" in msg, msg
    msg = _error(cfg.with_overrides, exchange_every=0)
    assert msg.startswith("simulation.exchange_every = 0: "), msg
    other = cfg.with_overrides({"integrator": {"tracked_bearing": 1}}, time_step=1e-5)
    assert other.integrator.tracked_bearing == 1 and other.simulation.time_step == 1e-5


def test_the_cli_overrides_go_through_the_config(preset):
    from tribosim.commands.options import config_with_overrides

    args = argparse.Namespace(config=None, speed=30000.0, model=None, duration=None,
                              time_step=None, exchange_every=None)
    msg = _error(config_with_overrides, args)      # named as the option, in rpm, and the field
    assert msg.startswith("--speed = 30000.0 rpm: ") and msg.endswith("(simulation.speed)"), msg
    args.speed, args.exchange_every = 10000.0, 2
    cfg = config_with_overrides(args)
    assert cfg.simulation.speed == 10000.0 * RPM and cfg.simulation.exchange_every == 2


def test_one_simulation_model_for_the_master_and_tribosim(preset):
    import shaft_dynamics_node.parameters as shaft_parameters
    import tribosim.config
    from shaft_dynamics_node.cosim_driver import build_driver

    assert tribosim.config.SimulationParameters is SimulationParameters
    assert not hasattr(shaft_parameters, "RunParameters")         # no second copy
    driver = build_driver(preset, "dry")          # what the ROS shaft master builds
    assert type(driver.run_params) is SimulationParameters
    assert driver.run_params == load_config().simulation.with_overrides(model="dry")
    assert type(load_config().simulation) is type(driver.run_params)


def test_config_pickles_and_accepts_a_dict_or_a_path(preset):
    cfg = load_config()
    back = pickle.loads(pickle.dumps(cfg))            # sweep points go to worker processes
    assert back.simulation == cfg.simulation and back.bearing == cfg.bearing
    assert back.raw == cfg.raw and back.path == cfg.path
    assert as_config(cfg) is cfg
    assert as_config(preset).simulation == cfg.simulation and as_config(preset).path is None
    assert as_config(cfg.path).raw == cfg.raw
    with pytest.raises(ValueError, match="expected a Config"):
        as_config(3)
