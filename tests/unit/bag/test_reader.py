"""The bag reader: paths, decoders, summary, simulated time, service call pairing."""
from __future__ import annotations

import pytest
from rclpy.serialization import serialize_message
from tribo_interfaces.msg import BearingKinematics
from tribo_interfaces.srv import ComputeBearingForces

from tribosim.bag import Bag, BagWriter, service_exchanges
from tribosim.bag.flatten import flatten
from tribosim.bag.reader import BagReadError, resolve_bag_path, sim_time_of

EVENT = "tribo_interfaces/srv/ComputeBearingForces_Event"
TOPIC = "/compute_bearing_forces/_service_event"


def event(kind: int, seq: int, step: int, gid: int = 7) -> ComputeBearingForces.Event:
    ev = ComputeBearingForces.Event()
    ev.info.event_type = kind
    ev.info.sequence_number = seq
    ev.info.client_gid = [gid] * 16
    if kind in (0, 1):
        req = ComputeBearingForces.Request()
        req.kinematics.step = step
        req.kinematics.header.stamp.nanosec = 5000 * step
        req.kinematics.y = [1e-6 * step]
        ev.request = [req]
    else:
        resp = ComputeBearingForces.Response()
        resp.forces.step = step
        resp.forces.header.stamp.nanosec = 5000 * step
        resp.forces.force_y = [-250.0 * step]
        ev.response = [resp]
    return ev


def write_events(path, events):
    w = BagWriter(path)
    w.add_topic(TOPIC, EVENT)
    for t, ev in enumerate(events):
        w.write(TOPIC, serialize_message(ev), 100 + t)
    w.close()


@pytest.mark.parametrize("decoder", ["mcap", "rclpy"])
def test_service_calls_pair_by_client_and_sequence(tmp_path, decoder):
    # server-side events, responses out of order, a second client reusing sequence numbers
    evs = [event(1, 1, 0), event(1, 1, 10, gid=9), event(2, 1, 10, gid=9), event(1, 2, 1),
           event(2, 2, 1), event(2, 1, 0), event(1, 3, 2)]
    write_events(tmp_path / "b", evs)
    ex = service_exchanges(Bag(tmp_path / "b", decoder=decoder), TOPIC)
    assert [e.request.kinematics.step for e in ex] == [0, 10, 1, 2]
    assert [None if e.response is None else e.response.forces.step for e in ex] == [0, 10, 1, None]
    assert ex[0].response_log_time == 105 and ex[0].request_log_time == 100
    assert ex[1].client_gid == bytes([9] * 16)
    assert list(ex[2].response.forces.force_y) == [-250.0]


def test_client_side_events_are_used_when_no_server_events(tmp_path):
    write_events(tmp_path / "c", [event(0, 1, 4), event(3, 1, 4)])
    ex = service_exchanges(Bag(tmp_path / "c"), TOPIC)
    assert len(ex) == 1 and ex[0].request.kinematics.step == 4 and ex[0].response.forces.step == 4


def test_both_decoders_agree_on_every_message(tmp_path):
    write_events(tmp_path / "d", [event(1, 1, 3), event(2, 1, 3)])
    a = [flatten(m.message) for m in Bag(tmp_path / "d").messages()]
    b = [flatten(m.message) for m in Bag(tmp_path / "d", decoder="rclpy").messages()]
    assert a == b and len(a) == 2


def test_sim_time_of_messages_and_events(tmp_path):
    k = BearingKinematics()
    k.header.stamp.sec, k.header.stamp.nanosec = 2, 250_000_000
    assert sim_time_of(k) == 2.25
    write_events(tmp_path / "e", [event(1, 1, 3), event(2, 1, 3)])
    assert [m.sim_time for m in Bag(tmp_path / "e").messages()] == [1.5e-5, 1.5e-5]
    assert sim_time_of(ComputeBearingForces.Event()) is None      # no request, no response: no time


def test_summary_counts_rates_and_sim_span(tmp_path):
    w = BagWriter(tmp_path / "s")
    w.add_topic("/k", "tribo_interfaces/msg/BearingKinematics")
    w.add_topic("/silent", "std_msgs/msg/String")
    for i in range(11):
        m = BearingKinematics(step=i)
        m.header.stamp.nanosec = 5000 * i
        w.write("/k", serialize_message(m), 1_000_000_000 + 100_000_000 * i)   # every 0.1 s
    w.close()
    s = Bag(tmp_path / "s").summary()
    k = s.topics["/k"]
    assert k.count == 11 and k.rate == pytest.approx(10.0)
    assert (k.first_sim_time, k.last_sim_time) == (0.0, 5e-5)
    assert (s.sim_time_start, s.sim_time_end) == (0.0, 5e-5)
    assert s.duration == 1_000_000_000 and s.start_time == 1_000_000_000
    assert s.topics["/silent"].count == 0 and s.topics["/silent"].rate is None
    assert s.complete and s.metadata_mismatches() == []


def test_metadata_mismatch_is_reported(tmp_path):
    w = BagWriter(tmp_path / "m")
    w.add_topic("/k", "tribo_interfaces/msg/BearingKinematics")
    w.write("/k", serialize_message(BearingKinematics()), 5)
    w.close()
    meta = tmp_path / "m" / "metadata.yaml"
    meta.write_text(meta.read_text().replace("message_count: 1", "message_count: 2"))
    problems = Bag(tmp_path / "m").summary().metadata_mismatches()
    assert any("message_count" in p for p in problems)
    assert any("topic /k: 2 messages in metadata.yaml, 1 in the file" in p for p in problems)


def test_paths(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        resolve_bag_path(tmp_path / "nope")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="no .mcap"):
        resolve_bag_path(tmp_path / "empty")
    (tmp_path / "two").mkdir()
    (tmp_path / "two" / "a.mcap").write_bytes(b"")
    (tmp_path / "two" / "b.mcap").write_bytes(b"")
    with pytest.raises(BagReadError, match="2 .mcap files"):
        resolve_bag_path(tmp_path / "two")
    (tmp_path / "junk.mcap").write_bytes(b"not an mcap file at all")
    with pytest.raises(BagReadError, match="bad magic"):
        Bag(tmp_path / "junk.mcap").summary()
    with pytest.raises(ValueError, match="decoder = 'json'"):
        Bag(tmp_path / "junk.mcap", decoder="json")
