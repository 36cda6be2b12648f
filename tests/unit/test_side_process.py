"""The side process that writes a run's CSVs beside its figure (forked,
``tribosim.commands.run._write_results``) and the side thread that writes a ROS run's
result files beside the nodes' tear-down (``tribosim.launcher.run.run_ros``'s
``after_master``): ``tribosim.launcher.side_process``."""
from __future__ import annotations

import errno
import os
from pathlib import Path

import numpy as np
import pytest

from tribosim.launcher.side_process import SideProcess


def test_runs_in_another_process_with_this_ones_memory(tmp_path):
    data = np.arange(1000.0) ** 2          # reaches the child without pickling
    out = tmp_path / "child.txt"

    def work():
        out.write_text(f"{os.getpid()} {data.sum():.1f}")

    SideProcess(work).join()
    pid, total = out.read_text().split()
    assert int(pid) != os.getpid()
    assert float(total) == pytest.approx(float((np.arange(1000.0) ** 2).sum()), rel=0, abs=0)


def test_an_oserror_in_the_child_keeps_errno_and_file_name(tmp_path):
    target = tmp_path / "missing" / "f.csv"
    with pytest.raises(FileNotFoundError) as info:
        SideProcess(lambda: target.write_text("x")).join()
    assert info.value.errno == errno.ENOENT
    assert info.value.filename == str(target)


def test_an_exception_that_does_not_pickle_comes_back_as_its_text():
    class Local(Exception):       # a local class does not pickle
        pass

    def work():
        raise Local("the reason")

    with pytest.raises(RuntimeError, match="Local: the reason"):
        SideProcess(work).join()


def test_a_child_that_dies_without_a_report_is_an_error():
    with pytest.raises(RuntimeError, match="status 3"):
        SideProcess(lambda: os._exit(3)).join()


def test_without_fork_the_function_runs_in_the_caller_at_join(monkeypatch):
    monkeypatch.delattr(os, "fork")
    ran = []
    side = SideProcess(lambda: ran.append(os.getpid()))
    assert ran == []
    side.join()
    assert ran == [os.getpid()]


def _result():
    from tribosim.config import load_config
    from tribosim.cosim import CoSimulation

    cfg = load_config().with_overrides(model="dry", duration=4e-4)
    return CoSimulation(cfg).run()


def test_result_files_are_the_same_forked_or_not(tmp_path, monkeypatch):
    from tribosim.commands.run import RESULT_FILES, _write_results

    res = _result()
    _write_results(res, tmp_path / "forked", 0.5)
    monkeypatch.delattr(os, "fork")
    _write_results(res, tmp_path / "here", 0.5)
    for f in [*RESULT_FILES, "timeseries_rollers.csv"]:
        if f.endswith((".csv", ".json")):
            assert (tmp_path / "forked" / f).read_bytes() == (tmp_path / "here" / f).read_bytes(), f
        else:
            assert (tmp_path / "forked" / f).stat().st_size > 0, f


def test_a_csv_that_cannot_be_written_removes_every_file_of_the_call(tmp_path):
    from tribosim.commands.run import RESULT_FILES, _write_results

    run_dir = tmp_path / "r"
    (run_dir / "timeseries_rollers.csv").mkdir(parents=True)   # the child's second file
    with pytest.raises(IsADirectoryError) as info:
        _write_results(_result(), run_dir, 0.5)
    assert Path(info.value.filename).name == "timeseries_rollers.csv"
    # everything the call created is gone; the folder in the way was there before
    assert [f for f in RESULT_FILES if (run_dir / f).exists()] == ["timeseries_rollers.csv"]
    assert (run_dir / "timeseries_rollers.csv").is_dir()


def test_thread_mode_runs_in_this_process_and_hands_objects_back():
    """run_ros's after_master runs beside the tear-down, in the launcher's memory."""
    out = []
    side = SideProcess(lambda: out.append(os.getpid()), mode="thread")
    side.join()
    assert out == [os.getpid()]


def test_thread_mode_raises_the_exception_itself():
    """The same object, not a copy: an OSError keeps its errno and file name."""
    error = OSError(28, "No space left on device", "out/run/timeseries.csv")

    def fail():
        raise error

    side = SideProcess(fail, mode="thread")
    with pytest.raises(OSError) as info:
        side.join()
    assert info.value is error and info.value.filename == "out/run/timeseries.csv"
    side.join()                   # joined: nothing more to raise


def test_an_unknown_mode_is_refused_naming_it():
    with pytest.raises(ValueError, match="mode = 'process': expected 'fork' or 'thread'"):
        SideProcess(lambda: None, mode="process")
