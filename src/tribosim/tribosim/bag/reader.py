"""Reading MCAP bags, including ones whose writer was killed.

The file is walked record by record from the start (never through the summary at the
end, which an interrupted recording lacks): each record's declared length is checked
against the bytes on disk, each chunk's and attachment's CRC against its content, a
compressed chunk must decompress, and reading stops at
the first record that is cut short or corrupt. What comes before -- every complete
chunk, the attachments and metadata records -- is returned; :attr:`Bag.status` tells
whether the file was complete (footer and closing magic reached) and, if not, where
and why reading stopped.

Messages are decoded with ``mcap-ros2-support`` from the schemas in the file (no
interface package needed), or with rclpy's deserialiser (``decoder="rclpy"``; the
generated classes must be installed).

Times: ``log_time`` and ``publish_time`` are ns since the Unix epoch as recorded
(see :mod:`tribosim.ros.recorder_node`); ``sim_time`` is the simulated time of the message,
s, taken from its content (``header.stamp``, ``/clock``, or the stamped request or
response inside a service event), or None.
"""
from __future__ import annotations

import io
import os
import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple

import yaml
import zstandard
from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.records import (Attachment, AttachmentIndex, Channel, Chunk, ChunkIndex, DataEnd,
                          Footer, Header, Message, MessageIndex, Metadata, MetadataIndex,
                          Schema, Statistics, SummaryOffset)
from mcap.stream_reader import breakup_chunk
from mcap_ros2._dynamic import generate_dynamic

from . import qos as qos_yaml
from .flatten import field_names
from .flatten import is_message as _is_message
from .summary import BagSummary, TopicSummary
from .typesupport import message_class
from .writer import METADATA_FILE

MAGIC = bytes([137, 77, 67, 65, 80, 48, 13, 10])

_RECORD_CLASSES = {
    Opcode.ATTACHMENT: Attachment, Opcode.ATTACHMENT_INDEX: AttachmentIndex,
    Opcode.CHANNEL: Channel, Opcode.CHUNK: Chunk, Opcode.CHUNK_INDEX: ChunkIndex,
    Opcode.DATA_END: DataEnd, Opcode.FOOTER: Footer, Opcode.HEADER: Header,
    Opcode.MESSAGE_INDEX: MessageIndex, Opcode.METADATA: Metadata,
    Opcode.METADATA_INDEX: MetadataIndex, Opcode.SCHEMA: Schema, Opcode.STATISTICS: Statistics,
    Opcode.SUMMARY_OFFSET: SummaryOffset,
}

#: What parsing a damaged record raises: mcap's own errors (CRC, bad record), a field
#: that does not decode (ValueError, UnicodeDecodeError), a length beyond the record
#: (struct.error, EOFError, IndexError) or beyond any size (OverflowError: a damaged
#: 64-bit length), a compressed chunk that does not decompress (zstandard.ZstdError;
#: lz4 raises RuntimeError).
CORRUPT_RECORD_ERRORS = (McapError, ValueError, struct.error, EOFError, IndexError, KeyError,
                         RuntimeError, OverflowError, zstandard.ZstdError)


class BagReadError(ValueError):
    """The path is not a readable MCAP bag."""


def ros2msg_decoder(schema: Schema | None, channel: ChannelInfo):
    """An mcap-ros2-support decoder (bytes -> message) for a ``ros2msg`` schema.

    mcap-ros2-support (0.6) validates message names with rosidl's ``.msg`` rule, which
    admits the ``_Request``/``_Response`` suffixes but not ``_Event``; a service event
    schema (named ``pkg/srv/Name_Event``, as rosbag2 names it) is therefore parsed under
    the alias ``pkg/srv/NameEvent``. Decoding depends on the structure only.
    """
    if schema is None or schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
        raise BagReadError(f"channel {channel.topic!r}: no ros2msg/cdr decoder (schema encoding "
                           f"{getattr(schema, 'encoding', None)!r}, message encoding "
                           f"{channel.message_encoding!r})")
    name = schema.name
    if name.endswith("_Event"):
        name = name[: -len("_Event")] + "Event"
    decoders = generate_dynamic(name, schema.data.decode())
    if name not in decoders:
        raise BagReadError(f"channel {channel.topic!r}: schema {schema.name!r} did not parse")
    return decoders[name]


def resolve_bag_path(path: str | os.PathLike) -> tuple[Path, Path | None]:
    """A bag directory or ``.mcap`` file -> (mcap file, bag directory or None).

    Raises
    ------
    FileNotFoundError
        Nothing at ``path``, or a directory without an ``.mcap`` file.
    BagReadError
        A directory with several ``.mcap`` files and no ``metadata.yaml`` to choose.
    """
    p = Path(path)
    if p.is_file():
        return p, (p.parent if (p.parent / METADATA_FILE).is_file() else None)
    if not p.is_dir():
        raise FileNotFoundError(f"bag {str(p)!r} does not exist")
    meta = p / METADATA_FILE
    if meta.is_file():
        info = yaml.safe_load(meta.read_text()) or {}
        files = (info.get("rosbag2_bagfile_information") or {}).get("relative_file_paths") or []
        if files and (p / files[0]).is_file():
            return p / files[0], p
    found = sorted(p.glob("*.mcap"))
    if not found:
        raise FileNotFoundError(f"bag directory {str(p)!r} holds no .mcap file")
    if len(found) > 1:
        raise BagReadError(f"bag directory {str(p)!r} holds {len(found)} .mcap files and no "
                           f"metadata.yaml naming one; pass the file")
    return found[0], p


@dataclass
class ReadStatus:
    """How far a file could be read.

    Attributes
    ----------
    complete : bool
        The footer and closing magic were reached (the writer closed the file).
    reason : str
        Why reading stopped early ("" when complete).
    bytes_valid : int
        Bytes up to the end of the last complete record.
    file_size : int
        Bytes on disk when reading started.
    chunks : int
        Complete chunks read.
    messages : int
        Messages read.
    """

    complete: bool = False
    reason: str = ""
    bytes_valid: int = 0
    file_size: int = 0
    chunks: int = 0
    messages: int = 0

    @property
    def bytes_lost(self) -> int:
        """Bytes after the last complete record (a partial chunk, or the summary)."""
        return self.file_size - self.bytes_valid


@dataclass
class ChannelInfo:
    """A channel of the file: topic, type and recorded metadata."""

    id: int
    topic: str
    type_name: str
    schema_id: int
    message_encoding: str
    metadata: dict[str, str]

    @property
    def offered_qos_profiles(self) -> list[dict[str, Any]]:
        return qos_yaml.qos_list_from_yaml(self.metadata.get("offered_qos_profiles", ""))

    @property
    def type_hash(self) -> str:
        return self.metadata.get("topic_type_hash", "")


class BagMessage(NamedTuple):
    """One message: ``(topic, log_time, publish_time, message)`` plus channel and raw bytes.

    Times in ns since the Unix epoch; ``message`` is the decoded object (None when
    reading raw).
    """

    topic: str
    log_time: int
    publish_time: int
    message: Any
    channel: ChannelInfo
    data: bytes

    @property
    def sim_time(self) -> float | None:
        """Simulated time carried by the message, s (None if it carries none)."""
        return sim_time_of(self.message) if self.message is not None else None


def _stamp_seconds(t: Any) -> float:
    return float(t.sec) + 1e-9 * float(t.nanosec)


def sim_time_of(msg: Any, depth: int = 3) -> float | None:
    """The simulated time of a decoded message, s: ``header.stamp``, a Clock's ``clock``,
    or the first stamp found in its nested messages (depth-first, ``depth`` levels),
    e.g. the request's or response's header inside a service event.

    >>> from types import SimpleNamespace as N
    >>> sim_time_of(N(header=N(stamp=N(sec=1, nanosec=500_000_000))))
    1.5
    >>> sim_time_of(N(request=[], response=[N(forces=N(header=N(stamp=N(sec=0, nanosec=5000))))]))
    5e-06
    """
    header = getattr(msg, "header", None)
    if header is not None and hasattr(header, "stamp"):
        return _stamp_seconds(header.stamp)
    clock = getattr(msg, "clock", None)
    if clock is not None and hasattr(clock, "nanosec"):
        return _stamp_seconds(clock)
    if depth <= 0:
        return None
    for name in field_names(msg):
        value = getattr(msg, name)
        if isinstance(value, (list, tuple)) and len(value) == 1:
            value = value[0]
        if _is_message(value):
            t = sim_time_of(value, depth - 1)
            if t is not None:
                return t
    return None


class Bag:
    """An MCAP bag (directory or file) opened for reading.

    Parameters
    ----------
    path : path
        Bag directory (``metadata.yaml`` + ``.mcap``) or ``.mcap`` file.
    decoder : {"mcap", "rclpy"}
        ``mcap``: decode with mcap-ros2-support from the file's schemas;
        ``rclpy``: ``rclpy.serialization.deserialize_message`` with the installed classes.

    Examples
    --------
    >>> bag = Bag("bags/run1")                                  # doctest: +SKIP
    >>> for m in bag.messages(["/bearing_kinematics"]):        # doctest: +SKIP
    ...     print(m.topic, m.log_time, m.sim_time, m.message.y)
    >>> bag.status.complete                                     # doctest: +SKIP
    True
    """

    def __init__(self, path: str | os.PathLike, decoder: str = "mcap"):
        if decoder not in ("mcap", "rclpy"):
            raise ValueError(f"decoder = {decoder!r}: expected 'mcap' or 'rclpy'")
        self.mcap_path, self.bag_dir = resolve_bag_path(path)
        self.decoder = decoder
        self.metadata_yaml: dict[str, Any] | None = None
        if self.bag_dir is not None and (self.bag_dir / METADATA_FILE).is_file():
            doc = yaml.safe_load((self.bag_dir / METADATA_FILE).read_text()) or {}
            self.metadata_yaml = doc.get("rosbag2_bagfile_information")
        self.status = ReadStatus()
        self.header: Header | None = None
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, ChannelInfo] = {}
        self.attachments: list[Attachment] = []
        self.metadata: dict[str, dict[str, str]] = {}
        self._decoders: dict[int, Any] = {}
        self._summary: BagSummary | None = None

    # -- the record walk --------------------------------------------------------------
    def _records(self) -> Iterator[Any]:
        """Every record in file order (chunks opened), stopping at the first bad one.

        Updates :attr:`status`, :attr:`schemas`, :attr:`channels`,
        :attr:`attachments`, :attr:`metadata` as it goes.
        """
        st = self.status = ReadStatus(file_size=self.mcap_path.stat().st_size)
        with open(self.mcap_path, "rb") as f:
            if f.read(8) != MAGIC:
                if self.metadata_yaml is None:
                    raise BagReadError(f"{str(self.mcap_path)!r} is not an MCAP file (bad magic)")
                # the recorder closed this bag (metadata.yaml): a damaged file, not a wrong one
                st.reason = "the file does not start with the MCAP magic"
                return
            pos = st.bytes_valid = 8
            while True:
                head = f.read(9)
                if len(head) < 9:
                    st.reason = f"file ends at byte {pos + len(head)} without a footer"
                    return
                opcode, length = struct.unpack("<BQ", head)
                if pos + 9 + length > st.file_size:
                    st.reason = (f"record at byte {pos} (opcode {opcode:#04x}, {length} bytes) is cut "
                                 f"short by the end of the file")
                    return
                body = f.read(length)
                try:
                    records = self._parse(opcode, body)
                except CORRUPT_RECORD_ERRORS as exc:
                    st.reason = (f"record at byte {pos} (opcode {opcode:#04x}) is corrupt: "
                                 f"{type(exc).__name__}: {exc}")
                    return
                pos += 9 + length
                st.bytes_valid = pos
                if opcode == Opcode.CHUNK:
                    st.chunks += 1
                for rec in records:
                    self._note(rec)
                    yield rec
                if opcode == Opcode.FOOTER:
                    if f.read(8) == MAGIC:
                        st.complete = True
                        st.bytes_valid = pos + 8
                    else:
                        st.reason = "footer not followed by the closing magic"
                    return

    def _parse(self, opcode: int, body: bytes) -> list[Any]:
        stream = ReadDataStream(io.BytesIO(body))
        if opcode == Opcode.MESSAGE:
            return [Message.read(stream, len(body))]
        cls = _RECORD_CLASSES.get(opcode)
        if cls is None:
            return []          # unknown record types are skipped, as the spec says
        rec = cls.read(stream)
        if isinstance(rec, Chunk):
            return breakup_chunk(rec, validate_crc=True)
        if isinstance(rec, Attachment):
            # mcap's Attachment.read skips the CRC (of the record's body without it)
            (crc,) = struct.unpack("<I", body[-4:])
            if crc != 0 and crc != zlib.crc32(body[:-4]):
                raise McapError(f"attachment {rec.name!r}: CRC mismatch")
        return [rec]

    def _note(self, rec: Any) -> None:
        if isinstance(rec, Header):
            self.header = rec
        elif isinstance(rec, Schema):
            self.schemas[rec.id] = rec
        elif isinstance(rec, Channel):
            schema = self.schemas.get(rec.schema_id)
            self.channels[rec.id] = ChannelInfo(
                rec.id, rec.topic, schema.name if schema else "", rec.schema_id,
                rec.message_encoding, dict(rec.metadata))
        elif isinstance(rec, Attachment):
            if not any(a.name == rec.name and a.log_time == rec.log_time for a in self.attachments):
                self.attachments.append(rec)
        elif isinstance(rec, Metadata):
            self.metadata[rec.name] = dict(rec.metadata)
        elif isinstance(rec, Message):
            self.status.messages += 1

    # -- messages ---------------------------------------------------------------------
    def decode(self, channel: ChannelInfo, data: bytes) -> Any:
        """Decode one message's CDR bytes for its channel."""
        dec = self._decoders.get(channel.id)
        if dec is None:
            if self.decoder == "rclpy":
                # rclpy only for this decoder: the bag tools read files without ROS
                from rclpy.serialization import deserialize_message

                cls = message_class(channel.type_name)

                def dec(b, cls=cls):
                    return deserialize_message(b, cls)
            else:
                dec = ros2msg_decoder(self.schemas.get(channel.schema_id), channel)
            self._decoders[channel.id] = dec
        return dec(data)

    def messages(self, topics: Iterable[str] | None = None, decode: bool = True) -> Iterator[BagMessage]:
        """Messages in file order (which is receive order), optionally of some topics.

        Reading stops quietly at the end of the last complete chunk of a truncated
        file; check :attr:`status` afterwards.
        """
        wanted = set(topics) if topics is not None else None
        for rec in self._records():
            if not isinstance(rec, Message):
                continue
            ch = self.channels.get(rec.channel_id)
            if ch is None or (wanted is not None and ch.topic not in wanted):
                continue
            msg = self.decode(ch, rec.data) if decode else None
            yield BagMessage(ch.topic, rec.log_time, rec.publish_time, msg, ch, rec.data)

    def read_all_records(self) -> ReadStatus:
        """Walk the whole file once (fills channels, attachments, metadata, status)."""
        for _ in self._records():
            pass
        return self.status

    # -- summary ----------------------------------------------------------------------
    def summary(self) -> BagSummary:
        """Per-topic counts, receive times and simulated times, and the file's state.

        One pass over the file (cached); only the first and the last message of each
        topic are decoded, for their simulated times.
        """
        if self._summary is not None:
            return self._summary
        topics: dict[str, TopicSummary] = {}
        last_data: dict[str, tuple[ChannelInfo, bytes]] = {}
        for rec in self._records():
            if not isinstance(rec, Message):
                continue
            ch = self.channels.get(rec.channel_id)
            if ch is None:
                continue
            t = topics.get(ch.topic)
            if t is None:
                t = topics[ch.topic] = TopicSummary(ch.topic, ch.type_name, ch)
                t.first_sim_time = self._sim_time_or_none(ch, rec.data)
            t.count += 1
            t.first_log_time = rec.log_time if t.first_log_time is None else min(t.first_log_time, rec.log_time)
            t.last_log_time = rec.log_time if t.last_log_time is None else max(t.last_log_time, rec.log_time)
            last_data[ch.topic] = (ch, rec.data)
        for topic, (ch, data) in last_data.items():
            topics[topic].last_sim_time = self._sim_time_or_none(ch, data)
        for ch in self.channels.values():   # channels without messages
            topics.setdefault(ch.topic, TopicSummary(ch.topic, ch.type_name, ch))
        sims = [(t.first_sim_time, t.last_sim_time) for t in topics.values()
                if t.first_sim_time is not None and t.last_sim_time is not None]
        clock = topics.get("/clock")
        if clock is not None and clock.first_sim_time is not None:
            sim_lo, sim_hi = clock.first_sim_time, clock.last_sim_time
        elif sims:
            sim_lo, sim_hi = min(a for a, _ in sims), max(b for _, b in sims)
        else:
            sim_lo = sim_hi = None
        self._summary = BagSummary(self.mcap_path, self.bag_dir, self.status, topics,
                                   list(self.attachments), dict(self.metadata),
                                   self.metadata_yaml, sim_lo, sim_hi)
        return self._summary

    def _sim_time_or_none(self, ch: ChannelInfo, data: bytes) -> float | None:
        try:
            return sim_time_of(self.decode(ch, data))
        except Exception:  # noqa: BLE001 - an undecodable channel simply has no simulated time
            return None
