"""BagWriter: rosbag2 layout, MCAP profile, metadata.yaml, and crash tolerance.

Independent references: the mcap library's own (summary-seeking) reader and
mcap-ros2-support's reader for what the file holds; the chunk arithmetic of the
writer's contract for what a killed writer must leave.
"""
from __future__ import annotations

import os
import signal
import struct
import subprocess
import sys
import textwrap
import time

import pytest
import yaml
from mcap.reader import make_reader
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from tribo_interfaces.msg import BearingKinematics

from tribosim.bag import Bag, BagWriter
from tribosim.bag.schema import type_hash

KIN = "tribo_interfaces/msg/BearingKinematics"
QOS = [{"history": "unknown", "depth": 0, "reliability": "reliable", "durability": "volatile",
        "deadline": {"sec": 9223372036, "nsec": 854775807},
        "lifespan": {"sec": 9223372036, "nsec": 854775807}, "liveliness": "automatic",
        "liveliness_lease_duration": {"sec": 9223372036, "nsec": 854775807},
        "avoid_ros_namespace_conventions": False}]


def kin(i: int) -> BearingKinematics:
    m = BearingKinematics(step=i, time=i * 5e-6)
    m.header.stamp.nanosec = i * 5000
    m.y = [i * 1e-7, -i * 1e-7]
    return m


def write_run(bag_dir, n=50, **kw):
    w = BagWriter(bag_dir, **kw)
    w.add_topic("/bearing_kinematics", KIN, offered_qos_profiles=QOS)
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
    w.add_attachment("config.yaml", b"simulation:\n  speed: 2199.1  # rad/s\n", "application/yaml")
    w.add_metadata("tribosim.run", {"name": "unit", "steps": n})
    times = []
    for i in range(n):
        t = 1_700_000_000_000_000_000 + 1000 * i
        w.write("/bearing_kinematics", serialize_message(kin(i)), t, t + 1)
        c = Clock()
        c.clock.nanosec = i * 5000
        w.write("/clock", serialize_message(c), t + 500)
        times += [t, t + 500]
    return w, times


def test_layout_profile_and_channels(tmp_path):
    w, times = write_run(tmp_path / "run1", n=50)
    w.close()
    d = tmp_path / "run1"
    assert sorted(p.name for p in d.iterdir()) == ["metadata.yaml", "run1_0.mcap"]
    with open(d / "run1_0.mcap", "rb") as f:
        r = make_reader(f)
        assert r.get_header().profile == "ros2"
        summary = r.get_summary()
        schemas = {s.name: s for s in summary.schemas.values()}
        assert {s.encoding for s in schemas.values()} == {"ros2msg"}
        assert set(schemas) == {KIN, "rosgraph_msgs/msg/Clock"}
        chans = {c.topic: c for c in summary.channels.values()}
        assert {c.message_encoding for c in chans.values()} == {"cdr"}
        k = chans["/bearing_kinematics"]
        assert k.metadata["topic_type_hash"] == type_hash(KIN)
        assert yaml.safe_load(k.metadata["offered_qos_profiles"]) == QOS
        assert chans["/clock"].metadata["offered_qos_profiles"] == ""
        assert summary.statistics.message_count == 100
        msgs = list(r.iter_messages())
        assert [m.log_time for _, _, m in msgs] == sorted(times)
        kin_msgs = [m for _, c, m in msgs if c.topic == "/bearing_kinematics"]
        assert all(m.publish_time == m.log_time + 1 for m in kin_msgs)
        clock_msgs = [m for _, c, m in msgs if c.topic == "/clock"]
        assert all(m.publish_time == m.log_time for m in clock_msgs)   # default: log time
        atts = list(r.iter_attachments())
        assert [a.name for a in atts] == ["config.yaml"]
        assert atts[0].media_type == "application/yaml"
        metas = {m.name: m.metadata for m in r.iter_metadata()}
        assert metas["tribosim.run"] == {"name": "unit", "steps": "50"}
        assert "serialized_metadata" in metas["rosbag2"]


def test_plain_mcap_ros2_reader_decodes_message_topics(tmp_path):
    from mcap_ros2.decoder import DecoderFactory
    w, _ = write_run(tmp_path / "r", n=20)
    w.close()
    with open(tmp_path / "r" / "r_0.mcap", "rb") as f:
        r = make_reader(f, decoder_factories=[DecoderFactory()])
        steps = [m.step for _, _, _, m in r.iter_decoded_messages(topics=["/bearing_kinematics"])]
    assert steps == list(range(20))


def test_metadata_yaml_is_rosbag2_version_9_and_matches_the_file(tmp_path):
    w, times = write_run(tmp_path / "run2", n=30)
    w.close()
    doc = yaml.safe_load((tmp_path / "run2" / "metadata.yaml").read_text())
    info = doc["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert info["message_count"] == 60
    assert info["starting_time"]["nanoseconds_since_epoch"] == min(times)
    assert info["duration"]["nanoseconds"] == max(times) - min(times)
    assert info["relative_file_paths"] == ["run2_0.mcap"]
    assert info["files"] == [{"path": "run2_0.mcap",
                              "starting_time": {"nanoseconds_since_epoch": min(times)},
                              "duration": {"nanoseconds": max(times) - min(times)},
                              "message_count": 60}]
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    assert topics["/bearing_kinematics"]["message_count"] == 30
    tm = topics["/bearing_kinematics"]["topic_metadata"]
    assert tm == {"name": "/bearing_kinematics", "type": KIN, "serialization_format": "cdr",
                  "offered_qos_profiles": QOS, "type_description_hash": type_hash(KIN)}
    assert info["compression_format"] == "" and info["compression_mode"] == ""
    assert Bag(tmp_path / "run2").summary().metadata_mismatches() == []


def test_a_killed_writer_leaves_every_closed_chunk_readable(tmp_path):
    """A child process writes 35 messages of 100 payload bytes with chunk_size 1310 and
    is SIGKILLed: each message record is 31 + 100 = 131 bytes, so chunks close after
    messages 10, 20 and 30 and exactly those 30 messages must be readable."""
    bag_dir = tmp_path / "killed"
    code = textwrap.dedent(f"""
        import os, signal
        from tribosim.bag import BagWriter
        w = BagWriter({str(bag_dir)!r}, chunk_size=1310, max_chunk_age=0)
        w.add_topic("/raw", "std_msgs/msg/String")
        w.add_attachment("config.yaml", b"a: 1\\n", "application/yaml")
        for i in range(35):
            w.write("/raw", bytes([i]) * 100, 1000 + i)
        os.kill(os.getpid(), signal.SIGKILL)
    """)
    proc = subprocess.run([sys.executable, "-c", code], timeout=60)
    assert proc.returncode == -signal.SIGKILL
    assert not (bag_dir / "metadata.yaml").exists()
    bag = Bag(bag_dir)
    msgs = list(bag.messages(decode=False))
    assert [m.data[0] for m in msgs] == list(range(30))
    assert [m.log_time for m in msgs] == [1000 + i for i in range(30)]
    s = bag.summary()
    assert not s.complete and not s.status.complete
    assert s.status.chunks == 3 and s.message_count == 30
    assert "without a footer" in s.status.reason
    assert s.attachment_text("config.yaml") == "a: 1\n"


def test_old_chunks_are_closed_by_age(tmp_path):
    w = BagWriter(tmp_path / "aged", chunk_size=1 << 20, max_chunk_age=0.05)
    w.add_topic("/raw", "std_msgs/msg/String")
    w.write("/raw", b"\x00\x01\x00\x00\x02\x00\x00\x00a\x00", 1)
    assert Bag(tmp_path / "aged").summary().message_count == 0    # still in the open chunk
    time.sleep(0.1)                                              # let the chunk age (not discovery)
    assert w.flush_if_due()
    assert Bag(tmp_path / "aged").summary().message_count == 1
    w.close()


def test_every_truncation_reads_a_prefix(tmp_path):
    w, _ = write_run(tmp_path / "t", n=40, chunk_size=700)
    w.close()
    data = (tmp_path / "t" / "t_0.mcap").read_bytes()
    full = [(m.topic, m.log_time) for m in Bag(tmp_path / "t").messages(decode=False)]
    assert len(full) == 80
    previous = 0
    cut_file = tmp_path / "cut.mcap"
    for cut in range(8, len(data), 37):
        cut_file.write_bytes(data[:cut])
        b = Bag(cut_file)
        got = [(m.topic, m.log_time) for m in b.messages(decode=False)]
        assert got == full[:len(got)], f"cut at {cut}: not a prefix"
        assert len(got) >= previous
        assert not b.status.complete and b.status.bytes_valid <= cut
        previous = len(got)
    assert previous > 70


def test_corrupt_chunk_stops_reading_with_a_reason(tmp_path):
    w, _ = write_run(tmp_path / "c", n=40, chunk_size=700, compression="none")
    w.close()
    path = tmp_path / "c" / "c_0.mcap"
    data = bytearray(path.read_bytes())
    # flip a bit of kinematics step 25's y[0] (uncompressed chunk): its CRC no longer matches
    pos = data.index(struct.pack("<d", 25 * 1e-7))
    data[pos] ^= 0x01
    path.write_bytes(bytes(data))
    b = Bag(path)
    got = [m.log_time for m in b.messages(decode=False)]
    assert not b.status.complete and "corrupt" in b.status.reason and "CRC" in b.status.reason.upper()
    assert 0 < len(got) < 50      # the chunks before the corrupt one only


@pytest.mark.parametrize("kwargs, match", [
    ({"compression": "gzip"}, "compression = 'gzip'"),
    ({"chunk_size": 0}, "chunk_size = 0"),
    ({"max_chunk_age": -1.0}, "max_chunk_age = -1.0"),
])
def test_bad_writer_settings_name_the_field(tmp_path, kwargs, match):
    with pytest.raises(ValueError, match=match):
        BagWriter(tmp_path / "x", **kwargs)


def test_existing_bag_is_not_overwritten_unless_asked(tmp_path):
    w, _ = write_run(tmp_path / "e", n=2)
    w.close()
    with pytest.raises(FileExistsError, match="not empty"):
        BagWriter(tmp_path / "e")
    w2 = BagWriter(tmp_path / "e", overwrite=True)
    w2.close()
    assert Bag(tmp_path / "e").summary().message_count == 0


def test_writes_reach_the_os_without_a_python_buffer(tmp_path):
    w = BagWriter(tmp_path / "u", chunk_size=200, max_chunk_age=0)
    w.add_topic("/raw", "std_msgs/msg/String")
    size0 = os.path.getsize(w.mcap_path)
    w.write("/raw", bytes(300), 5)                 # > chunk_size: the chunk closes at once
    assert os.path.getsize(w.mcap_path) > size0 + 300 // 50   # compressed chunk on disk
    assert Bag(w.mcap_path).summary().message_count == 1
    w.close()
