"""Fixtures for tests that start ROS 2 nodes in separate processes.

Every process started here runs in its own session (process group) and is
stopped at teardown: SIGINT first (the nodes shut down cleanly), SIGKILL for the
group after a grace period. The domain and discovery range are set suite-wide in
tests/conftest.py and inherited by the children.
"""
from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

PEERS = Path(__file__).parent / "peers"


class NodeProcess:
    """A child process whose stdout lines are collected in a queue."""

    def __init__(self, argv: list[str], env: dict | None = None):
        self.argv = argv
        self.proc = subprocess.Popen(
            argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            start_new_session=True, env={**os.environ, **(env or {})})
        self.lines: queue.Queue[str] = queue.Queue()
        self.stderr_lines: list[str] = []
        threading.Thread(target=self._pump, args=(self.proc.stdout, self.lines.put),
                         daemon=True).start()
        threading.Thread(target=self._pump, args=(self.proc.stderr, self.stderr_lines.append),
                         daemon=True).start()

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


@pytest.fixture
def start_process():
    """Factory: ``start_process([exe, args...])`` -> NodeProcess, all stopped at teardown."""
    started: list[NodeProcess] = []

    def _start(argv: list[str], env: dict | None = None) -> NodeProcess:
        p = NodeProcess(argv, env)
        started.append(p)
        return p

    yield _start
    for p in reversed(started):
        p.stop()


@pytest.fixture
def python_peer(start_process):
    """Start a script of tests/ros/peers with this interpreter."""
    def _start(script: str, *args: str) -> NodeProcess:
        return start_process([sys.executable, str(PEERS / script), *args])
    return _start


@pytest.fixture
def ros_node():
    """An rclpy context and node in the test process, torn down afterwards."""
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
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown(context=context)


def spin_until(node, predicate, timeout: float) -> bool:
    """Spin the node's executor until predicate() is true or timeout (s) passes."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        node.executor_for_test.spin_once(timeout_sec=0.05)
    return True


@pytest.fixture
def spin():
    return spin_until
