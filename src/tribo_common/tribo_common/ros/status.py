"""Readiness between processes over ROS: every node's latched ``~/status`` topic.
(docs/design/ros_protocol.md 14.3).

Each node of a run publishes its state on ``<namespace>/<node>/status``
(``std_msgs/msg/String``; QoS reliable, transient local, keep last 1: a subscriber
that joins later still gets the current state). States:

- ``"waiting"`` -- up, waiting for its peers (the recorder, until every required
  topic has a publisher);
- ``"ready"`` -- compiled (numba) and warmed up, serving / publishing
  (:func:`tribo_common.ros.executor.run_node` publishes it after building the node;
  the recorder once its subscriptions have matched; a managed (lifecycle) node once
  it is active);
- ``"unconfigured"``, ``"inactive"``, ``"finalized"`` -- the other primary states of
  a managed node (the bearing service: :mod:`tribo_common.ros.lifecycle`);
- ``"running"`` -- the master has taken step 0 (the run is under way);
- ``"stopping"`` -- the node is shutting down;
- ``"closed"`` -- the recorder has closed its bag.

The launcher (``tribosim.launcher.run``), the master, the benchmarks and the tests wait on
these topics (:class:`StatusWatch`, :func:`wait_for_state`); the human-readable stdout
lines (``READY``, ``STEP0``) stay for people reading logs; the one process that reads
one is the launcher, which also takes a master's ``STEP0`` on its host as the step-0 mark
when its watch has not seen ``running`` (``tribosim.launcher.run.note_step0_line``), and starts
the result files at the master's ``RESULTS`` line (``tribosim.launcher.run.RESULTS_LINE``).
"""
from __future__ import annotations

import threading
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

#: Topic of a node's state, relative to the node (``<namespace>/<node>/status``).
STATUS_TOPIC = "~/status"
WAITING = "waiting"
READY = "ready"
RUNNING = "running"
STOPPING = "stopping"
CLOSED = "closed"
UNCONFIGURED = "unconfigured"
INACTIVE = "inactive"
FINALIZED = "finalized"

#: Latched: reliable, transient local, depth 1.
STATUS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)


def status_topic(namespace: str, node: str) -> str:
    """Absolute status topic of ``node`` in ``namespace``.

    >>> status_topic("/tribosim_1", "shaft_dynamics")
    '/tribosim_1/shaft_dynamics/status'
    >>> status_topic("", "bearing_service")
    '/bearing_service/status'
    """
    return f"{namespace.rstrip('/')}/{node}/status"


class StatusPublisher:
    """The latched ``~/status`` publisher of ``node``."""

    def __init__(self, node) -> None:
        self.pub = node.create_publisher(String, STATUS_TOPIC, STATUS_QOS)
        self.state = ""

    def publish(self, state: str) -> None:
        self.state = state
        self.pub.publish(String(data=state))


class StatusWatch:
    """Follows status topics from its own rclpy context and spin thread.

    ``times[topic]`` is the monotonic time (s) at which each watched topic first
    reported ``state``; ``on_state(topic, time)`` is called then (spin thread).
    ``seen[topic][s]`` is the first time of every state ``s`` the topic reported (so
    one watch can also wait for another state, :meth:`wait` with ``state=``). Used by
    the launcher (when did step 0 happen? has the recorder opened its bag?) and the
    tests (wait until a node is ready).
    """

    def __init__(self, topics, state: str, on_state=None, domain_id: int | None = None) -> None:
        self.state = state
        self.on_state = on_state
        self.times: dict[str, float] = {}
        self.seen: dict[str, dict[str, float]] = {t: {} for t in topics}
        self._publishers: dict[str, object] = {}
        self._context = Context()
        rclpy.init(context=self._context, domain_id=domain_id)  # None: ROS_DOMAIN_ID
        self._node = rclpy.create_node("tribosim_status_watch", context=self._context,
                                       start_parameter_services=False)
        for topic in topics:
            self._node.create_subscription(String, topic, self._callback(topic), STATUS_QOS)
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self._node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _callback(self, topic: str):
        def on_status(msg: String) -> None:
            now = time.monotonic()
            self.seen[topic].setdefault(msg.data, now)
            if msg.data == self.state and topic not in self.times:
                self.times[topic] = now
                if self.on_state is not None:
                    self.on_state(topic, now)
        return on_status

    def _spin(self) -> None:
        try:
            while self._context.ok():
                self._executor.spin_once(timeout_sec=0.05)
        except Exception:  # noqa: BLE001 - context shut down under the spin: the watch ends
            pass

    def wait(self, topic: str, timeout: float, alive=None, state: str | None = None) -> bool:
        """True once ``topic`` reported ``state`` (default: the watch's state) -- or,
        with ``state="*"``, any state; False after ``timeout`` s, or as soon as
        ``alive()`` (optional: is the process publishing it still running?) is false."""
        def reached() -> bool:
            seen = self.seen[topic]
            return bool(seen) if state == "*" else (state or self.state) in seen

        deadline = time.monotonic() + timeout
        while not reached():
            if time.monotonic() > deadline or (alive is not None and not alive()):
                return reached()
            time.sleep(0.02)
        return True

    def publish_latched(self, topic: str, text: str) -> None:
        """Publish ``text`` (``std_msgs/String``) on ``topic``, latched (:data:`STATUS_QOS`),
        from the watch's node: the launcher's stop request to the recorder. The
        publisher lives as long as the watch, so a late subscriber still gets it."""
        pub = self._publishers.get(topic)
        if pub is None:
            pub = self._publishers[topic] = self._node.create_publisher(String, topic, STATUS_QOS)
        pub.publish(String(data=text))

    def close(self) -> None:
        rclpy.try_shutdown(context=self._context)
        self._thread.join(timeout=2.0)
        self._executor.shutdown()
        self._node.destroy_node()


def wait_for_state(topic: str, state: str = READY, timeout: float = 60.0, alive=None,
                   domain_id: int | None = None) -> bool:
    """Wait (at most ``timeout`` s) until the latched status ``topic`` reports ``state``.

    ``alive()`` (optional) ends the wait early, with False, once it is false (the
    node's process has exited). A one-shot :class:`StatusWatch`; True if seen.
    """
    watch = StatusWatch([topic], state, domain_id=domain_id)
    try:
        return watch.wait(topic, timeout, alive)
    finally:
        watch.close()
