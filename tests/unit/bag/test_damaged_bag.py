"""Every ``tribosim bag`` action on a damaged copy of a recorded run (conftest.py: 41
exchanges, written as the recorder writes them): cut to half its size, 100 bytes flipped
in the middle, a 1,000-byte stub. Each action still uses what precedes the damage, says
INCOMPLETE with the byte offset where reading stopped, and exits 3; ``verify`` states how
many of the run's exchanges it compared (the run's count from metadata.yaml) and is
never a PASS on such a bag.
"""
from __future__ import annotations

import csv
import json
import os
import re
import shutil
import struct

import pytest
from recorded_run import EVENT_TOPIC, N_STEPS, write_run

from tribosim.bag import Bag
from tribosim.cli import main
from tribosim.commands.bag import EXIT_INCOMPLETE

N_RUN = N_STEPS + 1            # exchanges of the run: steps 0..N_STEPS


def _mcap(bag_dir):
    (path,) = bag_dir.glob("*.mcap")
    return path


def damage(bag_dir, how: str, into):
    """A copy of ``bag_dir`` at ``into`` with its .mcap file damaged ``how``."""
    shutil.copytree(bag_dir, into)
    path = _mcap(into)
    size = path.stat().st_size
    if how == "cut to half":
        os.truncate(path, size // 2)
    elif how == "100 bytes flipped":
        data = bytearray(path.read_bytes())
        for i in range(size // 2, size // 2 + 100):
            data[i] ^= 0xFF
        path.write_bytes(bytes(data))
    elif how == "1000-byte stub":
        path.write_bytes(path.read_bytes()[:1000])
    return into


DAMAGES = ["cut to half", "100 bytes flipped", "1000-byte stub"]


@pytest.mark.parametrize("how", DAMAGES)
def test_info_export_and_plot_say_incomplete_with_the_offset_and_exit_3(run_bag, tmp_path,
                                                                       capsys, how):
    bag = damage(run_bag, how, tmp_path / "damaged")
    st = Bag(bag).summary().status
    assert not st.complete and 0 < st.bytes_valid < st.file_size
    offset = f"read to byte {st.bytes_valid} of {st.file_size}"

    assert main(["bag", "info", str(bag), "--no-config"]) == EXIT_INCOMPLETE
    out = capsys.readouterr().out
    assert "State:      INCOMPLETE:" in out and offset in out, out
    assert "damaged after the recorder closed it" in out
    # the run's outcome survives in metadata.yaml when the file lost its record
    assert f"Run:        completed {N_STEPS} of {N_STEPS} steps" in out
    assert main(["bag", "info", str(bag), "--json"]) == EXIT_INCOMPLETE
    d = json.loads(capsys.readouterr().out)
    assert not d["complete"] and offset in d["damage"]

    csv_file = tmp_path / "k.csv"
    rc = main(["bag", "export", str(bag), "--topic", "/bearing_kinematics", "--fields", "step",
               "--csv", str(csv_file)])
    err = capsys.readouterr().err
    assert "INCOMPLETE" in err and offset in err, err
    png = tmp_path / "y.png"
    rc_plot = main(["bag", "plot", str(bag), "--topic", "/bearing_kinematics", "--field", "y",
                    "--out", str(png)])
    err_plot = capsys.readouterr().err
    assert "INCOMPLETE" in err_plot and offset in err_plot, err_plot
    if how == "1000-byte stub":        # not even the topic's channel is readable
        assert rc == 2 and rc_plot == 2
        return
    assert rc == EXIT_INCOMPLETE and rc_plot == EXIT_INCOMPLETE
    with open(csv_file, newline="") as fh:
        steps = [int(r[2]) for r in list(csv.reader(fh))[1:]]
    assert 0 < len(steps) < N_RUN and steps == list(range(len(steps)))   # a prefix
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("how", DAMAGES)
def test_verify_of_a_damaged_bag_is_incomplete_never_a_pass(run_bag, tmp_path, capsys,
                                                            stand_in_service, how):
    bag = damage(run_bag, how, tmp_path / "damaged")
    st = Bag(bag).summary().status
    calls = stand_in_service()            # answers as the recorded bearing did
    report = tmp_path / "v.json"
    assert main(["bag", "verify", str(bag), "--json", str(report)]) == EXIT_INCOMPLETE
    out = capsys.readouterr().out
    d = json.loads(report.read_text())
    assert d["verdict"] == "INCOMPLETE" and not d["passed"]
    assert d["n_run"] == N_RUN and d["read_to"] == st.bytes_valid
    assert "PASS" not in out and "introspection" not in out
    assert f"of the {N_RUN} exchanges the run made compared" in out
    assert f"INCOMPLETE: the bag cannot be read past byte {st.bytes_valid} of {st.file_size}" in out
    assert "damaged after the recorder closed it" in out
    # what is readable was compared, all of it: a gap-free prefix of the run
    assert calls == list(range(d["n_compared"]))
    assert d["n_compared"] == d["n_recorded"] - d["n_without_response"]
    if how == "1000-byte stub":
        assert d["n_compared"] == 0 and "0 of the 41 exchanges the run made compared" in out
    else:
        assert 0 < d["n_compared"] < N_RUN


def test_a_bag_whose_recorder_was_killed_knows_no_count_and_is_incomplete(tmp_path, capsys,
                                                                          stand_in_service):
    bag = write_run(tmp_path / "run")
    (bag / "metadata.yaml").unlink()                   # the recorder never closed it
    os.truncate(_mcap(bag), _mcap(bag).stat().st_size * 3 // 4)
    stand_in_service()
    assert main(["bag", "verify", str(bag)]) == EXIT_INCOMPLETE
    out = capsys.readouterr().out
    assert "how many the run made is unknown" in out and "the recorder did not close" in out
    assert "its writer did not close it" in out and "no metadata.yaml" in out


def test_a_complete_bag_passes_with_every_exchange_of_the_run(run_bag, capsys, stand_in_service):
    calls = stand_in_service()
    assert main(["bag", "verify", str(run_bag)]) == 0
    out = capsys.readouterr().out
    assert calls == list(range(N_RUN))
    assert (f"PASS: {N_RUN} of the {N_RUN} exchanges the run made compared, every response "
            f"within tolerance") in out
    assert f"metadata.yaml: {2 * N_RUN} events on {EVENT_TOPIC}, 2 per exchange" in out


def test_a_request_without_its_response_leaves_the_verify_incomplete(tmp_path, capsys,
                                                                     stand_in_service):
    bag = write_run(tmp_path / "run", drop_response_of=N_STEPS)
    stand_in_service()
    assert main(["bag", "verify", str(bag)]) == EXIT_INCOMPLETE
    out = capsys.readouterr().out
    assert "1 recorded requests had no recorded response" in out
    assert f"INCOMPLETE: only {N_STEPS} of the {N_RUN} exchanges to compare were compared" in out


def test_a_verify_that_compared_nothing_is_not_a_pass(tmp_path, capsys, stand_in_service):
    bag = write_run(tmp_path / "run", n_steps=0, drop_response_of=0)   # one unanswered request
    stand_in_service()
    assert main(["bag", "verify", str(bag)]) == 1
    out = capsys.readouterr().out
    assert "FAIL: no exchange was compared" in out and "PASS" not in out


def test_a_chunk_length_beyond_any_size_stops_the_reading_with_a_reason(run_bag, tmp_path):
    """A length field inside a record damaged to 2^64 - 1 (a chunk's data length: the
    flips of the test below can make one) is a corrupt record like any other: reading
    stops there with the reason, never with an exception."""
    bag_dir = shutil.copytree(run_bag, tmp_path / "damaged")
    path = _mcap(bag_dir)
    data = bytearray(path.read_bytes())
    pos = 8                                          # after the magic
    while data[pos] != 0x06:                         # the first chunk record
        _, length = struct.unpack_from("<BQ", data, pos)
        pos += 9 + length
    body = pos + 9       # start, end time, uncompressed size (8 each), CRC, compression
    (compression_length,) = struct.unpack_from("<I", data, body + 28)
    struct.pack_into("<Q", data, body + 32 + compression_length, 2**64 - 1)
    path.write_bytes(bytes(data))
    bag = Bag(bag_dir)
    assert list(bag.messages(decode=False)) == []    # the messages are in the chunks
    assert not bag.status.complete and bag.status.bytes_valid == pos
    assert f"record at byte {pos} (opcode 0x06) is corrupt: OverflowError" in bag.status.reason


def test_flipped_bytes_anywhere_give_incomplete_or_the_same_messages(run_bag, tmp_path):
    """Wherever 100 bytes are flipped, reading either stops with a reason (never an
    exception) or yields exactly the original messages: a flip never passes unnoticed
    into what a command reports (chunk and attachment CRCs, decompression, lengths)."""
    original = [(m.topic, m.log_time, m.data) for m in Bag(run_bag).messages(decode=False)]
    path = _mcap(run_bag)
    data = path.read_bytes()
    copy = tmp_path / "flipped.mcap"
    for start in range(8, len(data) - 100, max(1, len(data) // 40)):
        b = bytearray(data)
        for i in range(start, start + 100):
            b[i] ^= 0xFF
        copy.write_bytes(bytes(b))
        bag = Bag(copy)
        got = [(m.topic, m.log_time, m.data) for m in bag.messages(decode=False)]
        if bag.status.complete:
            assert got == original, f"flip at {start}: a complete read differs"
        else:
            assert got == original[:len(got)], f"flip at {start}: not a prefix"
            assert re.search(r"record at byte \d+|file ends at byte \d+", bag.status.reason)


def test_a_bag_whose_magic_is_damaged_is_incomplete_not_a_wrong_file(run_bag, tmp_path, capsys):
    """metadata.yaml says the recorder closed the bag: a file whose first bytes are
    damaged is an INCOMPLETE bag (read to byte 0), not 'not an MCAP file'."""
    bag = damage(run_bag, "cut to half", tmp_path / "damaged")
    path = _mcap(bag)
    data = bytearray(path.read_bytes())
    data[1] ^= 0xFF
    path.write_bytes(bytes(data))
    assert main(["bag", "info", str(bag), "--no-config"]) == EXIT_INCOMPLETE
    out = capsys.readouterr().out
    assert "does not start with the MCAP magic; read to byte 0 of" in out
    (tmp_path / "loose.mcap").write_bytes(bytes(data))          # no metadata.yaml: not a bag
    assert main(["bag", "info", str(tmp_path / "loose.mcap")]) == 2
    assert "is not an MCAP file (bad magic)" in capsys.readouterr().err
