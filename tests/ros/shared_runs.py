"""ROS co-simulation runs shared between the ROS test modules (session fixtures in
tests/ros/conftest.py), and the launcher helpers they and test_run_lifetime.py use.

A four-process ROS run takes several seconds on this 2-core machine; the suite used to
start one per test module for the same kind of assertion (the ROS run equals the
in-process run, the bag holds every exchange). Each run below is made once per
session, by ``tribosim run --transport ros`` as a user runs it, and every test that
needs such a run asserts on its files:

- ``lockstep_run``: the preset, lubricated, K = 1, 400 steps, recorded
  (test_cosim_ros.py, test_bag_tools.py);
- ``model_pair_runs``: two runs at once in one ROS_DOMAIN_ID, dry at 6000 rpm and
  lubricated at 12,500 rpm (so a mix-up shows), K = 10 (the preset's), 400 steps,
  per-roller states every 50 steps, the lubricated one with ``--roller-topic``
  (test_run_lifetime.py, test_exchange_ros.py).

Every run has ended (launcher and nodes) when its fixture returns: no process outlives
it, and the suite's domain and localhost discovery (tests/conftest.py) are inherited.
Under pytest-xdist (pytest.ini) each session fixture is still made once for the whole
suite (:func:`launch_once`): the first worker that needs it launches the runs, in its
own domain, into a folder all workers share; a worker that needs it meanwhile waits
for them and reads the same files.
"""
from __future__ import annotations

import fcntl
import json
import os
import signal
import subprocess
import sys
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

TRIBOSIM = str(Path(sys.executable).parent / "tribosim")
TIME_STEP = 5e-6            # s, the preset's


class Launcher(subprocess.Popen):
    """``tribosim run --transport ros ARGS`` with its output collected by a thread."""

    def __init__(self, args, cwd, env=None):
        super().__init__([TRIBOSIM, "run", "--transport", "ros", *args], cwd=cwd,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         env={**os.environ, **(env or {})}, start_new_session=True)
        self.lines: list[str] = []
        self._pump = threading.Thread(target=lambda: self.lines.extend(self.stdout), daemon=True)
        self._pump.start()

    @property
    def text(self) -> str:
        return "".join(self.lines)


def finish(p: Launcher, timeout: float) -> str:
    """Wait for the launcher (SIGKILL to its group and fail after ``timeout`` s)."""
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        raise AssertionError(f"tribosim run did not finish in {timeout} s:\n{p.text}") from None
    p._pump.join(timeout=10)
    return p.text


@dataclass
class SharedRun:
    """A finished ROS run: the configuration it was given (as the CLI builds it from its
    options), the launcher's folder (``bags/`` and ``out/`` there), its files."""

    cfg: object                 # tribosim.config.Config
    work: Path
    run_dir: Path               # out/<name>/: result.npz, params.yaml, config.yaml, logs
    bag_dir: Path               # bags/<name>/
    roller_topic: bool          # started with --roller-topic
    returncode: int
    output: str                 # the launcher's stdout and stderr

    @property
    def n_steps(self) -> int:
        return round(self.cfg.simulation.duration / self.cfg.simulation.time_step)


def cli_config(config_file: Path | None = None, *, speed_rpm: float | None = None,
               model: str | None = None, duration: float | None = None,
               exchange_every: int | None = None):
    """The Config ``tribosim run --config FILE --speed ... --model ... --duration ...
    --exchange-every ...`` runs (tribosim.commands.run: the same overrides, the speed
    in rpm times tribosim.config.RPM)."""
    from tribosim.config import RPM, load_config

    return load_config(config_file).with_overrides(
        speed=speed_rpm * RPM if speed_rpm is not None else None, model=model,
        duration=duration, exchange_every=exchange_every)


def _cli_args(speed_rpm, model, duration, exchange_every) -> list[str]:
    args = []
    for flag, v in (("--speed", speed_rpm), ("--model", model), ("--duration", duration),
                    ("--exchange-every", exchange_every)):
        if v is not None:
            args += [flag, str(v)]
    return args


def launch_runs(work: Path, runs: dict[str, dict], config_file: Path | None = None,
                timeout: float = 300.0) -> dict[str, SharedRun]:
    """Start ``tribosim run --transport ros`` once per entry of ``runs`` (name ->
    options: speed_rpm, model, duration, exchange_every, roller_topic, and ``args``: more
    command-line arguments), all at once in ``work``, and wait for every one; returns
    name -> :class:`SharedRun` (its ``cfg`` from the first five options)."""
    procs = {}
    try:
        for name, o in runs.items():
            args = _cli_args(o.get("speed_rpm"), o.get("model"), o.get("duration"),
                             o.get("exchange_every"))
            if config_file is not None:
                args += ["--config", str(config_file)]
            if o.get("roller_topic"):
                args.append("--roller-topic")
            args += o.get("args", [])
            procs[name] = Launcher([*args, "--name", name, "--out", "out"], work)
        outs = {name: finish(p, timeout) for name, p in procs.items()}
    finally:
        for p in procs.values():            # a failed finish(): the others go too
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    return {name: _shared_run(work, name, o, config_file, procs[name].returncode, outs[name])
            for name, o in runs.items()}


def _shared_run(work: Path, name: str, o: dict, config_file: Path | None, returncode: int,
                output: str) -> SharedRun:
    return SharedRun(
        cli_config(config_file, speed_rpm=o.get("speed_rpm"), model=o.get("model"),
                   duration=o.get("duration"), exchange_every=o.get("exchange_every")),
        work, work / "out" / name, work / "bags" / name, bool(o.get("roller_topic")),
        returncode, output)


def launch_once(tmp_path_factory, key: str, runs: dict[str, dict],
                simulation: dict | None = None, timeout: float = 300.0) -> dict[str, SharedRun]:
    """:func:`launch_runs` of ``runs`` (with a --config of the preset with the
    ``simulation`` fields replaced, :func:`write_config`, if given) once per test
    session, also when pytest-xdist splits the session between worker processes.

    In ``<base temp>/shared_<key>`` (base temp: the one of the session, or under xdist
    the folder of the run that holds every worker's own), under an ``flock`` on
    ``shared_<key>.lock``: the first caller launches the runs and writes what they gave
    (exit code, output) to ``runs.json``; a later caller, in the same or another
    worker, waits for the lock and reads it. A launch that failed (a run that did not
    finish in ``timeout`` s) fails every caller with its message."""
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent
    work = root / f"shared_{key}"
    manifest = work / "runs.json"
    with open(root / f"shared_{key}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)        # released when the file is closed
        if not manifest.is_file():
            work.mkdir()
            config_file = write_config(work, **simulation) if simulation else None
            try:
                done = launch_runs(work, runs, config_file, timeout)
                record = {"config_file": config_file and str(config_file),
                          "runs": {n: {"options": runs[n], "returncode": r.returncode,
                                       "output": r.output} for n, r in done.items()}}
            except AssertionError as exc:
                record = {"error": str(exc)}
            manifest.write_text(json.dumps(record))
    record = json.loads(manifest.read_text())
    if "error" in record:
        raise AssertionError(record["error"])
    config_file = record["config_file"] and Path(record["config_file"])
    return {n: _shared_run(work, n, r["options"], config_file, r["returncode"], r["output"])
            for n, r in record["runs"].items()}


def write_config(work: Path, **simulation) -> Path:
    """The preset with some ``simulation`` fields replaced, as a --config file."""
    from tribosim.config import load_yaml

    raw = load_yaml()
    raw["simulation"] = {**raw["simulation"], **simulation}
    path = work / "config.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def assert_identical_columns(got: dict, ref: dict) -> None:
    """Same columns, each equal bit for bit (``CoSimResult.columns()`` of two runs)."""
    assert set(got) == set(ref)
    for name in ref:
        np.testing.assert_array_equal(np.asarray(got[name]), np.asarray(ref[name]),
                                      err_msg=name)


def assert_equal_columns(got: dict, ref: dict) -> None:
    """Same columns, shapes and finite entries; floats within 1e-9 relative (bit-identical
    in practice: the lockstep test's allowance), the rest equal."""
    assert set(got) == set(ref)
    for name, r in ref.items():
        r, g = np.asarray(r), np.asarray(got[name])
        assert g.shape == r.shape, name
        if np.issubdtype(r.dtype, np.floating):
            scale = np.maximum(np.abs(r), np.finfo(float).tiny)
            ok = np.isfinite(r)
            assert np.array_equal(np.isfinite(g), ok), name
            rel = np.abs(g[ok] - r[ok]) / scale[ok]
            assert rel.max(initial=0.0) <= 1e-9, f"{name}: relative difference {rel.max()}"
        else:
            assert np.array_equal(g, r), name
