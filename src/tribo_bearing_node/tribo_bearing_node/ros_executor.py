"""Spinning a node the way that works on these machines.

``rclpy.experimental.EventsExecutor`` gives the lowest latency (about 190 us per
service round trip between processes), but its blocking ``spin()`` never
dispatched incoming service requests here (measured: the client's calls all
timed out), and spinning it from a background thread hangs (ROS_WHEELS.md).
``spin_once`` from the owning thread works, so nodes spin with a loop of it until
the context shuts down (SIGINT/SIGTERM via rclpy's signal handlers).
"""
from __future__ import annotations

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
