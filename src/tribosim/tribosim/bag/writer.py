"""Writing a rosbag2-layout MCAP bag: ``<bag_dir>/<name>_0.mcap`` plus ``metadata.yaml``.

The file follows the ``ros2`` MCAP profile as rosbag2 (Jazzy) writes it: one schema
per type (encoding ``ros2msg``, the full definition text of :mod:`.schema`), one
channel per topic (message encoding ``cdr``, metadata ``offered_qos_profiles`` and
``topic_type_hash``), messages with ``log_time`` and ``publish_time`` in ns.

Crash tolerance: messages go into chunks of ``chunk_size`` bytes (uncompressed),
compressed (zstd by default) and written straight to the operating system when they
close -- the writer keeps no buffer of its own beyond the open chunk, and a chunk also
closes when it is older than ``max_chunk_age`` seconds. A writer that is killed
therefore loses at most its open chunk; everything before it stays readable by a
streaming reader (:mod:`.reader`). The summary (indexes, statistics), the footer and
``metadata.yaml`` are written by :meth:`BagWriter.close`; their absence is how a reader
tells an interrupted recording from a complete one.

The run's configuration is stored as an attachment and/or a metadata record
(:meth:`BagWriter.add_attachment`, :meth:`BagWriter.add_metadata`), written at once
(outside any chunk), so it survives a crash too.
"""
from __future__ import annotations

import os
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.writer import CompressionType, Writer

from . import qos as qos_yaml
from . import schema as schema_mod

#: File name of the rosbag2 metadata.
METADATA_FILE = "metadata.yaml"
#: Name of the metadata record (and ``custom_data`` key) in which the recorder states
#: how the run ended (``tribosim.bag.summary.BagSummary.outcome`` reads it).
OUTCOME_METADATA = "tribosim.outcome"
#: rosbag2 metadata version written (Jazzy).
METADATA_VERSION = 9
#: Profile, schema and message encodings of ROS 2 MCAP files.
PROFILE, SCHEMA_ENCODING, MESSAGE_ENCODING = "ros2", "ros2msg", "cdr"
LIBRARY = "tribosim.bag.writer"

_COMPRESSION = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                "none": CompressionType.NONE}


class _UnbufferedFile:
    """A write-only file whose every ``write`` reaches the OS at once.

    ``mcap.writer.Writer`` wraps raw files in a ``BufferedWriter``; this is not a
    ``RawIOBase``, so it is used as-is and a closed chunk is never held in a Python buffer.
    """

    def __init__(self, path: Path):
        self._f = open(path, "xb", buffering=0)
        self._pos = 0

    def write(self, data) -> int:
        view = memoryview(data)
        while view:
            n = self._f.write(view)
            view = view[n:]
            self._pos += n
        return len(data)

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        pass

    def fsync(self) -> None:
        os.fsync(self._f.fileno())

    def close(self) -> None:
        self._f.close()


@dataclass
class TopicRecord:
    """One recorded topic: its channel and what ``metadata.yaml`` says about it.

    Attributes
    ----------
    name, type_name : str
        Topic and ``pkg/ns/Name`` type.
    channel_id : int
    type_hash : str
        RIHS01 hash ("" when unknown).
    offered_qos_profiles : list of dict
        QoS of the publishers seen (rosbag2 version-9 mappings).
    message_count : int
    first_log_time, last_log_time : int or None
        ns.
    """

    name: str
    type_name: str
    channel_id: int
    type_hash: str
    offered_qos_profiles: list[dict[str, Any]] = field(default_factory=list)
    message_count: int = 0
    first_log_time: int | None = None
    last_log_time: int | None = None


class BagWriter:
    """Write a rosbag2-layout MCAP bag directory.

    Parameters
    ----------
    bag_dir : path
        Directory to create (``bags/<run>``); the file is ``<run>_0.mcap`` inside it.
    chunk_size : int
        Uncompressed chunk size, bytes, at which a chunk closes (default 128 KiB): the
        most a killed writer can lose.
    compression : {"zstd", "lz4", "none"}
    max_chunk_age : float
        A chunk holding messages closes once it is this old, s (checked on every
        write and by :meth:`flush_if_due`); ``0`` disables.
    overwrite : bool
        Replace an existing non-empty ``bag_dir`` instead of refusing.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp()) / "run1"
    >>> with BagWriter(d) as w:
    ...     w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
    ...     w.write("/clock", bytes([0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0]), log_time=10)
    1
    >>> sorted(p.name for p in d.iterdir())
    ['metadata.yaml', 'run1_0.mcap']
    """

    def __init__(self, bag_dir: str | os.PathLike, *, chunk_size: int = 128 * 1024,
                 compression: str = "zstd", max_chunk_age: float = 1.0,
                 overwrite: bool = False, library: str = LIBRARY):
        if compression not in _COMPRESSION:
            raise ValueError(f"compression = {compression!r}: expected one of {sorted(_COMPRESSION)}")
        if not chunk_size > 0:
            raise ValueError(f"chunk_size = {chunk_size!r}: expected a positive number of bytes")
        if not max_chunk_age >= 0:
            raise ValueError(f"max_chunk_age = {max_chunk_age!r}: expected >= 0 s")
        self.bag_dir = Path(bag_dir)
        if self.bag_dir.exists() and any(self.bag_dir.iterdir()):
            if not overwrite:
                raise FileExistsError(f"bag directory {str(self.bag_dir)!r} exists and is not empty")
            shutil.rmtree(self.bag_dir)
        self.bag_dir.mkdir(parents=True, exist_ok=True)
        self.mcap_path = self.bag_dir / f"{self.bag_dir.name}_0.mcap"
        self.compression = compression
        self.chunk_size = chunk_size
        self.max_chunk_age = max_chunk_age
        self.custom_data: dict[str, str] = {}
        self._file = _UnbufferedFile(self.mcap_path)
        # Chunk boundaries are decided here (write/flush), not by the mcap writer.
        self._writer = Writer(self._file, chunk_size=2**62,
                              compression=_COMPRESSION[compression])
        self._writer.start(profile=PROFILE, library=library)
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, TopicRecord] = {}
        self._by_channel: dict[int, TopicRecord] = {}
        self._chunk_opened: float | None = None   # monotonic time of the open chunk's first message
        self._chunk_bytes = 0
        self.closed = False

    # -- channels -------------------------------------------------------------------
    def add_topic(self, topic: str, type_name: str, *,
                  offered_qos_profiles: list[dict[str, Any]] | None = None,
                  type_hash: str | None = None,
                  message_definition: str | None = None) -> int:
        """Register a topic; returns its channel id (idempotent per topic name).

        ``type_hash`` and ``message_definition`` default to the installed interface's
        (:func:`.schema.type_hash`, :func:`.schema.message_definition`).
        """
        if topic in self.topics:
            return self.topics[topic].channel_id
        type_name = schema_mod.normalize_type_name(type_name)
        if type_name not in self._schemas:
            text = message_definition if message_definition is not None \
                else schema_mod.message_definition(type_name)
            self._schemas[type_name] = self._writer.register_schema(
                name=type_name, encoding=SCHEMA_ENCODING, data=text.encode())
        if type_hash is None:
            try:
                type_hash = schema_mod.type_hash(type_name)
            except LookupError:
                type_hash = ""
        offered = list(offered_qos_profiles or [])
        channel_id = self._writer.register_channel(
            topic=topic, message_encoding=MESSAGE_ENCODING, schema_id=self._schemas[type_name],
            metadata={"offered_qos_profiles": qos_yaml.qos_list_to_yaml(offered),
                      "topic_type_hash": type_hash})
        rec = TopicRecord(topic, type_name, channel_id, type_hash, offered)
        self.topics[topic] = rec
        self._by_channel[channel_id] = rec
        return channel_id

    def set_offered_qos(self, topic: str, offered_qos_profiles: list[dict[str, Any]]) -> None:
        """Update the QoS recorded in ``metadata.yaml`` (the channel record is already written)."""
        self.topics[topic].offered_qos_profiles = list(offered_qos_profiles)

    # -- data -----------------------------------------------------------------------
    def write(self, topic: str | int, data: bytes, log_time: int,
              publish_time: int | None = None) -> None:
        """Append one CDR-serialised message.

        Parameters
        ----------
        topic : str or int
            Topic name or channel id.
        data : bytes
            CDR bytes as received (``raw=True`` subscription) or from
            ``rclpy.serialization.serialize_message``.
        log_time : int
            Receive time, ns since the Unix epoch (system clock).
        publish_time : int, optional
            ns; defaults to ``log_time``.
        """
        rec = self._by_channel[topic] if isinstance(topic, int) else self.topics[topic]
        if publish_time is None:
            publish_time = log_time
        self._writer.add_message(channel_id=rec.channel_id, log_time=log_time, data=data,
                                 publish_time=publish_time, sequence=rec.message_count)
        rec.message_count += 1
        if rec.first_log_time is None:
            rec.first_log_time = log_time
        rec.last_log_time = log_time
        # Message record: opcode 1 + length 8 + channel 2 + sequence 4 + times 16 bytes.
        self._chunk_bytes += 31 + len(data)
        if self._chunk_opened is None:
            self._chunk_opened = time.monotonic()
        if self._chunk_bytes >= self.chunk_size:
            self.flush()
        else:
            self.flush_if_due()

    def write_message(self, topic: str, msg: Any, log_time: int | None = None,
                      publish_time: int | None = None) -> None:
        """Serialise an rclpy message and append it (``log_time`` defaults to now)."""
        from rclpy.serialization import serialize_message  # rclpy only where ROS is used (start-up of the bag tools)

        self.write(topic, serialize_message(msg),
                   time.time_ns() if log_time is None else log_time, publish_time)

    def add_attachment(self, name: str, data: bytes, media_type: str = "application/octet-stream",
                       log_time: int | None = None) -> None:
        """Store a file (e.g. the run's configuration YAML) in the bag, written at once."""
        now = time.time_ns()
        self._writer.add_attachment(create_time=now, log_time=now if log_time is None else log_time,
                                    name=name, media_type=media_type, data=bytes(data))

    def add_metadata(self, name: str, data: dict[str, Any]) -> None:
        """Store a named string-to-string record, written at once (values are str()-ed)."""
        self._writer.add_metadata(name, {str(k): str(v) for k, v in data.items()})

    def flush(self) -> None:
        """Close the open chunk (if it holds messages) and hand everything to the OS."""
        self._writer.flush()
        self._chunk_bytes, self._chunk_opened = 0, None

    def flush_if_due(self) -> bool:
        """Close the open chunk if it is older than ``max_chunk_age``; True if it did."""
        if (self.max_chunk_age and self._chunk_opened is not None
                and time.monotonic() - self._chunk_opened > self.max_chunk_age):
            self.flush()
            return True
        return False

    # -- closing --------------------------------------------------------------------
    @property
    def message_count(self) -> int:
        return sum(t.message_count for t in self.topics.values())

    def metadata(self) -> dict[str, Any]:
        """The ``metadata.yaml`` content (rosbag2 version 9) for what is written so far."""
        firsts = [t.first_log_time for t in self.topics.values() if t.first_log_time is not None]
        lasts = [t.last_log_time for t in self.topics.values() if t.last_log_time is not None]
        start = min(firsts) if firsts else 0
        duration = (max(lasts) - start) if lasts else 0
        count = self.message_count
        topics = [{
            "topic_metadata": {
                "name": t.name, "type": t.type_name, "serialization_format": MESSAGE_ENCODING,
                "offered_qos_profiles": t.offered_qos_profiles,
                "type_description_hash": t.type_hash,
            },
            "message_count": t.message_count,
        } for t in self.topics.values()]
        return {"rosbag2_bagfile_information": {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": duration},
            "starting_time": {"nanoseconds_since_epoch": start},
            "message_count": count,
            "topics_with_message_count": topics,
            # rosbag2's own (file/message) compression: none. The MCAP chunks are
            # compressed internally, which rosbag2 also reports as "".
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.mcap_path.name],
            "files": [{"path": self.mcap_path.name,
                       "starting_time": {"nanoseconds_since_epoch": start},
                       "duration": {"nanoseconds": duration},
                       "message_count": count}],
            "custom_data": dict(self.custom_data) or None,
            "ros_distro": "jazzy",
        }}

    def close(self) -> dict[str, Any]:
        """Finish the MCAP file (summary, footer) and write ``metadata.yaml``.

        Returns the metadata written. Idempotent.
        """
        if self.closed:
            return self.metadata()
        meta = self.metadata()
        text = yaml.safe_dump(meta, sort_keys=False, default_flow_style=False)
        # rosbag2's MCAP plugin keeps the same metadata inside the file.
        self._writer.add_metadata("rosbag2", {"serialized_metadata": text})
        self._writer.finish()
        self._file.fsync()
        self._file.close()
        tmp = self.bag_dir / (METADATA_FILE + ".tmp")
        tmp.write_text(text)
        tmp.replace(self.bag_dir / METADATA_FILE)
        self.closed = True
        return meta

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
