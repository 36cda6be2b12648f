"""The recorder node against a miniature run in separate processes.

A run peer publishes the run's topics with the run's QoS and calls a stand-in
bearing service (spring-damper law, introspection on) once per step; the recorder
records. The expected content is computed here from the peers' formulas; the file is
read back with three independent readers (mcap's summary-seeking reader,
mcap-ros2-support, rclpy's deserialiser). Every wait is on a matched count, a node's
latched status (``tribo_common.ros.status``) or a process exit, and bounded.
"""
from __future__ import annotations

import math
import os
import signal
import sys
import time
from pathlib import Path

import pytest
import yaml

from tribosim.ros.recorder_node import STATUS_TOPIC as RECORDER_STATUS  # its ~/status

pytestmark = pytest.mark.ros

BIN = Path(sys.executable).parent
K, C = 2.5e8, 500.0          # stand-in bearing: N/m, N s/m
RUN_TYPES = {
    "clock": "rosgraph_msgs/msg/Clock",
    "excitation_state": "tribo_interfaces/msg/ExcitationState",
    "bearing_kinematics": "tribo_interfaces/msg/BearingKinematics",
    "roller_states": "tribo_interfaces/msg/RollerStatesStamped",
}
EVENT_TYPE = "tribo_interfaces/srv/ComputeBearingForces_Event"


def topic_args(ns: str, service: str) -> list[str]:
    args = []
    for name, typ in RUN_TYPES.items():
        args += ["--topic", f"{ns}/{name}:{typ}"]
    return args + ["--topic", f"{service}/_service_event:{EVENT_TYPE}"]


def expected_y(i: int, moving_from: int = 0) -> tuple[list[float], list[float]]:
    """(y, ydot) of the run peer's kinematics at step i."""
    s, c = math.sin(0.1 * i), math.cos(0.1 * i)
    ydot = [1e-4 * c, 2e-4 * c] if i >= moving_from else [0.0, 0.0]
    return [1e-6 * s, 2e-6 * s], ydot


def wait_exit(proc, timeout: float) -> int:
    deadline = time.monotonic() + timeout
    while proc.proc.poll() is None:
        assert time.monotonic() < deadline, f"{proc.argv[:2]} did not exit: " + "\n".join(proc.stderr_lines[-10:])
        time.sleep(0.02)
    return proc.proc.returncode


def test_recorder_records_every_step_of_a_run(tmp_path, start_process, python_peer, ros_node, spin):
    """Issue 6: every step's kinematics, excitation and request/response pair; decodes
    completely with mcap-ros2-support and rclpy; metadata.yaml matches the file."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    from tribosim.bag import Bag, service_exchanges
    from tribosim.bag.flatten import flatten
    from tribosim.bag.schema import type_hash

    steps, every = 300, 10
    bearing = python_peer("fake_bearing_peer.py", "/compute_bearing_forces", str(K), str(C))
    bearing.wait_ready()
    config = tmp_path / "run.yaml"
    config.write_text("simulation:\n  speed: 1000.0   # rad/s\n  time_step: 5.0e-6   # s\n")
    bag_dir = tmp_path / "bags" / "run1"
    # /roller_states as the launcher adds it for a run with --roller-topic
    rec = start_process([str(BIN / "recorder"), "--bag", str(bag_dir), "--config", str(config),
                         "--meta", "speed_rpm=9549", "--optional-topic",
                         "/roller_states:tribo_interfaces/msg/RollerStatesStamped",
                         "--ros-args", "-p", "use_sim_time:=true"])
    run = python_peer("run_peer.py", "--steps", str(steps), "--roller-every", str(every))
    rec.wait_ready(RECORDER_STATUS, timeout=60)
    run.wait_for(f"DONE {steps}", timeout=60)
    # the graph's view of the type hashes (computed by rmw from the type support)
    graph_hashes = {}
    for t in ["/clock", "/bearing_kinematics", "/compute_bearing_forces/_service_event"]:
        assert spin(ros_node, lambda t=t: ros_node.get_publishers_info_by_topic(t), timeout=10)
        graph_hashes[t] = str(ros_node.get_publishers_info_by_topic(t)[0].topic_type_hash)
    assert rec.stop() == 0
    assert spin_wait(lambda: any(x.startswith("CLOSED") for x in list(rec.lines.queue)), 5)
    closed = [x for x in list(rec.lines.queue) if x.startswith("CLOSED")]
    assert closed[0].endswith(f" {5 * steps + steps // every}")

    bag = Bag(bag_dir)
    s = bag.summary()
    assert s.complete and s.metadata_mismatches() == []
    counts = {t: v.count for t, v in s.topics.items()}
    assert counts == {"/clock": steps, "/excitation_state": steps, "/bearing_kinematics": steps,
                      "/roller_states": steps // every,
                      "/compute_bearing_forces/_service_event": 2 * steps}

    # every step, in order, with the run peer's values
    kin = [m.message for m in bag.messages(["/bearing_kinematics"])]
    assert [k.step for k in kin] == list(range(steps))
    for i, k in enumerate(kin):
        assert list(k.y) == expected_y(i)[0]
        assert (k.header.stamp.sec, k.header.stamp.nanosec) == divmod(5000 * i, 10**9)
    assert [m.message.step for m in bag.messages(["/excitation_state"])] == list(range(steps))
    assert [m.message.clock.nanosec for m in bag.messages(["/clock"])] == [5000 * i for i in range(steps)]
    assert [m.message.step for m in bag.messages(["/roller_states"])] == list(range(0, steps, every))
    calls = service_exchanges(bag, "/compute_bearing_forces/_service_event")
    assert [c.request.kinematics.step for c in calls] == list(range(steps))
    for i, c in enumerate(calls):
        y, ydot = expected_y(i)
        assert list(c.response.forces.force_y) == [-K * a - C * b for a, b in zip(y, ydot)]
        assert c.response.forces.step == i

    # complete decoding: mcap-ros2-support and rclpy give the same values for every message
    by_mcap = [flatten(m.message) for m in Bag(bag_dir).messages()]
    by_rclpy = [flatten(m.message) for m in Bag(bag_dir, decoder="rclpy").messages()]
    assert len(by_mcap) == sum(counts.values()) and by_mcap == by_rclpy
    # ... and mcap-ros2-support's own decoder factory decodes every message channel as is
    mcap_file = bag_dir / "run1_0.mcap"
    with open(mcap_file, "rb") as f:
        n = sum(1 for _ in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(
            topics=["/clock", "/excitation_state", "/bearing_kinematics", "/roller_states"]))
    assert n == 3 * steps + steps // every

    # metadata.yaml against mcap's own reader of the file
    info = yaml.safe_load((bag_dir / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    with open(mcap_file, "rb") as f:
        r = make_reader(f)
        msgs = [(c.topic, m.log_time) for _, c, m in r.iter_messages()]
        chans = {c.topic: c for c in r.get_summary().channels.values()}
        attachments = {a.name: a.data for a in r.iter_attachments()}
        metadata = {m.name: m.metadata for m in r.iter_metadata()}
    assert info["message_count"] == len(msgs)
    assert info["starting_time"]["nanoseconds_since_epoch"] == min(t for _, t in msgs)
    assert info["duration"]["nanoseconds"] == max(t for _, t in msgs) - min(t for _, t in msgs)
    listed = {e["topic_metadata"]["name"]: e for e in info["topics_with_message_count"]}
    assert {t: e["message_count"] for t, e in listed.items()} == counts
    for t, e in listed.items():
        tm = e["topic_metadata"]
        assert tm["type_description_hash"] == chans[t].metadata["topic_type_hash"] == type_hash(tm["type"])
        assert tm["serialization_format"] == "cdr"
        assert [q["reliability"] for q in tm["offered_qos_profiles"]] == ["reliable"]
        assert yaml.safe_load(chans[t].metadata["offered_qos_profiles"])[0]["reliability"] == "reliable"
    for t, h in graph_hashes.items():
        assert listed[t]["topic_metadata"]["type_description_hash"] == h
    # the run's configuration and parameters are in the file
    assert attachments["config.yaml"] == config.read_bytes()
    assert metadata["tribosim.run"]["speed_rpm"] == "9549"
    assert metadata["tribosim.run"]["config_file"] == str(config)


def test_ready_waits_for_every_required_topic(tmp_path, start_process, ros_node, spin):
    """The recorder's readiness is its latched ~/status, named and valued as every
    node's (tribo_common.ros.status): waiting, then ready once all required topics match."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from tribo_common.ros.status import READY, STATUS_QOS, WAITING, status_topic
    from tribosim.ros.recorder_node import STATUS_TOPIC

    assert STATUS_TOPIC == status_topic("", "recorder") == RECORDER_STATUS
    status = []
    ros_node.create_subscription(String, status_topic("", "recorder"),
                                 lambda m: status.append(m.data), STATUS_QOS)
    rec = start_process([str(BIN / "recorder"), "--bag", str(tmp_path / "b"),
                         "--topic", "/rw/a:std_msgs/msg/String", "--topic", "/rw/b:std_msgs/msg/String",
                         "--optional-topic", "/rw/c:std_msgs/msg/String"])
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pub_a = ros_node.create_publisher(String, "/rw/a", qos)
    assert spin(ros_node, lambda: WAITING in status and pub_a.get_subscription_count() >= 1, 60)
    # /rw/a matched (seen from both sides), /rw/b has no publisher: not ready. Give the
    # recorder several of its 0.1 s polls to (wrongly) declare readiness.
    t_end = time.monotonic() + 0.6
    spin(ros_node, lambda: time.monotonic() > t_end, 1.0)
    assert READY not in status, status
    pub_b = ros_node.create_publisher(String, "/rw/b", qos)
    assert spin(ros_node, lambda: READY in status, 60), status
    assert spin(ros_node, lambda: pub_b.get_subscription_count() >= 1, 10)
    pub_a.publish(String(data="x"))
    pub_b.publish(String(data="y"))
    from tribosim.bag import Bag
    # the recorder receives both before it is stopped: wait on what it wrote (age flush 1 s)
    assert rec.stop() == 0
    s = Bag(tmp_path / "b").summary()
    assert {t: v.count for t, v in s.topics.items()} == {"/rw/a": 1, "/rw/b": 1, "/rw/c": 0}
    assert s.complete


def test_stop_message_closes_the_bag(tmp_path, start_process, ros_node, spin):
    from std_msgs.msg import String

    from tribosim.bag import Bag
    from tribosim.ros.recorder_node import latched_qos, recorder_command, wait_until_recorder_ready

    rec = start_process(recorder_command(tmp_path / "stopme", topics=[("/st/a", "std_msgs/msg/String")]))
    pub = ros_node.create_publisher(String, "/st/a", 10)
    assert wait_until_recorder_ready(ros_node, ros_node.executor_for_test, timeout=60), \
        "\n".join(rec.stderr_lines[-20:])
    stop = ros_node.create_publisher(String, "/recorder/stop", latched_qos())
    assert spin(ros_node, lambda: stop.get_subscription_count() >= 1 and pub.get_subscription_count() >= 1, 30)
    stop.publish(String(data="another_run"))          # names another bag: ignored
    t_end = time.monotonic() + 0.5
    spin(ros_node, lambda: time.monotonic() > t_end, 1.0)
    assert rec.proc.poll() is None
    pub.publish(String(data="kept"))
    stop.publish(String(data="stopme"))
    assert wait_exit(rec, 15) == 0
    s = Bag(tmp_path / "stopme").summary()
    assert s.complete and s.topics["/st/a"].count == 1


def test_best_effort_publishers_are_recorded(tmp_path, start_process, ros_node, spin):
    """A rig may publish best effort: the recorder re-subscribes to match it (rosbag2's rule)."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    from tribosim.bag import Bag

    rec = start_process([str(BIN / "recorder"), "--bag", str(tmp_path / "be"),
                         "--topic", "/be/a:std_msgs/msg/String"])
    pub = ros_node.create_publisher(String, "/be/a", QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    rec.wait_ready(RECORDER_STATUS, timeout=60)
    assert spin(ros_node, lambda: pub.get_subscription_count() >= 1, 30)
    for i in range(5):
        pub.publish(String(data=str(i)))
    # best effort on loopback: all 5 arrive in practice; wait for them via the recorder's
    # own summary after a clean stop, asserting at least one (best effort guarantees none)
    assert rec.stop() == 0
    s = Bag(tmp_path / "be").summary()
    assert s.complete and 1 <= s.topics["/be/a"].count <= 5
    offered = s.topics["/be/a"].channel.offered_qos_profiles
    assert [q["reliability"] for q in offered] == ["best_effort"]


def test_bad_command_lines_exit_2(tmp_path):
    import subprocess
    out = subprocess.run([str(BIN / "recorder"), "--bag", str(tmp_path / "x"), "--topic", "clock"],
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 2 and "expected NAME:TYPE" in out.stderr
    out = subprocess.run([str(BIN / "recorder"), "--bag", str(tmp_path / "x"), "--config", "/no/file"],
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 2 and "/no/file" in out.stderr


def test_sigterm_closes_the_bag_too(tmp_path, start_process):
    from tribosim.bag import Bag
    rec = start_process([str(BIN / "recorder"), "--bag", str(tmp_path / "term"),
                         "--optional-topic", "/tm/a:std_msgs/msg/String", "--topic", "/tm/b:std_msgs/msg/String"])
    # not ready (no publisher): SIGTERM must still close a valid, empty bag
    assert spin_wait(lambda: (tmp_path / "term" / "term_0.mcap").exists(), 30)
    os.killpg(rec.proc.pid, signal.SIGTERM)
    assert wait_exit(rec, 15) == 0
    s = Bag(tmp_path / "term").summary()
    assert s.complete and s.message_count == 0 and set(s.topics) == {"/tm/a", "/tm/b"}


def spin_wait(pred, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True
