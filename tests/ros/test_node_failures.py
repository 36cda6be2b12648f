"""Nodes that fail say why; the bearing service drops nothing; nodes run by hand.

- an exception inside the service callback (not bad input) is answered with
  STATUS_ERROR naming the node and the exception, and published on node_errors;
- 100 requests outstanding at once are all answered (KEEP_ALL on both sides), and a
  speed beyond the model's bound is answered as bad input;
- the nodes started separately as a ROS user does (``tribosim params`` then one
  command per node, no launcher) give the in-process result; each node prints its
  usage for --help; a node started with no arguments runs on the preset;
- at K = 10 an excitation node with another configuration, or one that stops
  publishing, stops the master with a message naming the cause;
- a recorder that cannot get ready (a bearing service without introspection offers
  no service events) is explained: its log and the master's time-out name the topic.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from rclpy.qos import HistoryPolicy, ReliabilityPolicy
from tribo_interfaces.msg import BearingForces
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.ros.conversions import kinematics_to_msg
from tribo_common.ros.status import status_topic
from tribo_common.bearing_exchange import BearingKinematicsSample
from tribosim.config import Config, load_config
from tribosim.cosim import CoSimulation
from tribosim.cosim_result import CoSimResult
from tribosim.launcher.processes import executable
from tribosim.launcher.run import write_run_files

pytestmark = pytest.mark.ros

SPEED = 12500 * 2 * math.pi / 60  # rad/s


def _kin(step, speed=SPEED):
    z = np.zeros(2)
    return BearingKinematicsSample(step, step * 5e-6, np.array([2e-7, 2e-7]), z, z, z,
                                   np.full(2, speed), z)


def test_callback_exception_becomes_error_status_and_report(monkeypatch):
    """In-process node: compute() raising RuntimeError is answered, reported, survived."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import String

    from tribo_bearing_node.ros.bearing_service import BearingService
    from tribo_common.ros.executor import NODE_ERRORS_TOPIC, node_errors_qos

    ctx = Context()
    rclpy.init(context=ctx, args=["x", "--ros-args", "-r", "__ns:=/failtest"])
    try:
        node = BearingService(context=ctx)
        listener = rclpy.create_node("listener", context=ctx, namespace="/failtest")
        got: list[str] = []
        listener.create_subscription(String, NODE_ERRORS_TOPIC, lambda m: got.append(m.data),
                                     node_errors_qos())
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        ex.add_node(listener)

        def boom(*_a, **_k):
            raise RuntimeError("kernel exploded")
        monkeypatch.setattr(node.model, "compute", boom)
        req = ComputeBearingForces.Request(kinematics=kinematics_to_msg(_kin(7)))
        res = node.on_request(req, ComputeBearingForces.Response())
        assert res.forces.status == BearingForces.STATUS_ERROR == 3
        assert res.forces.step == 7
        assert res.forces.message == "bearing_service: RuntimeError: kernel exploded"
        deadline = time.monotonic() + 10
        while not got and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
        assert got == ["bearing_service: request of step 7 failed: RuntimeError: kernel exploded"]
        monkeypatch.undo()
        ok = node.on_request(ComputeBearingForces.Request(kinematics=kinematics_to_msg(_kin(8))),
                             ComputeBearingForces.Response())
        assert ok.forces.status == BearingForces.STATUS_OK    # keeps serving
        ex.shutdown()
        listener.destroy_node()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


@pytest.fixture(scope="module")
def bearing_service(module_start_process, tmp_path_factory):
    """One bearing service on the preset for the module's tests that only send it
    requests (it keeps no state between requests), named ``queue_bearing``: its
    latched status is not the one of a ``bearing_service`` another test starts."""
    _, params = write_run_files(load_config(), tmp_path_factory.mktemp("queue_bearing"))
    proc = module_start_process([executable("bearing_service"), "--ros-args", "--params-file",
                                 str(params), "-p", "service_name:=/queue_test",
                                 "-r", "__node:=queue_bearing"])
    proc.wait_ready(status_topic("", "queue_bearing"), timeout=120)
    return proc


def test_many_outstanding_requests_are_all_answered(bearing_service, ros_node, spin):
    """A client configured as the bearing README says (``CLIENT_QOS``: KEEP_ALL request
    writer and response reader) loses nothing with 100 requests in flight, all sent
    before it takes a single answer (rclpy's default keep-last 10 response queue got
    57-91 of 100 answers so)."""
    from tribo_bearing_node.ros.bearing_service import CLIENT_QOS

    assert CLIENT_QOS.history == HistoryPolicy.KEEP_ALL
    assert CLIENT_QOS.reliability == ReliabilityPolicy.RELIABLE
    client = ros_node.create_client(ComputeBearingForces, "/queue_test", qos_profile=CLIENT_QOS)
    assert client.wait_for_service(timeout_sec=30.0)
    n = 100
    futures = [client.call_async(ComputeBearingForces.Request(kinematics=kinematics_to_msg(_kin(k))))
               for k in range(n)]
    assert spin(ros_node, lambda: all(f.done() for f in futures), 60.0), \
        f"{sum(f.done() for f in futures)} of {n} answered"
    assert sorted(f.result().forces.step for f in futures) == list(range(n))
    assert {f.result().forces.status for f in futures} == {BearingForces.STATUS_OK}


def test_speed_beyond_the_model_bound_is_bad_input(bearing_service, ros_node, spin):
    client = ros_node.create_client(ComputeBearingForces, "/queue_test")
    assert client.wait_for_service(timeout_sec=30.0)
    fut = client.call_async(ComputeBearingForces.Request(kinematics=kinematics_to_msg(_kin(3, 1e9))))
    assert spin(ros_node, fut.done, 10.0)
    f = fut.result().forces
    assert f.status == BearingForces.STATUS_BAD_INPUT
    assert f.message.startswith("kinematics.shaft_speed[0] = 1000000000.0 rad/s")
    assert "n d_m <= 2e+06 mm rpm" in f.message


@pytest.mark.parametrize("exe", ["bearing_service", "excitation", "shaft_dynamics", "recorder"])
def test_help_prints_usage(exe):
    import subprocess

    r = subprocess.run([executable(exe), "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert exe.split("_")[0] in r.stdout.lower() and "Traceback" not in r.stderr


def test_node_without_arguments_runs_on_the_preset(start_process):
    proc = start_process([executable("bearing_service"), "--ros-args", "-p",
                          "service_name:=/preset_test"])
    proc.wait_ready(status_topic("", "bearing_service"), timeout=120)
    assert any("no parameters given: using the preset" in line
               for line in proc.stderr_lines), proc.stderr_lines


def _params_and_namespace(tmp_path, duration: str, prefix: str) -> tuple[Path, str]:
    """``tribosim params`` on the preset for ``duration`` s, written into ``tmp_path``,
    and a namespace of the test's own (``/<prefix>_<test>``)."""
    import subprocess

    params = tmp_path / "params.yaml"
    tribosim = str(Path(sys.executable).parent / "tribosim")
    subprocess.run([tribosim, "params", "--duration", duration, "--out", str(params)],
                   check=True, timeout=60)
    return params, f"/{prefix}_{tmp_path.name[-12:].replace('-', '_')}"


def _by_hand(start_process, tmp_path, duration: str, excitation_args: list[str] = (),
             master_args: list[str] = ()):
    """The README's recipe: ``tribosim params`` on the preset (K = 10) for ``duration``
    s, then bearing, excitation (with ``excitation_args``) and master (with
    ``master_args``) started by hand in a namespace of the test's own; returns the
    master's process once it ended."""
    params, ns = _params_and_namespace(tmp_path, duration, "by_hand")
    assert "exchange_every: 10" in params.read_text()      # the preset's K (auto, resolved)
    ros = ["--ros-args", "--params-file", str(params), "-r", f"__ns:={ns}"]
    start_process([executable("bearing_service"), *ros])
    start_process([executable("excitation"), *ros, *excitation_args])
    master = start_process([executable("shaft_dynamics"), *ros, *master_args])
    master.proc.wait(timeout=300)
    return master


def test_nodes_started_by_hand_equal_the_in_process_run(start_process, tmp_path):
    """The README's recipe: tribosim params, then one command per node (no launcher)."""
    result = tmp_path / "result.npz"
    master = _by_hand(start_process, tmp_path, "0.0005",
                      master_args=["-p", f"result_file:={result}"])
    assert master.proc.returncode == 0, "\n".join(master.stderr_lines[-20:])
    cfg = load_config()
    cfg = Config({**cfg.raw, "simulation": {**cfg.raw["simulation"], "duration": 0.0005}}, cfg.path)
    ref = CoSimulation(cfg).run(0.0005, path="provider").columns()
    got = CoSimResult.from_npz(result).columns()
    for name, r in ref.items():
        r, g = np.asarray(r), np.asarray(got[name])
        if np.issubdtype(r.dtype, np.floating):
            assert np.allclose(g, r, rtol=1e-9, atol=0.0, equal_nan=True), name
        else:
            assert np.array_equal(g, r), name


def test_an_excitation_node_with_another_configuration_stops_the_run(start_process, tmp_path):
    """K = 10: the master evaluates the excitation itself and checks the node's sample of
    every K-th step: a node with another ripple amplitude stops the run at step 10 (the
    ripple's period is 40 steps here: step 0 agrees), naming the fields that differ,
    with the peer-error exit code."""
    from shaft_dynamics_node.ros.shaft_dynamics import EXIT_PEER_ERROR

    master = _by_hand(start_process, tmp_path, "0.002", ["-p", "motor.ripple.amplitude:=0.06"])
    err = "\n".join(master.stderr_lines[-20:])
    assert master.proc.returncode == EXIT_PEER_ERROR, err
    assert "excitation node's step 10 differs from the master's model in" in err, err
    assert "motor_torque (" in err and "different excitation configurations" in err, err
    assert "shaft_speed" not in err, err          # only the fields that differ are named


def test_an_excitation_node_that_stops_publishing_is_reported_silent(start_process, tmp_path):
    """K = 10: a node whose run ends after 40 steps (shorter duration) leaves the master
    without its sample of step 50: after the time-out (2 s) the master stops, naming
    the node, the step and the topic, with the peer-time-out exit code."""
    from shaft_dynamics_node.ros.shaft_dynamics import EXIT_PEER_TIMEOUT

    master = _by_hand(start_process, tmp_path, "0.001", ["-p", "simulation.duration:=0.0002"])
    err = "\n".join(master.stderr_lines[-20:])
    assert master.proc.returncode == EXIT_PEER_TIMEOUT, err
    assert "excitation node went silent: no ExcitationState for step 50 on /by_hand_" in err, err
    assert "/excitation_state within 2.0 s" in err, err


def test_a_recorder_left_waiting_is_explained(start_process, tmp_path):
    """A bearing service with its introspection off offers no service events, so the
    recorder never gets ready: the recorder's log names the topic without a publisher,
    and the master's start-up time-out names it too, with the likely cause, instead of
    only "the recorder's ready status not discovered"."""
    from shaft_dynamics_node.ros.shaft_dynamics import EXIT_PEER_TIMEOUT
    from tribosim.launcher.run import namespace_args

    params, ns = _params_and_namespace(tmp_path, "0.0005", "rec_wait")
    ros = ["--ros-args", "--params-file", str(params), *namespace_args(ns)]
    recorder = start_process([executable("recorder"), "--bag", str(tmp_path / "bag"),
                              "--ros-args", *namespace_args(ns)])
    bearing = start_process([executable("bearing_service"), *ros, "-p", "introspection:=off"])
    excitation = start_process([executable("excitation"), *ros,
                                "-p", "expected_subscribers:=2"])
    bearing.wait_ready(status_topic(ns, "bearing_service"))
    excitation.wait_ready(status_topic(ns, "excitation"))
    # the other peers are up and ready before the master starts, so of its start-up
    # time-out (counted from its kernels loaded) discovering them takes a fraction of a
    # second (0.0-0.1 s measured) and the rest goes to the recorder's readiness, which
    # never comes: 5 s say the same as a longer wait would
    master = start_process([executable("shaft_dynamics"), *ros, "-p", "wait_for_recorder:=true",
                            "-p", "startup_timeout:=5.0"])
    master.proc.wait(timeout=120)
    err = "\n".join(master.stderr_lines[-20:])
    topic = f"{ns}/compute_bearing_forces/_service_event"
    assert master.proc.returncode == EXIT_PEER_TIMEOUT, err
    assert "the recorder's ready status not discovered within 5.0 s" in err, err
    assert f"no publisher on {topic}" in err and "introspection" in err, err
    # the recorder's log says what it waits for, as progress (INFO), not as a warning
    waits = [ln for ln in recorder.stderr_lines if "waiting for a publisher on " in ln]
    assert waits, recorder.stderr_lines[-10:]
    assert all("[INFO]" in ln for ln in waits), waits
    # and it names only what is missing: once the master is up, its other topics have
    # their publishers (after the master's time-out they lose them again, and it says so)
    named = [ln.split("waiting for a publisher on ", 1)[1].split(" (", 1)[0].strip()
             for ln in waits]
    assert topic in named, waits
