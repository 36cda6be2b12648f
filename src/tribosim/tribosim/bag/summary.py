"""What a bag holds and whether it is complete: :class:`BagSummary` (per-topic counts and
times, attachments, metadata records, ``metadata.yaml``, the run's outcome), built by
:meth:`tribosim.bag.reader.Bag.summary` in one pass over the file.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .writer import OUTCOME_METADATA

if TYPE_CHECKING:                   # annotations only: the reader imports this module
    from mcap.records import Attachment

    from .reader import ChannelInfo, ReadStatus


@dataclass
class TopicSummary:
    """Counts and times of one topic.

    Attributes
    ----------
    count : int
    first_log_time, last_log_time : int or None
        ns since the Unix epoch.
    first_sim_time, last_sim_time : float or None
        Simulated time of the first and the last message, s.
    """

    topic: str
    type_name: str
    channel: ChannelInfo
    count: int = 0
    first_log_time: int | None = None
    last_log_time: int | None = None
    first_sim_time: float | None = None
    last_sim_time: float | None = None

    @property
    def rate(self) -> float | None:
        """Mean receive rate, messages per wall-clock second (None below 2 messages)."""
        if self.count < 2 or self.last_log_time == self.first_log_time:
            return None
        return (self.count - 1) / ((self.last_log_time - self.first_log_time) * 1e-9)


@dataclass
class BagSummary:
    """What a bag holds and whether it is complete (see :meth:`Bag.summary`)."""

    mcap_path: Path
    bag_dir: Path | None
    status: ReadStatus
    topics: dict[str, TopicSummary]
    attachments: list[Attachment]
    metadata: dict[str, dict[str, str]]
    metadata_yaml: dict[str, Any] | None
    sim_time_start: float | None = None
    sim_time_end: float | None = None
    problems: list[str] = field(default_factory=list)

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    @property
    def start_time(self) -> int | None:
        """First receive time, ns since the Unix epoch."""
        times = [t.first_log_time for t in self.topics.values() if t.first_log_time is not None]
        return min(times) if times else None

    @property
    def end_time(self) -> int | None:
        times = [t.last_log_time for t in self.topics.values() if t.last_log_time is not None]
        return max(times) if times else None

    @property
    def duration(self) -> int:
        """Receive-time span, ns."""
        return (self.end_time - self.start_time) if self.start_time is not None else 0

    @property
    def complete(self) -> bool:
        """File closed by its writer and, for a bag directory, ``metadata.yaml`` written."""
        return self.status.complete and (self.bag_dir is None or self.metadata_yaml is not None)

    @property
    def damage(self) -> str | None:
        """Why the bag cannot be read to its end, in one line with the byte offset where
        reading stopped; None when it is complete.

        A file that stops short while ``metadata.yaml`` exists was damaged after its
        recorder closed it (the writer writes the footer before ``metadata.yaml``); one
        without ``metadata.yaml`` was not closed by its writer.
        """
        parts = []
        st = self.status
        if not st.complete:
            cause = ("the file was damaged after the recorder closed it (metadata.yaml exists)"
                     if self.metadata_yaml is not None else "its writer did not close it")
            parts.append(f"{st.reason}; read to byte {st.bytes_valid} of {st.file_size} "
                         f"({st.chunks} complete chunks); {cause}")
        if self.bag_dir is not None and self.metadata_yaml is None:
            parts.append("no metadata.yaml (written when the recorder closes the bag)")
        return "; ".join(parts) or None

    def recorded_count(self, topic: str) -> int | None:
        """Messages of ``topic`` the recorder wrote, as its ``metadata.yaml`` states (it
        survives damage to the ``.mcap`` file); None without ``metadata.yaml`` or the topic.
        """
        for entry in (self.metadata_yaml or {}).get("topics_with_message_count") or []:
            if (entry.get("topic_metadata") or {}).get("name") == topic:
                count = entry.get("message_count")
                return int(count) if count is not None else None
        return None

    @property
    def outcome(self) -> dict[str, str] | None:
        """How the recorded run ended (``status``: completed | aborted, ``text``), from
        the recorder's ``tribosim.outcome`` record, or, when the file lost it (damaged
        after the close), from the same statement in ``metadata.yaml``'s ``custom_data``;
        None for a bag with neither (an older recording, or a recorder killed before it
        closed the bag)."""
        record = self.metadata.get(OUTCOME_METADATA)
        if record is not None:
            return record
        custom = (self.metadata_yaml or {}).get("custom_data") or {}
        if OUTCOME_METADATA in custom:
            return {"status": str(custom.get(f"{OUTCOME_METADATA}.status", "")),
                    "text": str(custom[OUTCOME_METADATA])}
        return None

    @property
    def aborted(self) -> bool:
        """True when the bag states that its run did not complete."""
        return self.outcome is not None and self.outcome.get("status") != "completed"

    def attachment_text(self, name: str) -> str | None:
        for a in self.attachments:
            if a.name == name:
                return a.data.decode("utf-8", errors="replace")
        return None

    def metadata_mismatches(self) -> list[str]:
        """Where ``metadata.yaml`` disagrees with the file (topics, types, counts,
        start, duration); empty when they agree or there is no ``metadata.yaml``."""
        m = self.metadata_yaml
        if m is None:
            return []
        out = []
        if m.get("message_count") != self.message_count:
            out.append(f"message_count: metadata.yaml {m.get('message_count')}, file {self.message_count}")
        if self.start_time is not None:
            if (m.get("starting_time") or {}).get("nanoseconds_since_epoch") != self.start_time:
                out.append("starting_time differs from the first message's log time")
            if (m.get("duration") or {}).get("nanoseconds") != self.duration:
                out.append("duration differs from the file's log-time span")
        listed = {}
        for entry in m.get("topics_with_message_count") or []:
            tm = entry.get("topic_metadata") or {}
            listed[tm.get("name")] = (tm.get("type"), entry.get("message_count"),
                                      tm.get("type_description_hash"))
        for name, t in self.topics.items():
            if name not in listed:
                out.append(f"topic {name}: in the file, not in metadata.yaml")
                continue
            typ, count, th = listed.pop(name)
            if typ != t.type_name:
                out.append(f"topic {name}: type {typ!r} in metadata.yaml, {t.type_name!r} in the file")
            if count != t.count:
                out.append(f"topic {name}: {count} messages in metadata.yaml, {t.count} in the file")
            if th != t.channel.type_hash:
                out.append(f"topic {name}: type hash differs between metadata.yaml and the channel")
        for name in listed:
            out.append(f"topic {name}: in metadata.yaml, not in the file")
        return out
