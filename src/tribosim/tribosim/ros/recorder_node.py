"""The ``recorder`` node: records every topic of a run into an MCAP bag.

Usage::

    recorder --bag bags/RUN --config RUN_CONFIG.yaml [--topic NAME:TYPE ...]
             [--optional-topic NAME:TYPE ...] [--meta KEY=VALUE ...] [--ros-args ...]

It subscribes with raw (serialised) subscriptions -- the recorder never deserialises
-- to each topic (default: the run's topics, :data:`DEFAULT_TOPICS`, service event
topic included) and writes ``bags/RUN/`` in the rosbag2 layout through
:class:`tribosim.bag.writer.BagWriter`: ``metadata.yaml`` plus ``RUN_0.mcap`` with
``ros2msg`` schemas, ``cdr`` messages, channel metadata ``offered_qos_profiles`` and
``topic_type_hash``, chunked (128 KiB, zstd, and at most 1 s old) so that a killed
recorder leaves a file readable up to its last complete chunk.

Times: ``log_time`` is the receive time (system clock, ns since the Unix epoch);
``publish_time`` is the same value. (rosbag2 Jazzy puts the DDS source timestamp
there, but rclpy's EventsExecutor cannot hand raw messages over with their message
info; putting the simulated header stamp there instead would mix two epochs in one
field.) The simulated time is in every message (``header.stamp``, ``/clock``) and is
what :mod:`tribosim.bag.reader` reports as ``sim_time``.

Configuration: the file given with ``--config`` (the YAML of the shared configuration
and the run parameters) is stored verbatim as the attachment ``config.yaml``
(media type ``application/yaml``), and a metadata record ``tribosim.run`` holds the
``--meta`` pairs, the config path and the topics; both are written at start, outside
any chunk, so an interrupted bag still has them.

Readiness handshake: QoS of the subscriptions is reliable, volatile, keep-last
``--depth`` (1000), adapted the way rosbag2 does it once publishers are seen (best
effort if any publisher is best effort; transient local if all are). When every topic
of the required list (``--topic``; not ``--optional-topic``) has
``subscription.get_publisher_count() >= 1``, the recorder publishes ``"ready"`` on
its ``~/status`` like every node of a run (:mod:`tribo_common.ros.status`:
``std_msgs/msg/String``, reliable, transient local, depth 1: latched, so a master that
subscribes later still gets it); node ``recorder``, so :data:`STATUS_TOPIC` in the
root namespace, ``<namespace>/recorder/status`` in a run's. The master waits for it
(:func:`wait_until_recorder_ready`) before step 0. The status goes ``waiting`` ->
``ready`` -> ``stopping`` -> ``closed``. The ``READY`` line it also prints on stdout is
for people reading the log; nothing depends on it. While waiting, the log names the
required topics that still have no publisher (after 10 s, then every 30 s), so a peer
that never offers one (a bearing service with its introspection off) is named.
"ready" means the recorder's readers have matched; a publisher's own side of the match
can lag by a few milliseconds, so a master should also wait until each of its
publishers has ``get_subscription_count() >= 1`` before publishing step 0.

Stopping: SIGINT or SIGTERM, or a ``std_msgs/msg/String`` on :data:`STOP_TOPIC`
(reliable, transient local: only latched publishers match) whose data is ``"*"`` or the
bag directory's name (so a stale latched stop of another run does not stop this one),
optionally followed by a newline and the cause of the stop (the launcher sends it when
a node failed or the run was interrupted: the bag's outcome then names it).
The recorder then keeps receiving until no message has arrived for ``--drain`` s
(default 0.3 s; at most 5 s), so the messages still in flight when the run ended are
kept, closes the bag (summary, footer, ``metadata.yaml``), prints
``CLOSED <mcap path> <message count>`` and exits 0. A second SIGINT closes at once.
"""
from __future__ import annotations

import argparse
import functools
import os
import signal
import socket
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import yaml
from tribo_common.fast_exit import console_entry
from tribo_common.kernel_start import STATE_PREFIX
from tribo_common.ros import READY_LINE
from tribosim.bag.qos import adapted_request, qos_to_dict
from tribosim.bag.schema import normalize_type_name
from tribosim.bag.typesupport import message_class
from tribosim.bag.writer import OUTCOME_METADATA, BagWriter

# Function-level imports: the launcher and ``tribosim bag`` import this module for its
# names (topics, attachment, records) without ROS, and :func:`main` installs its signal
# handlers before rclpy's import; so rclpy, the message packages and the status topic
# (tribo_common.ros.status) are imported by the functions that use them.

#: (topic, type) recorded by default, and waited for: every topic of a ROS run.
DEFAULT_TOPICS: list[tuple[str, str]] = [
    ("/clock", "rosgraph_msgs/msg/Clock"),
    ("/excitation_state", "tribo_interfaces/msg/ExcitationState"),
    ("/bearing_kinematics", "tribo_interfaces/msg/BearingKinematics"),
    ("/compute_bearing_forces/_service_event", "tribo_interfaces/srv/ComputeBearingForces_Event"),
]
#: The master's ``/roller_states``, published only with ``tribosim run --roller-topic``
#: (the per-roller states are in the service's response events anyway;
#: docs/design/ros_protocol.md 14.13): the launcher then adds it (``--optional-topic``).
ROLLER_STATES_TOPIC: tuple[str, str] = ("/roller_states", "tribo_interfaces/msg/RollerStatesStamped")
#: ROS node name of the recorder (as in :data:`tribosim.launcher.nodes.NODES`).
NODE_NAME = "recorder"
#: Its latched ``~/status`` in the root namespace (``status_topic("", NODE_NAME)``).
STATUS_TOPIC = f"/{NODE_NAME}/status"
STOP_TOPIC = "/recorder/stop"
#: The master's statement of how the run ended (latched std_msgs/String).
OUTCOME_TOPIC = "/run_outcome"
#: Name of the configuration attachment and of the run metadata record in the bag.
CONFIG_ATTACHMENT = "config.yaml"
RUN_METADATA = "tribosim.run"


def latched_qos():
    """Reliable, transient local, depth 1: the QoS of the stop and outcome topics (that of
    ``tribo_common.ros.status.STATUS_QOS`` too)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


@dataclass(frozen=True)
class TopicSpec:
    """A topic to record: name, ``pkg/ns/Name`` type, and whether readiness waits for it."""

    name: str
    type_name: str
    required: bool = True

    @classmethod
    def parse(cls, text: str, required: bool = True) -> TopicSpec:
        """``NAME:TYPE`` -> TopicSpec.

        >>> TopicSpec.parse("/clock:rosgraph_msgs/msg/Clock")
        TopicSpec(name='/clock', type_name='rosgraph_msgs/msg/Clock', required=True)
        """
        name, sep, type_name = text.partition(":")
        if not sep or not name.startswith("/") or not type_name:
            raise ValueError(f"--topic {text!r}: expected NAME:TYPE, e.g. /clock:rosgraph_msgs/msg/Clock")
        return cls(name, normalize_type_name(type_name), required)


def recorder_command(bag: str | os.PathLike, config: str | os.PathLike | None = None,
                     topics: Sequence[tuple[str, str]] | None = None,
                     optional_topics: Sequence[tuple[str, str]] = (),
                     meta: dict[str, str] | None = None) -> list[str]:
    """The argv that starts a recorder (for a launcher: ``subprocess.Popen(argv)``,
    wait for ``ready`` on its status (:func:`wait_until_recorder_ready`,
    ``tribo_common.ros.status.wait_for_state``), SIGINT at the end)."""
    argv = [sys.executable, "-m", "tribosim.ros.recorder_node", "--bag", str(bag)]
    if config is not None:
        argv += ["--config", str(config)]
    for name, typ in topics or []:
        argv += ["--topic", f"{name}:{typ}"]
    for name, typ in optional_topics:
        argv += ["--optional-topic", f"{name}:{typ}"]
    for k, v in (meta or {}).items():
        argv += ["--meta", f"{k}={v}"]
    return argv


def wait_until_recorder_ready(node, executor, timeout: float) -> bool:
    """Spin ``executor`` until a recorder has published ``"ready"`` on STATUS_TOPIC.

    For a node of the caller's before step 0. Returns False after ``timeout`` s.
    """
    from std_msgs.msg import String

    from tribo_common.ros.status import READY, STATUS_QOS

    got = []
    sub = node.create_subscription(String, STATUS_TOPIC, lambda m: got.append(m.data), STATUS_QOS)
    try:
        deadline = time.monotonic() + timeout
        while READY not in got:
            if time.monotonic() > deadline:
                return False
            executor.spin_once(timeout_sec=0.05)
        return True
    finally:
        node.destroy_subscription(sub)


class Recorder:
    """The recording node and its loop (see the module docstring).

    Parameters
    ----------
    bag_dir : path
    topics : list of TopicSpec
    config_path : path, optional
        Stored verbatim as the ``config.yaml`` attachment.
    meta : dict, optional
        Stored in the ``tribosim.run`` metadata record.
    depth : int
        Keep-last depth of the subscriptions.
    chunk_size : int
        bytes; compression : str; max_chunk_age : float, s (see BagWriter).
    drain : float
        Quiet time that ends the drain after a stop request, s.
    """

    DRAIN_MAX = 5.0   # s, longest drain after a stop request
    POLL_PERIOD = 0.1  # s, graph polling (publishers, QoS, readiness)
    WAIT_LOG_FIRST = 10.0    # s of waiting after which the waiting line gives the time
    WAIT_LOG_PERIOD = 30.0   # s between repeated waiting lines for the same topics

    def __init__(self, bag_dir, topics: list[TopicSpec], config_path=None, meta=None, *,
                 depth: int = 1000, chunk_size: int = 128 * 1024, compression: str = "zstd",
                 max_chunk_age: float = 1.0, drain: float = 0.3, overwrite: bool = False,
                 context=None, node_name: str = NODE_NAME, out=sys.stdout):
        import rclpy
        from std_msgs.msg import String

        from tribo_common.ros.status import WAITING, StatusPublisher

        names = [t.name for t in topics]
        if len(set(names)) != len(names):
            raise ValueError(f"topics = {names}: each topic once")
        if not depth >= 1:
            raise ValueError(f"depth = {depth!r}: expected >= 1")
        self.topics = {t.name: t for t in topics}
        self.classes = {t.name: message_class(t.type_name) for t in topics}
        config_text = Path(config_path).read_bytes() if config_path is not None else None
        self.out = out
        self.depth = depth
        self.drain = drain
        self.writer = BagWriter(bag_dir, chunk_size=chunk_size, compression=compression,
                                max_chunk_age=max_chunk_age, overwrite=overwrite,
                                library="tribosim recorder")
        self.bag_name = self.writer.bag_dir.name
        if config_text is not None:
            self.writer.add_attachment(CONFIG_ATTACHMENT, config_text, "application/yaml")
        self.writer.add_metadata(RUN_METADATA, {
            **(meta or {}),
            "config_file": str(config_path) if config_path is not None else "",
            "config_attachment": CONFIG_ATTACHMENT if config_text is not None else "",
            "topics": " ".join(f"{t.name}:{t.type_name}" for t in topics),
            "recorder_start_time_ns": str(time.time_ns()),
            "host": socket.gethostname(),
        })
        self.writer.custom_data = {"tribosim.config_attachment": CONFIG_ATTACHMENT if config_text else "",
                                   **{f"tribosim.{k}": str(v) for k, v in (meta or {}).items()}}
        self.node = rclpy.create_node(node_name, context=context)
        self.node_status = StatusPublisher(self.node)   # latched ~/status, as every node's
        self.node.create_subscription(String, STOP_TOPIC, self._on_stop, latched_qos())
        self.outcome: str | None = None
        self.node.create_subscription(String, OUTCOME_TOPIC, self._on_outcome, latched_qos())
        self.subs: dict[str, object] = {}
        self.sub_qos: dict[str, tuple] = {}
        self.offered: dict[str, dict[str, dict]] = {t.name: {} for t in topics}  # gid -> qos
        for t in topics:
            self._subscribe(t.name, None)
        self.ready = False
        self.t_start = time.monotonic()
        self._next_wait_log = self.t_start
        self._waiting_for: tuple[str, ...] = ()
        self.stop_reason: str | None = None
        self.stop_cause: str | None = None    # sent with a stop message, for the outcome
        self.last_message = time.monotonic()
        self.received = 0
        self._publish_status(WAITING)

    # -- subscriptions ------------------------------------------------------------------
    def _subscribe(self, topic: str, qos) -> None:
        if qos is None:
            qos = adapted_request([], self.depth)
        old = self.subs.pop(topic, None)
        if old is not None:
            self.node.destroy_subscription(old)
        self.subs[topic] = self.node.create_subscription(
            self.classes[topic], topic, functools.partial(self._on_message, topic), qos, raw=True)
        self.sub_qos[topic] = (qos.reliability, qos.durability)

    def _on_message(self, topic: str, data: bytes) -> None:
        now = time.time_ns()
        if topic not in self.writer.topics:
            self._register(topic)
        self.writer.write(topic, data, now, now)
        self.received += 1
        self.last_message = time.monotonic()

    def _register(self, topic: str) -> None:
        self.writer.add_topic(topic, self.topics[topic].type_name,
                              offered_qos_profiles=list(self.offered[topic].values()))

    def _on_stop(self, msg) -> None:
        name, _, cause = msg.data.partition("\n")
        if name in ("*", self.bag_name):
            self.stop_cause = self.stop_cause or cause.strip() or None
            self.request_stop(f"{STOP_TOPIC} message {name!r}")

    def _on_outcome(self, msg) -> None:
        self.outcome = msg.data

    def outcome_record(self) -> dict[str, str]:
        """How the run ended, for the bag: the master's statement, or why there is none,
        with the launcher's cause when it sent one with its stop. A master that the
        launcher stopped (another node failed, a signal to the launcher) states only
        "stopped by SIGINT", the launcher's signal: the cause then replaces that reason.

        ``status`` is ``completed`` or ``aborted``; ``text`` the sentence.
        """
        if self.outcome is None:
            text = (f"aborted: the master stated no outcome (recording stopped by "
                    f"{self.stop_reason or 'shutdown'})")
        else:
            text = self.outcome
        if self.stop_cause and not text.startswith("completed"):
            where, sep, reason = text.partition(": ")
            if sep and where.startswith("aborted at step") and reason.startswith("stopped by SIG"):
                # the launcher's own SIGINT stopped the master: its cause is the reason
                text = f"{where}: {self.stop_cause}"
            else:
                text += f"; the launcher's cause: {self.stop_cause}"
        status = "completed" if text.startswith("completed") else "aborted"
        return {"status": status, "text": text}

    def request_stop(self, reason: str) -> None:
        if self.stop_reason is None:
            self.stop_reason = reason

    def _publish_status(self, text: str) -> None:
        self.node_status.publish(text)

    # -- graph polling ---------------------------------------------------------------------
    def poll_graph(self, readiness: bool = True) -> None:
        """Collect offered QoS, adapt subscription QoS, detect readiness (if asked)."""
        for topic in self.topics:
            infos = self.node.get_publishers_info_by_topic(topic)
            for info in infos:
                gid = ".".join(f"{b:02x}" for b in info.endpoint_gid)
                if gid not in self.offered[topic]:
                    self.offered[topic][gid] = qos_to_dict(info.qos_profile)
            if infos:
                want = adapted_request([qos_to_dict(i.qos_profile) for i in infos], self.depth)
                if (want.reliability, want.durability) != self.sub_qos[topic]:
                    self.node.get_logger().info(
                        f"{topic}: publishers offer {want.reliability.name.lower()}/"
                        f"{want.durability.name.lower()}; re-subscribing to match them")
                    self._subscribe(topic, want)
            if topic in self.writer.topics:
                self.writer.set_offered_qos(topic, list(self.offered[topic].values()))
        if not readiness or self.ready:
            return
        # as subscribed: a remapped name (a run's namespace) is the one the log names
        missing = [self.subs[t].topic_name for t, spec in self.topics.items()
                   if spec.required and self.subs[t].get_publisher_count() < 1]
        if missing:
            self._log_waiting(missing)
        else:
            self.ready = True
            for topic in self.topics:     # channels now carry the publishers' QoS
                if topic not in self.writer.topics and self.offered[topic]:
                    self._register(topic)
            from tribo_common.ros.status import READY
            self._publish_status(READY)
            print(READY_LINE, file=self.out, flush=True)   # for people reading the log

    def _log_waiting(self, missing: list[str]) -> None:
        """Say which required topics still have no publisher: a ``STATE waiting`` line
        (the launcher shows it as this node's progress) and an INFO log line when the
        set changes, and again every WAIT_LOG_PERIOD s with the time waited (a peer
        that never offers one, e.g. a bearing service with its introspection off, is
        named). Waiting is normal while the peers start, so it is no warning: the
        master's start-up time-out is what ends a wait that lasts too long."""
        now = time.monotonic()
        names = tuple(missing)
        if names == self._waiting_for and now < self._next_wait_log:
            return
        self._waiting_for = names
        self._next_wait_log = now + self.WAIT_LOG_PERIOD
        waited = now - self.t_start
        text = (f"for a publisher on {', '.join(missing)}"
                + (f" ({waited:.0f} s so far)" if waited >= self.WAIT_LOG_FIRST else ""))
        print(f"{STATE_PREFIX}waiting: {text}", file=self.out, flush=True)
        self.node.get_logger().info(f"waiting {text}")

    # -- the loop --------------------------------------------------------------------------
    def spin(self) -> None:
        """Record until a stop is requested, then drain. Spins from this thread."""
        from rclpy.experimental import EventsExecutor

        executor = EventsExecutor(context=self.node.context)
        executor.add_node(self.node)
        next_poll = 0.0
        try:
            while self.stop_reason is None and self.node.context.ok():
                # spin_once from the owning thread (the pattern that works with the
                # EventsExecutor here, docs/design/ros_protocol.md 14.9); housekeeping every POLL_PERIOD
                self._spin_once(executor)
                now = time.monotonic()
                if now >= next_poll:
                    self.poll_graph()
                    self.writer.flush_if_due()
                    next_poll = now + self.POLL_PERIOD
            self._publish_status("stopping")
            t_stop = time.monotonic()
            self.last_message = max(self.last_message, t_stop)
            while self.node.context.ok() and not self._force:
                now = time.monotonic()
                if now - self.last_message > self.drain or now - t_stop > self.DRAIN_MAX:
                    break
                self._spin_once(executor)
        finally:
            executor.remove_node(self.node)
            executor.shutdown()

    _force = False

    #: Events dropped because their subscription had been replaced (``_spin_once``).
    stale_events = 0

    def _spin_once(self, executor) -> None:
        """One ``spin_once``; an event still queued for a subscription this recorder has
        replaced (``_subscribe``, to match a publisher's QoS) is dropped: rclpy raises
        InvalidHandle for it ("cannot use Destroyable because destruction was requested",
        ros2/rclpy#1142), and the replacement subscription receives the topic from then
        on. Only replaced subscriptions are destroyed while recording, so nothing else
        raises it."""
        from rclpy._rclpy_pybind11 import InvalidHandle   # rclpy: this module runs without ROS too

        try:
            executor.spin_once(timeout_sec=0.02)
        except InvalidHandle:
            self.stale_events += 1

    def close(self) -> dict:
        """Close the bag (summary, footer, metadata.yaml) and the node."""
        if self.node.context.ok():
            try:
                self.poll_graph(readiness=False)
            except Exception:  # noqa: BLE001 - a graph query during shutdown may fail; QoS stays as last seen
                pass
        for topic in self.topics:     # topics that never got a message still get a channel
            if topic not in self.writer.topics:
                self._register(topic)
        outcome = self.outcome_record()
        self.writer.add_metadata(OUTCOME_METADATA, outcome)
        self.writer.custom_data[f"{OUTCOME_METADATA}.status"] = outcome["status"]
        self.writer.custom_data[OUTCOME_METADATA] = outcome["text"]
        meta = self.writer.close()
        if self.node.context.ok():
            from tribo_common.ros.status import CLOSED
            self._publish_status(CLOSED)
        try:
            self.node.destroy_node()
        except Exception as exc:  # noqa: BLE001 - the bag is closed; a teardown error is only logged
            print(f"recorder: destroy_node: {type(exc).__name__}: {exc}", file=sys.stderr)
        return meta


def exchange_every_of(config_path) -> int:
    """``simulation.exchange_every`` of a run's configuration file (1 when absent):
    the communication step K, stored in the bag's ``tribosim.run`` metadata."""
    raw = yaml.safe_load(Path(config_path).read_text()) or {}
    sim = raw.get("simulation") if isinstance(raw, dict) else None
    return int(sim.get("exchange_every", 1)) if isinstance(sim, dict) else 1


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="recorder", description=(
        "Record the co-simulation's topics (service events included) into a rosbag2-layout "
        "MCAP bag. Publishes ready on its latched ~/status (/recorder/status) when every "
        "required topic has a matched publisher; stops on "
        "SIGINT/SIGTERM or a /recorder/stop message."))
    p.add_argument("--bag", required=True, help="bag directory to create, e.g. bags/run1")
    p.add_argument("--config", help="YAML file of the run's configuration, stored in the bag")
    p.add_argument("--topic", action="append", default=[], metavar="NAME:TYPE",
                   help="topic to record and wait for (repeatable; default: the run's topics)")
    p.add_argument("--optional-topic", action="append", default=[], metavar="NAME:TYPE",
                   help="topic to record without waiting for it (repeatable)")
    p.add_argument("--meta", action="append", default=[], metavar="KEY=VALUE",
                   help="run parameter stored in the bag's tribosim.run metadata (repeatable)")
    p.add_argument("--depth", type=int, default=1000, help="subscription keep-last depth (1000)")
    p.add_argument("--chunk-size", type=int, default=128 * 1024, help="chunk size, bytes (131072)")
    p.add_argument("--compression", choices=["zstd", "lz4", "none"], default="zstd")
    p.add_argument("--max-chunk-age", type=float, default=1.0,
                   help="close a chunk once it is this old, s (1.0)")
    p.add_argument("--drain", type=float, default=0.3,
                   help="after a stop request, keep recording until this long without a message, s (0.3)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing bag directory")
    return p


def main(args: Sequence[str] | None = None) -> int:
    # Our own handlers, installed first (before rclpy's import, ~0.3 s): a signal at any
    # time ends in a closed bag, also one that arrives while the recorder is starting (the
    # bag is then created and closed at once, aborted); rclpy's default handlers would
    # shut the context down at once, Python's would raise KeyboardInterrupt mid-import.
    signals: list[str] = []
    holder: list[Recorder] = []

    def on_signal(signum, _frame):
        signals.append(signal.Signals(signum).name)
        if holder:
            if holder[0].stop_reason is not None:
                holder[0]._force = True
            holder[0].request_stop(signals[-1])

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from rclpy.utilities import remove_ros_args

    argv = list(sys.argv if args is None else ["recorder", *args])
    ns = build_parser().parse_args(remove_ros_args(argv)[1:])   # --ros-args ... go to rclpy
    try:
        topics = [TopicSpec.parse(t) for t in ns.topic] if ns.topic else \
            [TopicSpec(n, t) for n, t in DEFAULT_TOPICS]
        topics += [TopicSpec.parse(t, required=False) for t in ns.optional_topic]
        meta = {}
        for kv in ns.meta:
            k, sep, v = kv.partition("=")
            if not sep or not k:
                raise ValueError(f"--meta {kv!r}: expected KEY=VALUE")
            meta[k] = v
        if ns.config is not None and not Path(ns.config).is_file():
            raise FileNotFoundError(f"--config {ns.config!r}: no such file")
        if ns.config is not None:
            meta.setdefault("exchange_every", str(exchange_every_of(ns.config)))
    except (ValueError, FileNotFoundError) as exc:
        print(f"recorder: error: {exc}", file=sys.stderr)
        return 2

    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    rec = None
    try:
        rec = Recorder(ns.bag, topics, ns.config, meta, depth=ns.depth, chunk_size=ns.chunk_size,
                       compression=ns.compression, max_chunk_age=ns.max_chunk_age,
                       drain=ns.drain, overwrite=ns.overwrite)
        holder.append(rec)
        if signals:
            rec.request_stop(signals[0])
        rec.spin()
    except (FileExistsError, ValueError) as exc:
        print(f"recorder: error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except OSError as exc:
        print(f"recorder: error: cannot write the bag {ns.bag!r}: {exc.strerror or exc}"
              f"{' (' + str(exc.filename) + ')' if exc.filename else ''}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    finally:
        if rec is not None:
            meta_out = rec.close()
            info = meta_out["rosbag2_bagfile_information"]
            print(f"CLOSED {rec.writer.mcap_path} {info['message_count']}", flush=True)
            print(f"recorder: stopped ({rec.stop_reason}); {info['message_count']} messages in "
                  f"{rec.writer.mcap_path}", file=sys.stderr, flush=True)
        rclpy.try_shutdown()
    return 0


#: The console script: :func:`main`, then a fast exit (tribo_common.fast_exit).
console_main = console_entry(main)


if __name__ == "__main__":
    console_main()
