"""Spinning a node the way that works on these machines, and reporting its failures.

``rclpy.experimental.EventsExecutor`` gives the lowest latency (about 190 us per
service round trip between processes), but its blocking ``spin()`` does not
dispatch incoming service requests (the client's calls time out), and spinning it
from a background thread hangs (docs/design/ros_protocol.md 14.9).
``spin_once`` from the owning thread works, so nodes spin with a loop of it until
the context shuts down (SIGINT/SIGTERM via rclpy's signal handlers).

Failures: an exception inside a callback must never vanish into rclpy's log (where
it ends the node's spinning with a FATAL line and leaves its peers waiting for a
timeout). :class:`FailureReporter` wraps callbacks: the exception is logged
and published on :data:`NODE_ERRORS_TOPIC` (``std_msgs/msg/String``, latched) as
``"<node>: <what> failed: <ExceptionType>: <message>"``; the master subscribes to
it and stops with that text instead of "went silent".
"""
from __future__ import annotations

import functools
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from . import READY_LINE, startup
from .status import READY, StatusPublisher

#: Relative topic name (inside the run's namespace) of the nodes' failure reports.
NODE_ERRORS_TOPIC = "node_errors"


def node_errors_qos():
    """Reliable, transient local, depth 10: a master that matches late still gets them."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def describe_exception(exc: BaseException) -> str:
    """``"Type: message"`` (the type alone when the message is empty).

    >>> describe_exception(ValueError("speed = -1"))
    'ValueError: speed = -1'
    >>> describe_exception(KeyboardInterrupt())
    'KeyboardInterrupt'
    """
    text = str(exc)
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


class FailureReporter:
    """Publishes a node's callback failures on :data:`NODE_ERRORS_TOPIC`.

    ``failures`` lists the texts published so far (the node's own record).
    """

    def __init__(self, node):
        self.node = node
        self._String = String
        self.publisher = node.create_publisher(String, NODE_ERRORS_TOPIC, node_errors_qos())
        self.failures: list[str] = []

    def report(self, what: str, exc: BaseException) -> str:
        """Log and publish ``exc`` raised while doing ``what``; returns the text."""
        return self._publish(f"{self.node.get_name()}: {what} failed: {describe_exception(exc)}")

    def _publish(self, text: str) -> str:
        self.failures.append(text)
        self.node.get_logger().error(text)
        try:
            self.publisher.publish(self._String(data=text))
        except Exception as pub_exc:  # noqa: BLE001 - the context may be going down
            print(f"{text} (not published: {describe_exception(pub_exc)})", file=sys.stderr,
                  flush=True)
        return text

    def report_reason(self, what: str, reason: str) -> str:
        """Log and publish a failure given as text (``"<node>: <what> failed: <reason>"``,
        e.g. a lifecycle transition that did not complete); returns the text."""
        return self._publish(f"{self.node.get_name()}: {what} failed: {reason}")

    def guard(self, what: str, callback):
        """``callback`` wrapped so that an exception is reported instead of raised."""
        @functools.wraps(callback)
        def guarded(*args, **kwargs):
            try:
                return callback(*args, **kwargs)
            except Exception as exc:  # noqa: BLE001 - every failure is reported, none escapes
                self.report(what, exc)
                return None
        return guarded


def make_executor(context=None):
    """An EventsExecutor for ``context`` (default context if None)."""
    return EventsExecutor(context=context)


def spin_node(node, executor=None, period: float = 0.1) -> None:
    """Spin ``node`` with ``spin_once`` until its context is shut down."""
    executor = executor or make_executor(node.context)
    executor.add_node(node)
    try:
        while rclpy.ok(context=node.context):
            executor.spin_once(timeout_sec=period)
    finally:
        executor.shutdown()


def wants_help(args) -> bool:
    """True when the user asked for ``--help``/``-h`` outside ``--ros-args``."""
    argv = list(sys.argv[1:] if args is None else args)
    if "--ros-args" in argv:
        argv = argv[:argv.index("--ros-args")]
    return "-h" in argv or "--help" in argv


def run_node(factory, name: str, args=None, usage: str | None = None) -> int:
    """``main()`` of a serving node: init, build, publish ``ready`` on its latched
    ``~/status`` (:mod:`.status`; also printed as READY), spin, shut down.

    A node that publishes its own status (it has a ``node_status``, e.g. a lifecycle
    node that says ``ready`` once activated) is left to do so.

    ``--help`` prints ``usage`` (default: the factory's module docstring). A
    configuration error (ValueError/KeyError from the parameter models, a
    ``--params-file`` that cannot be read) or an OSError is printed in one line naming
    the node and returns exit code 2; any other exception while building the node
    returns 1 with its type and message. A stop signal before the node spins ends the
    process with one line (:mod:`.startup`, when the node's module called
    ``quiet_start``; else ``KeyboardInterrupt`` is caught here, exit code 130).
    """
    if wants_help(args):
        print(usage or sys.modules[factory.__module__].__doc__ or name)
        return 0
    failed = startup.init_ros(name, args)
    if failed is not None:
        return failed
    try:
        node = factory()
    except KeyboardInterrupt:        # stopped while compiling / warming up: no traceback
        print(f"{name}: stopped during start-up", file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        return 130
    except (ValueError, KeyError, OSError) as exc:
        print(f"{name}: configuration error: {describe_exception(exc) if isinstance(exc, OSError) else exc}",
              file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        return 2
    except Exception as exc:  # noqa: BLE001 - start-up failure: say what, exit non-zero
        print(f"{name}: start-up failed: {describe_exception(exc)}", file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        return 1
    if getattr(node, "node_status", None) is None:
        node.node_status = StatusPublisher(node)     # latched ~/status: what peers wait on
        node.node_status.publish(READY)
        print(READY_LINE, flush=True)        # for people reading the log (the launcher shows it)
    startup.serving()
    try:
        spin_node(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        on_exit = getattr(node, "on_exit", None)
        if on_exit:
            on_exit()
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
