"""The launcher's side of a run whose master runs on another host (``--nodes`` without
``master``): follow the remote master over ROS until it states the run's outcome
(:class:`RemoteMasterFollower`).

ROS side of :mod:`tribosim.launcher.run` (which imports this lazily), so that the launcher
module itself stays free of ROS imports (tests/workspace/test_ros_boundary.py).
"""
from __future__ import annotations

import os
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from tribo_common.ros import FOLLOWER_NODE_PREFIX

from ..processes import EXIT_NODE_EXITED, NodeProcess, exit_text


class RemoteMasterFollower:
    """The launcher's ROS node that follows a remote master (``--nodes`` without
    ``master``), made before the local nodes start: its latched ``run_outcome``
    subscription is then discovered by the master as early as the local bearing is, so
    the master's end-of-run acknowledgement wait covers it even when the run is shorter
    than discovery. Made after them, a short run could end, and the master exit, before
    the subscription matched: the outcome never arrived and the follower waited for
    its time-outs (seen once in the cross-host test, a 400-step run on a loaded machine).
    """

    def __init__(self, namespace: str):
        self.namespace = namespace
        self.context = Context()
        rclpy.init(context=self.context, args=["--ros-args", "-r", f"__ns:={namespace}"])
        self.node = rclpy.create_node(f"{FOLLOWER_NODE_PREFIX}{os.getpid()}", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.outcome: list[str] = []
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.node.create_subscription(String, f"{namespace}/run_outcome",
                                      lambda m: self.outcome.append(m.data), qos)

    def wait(self, procs: list[NodeProcess], timeout: float,
             startup_timeout: float) -> tuple[int, str]:
        """Wait for the remote master to state the run's outcome.

        The master must appear (publish ``<namespace>/clock``) within ``startup_timeout``
        s plus the local nodes' start-up; the run ends when its outcome (latched)
        arrives: 0 when it completed, 1 with the master's reason when it aborted. A
        master that disappears without an outcome fails the run after ``timeout`` s; a
        local node that exits first fails it at once. (rc, message).
        """
        # here: the master's node module installs its start-up signal handlers on import
        # (quiet_start), which the launcher must not get
        from shaft_dynamics_node.ros.shaft_dynamics import EXIT_PEER_ERROR, EXIT_PEER_TIMEOUT

        namespace, node = self.namespace, self.node
        clock = f"{namespace}/clock"
        # local nodes compile and warm up first (the master waits as long for them)
        deadline = time.monotonic() + 2.0 * startup_timeout
        seen_master, gone_since = False, None
        while not self.outcome:
            self.executor.spin_once(timeout_sec=0.1)
            for p in procs:
                if p.returncode is not None:
                    return EXIT_NODE_EXITED, (f"{exit_text(p.name, p.returncode)} before the "
                                              f"remote master ended the run; its last lines:"
                                              f"\n{p.tail(10)}")
            here = node.count_publishers(clock) > 0
            seen_master = seen_master or here
            now = time.monotonic()
            if not seen_master and now > deadline:
                return EXIT_PEER_TIMEOUT, (f"start-up: the remote master (shaft_dynamics in {namespace}) was not "
                           f"discovered within {2.0 * startup_timeout:g} s")
            if seen_master and not here:
                gone_since = gone_since or now
                if now - gone_since > max(timeout, 2.0):
                    return EXIT_PEER_ERROR, (f"the remote master (shaft_dynamics in {namespace}) disappeared "
                               f"without stating the run's outcome")
            else:
                gone_since = None
        text = self.outcome[0]
        return (0, text) if text.startswith("completed") else (1, f"remote master: {text}")

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
