"""``tribosim bag`` on recorded runs (issue 8's tests).

- ``info`` on a bag whose recorder was killed (after the run, and mid-stream while the
  run still publishes) reports it incomplete and lists what it holds, up to the last
  complete chunk;
- ``replay`` publishes the recorded messages in order with their timestamps;
- ``verify`` passes against the same node and fails, at the right step, against a
  node whose model differs -- with the stand-in spring-damper bearing (a changed
  damping coefficient, visible once the shaft moves) and with the real bearing service
  (a changed viscosity, visible once the shaft turns);
- the same against a full ``tribosim run --transport ros`` (a broken launcher fails).

Each test uses its own topic prefix, so the suite's DDS domain carries no endpoints of
another test. Every wait is bounded and waits for a matched count, a node's latched
status (readiness: ``tribo_common.ros.status``), a result line or an exit.
"""
from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest
import yaml

from tribosim.ros.recorder_node import STATUS_TOPIC as RECORDER_STATUS  # its ~/status

pytestmark = pytest.mark.ros

BIN = Path(sys.executable).parent
TRIBOSIM = str(BIN / "tribosim")
K = 2.5e8                   # stand-in bearing stiffness, N/m
EVENT_TYPE = "tribo_interfaces/srv/ComputeBearingForces_Event"
RUN_TYPES = {
    "clock": "rosgraph_msgs/msg/Clock",
    "excitation_state": "tribo_interfaces/msg/ExcitationState",
    "bearing_kinematics": "tribo_interfaces/msg/BearingKinematics",
    "roller_states": "tribo_interfaces/msg/RollerStatesStamped",
}


def start_recording(tmp_path, start_process, python_peer, ns, steps, service=None,
                    damping=500.0, extra_run_args=(), recorder_args=(), bearing_argv=None):
    """Start the recorder and a miniature run under topic prefix ``ns``; returns
    (bag_dir, recorder, run peer) once the recorder is ready (the run is under way).

    The bearing is the stand-in peer (stiffness K, given damping) unless ``bearing_argv``
    starts a bearing service (:func:`_bearing_service_argv` of ``service``)."""
    service = service or f"{ns}/bearing"
    if bearing_argv is None:
        bearing = python_peer("fake_bearing_peer.py", service, str(K), str(damping))
    else:
        bearing = start_process(bearing_argv, status_topic=_bearing_status(service))
    bearing.wait_ready(timeout=120)
    config = tmp_path / "config.yaml"
    config.write_text("simulation:\n  speed: 1000.0   # rad/s\n")
    bag_dir = tmp_path / "bags" / ns.strip("/")
    topics = []
    for name, typ in RUN_TYPES.items():
        topics += ["--topic", f"{ns}/{name}:{typ}"]
    topics += ["--topic", f"{service}/_service_event:{EVENT_TYPE}"]
    rec = start_process([str(BIN / "recorder"), "--bag", str(bag_dir), "--config", str(config),
                         *topics, *recorder_args])
    run = python_peer("run_peer.py", "--steps", str(steps), "--ns", ns, "--service", service,
                      *extra_run_args)
    rec.wait_ready(RECORDER_STATUS, timeout=60)
    return bag_dir, rec, run


def record(tmp_path, start_process, python_peer, ns, steps, **kw):
    """Record a miniature run (:func:`start_recording`) to its end; returns (bag_dir,
    recorder, run peer)."""
    bag_dir, rec, run = start_recording(tmp_path, start_process, python_peer, ns, steps, **kw)
    run.wait_for(f"DONE {steps}", timeout=90)
    return bag_dir, rec, run


def tribosim(*args, timeout=120):
    return subprocess.run([TRIBOSIM, "bag", *args], capture_output=True, text=True, timeout=timeout)


def tribosim_parallel(*argvs, timeout=120):
    """Run several ``tribosim bag`` commands at once; their CompletedProcess-like results."""
    procs = [subprocess.Popen([TRIBOSIM, "bag", *a], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for a in argvs]
    out = []
    for p in procs:
        stdout, stderr = p.communicate(timeout=timeout)
        out.append(subprocess.CompletedProcess(p.args, p.returncode, stdout, stderr))
    return out


def test_info_on_a_bag_whose_recorder_was_killed(tmp_path, start_process, python_peer):
    steps = 300
    bag_dir, rec, _ = record(tmp_path, start_process, python_peer, "/killed", steps,
                             recorder_args=["--chunk-size", "4096"])
    os.killpg(rec.proc.pid, signal.SIGKILL)
    rec.proc.wait(timeout=10)
    assert not (bag_dir / "metadata.yaml").exists()

    out = tribosim("info", str(bag_dir))
    assert out.returncode == 3, out.stderr         # INCOMPLETE, and says so
    assert "INCOMPLETE" in out.stdout and ("without a footer" in out.stdout or "cut short" in out.stdout)
    assert "no metadata.yaml" in out.stdout and "its writer did not close it" in out.stdout
    assert "speed: 1000.0   # rad/s" in out.stdout            # the configuration survived
    d = json.loads(tribosim("info", str(bag_dir), "--json").stdout)
    assert not d["complete"] and not d["file_complete"] and not d["metadata_yaml"]
    counts = {t["name"]: t["count"] for t in d["topics"]}
    assert set(counts) == {f"/killed/{n}" for n in RUN_TYPES} | {"/killed/bearing/_service_event"}
    # what is there is a prefix of the run: most of it (a 4 KiB chunk holds about a dozen steps)
    assert steps // 2 < counts["/killed/bearing_kinematics"] <= steps
    csv_file = tmp_path / "k.csv"
    assert tribosim("export", str(bag_dir), "--topic", "/killed/bearing_kinematics",
                    "--fields", "step", "--csv", str(csv_file)).returncode == 3
    with open(csv_file) as fh:
        rows = list(csv.reader(fh))[1:]
    assert [int(r[2]) for r in rows] == list(range(counts["/killed/bearing_kinematics"]))


def _mcap_reference_counts(path: Path) -> Counter:
    """Messages per topic that mcap's StreamReader yields before the truncation."""
    from mcap.records import Channel, Message
    from mcap.stream_reader import StreamReader

    topics, counts = {}, Counter()
    with open(path, "rb") as fh:
        try:
            for rec in StreamReader(fh, skip_magic=False, emit_chunks=False).records:
                if isinstance(rec, Channel):
                    topics[rec.id] = rec.topic
                elif isinstance(rec, Message):
                    counts[topics[rec.channel_id]] += 1
        except Exception:   # noqa: BLE001 -- the cut: any error of the library ends the walk
            pass
    return counts


def test_info_on_a_bag_whose_recorder_was_killed_mid_stream(tmp_path, start_process,
                                                          python_peer):
    """SIGKILL while the run still publishes: ``bag info`` reads the bag up to its last
    complete chunk -- exactly the messages mcap's own stream reader yields before the
    cut, a gap-free prefix of the run that ends before the run did."""
    steps, kill_after, went_on, ns = 4000, 1500, 2000, "/midkill"
    bag_dir, rec, run = start_recording(tmp_path, start_process, python_peer, ns, steps,
                                        recorder_args=["--chunk-size", "8192"])
    run.wait_for(f"STEP {kill_after}", timeout=120)
    os.killpg(rec.proc.pid, signal.SIGKILL)          # mid-stream: the run goes on
    rec.proc.wait(timeout=10)
    # ...for 500 steps more at least: then it is stopped (the rest of its 4000 steps
    # would add nothing to what the bag holds)
    run.wait_for(f"STEP {went_on}", timeout=120)
    run.stop()
    assert not (bag_dir / "metadata.yaml").exists()
    mcaps = list(bag_dir.glob("*.mcap"))
    assert len(mcaps) == 1

    out = tribosim("info", str(bag_dir), "--json")
    assert out.returncode == 3, out.stderr
    d = json.loads(out.stdout)
    assert not d["complete"] and not d["file_complete"]
    counts = {t["name"]: t["count"] for t in d["topics"]}
    ref = _mcap_reference_counts(mcaps[0])
    assert sum(ref.values()) > 0, "no complete chunk before the kill"
    assert counts == dict(ref)
    # chunks were written while the stream ran (8 KiB: about a dozen steps each), not
    # only at the end: most of what preceded the kill is there, none of what followed
    kin = counts[f"{ns}/bearing_kinematics"]
    assert kill_after // 4 < kin < went_on
    csv_file = tmp_path / "k.csv"
    assert tribosim("export", str(bag_dir), "--topic", f"{ns}/bearing_kinematics",
                    "--fields", "step", "--csv", str(csv_file)).returncode == 3
    with open(csv_file) as fh:
        rows = list(csv.reader(fh))[1:]
    assert [int(r[2]) for r in rows] == list(range(kin))
    txt = tribosim("info", str(bag_dir))
    assert txt.returncode == 3 and "INCOMPLETE" in txt.stdout, txt.stdout + txt.stderr


def test_replay_publishes_the_recorded_messages_in_order_with_their_timestamps(
        tmp_path, start_process, python_peer, ros_node, spin):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from tribo_interfaces.msg import BearingKinematics

    from tribosim.bag import Bag

    steps = 200
    bag_dir, rec, run = record(tmp_path, start_process, python_peer, "/rp", steps)
    assert rec.stop() == 0
    run.stop()
    recorded_kin = [(m.message.step, m.message.header.stamp.sec, m.message.header.stamp.nanosec,
                     tuple(m.message.y)) for m in Bag(bag_dir).messages(["/rp/bearing_kinematics"])]
    recorded_clock = [(m.message.clock.sec, m.message.clock.nanosec)
                      for m in Bag(bag_dir).messages(["/rp/clock"])]
    assert [k[0] for k in recorded_kin] == list(range(steps))

    got_kin, got_clock = [], []
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    ros_node.create_subscription(BearingKinematics, "/rp/bearing_kinematics", lambda m: got_kin.append(
        (m.step, m.header.stamp.sec, m.header.stamp.nanosec, tuple(m.y))), qos)
    ros_node.create_subscription(Clock, "/rp/clock", lambda m: got_clock.append(
        (m.clock.sec, m.clock.nanosec)), qos)
    replay = start_process([TRIBOSIM, "bag", "replay", str(bag_dir), "--rate", "2",
                            "--topics", "/rp/clock", "/rp/bearing_kinematics",
                            "--wait-subscribers", "1"])
    assert spin(ros_node, lambda: len(got_kin) >= steps and len(got_clock) >= steps, 60), \
        (len(got_kin), len(got_clock), replay.stderr_lines[-5:])
    assert got_kin == recorded_kin and got_clock == recorded_clock
    line = replay.wait_for("REPLAYED", timeout=30)
    wall, span = (float(x) for x in
                  (line.split(" in ")[1].split(" s")[0], line.split("span ")[1].split(" s")[0]))
    assert wall >= 0.9 * span / 2.0          # paced at rate 2 on the recorded receive times


def expected_ydot_max(steps: int, moving_from: int) -> tuple[float, float]:
    """max over steps >= moving_from of max_b |ydot_b| and |zdot_b| of the run peer, m/s."""
    ydot = max(max(abs(1e-4 * math.cos(0.1 * i)), abs(2e-4 * math.cos(0.1 * i)))
               for i in range(moving_from, steps))
    zdot = max(abs(2e-4 * math.sin(0.1 * i)) for i in range(moving_from, steps))
    return ydot, zdot


def test_verify_passes_against_the_same_model_and_fails_at_the_step_it_differs(
        tmp_path, start_process, python_peer):
    steps, moving_from, c0, c1 = 200, 120, 500.0, 800.0
    bag_dir, rec, _ = record(tmp_path, start_process, python_peer, "/vf", steps, damping=c0,
                             extra_run_args=["--moving-from", str(moving_from)])
    assert rec.stop() == 0
    # "same": the very node the run was recorded against; "changed": damping c1
    python_peer("fake_bearing_peer.py", "/vf/changed", str(K), str(c1)).wait_ready()

    # both verifications at once (each spends most of its time discovering the service)
    # the damping coefficient itself is reported in every response; leave it out of the
    # second to see where the *forces* start to differ: when the shaft starts moving
    same, diff = tribosim_parallel(
        ["verify", str(bag_dir), "--json", str(tmp_path / "s.json")],     # the recorded service
        ["verify", str(bag_dir), "--service", "/vf/changed", "--ignore", "forces.damping",
         "--json", str(tmp_path / "d.json")])
    assert same.returncode == 0, same.stdout + same.stderr
    assert "PASS" in same.stdout
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["passed"] and s["n_compared"] == steps
    assert all(f["max_abs"] == 0.0 for f in s["fields"].values())

    assert diff.returncode == 1, diff.stdout + diff.stderr
    assert f"first step exceeding the tolerance: {moving_from}" in diff.stdout
    d = json.loads((tmp_path / "d.json").read_text())
    assert d["first_exceed_step"] == moving_from and not d["passed"]
    ymax, zmax = expected_ydot_max(steps, moving_from)
    fy, fz = d["fields"]["forces.force_y"], d["fields"]["forces.force_z"]
    assert math.isclose(fy["max_abs"], (c1 - c0) * ymax, rel_tol=1e-9)
    assert math.isclose(fz["max_abs"], (c1 - c0) * zmax, rel_tol=1e-9)
    assert fy["first_exceed_step"] == moving_from and fy["n_exceed"] == steps - moving_from
    assert d["fields"]["forces.stiffness"]["max_abs"] == 0.0
    assert "forces.damping" not in d["fields"]


def _bearing_node(service: str) -> str:
    """Node name of the bearing service serving ``service`` (two may run at once, each
    with its own status topic)."""
    return "bearing" + service.replace("/", "_")


def _bearing_status(service: str) -> str:
    from tribo_common.ros.status import status_topic

    return status_topic("", _bearing_node(service))


def _bearing_service_argv(params: Path, service: str, *extra: str) -> list[str]:
    return [str(BIN / "bearing_service"), "--ros-args", "--params-file", str(params),
            "-p", f"service_name:={service}", "-r", f"__node:={_bearing_node(service)}", *extra]


def _start_bearing_service(start_process, params: Path, service: str, *extra: str):
    """A bearing service serving ``service``, once it is ready (its latched status)."""
    proc = start_process(_bearing_service_argv(params, service, *extra),
                         status_topic=_bearing_status(service))
    proc.wait_ready(timeout=120)
    return proc


def test_verify_against_the_real_bearing_service_and_a_changed_viscosity(
        tmp_path, start_process, python_peer):
    """The real model: the same node passes; eta_0 0.08 -> 0.10 Pa s fails exactly from the
    first step with a turning shaft (no entrainment, no film, no viscosity effect before)."""
    from tribo_common.ros.params import params_document

    from tribosim.config import load_yaml

    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump(params_document(load_yaml()), sort_keys=False))
    steps, speed_from = 80, 30
    bag_dir, rec, _ = record(
        tmp_path, start_process, python_peer, "/rb", steps, service="/rb/bearing",
        extra_run_args=["--speed-from", str(speed_from)],
        bearing_argv=_bearing_service_argv(params, "/rb/bearing"))
    assert rec.stop() == 0
    _start_bearing_service(start_process, params, "/rb/visc", "-p", "lubricant.dynamic_viscosity:=0.1")
    same, diff = tribosim_parallel(
        ["verify", str(bag_dir), "--service", "/rb/bearing"],
        ["verify", str(bag_dir), "--service", "/rb/visc", "--json", str(tmp_path / "v.json")])
    assert same.returncode == 0, same.stdout + same.stderr
    assert diff.returncode == 1, diff.stdout + diff.stderr
    d = json.loads((tmp_path / "v.json").read_text())
    assert d["first_exceed_step"] == speed_from
    assert d["fields"]["forces.min_film_thickness"]["first_exceed_step"] == speed_from
    # thicker oil, thicker film (Dowson-Toyoda: h ~ eta^0.69)
    assert d["fields"]["forces.min_film_thickness"]["max_rel"] > 0.1


def test_verify_a_bag_of_the_nested_roller_layout_against_todays_service(tmp_path, start_process):
    """A bag recorded before the roller table (one RollerStates per bearing; commit
    251b2a8, tests/data/bags/nested_rollers) verifies against today's bearing service:
    its requests are copied into today's type, and every field, the per-roller rows
    included, compares by name (ros_protocol.md 14.13). The service runs the bag's own
    configuration (its config.yaml attachment): the preset's calibrated values have moved
    since the recording, the physics has not."""
    from tribo_common.ros.params import params_document

    from tribosim.bag.reader import Bag

    bag = Path(__file__).resolve().parents[1] / "data" / "bags" / "nested_rollers"
    recorded = yaml.safe_load(Bag(bag).summary().attachment_text("config.yaml"))
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump(params_document(recorded), sort_keys=False))
    _start_bearing_service(start_process, params, "/nested/bearing")
    (out,) = tribosim_parallel(["verify", str(bag), "--service", "/nested/bearing",
                                "--json", str(tmp_path / "n.json")])
    assert out.returncode == 0, out.stdout + out.stderr
    d = json.loads((tmp_path / "n.json").read_text())
    assert d["n_compared"] == 3
    for row in ("bearing_index", "angle", "contact_force", "film_thickness", "deformation",
                "contact_stiffness", "film_stiffness", "lambda_ratio"):
        assert d["fields"][f"forces.rollers.{row}"]["n_exceed"] == 0, row


# -- against the full ROS co-simulation (the lead's launcher) -----------------------------
def test_the_launcher_offers_the_ros_transport():
    """A broken launcher fails here (and in the tests below), it is never a skip."""
    assert (BIN / "bearing_service").is_file(), f"{BIN / 'bearing_service'} not installed"
    out = subprocess.run([TRIBOSIM, "run", "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    assert "--transport" in out.stdout and "ros" in out.stdout, out.stdout


DURATION = 2.0e-3            # s: 400 steps of the preset's 5 us


@pytest.fixture(scope="module")
def ros_run(lockstep_run):
    """A short full ROS co-simulation of the preset, recorded by the launcher: the
    session's ``tribosim run --transport ros --duration 0.002 --exchange-every 1``
    (tests/ros/shared_runs.py, shared with test_cosim_ros.py); its run folder and bag."""
    assert lockstep_run.cfg.simulation.duration == DURATION
    assert lockstep_run.cfg.simulation.exchange_every == 1           # lockstep
    return lockstep_run.run_dir, lockstep_run.bag_dir


def test_export_of_a_ros_run_matches_the_in_process_result(ros_run, tmp_path):
    """What crosses the wire unchanged -- the bearing model's tangent matrices and film
    diagnostics per step, the excitation per step -- exported from the bag equals the
    in-process (embedded) co-simulation of the same configuration bit for bit."""
    import numpy as np

    from tribosim.cosim_result import CoSimResult

    run_dir, bag_dir = ros_run
    static = int(CoSimResult.from_npz(run_dir / "result.npz").metadata["static_evaluations"])
    work = tmp_path
    info = json.loads(tribosim("info", str(bag_dir), "--json").stdout)
    assert info["complete"] and info["metadata_mismatches"] == []
    res = subprocess.run([TRIBOSIM, "run", "--transport", "embedded", "--name", "inproc",
                          "--duration", str(DURATION), "--exchange-every", "1",
                          "--out", str(work / "out")], cwd=work,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    ref = CoSimResult.from_npz(work / "out" / "inproc" / "result.npz")

    def export(topic, *fields):
        f = work / (topic.strip("/").replace("/", "_") + ".csv")
        out = tribosim("export", str(bag_dir), "--topic", topic, "--fields", *fields, "--csv", str(f))
        assert out.returncode == 0, out.stderr
        with open(f, newline="") as fh:
            rows = list(csv.DictReader(fh))
        return rows

    rows = export("/compute_bearing_forces/_service_event", "request.kinematics.step",
                  "response.forces.stiffness", "response.forces.damping",
                  "response.forces.min_film_thickness", "response.forces.max_contact_force")
    steps = np.array([int(r["request.kinematics.step"]) for r in rows])
    # first the static solve's requests to the served bearing (step 0), then every step
    assert static >= 2 and list(steps[:static]) == [0] * static
    rows, steps = rows[static:], steps[static:]
    assert list(steps) == list(range(ref.step.size))          # every step, 0..n, once
    nb = ref.n_bearings
    for name, ref_arr, unit in (("stiffness", ref.stiffness, "N/m"), ("damping", ref.damping, "N s/m")):
        got = np.array([[[[float(r[f"response.forces.{name}[{b},{i}{j}] ({unit})"])
                           for j in "yz"] for i in "yz"] for b in range(nb)] for r in rows])
        np.testing.assert_array_equal(got, ref_arr[steps])
    for name, ref_arr, unit in (("min_film_thickness", ref.min_film_thickness, "m"),
                                ("max_contact_force", ref.max_contact_force, "N")):
        got = np.array([[float(r[f"response.forces.{name}[{b}] ({unit})"]) for b in range(nb)]
                        for r in rows])
        np.testing.assert_array_equal(got, ref_arr[steps])
    exc = export("/excitation_state", "step", "force_y", "force_z", "torque_x")
    s = np.array([int(r["step"]) for r in exc])
    for col, ref_arr in (("force_y (N)", ref.force_y), ("force_z (N)", ref.force_z),
                         ("torque_x (N m)", ref.torque_x)):
        np.testing.assert_array_equal(np.array([float(r[col]) for r in exc]), ref_arr[s])


def _damaged_copy(bag_dir: Path, into: Path, keep: int | None = None) -> Path:
    """A copy of the bag with its .mcap cut to ``keep`` bytes (default: half its size)."""
    import shutil

    shutil.copytree(bag_dir, into)
    (mcap,) = into.glob("*.mcap")
    os.truncate(mcap, keep if keep is not None else mcap.stat().st_size // 2)
    return into


def test_verify_a_ros_run_against_the_same_model_and_a_changed_viscosity(ros_run, start_process, tmp_path):
    """The same model passes, a changed viscosity fails from step 0; a copy of the bag cut
    to half its size, and a 1,000-byte stub of it, are INCOMPLETE against the same model
    (exit 3), stating how many of the run's exchanges could be compared."""
    from tribosim.cosim_result import CoSimResult

    run_dir, bag_dir = ros_run
    params = run_dir / "params.yaml"                        # what the run's nodes were given
    assert params.is_file()
    half = _damaged_copy(bag_dir, tmp_path / "half")
    stub = _damaged_copy(bag_dir, tmp_path / "stub", keep=1000)
    _start_bearing_service(start_process, params, "/full/same")
    _start_bearing_service(start_process, params, "/full/visc", "-p", "lubricant.dynamic_viscosity:=0.1")
    same, diff, cut, tiny = tribosim_parallel(
        ["verify", str(bag_dir), "--service", "/full/same"],
        ["verify", str(bag_dir), "--service", "/full/visc", "--json", str(tmp_path / "v.json")],
        ["verify", str(half), "--service", "/full/same", "--json", str(tmp_path / "h.json")],
        ["verify", str(stub), "--service", "/full/same"])
    # the run's exchanges: steps 0..400 (lockstep), and the static solve's requests at
    # step 0 (what the master reports)
    static = int(CoSimResult.from_npz(run_dir / "result.npz").metadata["static_evaluations"])
    n_run = round(DURATION / 5e-6) + 1 + static
    assert same.returncode == 0, same.stdout + same.stderr
    assert f"PASS: {n_run} of the {n_run} exchanges the run made compared" in same.stdout
    assert diff.returncode == 1, diff.stdout + diff.stderr
    d = json.loads((tmp_path / "v.json").read_text())
    # the preset turns the shaft from step 0: the film (and so everything) differs at once
    assert d["first_exceed_step"] == 0 and d["n_compared"] == d["n_recorded"] == n_run
    assert d["fields"]["forces.min_film_thickness"]["n_exceed"] == d["n_compared"]
    assert cut.returncode == 3, cut.stdout + cut.stderr
    h = json.loads((tmp_path / "h.json").read_text())
    assert h["verdict"] == "INCOMPLETE" and h["n_run"] == n_run and 0 < h["n_compared"] < n_run
    assert h["fields"] and all(f["n_exceed"] == 0 for f in h["fields"].values())
    assert f"of the {n_run} exchanges the run made compared" in cut.stdout
    assert f"cannot be read past byte {h['read_to']} of " in cut.stdout and "PASS" not in cut.stdout
    assert tiny.returncode == 3, tiny.stdout + tiny.stderr
    assert f"0 of the {n_run} exchanges the run made compared" in tiny.stdout
    assert "damaged" in tiny.stdout and "introspection" not in tiny.stdout + tiny.stderr


def test_verify_without_a_service_exits_2(tmp_path):
    from rclpy.serialization import serialize_message
    from tribo_interfaces.srv import ComputeBearingForces

    from tribosim.bag import BagWriter
    w = BagWriter(tmp_path / "lonely")
    w.add_topic("/nobody/_service_event", EVENT_TYPE)
    for kind in (1, 2):
        ev = ComputeBearingForces.Event()
        ev.info.event_type, ev.info.sequence_number = kind, 1
        if kind == 1:
            ev.request = [ComputeBearingForces.Request()]
        else:
            ev.response = [ComputeBearingForces.Response()]
        w.write("/nobody/_service_event", serialize_message(ev), time.time_ns())
    w.close()
    out = tribosim("verify", str(tmp_path / "lonely"), "--timeout", "1")
    assert out.returncode == 2 and "'/nobody': not available within 1.0 s" in out.stderr
