"""Fixtures for tests that start ROS 2 nodes in separate processes.

Every process started here runs in its own session (process group) and is
stopped at teardown: SIGINT first (the nodes shut down cleanly), SIGKILL for the
group after a grace period. The domain and discovery range are set suite-wide in
tests/conftest.py and inherited by the children.

Readiness comes over ROS, as between the product's processes: a test waits on the
node's latched ``~/status`` (:meth:`NodeProcess.wait_ready`,
``tribo_common.ros.status``), never on a line the process prints.
"""
from __future__ import annotations

import itertools
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import shared_runs  # noqa: E402  (tests/ros/shared_runs.py: the runs shared by the modules)

PEERS = Path(__file__).parent / "peers"


class NodeProcess:
    """A child process whose stdout lines are collected in a queue."""

    def __init__(self, argv: list[str], env: dict | None = None, status_topic: str | None = None):
        self.argv = argv
        self.status_topic = status_topic     # the node's latched status (wait_ready)
        self.proc = subprocess.Popen(
            argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            start_new_session=True, env={**os.environ, **(env or {})})
        self.lines: queue.Queue[str] = queue.Queue()
        self.stderr_lines: list[str] = []
        self._pumps = [threading.Thread(target=self._pump, args=(self.proc.stdout, self.lines.put),
                                        daemon=True),
                       threading.Thread(target=self._pump,
                                        args=(self.proc.stderr, self.stderr_lines.append),
                                        daemon=True)]
        for t in self._pumps:
            t.start()

    @staticmethod
    def _pump(stream, sink):
        for line in stream:
            sink(line.rstrip("\n"))

    def readline(self, timeout: float) -> str:
        """Next stdout line; fails the test with the stderr tail on timeout or exit."""
        deadline = time.monotonic() + timeout
        while True:
            try:
                return self.lines.get(timeout=0.05)
            except queue.Empty:
                if self.proc.poll() is not None and self.lines.empty():
                    raise AssertionError(
                        f"{self.argv[1:2]} exited with {self.proc.returncode}: "
                        + "\n".join(self.stderr_lines[-20:])) from None
                if time.monotonic() > deadline:
                    raise AssertionError(f"no output from {self.argv} in {timeout} s; stderr: "
                                         + "\n".join(self.stderr_lines[-20:])) from None

    def wait_ready(self, topic: str | None = None, timeout: float = 120.0,
                   state: str | None = None) -> None:
        """Wait until the latched status ``topic`` (default: :attr:`status_topic`) reports
        ``state`` (default ``ready``); fails the test with the process's captured output
        if it exits first or nothing comes within ``timeout`` s (generous: the machine is
        shared, and a node compiles and warms up before it is ready)."""
        from tribo_common.ros.status import READY, wait_for_state

        topic = topic or self.status_topic
        assert topic, f"{self.argv[:2]}: no status topic to wait on"
        state = state or READY
        if wait_for_state(topic, state, timeout, alive=lambda: self.proc.poll() is None):
            return
        if self.proc.poll() is not None:
            for t in self._pumps:       # exited: collect its last lines
                t.join(timeout=2.0)
            why = f"exited with {self.proc.returncode} before {topic} said {state!r}"
        else:
            why = f"{topic} did not say {state!r} within {timeout} s"
        raise AssertionError(f"{self.argv[:2]}: {why}; stdout:\n"
                             + "\n".join(list(self.lines.queue)[-20:]) + "\nstderr:\n"
                             + "\n".join(self.stderr_lines[-20:]))

    def wait_for(self, text: str, timeout: float = 30.0) -> str:
        deadline = time.monotonic() + timeout
        while True:
            line = self.readline(max(0.0, deadline - time.monotonic()))
            if text in line:
                return line

    def stop(self, grace: float = 5.0) -> int | None:
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGINT)
                self.proc.wait(timeout=grace)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)  # whatever is left of the group
        except ProcessLookupError:
            pass
        self.proc.wait(timeout=grace)
        return self.proc.returncode


def _process_starter():
    """The ``start_process`` factory and its teardown (generator: yields the factory)."""
    started: list[NodeProcess] = []

    def _start(argv: list[str], env: dict | None = None,
               status_topic: str | None = None) -> NodeProcess:
        p = NodeProcess(argv, env, status_topic)
        started.append(p)
        return p

    def stop_all() -> None:
        for p in reversed(started):
            p.stop()

    _start.stop_all = stop_all      # ros_node stops them before its participant goes
    yield _start
    stop_all()


@pytest.fixture
def start_process():
    """Factory: ``start_process([exe, args...], status_topic=...)`` -> NodeProcess, all
    stopped at teardown."""
    yield from _process_starter()


@pytest.fixture(scope="module")
def module_start_process():
    """``start_process`` for processes shared by the tests of one module (a node that
    several tests query and none changes), all stopped at the module's end."""
    yield from _process_starter()


@pytest.fixture
def python_peer(start_process):
    """Start a script of tests/ros/peers with this interpreter, its node renamed
    ``<script>_<n>`` (unique in the test, so two peers of one script have two status
    topics); ``wait_ready()`` waits on that node's latched status."""
    from tribo_common.ros.status import status_topic

    count = itertools.count()

    def _start(script: str, *args: str) -> NodeProcess:
        node = f"{Path(script).stem}_{next(count)}"
        return start_process([sys.executable, str(PEERS / script), *args,
                              "--ros-args", "-r", f"__node:={node}"],
                             status_topic=status_topic("", node))
    return _start


#: s without a change of the graph after which the teardown of ``ros_node`` stops
#: waiting for the stopped nodes to leave it (see :func:`ros_node`).
GRAPH_QUIET = 1.0


def _graph(node) -> tuple:
    """The nodes, topics and services ``node`` sees."""
    return (sorted(node.get_node_names_and_namespaces()),
            sorted(n for n, _ in node.get_topic_names_and_types()),
            sorted(n for n, _ in node.get_service_names_and_types()))


def _ros_node(start_process):
    """The ``ros_node`` fixture's node and teardown (generator: yields the node)."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node(f"test_client_{os.getpid()}", context=context)
    from rclpy.executors import SingleThreadedExecutor
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    node.executor_for_test = executor
    yield node
    start_process.stop_all()
    own = (node.get_name(), node.get_namespace())
    deadline = time.monotonic() + 5.0
    seen, since = None, time.monotonic()
    while (any(n != own for n in node.get_node_names_and_namespaces())
           and time.monotonic() < deadline):
        graph = _graph(node)
        if graph != seen:
            seen, since = graph, time.monotonic()
        elif time.monotonic() - since >= GRAPH_QUIET:
            break
        executor.spin_once(timeout_sec=0.05)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=context)


@pytest.fixture
def ros_node(start_process):
    """An rclpy context and node in the test process, torn down afterwards.

    Teardown stops the test's processes first and waits (at most 5 s) until their
    nodes have left this node's graph, then destroys the node (and with it the
    context's participant). Destroying a Fast DDS 2.14 participant while a discovery
    callback of a departing peer is in flight can deadlock: seen once in CI, the test
    process spun forever (GIL held, so no timeout fired) in rmw_destroy_node ->
    DomainParticipant::set_listener against a receive thread's onReaderDiscovery
    waiting for the participant's mutex (eProsima/Fast-DDS#6513 describes the spin).

    A node can stay in the graph after its process ended: the bearing service (a
    lifecycle node) stays listed with its six lifecycle services and its
    ``transition_event`` publisher after a clean stop (exit code 0), as its process
    ends without finalising its rclpy context (tribo_common.fast_exit), and its peers
    drop it only when the participant's lease runs out, 20 s later (measured). Its
    process has ended (``stop_all``) and sends nothing more: once the graph has not
    changed for :data:`GRAPH_QUIET` s, no discovery callback of it is in flight, and
    the wait ends there instead of at the 5 s.
    """
    yield from _ros_node(start_process)


@pytest.fixture(scope="module")
def module_ros_node(module_start_process):
    """``ros_node`` for the tests of one module (with ``module_start_process``: its
    processes are stopped before the node goes)."""
    yield from _ros_node(module_start_process)


def spin_until(node, predicate, timeout: float) -> bool:
    """Spin the node's executor until predicate() is true or timeout (s) passes."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        node.executor_for_test.spin_once(timeout_sec=0.05)
    return True


@pytest.fixture(scope="session")
def spin():
    return spin_until


# -- ROS runs shared between the test modules (tests/ros/shared_runs.py) -----------------
@pytest.fixture(scope="session")
def lockstep_run(tmp_path_factory):
    """``tribosim run --transport ros --duration 0.002 --exchange-every 1``: the preset
    (lubricated, 12,500 rpm, per-roller states every 10 steps) in lockstep, 400 steps,
    recorded to bags/lockstep (test_cosim_ros.py, test_bag_tools.py)."""
    run = shared_runs.launch_once(
        tmp_path_factory, "lockstep", {"lockstep": {"duration": 0.002, "exchange_every": 1}},
        timeout=600)["lockstep"]
    assert run.returncode == 0, run.output[-3000:]
    return run


@pytest.fixture(scope="session")
def model_pair_runs(tmp_path_factory):
    """Two runs started at once in the suite's ROS_DOMAIN_ID: ``dry`` at 6000 rpm and
    ``lubricated`` at 12,500 rpm with ``--roller-topic``, both K = 10, 400 steps, the
    preset with per-roller states every 50 steps (test_run_lifetime.py,
    test_exchange_ros.py). The launchers' exit codes are asserted by the tests."""
    common = {"duration": 0.002, "exchange_every": 10}
    return shared_runs.launch_once(
        tmp_path_factory, "model_pair",
        {"dry": {"model": "dry", "speed_rpm": 6000, **common},
         "lubricated": {"model": "lubricated", "speed_rpm": 12500, "roller_topic": True,
                        **common}},
        simulation={"roller_decimation": 50}, timeout=300)
