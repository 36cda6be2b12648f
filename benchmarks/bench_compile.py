"""Benchmark of the numba compile budget: every entry point with a cold cache against
the same entry point warm, in one run.

For each entry point the command runs twice in a fresh, empty ``NUMBA_CACHE_DIR``: the
first run compiles every kernel it reaches (a new clone, a new host, a Dask worker, an
edit of a kernel's source), the second loads them from that cache (the baseline: the
same work, nothing to compile). Entry points:

* ``bearing CLI`` -- ``tribosim bearing --speed 12500 --load 1500 0`` (wall time);
* ``embedded run`` -- ``tribosim run --transport embedded --duration 0.001`` (wall);
* ``ROS run start-up`` -- ``tribosim run --transport ros --duration 0.001 --no-record``:
  the launcher's start-up figure (its start to the master's first step: the kernel
  compile step, the nodes' start and discovery);
* ``<node> start-up`` -- each node started on its own with the preset's parameters file
  (``tribosim params``), from its start to its kernels loaded (``STATE loaded``, or
  ``READY`` for a node without that line), then stopped: what a node started by hand
  or on another host costs.

Targets (issue "Seconds, not minutes"): bearing CLI <= 20 s, embedded run <= 40 s, ROS
run start-up <= 60 s, cold.

Run: .venv/bin/python benchmarks/bench_compile.py [--only NAME ...] [--checkout DIR]
(``--checkout`` runs the commands of another checkout's venv, e.g. a baseline commit's,
with this script's method.)
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STARTUP = re.compile(r"start-up ([0-9.]+) s")


def _env(cache: Path, domain: int) -> dict[str, str]:
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(cache)
    env["ROS_DOMAIN_ID"] = str(domain)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    return env


def timed(argv: list[str], env: dict[str, str], cwd: Path, figure=None) -> float:
    """Wall time of ``argv`` (s), or the figure ``figure(stdout)`` returns; fails loudly."""
    t0 = time.monotonic()
    proc = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True, timeout=1200)
    wall = time.monotonic() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited with {proc.returncode}:\n"
                         f"{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return figure(proc.stdout) if figure else wall


def node_start(argv: list[str], env: dict[str, str], cwd: Path) -> float:
    """Seconds from starting the node ``argv`` to its kernels loaded (``STATE loaded``)
    or, for a node without kernels, ``READY``; then SIGINT to its process group."""
    t0 = time.monotonic()
    proc = subprocess.Popen(argv, env=env, cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    seen = []
    try:
        for line in proc.stdout:
            seen.append(line)
            if line.startswith("STATE loaded") or line.strip() == "READY":
                return time.monotonic() - t0
        raise SystemExit(f"{argv[0]} exited with {proc.wait()} before it was ready:\n"
                         + "".join(seen[-20:]))
    finally:
        try:
            os.killpg(proc.pid, signal.SIGINT)
            proc.wait(timeout=10)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(proc.pid, signal.SIGKILL)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checkout", type=Path, default=ROOT,
                    help="checkout whose .venv commands are timed (default this one)")
    ap.add_argument("--only", nargs="+", default=None, metavar="NAME",
                    help="entry points: bearing embedded ros bearing_service excitation "
                         "shaft_dynamics (default all)")
    args = ap.parse_args()
    root = args.checkout.resolve()
    bin_ = root / ".venv" / "bin"
    work = Path(tempfile.mkdtemp(prefix="bench_compile_"))
    params = work / "params.yaml"
    subprocess.run([str(bin_ / "tribosim"), "params", "--duration", "0.001", "--out",
                    str(params)], cwd=root, check=True, capture_output=True)
    out = str(work / "out")

    def startup(stdout: str) -> float:
        m = STARTUP.search(stdout)
        if not m:
            raise SystemExit(f"no start-up figure in:\n{stdout[-2000:]}")
        return float(m.group(1))

    entries = {
        "bearing": ("bearing CLI", lambda env: timed(
            [str(bin_ / "tribosim"), "bearing", "--speed", "12500", "--load", "1500", "0"],
            env, root)),
        "embedded": ("embedded run (0.001 s)", lambda env: timed(
            [str(bin_ / "tribosim"), "run", "--transport", "embedded", "--duration", "0.001",
             "--out", out, "--name", f"e{time.monotonic_ns()}"], env, root)),
        "ros": ("ROS run start-up", lambda env: timed(
            [str(bin_ / "tribosim"), "run", "--transport", "ros", "--duration", "0.001",
             "--no-record", "--out", out, "--name", f"r{time.monotonic_ns()}"], env, root,
            figure=startup)),
    }
    for node in ("bearing_service", "excitation", "shaft_dynamics"):
        entries[node] = (f"{node} start-up (alone)", lambda env, n=node: node_start(
            [str(bin_ / n), "--ros-args", "--params-file", str(params)], env, root))
    names = args.only or list(entries)
    rows = []
    for i, name in enumerate(names):
        what, fn = entries[name]
        cache = work / f"cache_{name}"
        cache.mkdir()
        env = _env(cache, 60 + i)
        cold = fn(env)
        warm = fn(env)
        rows.append((what, cold, warm))
        print(f"{what}: cold {cold:.1f} s, warm {warm:.1f} s", flush=True)
    print("\n| entry point | cold cache, s | warm cache, s |\n| --- | --- | --- |")
    for what, cold, warm in rows:
        print(f"| {what} | {cold:.1f} | {warm:.1f} |")
    print(f"\ncheckout {root}, load average {os.getloadavg()[0]:.1f} at the end")
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
