"""Republishing a recording onto ROS 2 (``tribosim bag replay``).

Every selected topic is published with the type and QoS recorded for it (the first
offered profile; keep-last depth at least 1000), the recorded CDR bytes as they are
(no re-serialisation), in file order -- receive order, which preserves each topic's
order -- paced by the recorded receive times divided by ``rate`` (``rate <= 0``: as
fast as possible). The recorded clock (every ``rosgraph_msgs/msg/Clock`` topic) is
always replayed with the selected topics, unless ``clock=False``, so nodes with
``use_sim_time`` follow the recorded simulated time; a bag without a clock gets a
``/clock`` synthesised from the messages' simulated times (each time it advances).

Subscribers that must see the first message should exist before the replay starts:
``wait_subscribers=N`` waits (bounded) until each publisher has N matched subscribers.
At the end the replay waits until reliable subscribers acknowledged everything.
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from typing import Iterable, TextIO

import rclpy
from rclpy.context import Context
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock

from .qos import qos_from_dict
from .reader import Bag
from .schema import type_hash
from .typesupport import message_class


@dataclass
class ReplayResult:
    """What a replay published.

    Attributes
    ----------
    count : int
        Messages published (synthesised /clock included).
    per_topic : dict
        Topic -> messages published.
    wall_s : float
        Duration of the publishing loop, s.
    recorded_s : float
        Receive-time span of the replayed messages, s.
    """

    count: int = 0
    per_topic: dict[str, int] = field(default_factory=dict)
    wall_s: float = 0.0
    recorded_s: float = 0.0


def check_recorded_layout(channel) -> None:
    """Refuse a channel recorded with another layout of its type than the installed one
    (their RIHS01 type hashes differ, e.g. a bag of the per-roller states as one
    message per bearing, ros_protocol.md 14.13): replay republishes the recorded bytes
    under the installed type, which its readers would misread. A channel without a
    recorded hash is not checked.

    Raises
    ------
    ValueError
        Names the topic, the type and both hashes.
    """
    recorded = channel.type_hash
    if not recorded:
        return
    installed = type_hash(channel.type_name)
    if recorded != installed:
        raise ValueError(
            f"{channel.topic}: recorded as {channel.type_name} of type hash {recorded}, the "
            f"installed interface's is {installed} (the interface changed since the bag was "
            "recorded): replay republishes the recorded bytes, which readers of today's "
            "type cannot decode. `tribosim bag export` and `bag plot` read the bag with its "
            "own schema; `bag verify` re-sends its requests to today's node; or leave the "
            "topic out with --topics")


def replay(bag_path, rate: float = 1.0, topics: Iterable[str] | None = None,
           wait_subscribers: int = 0, wait_timeout: float = 30.0, clock: bool = True,
           out: TextIO = sys.stdout) -> ReplayResult:
    """Replay a bag (see the module docstring). Creates and shuts down its own context.

    Raises
    ------
    ValueError
        Unknown topic, bad rate, or subscribers not matched within ``wait_timeout``.
    """
    if rate != rate or rate == float("inf"):
        raise ValueError(f"--rate {rate!r}: expected a finite number (<= 0: as fast as possible)")
    bag = Bag(bag_path)
    bag.read_all_records()
    recorded = {c.topic: c for c in bag.channels.values()}
    selected = list(topics) if topics else sorted(recorded)
    for t in selected:
        if t not in recorded:
            raise ValueError(f"--topics {t!r}: not in the bag; topics are {sorted(recorded)}")
        check_recorded_layout(recorded[t])
    clock_topics = [t for t, c in recorded.items() if c.type_name == "rosgraph_msgs/msg/Clock"]
    if clock:
        selected += [t for t in clock_topics if t not in selected]
    else:
        selected = [t for t in selected if t not in clock_topics]
    synth_clock = clock and not clock_topics

    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node("tribosim_replay", context=context)
    result = ReplayResult()
    try:
        pubs = {}
        for t in selected:
            ch = recorded[t]
            offered = ch.offered_qos_profiles
            qos = qos_from_dict(offered[0] if offered else {})
            pubs[t] = node.create_publisher(message_class(ch.type_name), t, qos)
        if synth_clock:
            pubs["/clock"] = node.create_publisher(Clock, "/clock", qos_from_dict({}, 100))
        if wait_subscribers > 0:
            deadline = time.monotonic() + wait_timeout
            for t, pub in pubs.items():
                if synth_clock and t == "/clock":
                    continue
                while pub.get_subscription_count() < wait_subscribers:
                    if time.monotonic() > deadline:
                        raise ValueError(f"replay: {t} has {pub.get_subscription_count()} subscribers, "
                                         f"not {wait_subscribers}, after {wait_timeout} s")
                    time.sleep(0.01)
        print(f"REPLAYING {bag.status.messages} recorded messages of {len(selected)} topics "
              f"at rate {rate:g}", file=out, flush=True)
        t_wall0 = time.monotonic()
        first_log = last_log = None
        last_sim = None
        for m in bag.messages(selected, decode=synth_clock):
            if first_log is None:
                first_log = m.log_time
            last_log = m.log_time
            if rate > 0:
                due = t_wall0 + (m.log_time - first_log) * 1e-9 / rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            if synth_clock:
                s = m.sim_time
                if s is not None and (last_sim is None or s > last_sim):
                    c = Clock()
                    ns = int(round(s * 1e9))
                    c.clock.sec, c.clock.nanosec = divmod(ns, 1_000_000_000)
                    pubs["/clock"].publish(c)
                    result.per_topic["/clock"] = result.per_topic.get("/clock", 0) + 1
                    result.count += 1
                    last_sim = s
            pubs[m.topic].publish(m.data)
            result.per_topic[m.topic] = result.per_topic.get(m.topic, 0) + 1
            result.count += 1
        for pub in pubs.values():
            pub.wait_for_all_acked(Duration(seconds=10.0))
        result.wall_s = time.monotonic() - t_wall0
        result.recorded_s = ((last_log - first_log) * 1e-9) if first_log is not None else 0.0
        print(f"REPLAYED {result.count} messages in {result.wall_s:.3f} s (recorded span "
              f"{result.recorded_s:.3f} s)", file=out, flush=True)
        return result
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)
