"""Every option of ``tribosim run`` / ``sweep`` / ``params`` takes effect or is refused with
a reason, and a bad value is named as the option the user gave, in its unit.

No ROS node starts: the launcher's node processes are stand-ins that record their
command line; the refusals happen before any work.
"""
from __future__ import annotations

import math
import re

import pytest
from doubles import RecordedNodeProcess

from tribosim.cli import build_parser, main
from tribosim.commands.run import EMBEDDED_ONLY, ROS_ONLY
from tribosim.config import RPM, load_config
from tribosim.launcher import run as ros_run


_Recorded = RecordedNodeProcess


@pytest.fixture
def launcher(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(ros_run, "NodeProcess", _Recorded)
    monkeypatch.setattr(ros_run, "executable", lambda name: f"/bin/{name}")
    monkeypatch.setattr(ros_run, "_watch_first_step", lambda namespace, first_step: None)
    # nor the bearing service's lifecycle bring-up over ROS: the nodes are stand-ins
    monkeypatch.setattr(ros_run, "_bring_up", lambda namespace, procs, timeout: None)
    _Recorded.started = []
    return _Recorded.started


def _recorder_bag(started) -> str:
    (rec,) = [p for p in started if p.name == "recorder"]
    return rec.argv[rec.argv.index("--bag") + 1]


@pytest.mark.parametrize("args, bag", [
    (["--bag", "mybag", "--name", "myname"], "bags/mybag"),
    (["--name", "myname"], "bags/myname"),
    (["--bag", "sub/dir/b1", "--name", "myname"], "sub/dir/b1"),
])
def test_the_bag_option_takes_effect(launcher, tmp_path, capsys, args, bag):
    assert main(["run", "--transport", "ros", "--duration", "0.001", *args]) == 0
    assert _recorder_bag(launcher) == bag
    assert f"bag {bag}" in capsys.readouterr().out
    assert (tmp_path / "out" / "myname" / "params.yaml").is_file()      # the run's folder


def _argv_of(option: str) -> list[str]:
    """The option with a valid value (from the parser: flags take none)."""
    action = next(a for p in [build_parser()._subparsers._group_actions[0].choices["run"]]
                  for a in p._actions if option in a.option_strings)
    if action.nargs == 0:
        return [option]
    value = {"--nodes": "master", "--namespace": "/tribosim_1", "--path": "fused",
             "--bag": "b1"}.get(option, "1.5")
    return [option, value]


@pytest.mark.parametrize("transport, option", [("embedded", o) for o in ROS_ONLY.values()]
                         + [("ros", o) for o in EMBEDDED_ONLY.values()])
def test_an_option_the_transport_does_not_use_is_refused(tmp_path, monkeypatch, capsys,
                                                         transport, option):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--transport", transport, *_argv_of(option)]) == 2
    err = capsys.readouterr().err
    other = "ros" if transport == "embedded" else "embedded"
    assert f"{option} with --transport {transport}: it applies only to --transport {other}" in err
    assert not (tmp_path / "out").exists()


def test_every_run_option_is_used_by_some_transport():
    """Each option of ``run`` either applies to both transports or is in exactly one of
    the refusal tables (an option added to one transport only cannot be forgotten)."""
    parser = build_parser()._subparsers._group_actions[0].choices["run"]
    both = {"help", "transport", "speed", "model", "duration", "time_step", "exchange_every",
            "exchange_delay", "config", "out", "name", "steady_fraction"}
    dests = {a.dest for a in parser._actions}
    assert dests == both | set(ROS_ONLY) | set(EMBEDDED_ONLY)
    assert not set(ROS_ONLY) & set(EMBEDDED_ONLY)


@pytest.mark.parametrize("args, fragment", [
    (["--transport", "ros", "--bag", "b", "--no-record"],
     "--bag 'b' with --no-record: a run without a recorder writes no bag"),
    (["--transport", "ros", "--bag", "b", "--nodes", "master,excitation"],
     "--bag 'b' with --nodes 'master,excitation': the recorder runs on another host"),
    (["--name", "a/b"], "--name = 'a/b': expected a plain run name"),
    (["--transport", "ros", "--bag", "x/"], "--bag = 'x/': expected a bag name"),
])
def test_contradicting_options_are_refused(tmp_path, monkeypatch, capsys, args, fragment):
    monkeypatch.chdir(tmp_path)
    assert main(["run", *args]) == 2
    assert fragment in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_bag_folder_that_cannot_be_created_names_the_bag_option(launcher, tmp_path, capsys):
    (tmp_path / "afile").write_text("")
    assert main(["run", "--transport", "ros", "--duration", "0.001", "--bag", "afile/b1"]) == 2
    err = capsys.readouterr().err
    assert ("--bag 'afile/b1': the bag folder 'afile/b1' cannot be created: 'afile' is not a "
            "directory") in err and "--out" not in err
    assert main(["run", "--transport", "ros", "--duration", "0.001", "--out", "afile"]) == 2
    err = capsys.readouterr().err
    assert "--out 'afile': the run folder" in err and "'afile' is not a directory" in err
    assert launcher == []                      # no node started


@pytest.mark.parametrize("argv, expected", [
    (["run", "--speed", "-5"], "--speed = -5.0 rpm: expected > 0 rpm (simulation.speed)"),
    (["params", "--speed", "-5"], "--speed = -5.0 rpm: expected > 0 rpm (simulation.speed)"),
    (["run", "--speed", "30000"], "--speed = 30000.0 rpm: expected 0 <= speed <= max_speed"),
    (["run", "--exchange-every", "0"],
     "--exchange-every = 0: expected >= 1 (simulation.exchange_every)"),
    (["run", "--exchange-every", "101"],
     "--exchange-every = 101: expected <= 100 (simulation.exchange_every)"),
    (["run", "--exchange-delay", "9"],
     "--exchange-delay = 9: expected <= 8 (simulation.exchange_delay)"),
    (["run", "--time-step", "0.002"],
     "--time-step = 0.002 s: expected < 0.001 s (simulation.time_step)"),
    (["sweep", "--time-step", "0.002"], "--time-step = 0.002 s: expected < 0.001 s (sweep.time_step)"),
    (["sweep", "--tolerance", "2"], "--tolerance = 2.0: expected < 1 (steady_state.tolerance)"),
    (["sweep", "--consecutive", "101"],
     "--consecutive = 101: expected <= 100 (steady_state.consecutive)"),
    (["sweep", "--speeds", "30000", "--refine", "none"],
     "--speeds = 30000 rpm: expected 0 <= speed <= max_speed"),
    (["sweep", "--speeds", "-5", "--refine", "none"], "--speeds = '-5': expected speeds > 0 rpm"),
])
def test_a_bad_value_is_named_as_its_option_in_its_unit(tmp_path, monkeypatch, capsys, argv,
                                                         expected):
    monkeypatch.chdir(tmp_path)
    assert main([*argv, "--out", "o"]) == 2
    err = capsys.readouterr().err
    assert expected in err, err
    assert "rad/s (" not in err.split(":", 2)[-1].split("expected")[0]   # the value in rpm
    assert not (tmp_path / "o").exists()


def _cage_period(rpm: float) -> float:
    """The cage's revolution, s: it turns at w (1 - D/d_m) / 2 (docs/design/kinematics.md)."""
    geo = load_config().bearing.bearing
    w = rpm * RPM
    return 2 * math.pi / (0.5 * w * (1 - geo.roller_diameter / geo.pitch_diameter))


def test_a_time_cap_below_what_a_point_runs_is_refused_naming_the_minimum(tmp_path, monkeypatch,
                                                                          capsys):
    monkeypatch.chdir(tmp_path)
    argv = ["sweep", "--speeds", "1000", "--max-time", "0.02", "--min-window", "0.005",
            "--refine", "none", "--no-campbell", "--workers", "1", "--out", "s"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    least = 3 * _cage_period(1000.0)           # 3 windows of one cage revolution (0.1406 s)
    m = re.search(r"so ([0-9.]+) s; that minimum wins over the cap: expected --max-time >= "
                  r"([0-9.]+) s", err)
    assert m, err
    said, enough = float(m.group(1)), float(m.group(2))
    # each window: the cage revolution, rounded up to whole roller-output decimations
    # (at most simulation.roller_decimation steps of simulation.time_step)
    sim = load_config().simulation
    assert least <= said <= least + 3 * sim.roller_decimation * sim.time_step
    assert said <= enough < said * 1.001                   # the suggestion is accepted
    assert "--max-time = 0.02 s" in err
    assert not (tmp_path / "s").exists()


def test_an_accepted_cap_is_kept():
    """Just above the least a point runs, the cap is accepted, and the windows the point
    runs fit in it; just below, it is refused."""
    from tribosim.sweep.envelope import window_steps
    from tribosim.sweep.point import PointSettings, check_time_cap, least_point_time
    from tribosim.sweep.steady_state import SteadyStateCriterion

    cfg = load_config()
    w = 1000.0 * RPM
    crit = SteadyStateCriterion(min_window=0.005)
    least = least_point_time(cfg, w, PointSettings(criterion=crit))
    sim = cfg.simulation
    assert 3 * _cage_period(1000.0) <= least <= 3 * (_cage_period(1000.0)
                                                     + sim.roller_decimation * sim.time_step)
    for cap, ok in ((least * (1 + 1e-6), True), (least * (1 - 1e-6), False)):
        settings = PointSettings(criterion=SteadyStateCriterion(min_window=0.005, max_time=cap))
        if not ok:
            with pytest.raises(ValueError, match="that minimum wins over the cap"):
                check_time_cap(cfg, [w], settings)
            continue
        check_time_cap(cfg, [w], settings)
        geo = cfg.bearing.bearing
        h = cfg.simulation.time_step
        chunk = window_steps(w, h, geo.roller_diameter, geo.pitch_diameter, 0.005)
        assert settings.criterion.max_chunks(chunk * h) * chunk * h <= cap


@pytest.mark.parametrize("model", ["dry", "lubricated"])
@pytest.mark.parametrize("delay", [0, 1, 2])
@pytest.mark.parametrize("beyond, warned", [(0, False), (1, True)])
def test_a_run_beyond_the_accuracy_studys_k_is_noted(capsys, model, delay, beyond, warned):
    """At the model's largest K within 1 % at the run's delay (exchange_every: auto's,
    the one the study measured) no note; one more, a note naming that K."""
    from tribo_common.simulation import AUTO_EXCHANGE_EVERY

    from tribosim.commands.run import _warn_dry_exchange

    largest = AUTO_EXCHANGE_EVERY[model][delay]
    cfg = load_config().with_overrides(model=model, exchange_every=largest + beyond,
                                       exchange_delay=delay)
    _warn_dry_exchange(cfg)
    out = capsys.readouterr().out
    assert bool(out) == warned
    if warned:
        assert f"stays within 1 % up to K = {largest}" in out


def test_auto_takes_the_studys_k_of_the_model_and_the_delay():
    """exchange_every: auto resolves with the configuration's delay (the study's table in
    benchmarks/RESULTS.md: lubricated K = 10 is 1.8 % off at d = 1, K = 5 0.19 %), and a
    model or delay override re-resolves it."""
    cfg = load_config()
    assert cfg.raw["simulation"]["exchange_every"] == "auto"
    sim = cfg.simulation
    assert (sim.model, sim.exchange_delay, sim.exchange_every) == ("lubricated", 0, 10)
    assert cfg.with_overrides(exchange_delay=1).simulation.exchange_every == 5
    assert cfg.with_overrides(model="dry").simulation.exchange_every == 2
    assert cfg.with_overrides(model="dry", exchange_delay=2).simulation.exchange_every == 1
    assert cfg.with_overrides(exchange_delay=5).simulation.exchange_every == 1   # unstudied
