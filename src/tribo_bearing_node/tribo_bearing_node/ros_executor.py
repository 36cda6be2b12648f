"""Spinning a node the way that works on these machines.

``rclpy.experimental.EventsExecutor`` gives the lowest latency (about 190 us per
service round trip between processes), but its blocking ``spin()`` never
dispatched incoming service requests here (measured: the client's calls all
timed out), and spinning it from a background thread hangs (ROS_WHEELS.md).
``spin_once`` from the owning thread works, so nodes spin with a loop of it until
the context shuts down (SIGINT/SIGTERM via rclpy's signal handlers).
"""
from __future__ import annotations

import sys

import rclpy


def make_executor(context=None):
    """An EventsExecutor for ``context`` (default context if None)."""
    from rclpy.experimental import EventsExecutor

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


def run_node(factory, name: str, args=None) -> int:
    """``main()`` of a serving node: init, build, print READY, spin, shut down.

    A configuration error (ValueError/KeyError from the parameter models) is
    printed naming the node and returns exit code 2.
    """
    from rclpy.executors import ExternalShutdownException

    rclpy.init(args=args)
    try:
        node = factory()
    except (ValueError, KeyError) as exc:
        print(f"{name}: configuration error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    print("READY", flush=True)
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
