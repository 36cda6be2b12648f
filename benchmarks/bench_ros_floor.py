"""What the lockstep protocol itself costs on this machine, with no physics in it.

Two measurements, beside the project's own lockstep (``bench_ros.py``):

1. **One DDS delivery**: a reliable topic ping-pong between two processes
   (``BearingKinematics``, wait sets, no executor), with the CPU time both
   processes spend per round trip (``getrusage`` and ``/proc/<pid>/stat``, all
   threads: Python, rcl, Fast DDS and the kernel on their behalf).
2. **The null lockstep**: the run's four processes exchanging exactly the run's
   messages, per step n -- ``ExcitationState`` n from the excitation process
   (run-ahead window 200 of ``/clock``) to the master and the recorder,
   ``BearingKinematics`` n from the master to the recorder, one
   ``ComputeBearingForces`` call with service introspection ``contents`` (so
   two service events to the recorder), ``/clock`` every 10 steps and, every 10
   steps, a response with the per-roller states and a ``RollerStatesStamped`` -- with the
   project's QoS profiles and real message sizes, but prebuilt messages, no
   physics, no disk, and the leanest rclpy path (wait sets, no executor, no
   futures). Its steps/s is a ceiling for any Python implementation of the
   issue's protocol over rclpy and Fast DDS here; the recorder counts what it
   received, so the ceiling is not bought by losing messages.

    .venv/bin/python benchmarks/bench_ros_floor.py [--steps N] [--pings N]
        [--bearing null|events|node] [--protocol service|topics]

``--protocol topics`` measures what a changed protocol would buy: the bearing
answers over a topic pair (kinematics in, ``BearingForces`` out) instead of the
introspected service.

``bench_ros.py`` runs the null lockstep beside the project's lockstep and prints
the ratio of the two.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 50))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

WINDOW = 200           # excitation run-ahead, steps (the node's default)
CLOCK_DECIMATION = 10  # /clock every 10 steps (the master's default)
ROLLER_DECIMATION = 10  # per-roller states every 10 steps (the preset)
WAIT_NS = 100_000_000  # one wait, ns
TIMEOUT = 10.0  # a peer silent this long stops the benchmark, s
START_TIMEOUT = 120.0  # a role not ready this long after its start (imports on a loaded machine), s


from tribo_common.cpu_time import own_cpu as _self_cpu  # noqa: E402
from tribo_common.cpu_time import process_cpu as _proc_cpu  # noqa: E402


class _Waiter:
    """A reusable rcl wait set over one entity: ``wait()`` blocks until it is ready."""

    def __init__(self, node, kind: str, handle):
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

        counts = {"subscription": (1, 0, 0, 0, 0, 0), "client": (0, 0, 0, 1, 0, 0),
                  "service": (0, 0, 0, 0, 1, 0)}[kind]
        self.ws = _rclpy.WaitSet(*counts, node.context.handle)
        self.add = getattr(self.ws, "add_" + kind)
        self.handle = handle

    def wait(self) -> None:
        self.ws.clear_entities()
        self.add(self.handle)
        self.ws.wait(WAIT_NS)

    def take(self, take, what: str):
        """``take()`` until it returns something, waiting in between; SystemExit after TIMEOUT."""
        deadline = time.monotonic() + TIMEOUT
        while (got := take()) is None:
            if time.monotonic() > deadline:
                raise SystemExit(f"null lockstep: {what} went silent for {TIMEOUT} s")
            self.wait()
        return got


def _die_with_parent() -> None:
    """A role process gets SIGKILL when the benchmark process ends (Linux prctl)."""
    import ctypes
    import signal

    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


#: ROS node name of each role (its readiness is on ``/<name>/status``).
ROLE_NODES = {"bearing": "floor_bearing", "bearing-topics": "floor_bearing",
              "bearing-events": "floor_bearing", "excitation": "floor_excitation",
              "recorder": "floor_recorder", "echo": "floor_echo"}


def _announce_ready(node) -> None:
    """Latch ``ready`` on the role's ``~/status`` (the project's readiness protocol)."""
    from tribo_common.ros.status import READY, StatusPublisher

    node._floor_status = StatusPublisher(node)      # kept alive with the node
    node._floor_status.publish(READY)


def _start(role: str, *extra: str, stdin=None) -> subprocess.Popen:
    """Start a role process and wait for its ``ready`` status (SystemExit if it dies)."""
    from tribo_common.ros.status import status_topic, wait_for_state

    p = subprocess.Popen([sys.executable, __file__, "--role", role, *extra],
                         stdout=subprocess.PIPE, stdin=stdin, text=True)
    if not wait_for_state(status_topic("", ROLE_NODES[role]), timeout=START_TIMEOUT,
                          alive=lambda: p.poll() is None):
        p.kill()
        raise SystemExit(f"{role} process did not become ready (exit code {p.poll()})")
    return p


def _wait_matched(cond, what: str, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not cond():
        if time.monotonic() > deadline:
            raise SystemExit(f"discovery: {what} not matched within {timeout} s")
        time.sleep(0.01)


# -- the roles -------------------------------------------------------------------------
def _sample_messages():
    """Realistic messages of the preset run: request, response, response with the
    per-roller states, the RollerStatesStamped of that response, excitation."""
    import numpy as np
    from tribo_common.ros.excitation_conversions import excitation_to_msg
    from tribo_common.excitation.excitation_model import Excitation
    from tribo_bearing_node.bearing import BearingModel
    from tribo_common.ros.conversions import forces_to_msg, kinematics_to_msg
    from tribo_common.bearing_exchange import BearingKinematicsSample
    from tribo_bearing_node.parameters import BearingParameters
    from shaft_dynamics_node.cosim_driver import build_driver
    from tribo_interfaces.srv import ComputeBearingForces
    from tribosim.config import load_config

    cfg = load_config(ROOT / "config" / "paper.yaml")
    model = BearingModel(BearingParameters.from_config(cfg.raw), model="lubricated")
    omega = np.full(2, 12500 * 2 * np.pi / 60)
    kin = BearingKinematicsSample(7, 7e-6, np.array([1e-6, 2e-6]), np.array([-1e-6, 3e-6]),
                                  np.zeros(2), np.zeros(2), omega, np.zeros(2))
    req = ComputeBearingForces.Request()
    kinematics_to_msg(kin, msg=req.kinematics)
    resp = ComputeBearingForces.Response()
    forces_to_msg(model.compute(kin), msg=resp.forces)
    resp_rollers = ComputeBearingForces.Response()
    with_rollers = model.compute(kin, want_rollers=True)
    forces_to_msg(with_rollers, msg=resp_rollers.forces)
    from tribo_common.ros.conversions import roller_states_message
    rollers = roller_states_message(7, build_driver(cfg.raw, "lubricated").integrator.time_of(7),
                                    with_rollers)
    exc = excitation_to_msg(Excitation.from_config(cfg.raw).sample(7, 7e-6))
    return req, resp, resp_rollers, rollers, exc


def role_bearing() -> None:
    import rclpy
    from tribo_bearing_node.ros.bearing_service import SERVICE_EVENT_QOS
    from tribo_interfaces.srv import ComputeBearingForces
    from rclpy.service_introspection import ServiceIntrospectionState

    _, plain, with_rollers, _, _ = _sample_messages()
    rclpy.init()
    node = rclpy.create_node("floor_bearing")
    srv = node.create_service(ComputeBearingForces, "floor_forces", lambda a, b: b)
    srv.configure_introspection(node.get_clock(), SERVICE_EVENT_QOS, ServiceIntrospectionState.CONTENTS)
    h, waiter, Req = srv.handle, _Waiter(node, "service", srv.handle), ComputeBearingForces.Request
    _announce_ready(node)
    while True:
        waiter.wait()
        while True:
            got = h.service_take_request(Req)
            if got is None or got[1] is None:
                break
            req, header = got
            resp = with_rollers if req.want_rollers else plain
            resp.forces.step = req.kinematics.step
            h.service_send_response(resp, header.request_id)


def role_bearing_topics() -> None:
    """The bearing answer over a topic pair: kinematics in, BearingForces out (no service)."""
    import rclpy
    from shaft_dynamics_node.ros.shaft_dynamics import STEP_QOS
    from tribo_interfaces.msg import BearingForces, BearingKinematics

    _, plain, with_rollers, _, _ = _sample_messages()
    rclpy.init()
    node = rclpy.create_node("floor_bearing")
    pub = node.create_publisher(BearingForces, "floor_forces_topic", STEP_QOS)
    sub = node.create_subscription(BearingKinematics, "floor_kinematics", lambda m: None, STEP_QOS)
    waiter = _Waiter(node, "subscription", sub.handle)
    _announce_ready(node)
    while True:
        waiter.wait()
        while (got := sub.handle.take_message(BearingKinematics, False)) is not None:
            step = int(got[0].step)
            forces = (with_rollers if step % ROLLER_DECIMATION == 0 else plain).forces
            forces.step = step
            pub.publish(forces)


def role_bearing_events() -> None:
    """As role_bearing, dispatched by the EventsExecutor like the project's nodes."""
    import rclpy
    from tribo_bearing_node.ros.bearing_service import SERVICE_EVENT_QOS
    from tribo_common.ros.executor import spin_node
    from tribo_interfaces.srv import ComputeBearingForces
    from rclpy.service_introspection import ServiceIntrospectionState

    _, plain, with_rollers, _, _ = _sample_messages()
    rclpy.init()
    node = rclpy.create_node("floor_bearing")

    def answer(req, _unused):
        resp = with_rollers if req.want_rollers else plain
        resp.forces.step = req.kinematics.step
        return resp

    srv = node.create_service(ComputeBearingForces, "floor_forces", answer)
    srv.configure_introspection(node.get_clock(), SERVICE_EVENT_QOS, ServiceIntrospectionState.CONTENTS)
    _announce_ready(node)
    spin_node(node)


def role_excitation(steps: int) -> None:
    import rclpy
    from excitation_node.ros.excitation import CLOCK_QOS, excitation_qos
    from rosgraph_msgs.msg import Clock
    from tribo_interfaces.msg import ExcitationState

    *_, exc = _sample_messages()
    rclpy.init()
    node = rclpy.create_node("floor_excitation")
    pub = node.create_publisher(ExcitationState, "floor_excitation", excitation_qos(WINDOW))
    sub = node.create_subscription(Clock, "/floor_clock", lambda m: None, CLOCK_QOS)
    waiter = _Waiter(node, "subscription", sub.handle)
    _announce_ready(node)
    _wait_matched(lambda: pub.get_subscription_count() >= 2, "excitation subscribers")
    clock_step, sent = 0, 0
    while sent < steps:
        while sent < steps and sent <= clock_step + WINDOW:
            exc.step = sent
            pub.publish(exc)
            sent += 1
        waiter.wait()
        while (got := sub.handle.take_message(Clock, False)) is not None:
            clock_step = int(round(got[0].clock.nanosec / 1000))  # the master encodes the step in us
    pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
    time.sleep(3600)


def role_recorder() -> None:
    import rclpy
    from excitation_node.ros.excitation import CLOCK_QOS, excitation_qos
    from rosgraph_msgs.msg import Clock
    from shaft_dynamics_node.ros.shaft_dynamics import STEP_QOS
    from tribo_bearing_node.ros.bearing_service import SERVICE_EVENT_QOS
    from tribo_interfaces.msg import BearingForces, BearingKinematics, ExcitationState, RollerStatesStamped
    from tribo_interfaces.srv import ComputeBearingForces
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy

    rclpy.init()
    node = rclpy.create_node("floor_recorder")
    topics = [(BearingKinematics, "floor_kinematics", STEP_QOS),
              (BearingForces, "floor_forces_topic", STEP_QOS),
              (RollerStatesStamped, "floor_roller_states", STEP_QOS),
              (ExcitationState, "floor_excitation", excitation_qos(WINDOW)),
              (Clock, "/floor_clock", CLOCK_QOS),
              (ComputeBearingForces.Event, "floor_forces/_service_event", SERVICE_EVENT_QOS)]
    subs = [node.create_subscription(t, n, lambda m: None, q, raw=True) for t, n, q in topics]
    counts = {n: 0 for _, n, _ in topics}
    ws = _rclpy.WaitSet(len(subs), 0, 0, 0, 0, 0, node.context.handle)
    kept = []  # like a recorder's chunk buffer: the bytes are kept, not parsed
    _announce_ready(node)
    import select  # the parent ends the recorder with a line on its stdin

    while True:
        ws.clear_entities()
        for s in subs:
            ws.add_subscription(s.handle)
        ws.wait(100_000_000)
        for (t, n, _), s in zip(topics, subs):
            while (got := s.handle.take_message(t, True)) is not None:
                counts[n] += 1
                kept.append(got[0])
                if len(kept) > 10000:
                    kept.clear()
        if select.select([sys.stdin], [], [], 0)[0]:
            sys.stdin.readline()
            print(" ".join(f"{n}={c}" for n, c in counts.items()), flush=True)
            return


def role_echo() -> None:
    import rclpy
    from shaft_dynamics_node.ros.shaft_dynamics import STEP_QOS
    from tribo_interfaces.msg import BearingKinematics

    rclpy.init()
    node = rclpy.create_node("floor_echo")
    pub = node.create_publisher(BearingKinematics, "floor_pong", STEP_QOS)
    sub = node.create_subscription(BearingKinematics, "floor_ping", lambda m: None, STEP_QOS)
    waiter = _Waiter(node, "subscription", sub.handle)
    _announce_ready(node)
    while True:
        waiter.wait()
        while (got := sub.handle.take_message(BearingKinematics, False)) is not None:
            pub.publish(got[0])


# -- the measurements --------------------------------------------------------------------
def delivery_cost(n: int) -> tuple[float, float, float]:
    """Topic ping-pong: (round trips/s, CPU per round trip of the pinger, of the echo), s."""
    import rclpy
    from shaft_dynamics_node.ros.shaft_dynamics import STEP_QOS
    from tribo_interfaces.msg import BearingKinematics

    echo = _start("echo")
    try:
        rclpy.init()
        node = rclpy.create_node("floor_pinger")
        pub = node.create_publisher(BearingKinematics, "floor_ping", STEP_QOS)
        sub = node.create_subscription(BearingKinematics, "floor_pong", lambda m: None, STEP_QOS)
        _wait_matched(lambda: pub.get_subscription_count() >= 1 and sub.get_publisher_count() >= 1,
                      "the echo")
        waiter, msg = _Waiter(node, "subscription", sub.handle), BearingKinematics()
        for i in range(n + 500):  # the first 500 (discovery, first deliveries) are not timed
            if i == 500:
                t0, c0, e0 = time.perf_counter(), _self_cpu(), _proc_cpu(echo.pid)
            msg.step = i
            pub.publish(msg)
            while True:
                waiter.wait()
                if sub.handle.take_message(BearingKinematics, False) is not None:
                    break
        wall, cpu, ecpu = time.perf_counter() - t0, _self_cpu() - c0, _proc_cpu(echo.pid) - e0
        node.destroy_node()
        rclpy.shutdown()
    finally:
        echo.kill()
        echo.wait()
    return n / wall, cpu / n, ecpu / n


def _real_bearing_node(tmp: Path) -> subprocess.Popen:
    """The project's ``bearing_service`` node at the preset point, serving ``floor_forces``."""
    from tribosim.config import load_config
    from tribosim.launcher.run import executable, write_run_files

    _, params = write_run_files(load_config(ROOT / "config" / "paper.yaml"), tmp)
    return subprocess.Popen([executable("bearing_service"), "--ros-args", "--params-file", str(params),
                             "-p", "service_name:=floor_forces", "-p", "model:=lubricated"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


BEARINGS = {
    "null": "prebuilt answer, wait-set dispatch",
    "events": "prebuilt answer, dispatched by the EventsExecutor like the project's nodes",
    "node": "the project's bearing_service node (physics, conversions, its executor)",
}


def null_lockstep(steps: int, bearing: str = "null",
                  protocol: str = "service") -> tuple[float, dict[str, int], dict[str, float]]:
    """The run's message set without physics: (steps/s, recorder counts, CPU per step of each process, s).

    ``protocol="topics"``: the bearing answers over a topic pair instead of the
    service (the kinematics topic is the request; ``BearingForces`` comes back on
    its own topic, which the recorder records instead of the service events).
    """
    import rclpy
    from rosgraph_msgs.msg import Clock
    from shaft_dynamics_node.ros.shaft_dynamics import CLOCK_QOS, STEP_QOS
    from excitation_node.ros.excitation import excitation_qos
    from tribo_interfaces.msg import BearingForces, BearingKinematics, ExcitationState, RollerStatesStamped
    from tribo_interfaces.srv import ComputeBearingForces

    req, _, _, rollers, _ = _sample_messages()
    topics = protocol == "topics"
    if topics and bearing != "null":
        raise SystemExit("--protocol topics runs with the null bearing only")
    procs = {"recorder": _start("recorder", stdin=subprocess.PIPE)}
    import tempfile

    tmp = Path(tempfile.mkdtemp(prefix="bench_ros_floor_"))
    procs["bearing"] = (_real_bearing_node(tmp) if bearing == "node" else _start(
        "bearing-topics" if topics else {"null": "bearing", "events": "bearing-events"}[bearing]))
    procs["excitation"] = _start("excitation", "--steps", str(steps))
    try:
        rclpy.init()
        node = rclpy.create_node("floor_master")
        kin_pub = node.create_publisher(BearingKinematics, "floor_kinematics", STEP_QOS)
        clock_pub = node.create_publisher(Clock, "/floor_clock", CLOCK_QOS)
        roller_pub = node.create_publisher(RollerStatesStamped, "floor_roller_states", STEP_QOS)
        exc_sub = node.create_subscription(ExcitationState, "floor_excitation", lambda m: None,
                                           excitation_qos(WINDOW))
        if topics:
            forces_sub = node.create_subscription(BearingForces, "floor_forces_topic", lambda m: None,
                                                  STEP_QOS)
            _wait_matched(lambda: forces_sub.get_publisher_count() >= 1, "the forces publisher")
            _wait_matched(lambda: kin_pub.get_subscription_count() >= 2, "the kinematics subscribers")
            resp_wait = _Waiter(node, "subscription", forces_sub.handle)
        else:
            client = node.create_client(ComputeBearingForces, "floor_forces")
            _wait_matched(client.service_is_ready, "the service")
            resp_wait = _Waiter(node, "client", client.handle)
        _wait_matched(lambda: kin_pub.get_subscription_count() >= 1, "the kinematics subscriber")
        _wait_matched(lambda: roller_pub.get_subscription_count() >= 1, "the roller-state subscriber")
        _wait_matched(lambda: clock_pub.get_subscription_count() >= 2, "the /clock subscribers")
        _wait_matched(lambda: exc_sub.get_publisher_count() >= 1, "the excitation publisher")
        exc_wait = _Waiter(node, "subscription", exc_sub.handle)
        Resp, clock, buffered = ComputeBearingForces.Response, Clock(), set()
        t0 = time.perf_counter()
        cpu0 = {"master": _self_cpu(), **{k: _proc_cpu(p.pid) for k, p in procs.items()}}
        for n in range(steps):
            while n not in buffered:  # the excitation of step n, by index
                got = exc_wait.take(lambda: exc_sub.handle.take_message(ExcitationState, False),
                                    "the excitation process")
                buffered.add(int(got[0].step))
            buffered.discard(n)
            req.kinematics.step = n
            req.want_rollers = n % ROLLER_DECIMATION == 0
            kin_pub.publish(req.kinematics)
            if topics:
                forces = resp_wait.take(lambda: forces_sub.handle.take_message(BearingForces, False),
                                        "the bearing process")[0]
            else:
                client.handle.send_request(req)
                forces = resp_wait.take(lambda: (r if (r := client.handle.take_response(Resp))[0] else None),
                                        "the bearing process")[1].forces
            if forces.step != n:
                raise SystemExit(f"null lockstep: answer for step {forces.step}, expected {n}")
            if req.want_rollers:
                rollers.step = n
                roller_pub.publish(rollers)
            if n % CLOCK_DECIMATION == 0 or n == steps - 1:
                clock.clock.nanosec = (n % 1_000_000) * 1000  # the step, for the excitation window
                clock_pub.publish(clock)
        wall = time.perf_counter() - t0
        cpu1 = {"master": _self_cpu(), **{k: _proc_cpu(p.pid) for k, p in procs.items()}}
        cpu = {k: (cpu1[k] - cpu0[k]) / steps for k in cpu0}
        for pub in (kin_pub, clock_pub, roller_pub):
            pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
        time.sleep(0.5)  # service events and the last excitations reach the recorder
        procs["recorder"].stdin.write("stop\n")
        procs["recorder"].stdin.flush()
        counts = dict(kv.split("=") for kv in procs["recorder"].stdout.readline().split())
        node.destroy_node()
        rclpy.shutdown()
    finally:
        for p in procs.values():
            p.kill()
            p.wait()
    return steps / wall, {k: int(v) for k, v in counts.items()}, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--role", choices=["bearing", "bearing-events", "bearing-topics", "excitation", "recorder", "echo"])
    ap.add_argument("--steps", type=int, default=10000, help="null-lockstep steps")
    ap.add_argument("--pings", type=int, default=10000, help="topic ping-pong round trips")
    ap.add_argument("--protocol", choices=["service", "topics"], default="service",
                    help="the bearing exchange: the issue's service (default) or a topic pair "
                         "(what a protocol change would buy; null bearing only)")
    ap.add_argument("--bearing", choices=list(BEARINGS), default="null",
                    help="what answers the null lockstep's service calls: "
                         + "; ".join(f"{k}: {v}" for k, v in BEARINGS.items()))
    a = ap.parse_args()
    if a.role:
        _die_with_parent()
        roles = {"bearing": role_bearing, "bearing-events": role_bearing_events,
                 "bearing-topics": role_bearing_topics,
                 "recorder": role_recorder, "echo": role_echo,
                 "excitation": lambda: role_excitation(a.steps)}
        roles[a.role]()
        return
    rate, cpu_ping, cpu_echo = delivery_cost(a.pings)
    print(f"topic ping-pong : {rate:8.0f} round trips/s; CPU per round trip {cpu_ping * 1e6:.0f} us "
          f"(pinger) + {cpu_echo * 1e6:.0f} us (echo): {(cpu_ping + cpu_echo) * 5e5:.0f} us per delivery")
    report_null_lockstep(a.steps, a.bearing, a.protocol)


def report_null_lockstep(steps: int, bearing: str = "null", protocol: str = "service") -> float:
    """Run the null lockstep, print its figures (and anything lost), return steps/s."""
    steps_s, counts, cpu = null_lockstep(steps, bearing, protocol)
    expect = {"floor_kinematics": steps, "floor_excitation": steps,
              "floor_roller_states": -(-steps // ROLLER_DECIMATION)}
    if protocol == "topics":
        expect["floor_forces_topic"] = steps
    else:
        expect["floor_forces/_service_event"] = 2 * steps
    counts = {k: v for k, v in counts.items() if v or k in expect}
    lost = {k: v - counts.get(k, 0) for k, v in expect.items() if counts.get(k, 0) != v}
    what = "no physics" if bearing == "null" else f"bearing: {BEARINGS[bearing]}"
    if protocol == "topics":
        what += ", bearing over a topic pair"
    print(f"null lockstep   : {steps_s:8.0f} steps/s ({steps} steps, {what}); CPU of the four "
          f"processes per step {sum(cpu.values()) * 1e6:.0f} us ("
          + ", ".join(f"{k} {v * 1e6:.0f}" for k, v in cpu.items()) + f" us); recorder got {counts}"
          + (f"; MISSING {lost}" if lost else "; nothing lost"))
    return steps_s


if __name__ == "__main__":
    main()
