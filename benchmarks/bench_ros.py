"""Lockstep co-simulation over ROS 2 vs the raw service round trip, same run.

1. Raw ping: an empty ``ComputeBearingForces`` request/response between two
   processes (EventsExecutor on both sides, loopback), round trips per second.
2. Lockstep: ``tribosim run --transport ros`` at the preset point (four processes,
   recording on), steps per second of the master's loop, and start-up time from
   the launcher's start to the master's first step.
3. The null lockstep (``bench_ros_floor.py``): the same four processes and messages
   with no physics and the leanest rclpy path, the ceiling of the protocol here.
Prints all three and the ratios (target: lockstep >= 50 % of the ping rate,
>= 2,500 steps/s).

    .venv/bin/python benchmarks/bench_ros.py [--steps N] [--pings N]
"""
from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("ROS_DOMAIN_ID", str(150 + os.getpid() % 50))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def ping_rate(n: int) -> tuple[float, list[float]]:
    import rclpy
    from rclpy.experimental import EventsExecutor
    from shaft_dynamics_node.ros_providers import spin_until
    from tribo_interfaces.srv import ComputeBearingForces
    from tribosim.processes import NodeProcess

    server = NodeProcess("ping_server", [sys.executable, str(ROOT / "benchmarks" / "ping_server.py")],
                         Path("/tmp") / f"ping_server_{os.getpid()}.log")
    try:
        assert server.wait_ready(30.0), "ping server did not start"
        rclpy.init()
        node = rclpy.create_node("ping_client")
        client = node.create_client(ComputeBearingForces, "bench_ping")
        executor = EventsExecutor()
        executor.add_node(node)
        assert client.wait_for_service(timeout_sec=30.0)
        req = ComputeBearingForces.Request()
        lat = []
        for i in range(n + 200):
            t = time.perf_counter()
            fut = client.call_async(req)
            assert spin_until(executor, fut.done, 5.0), "ping lost"
            if i >= 200:  # warm-up excluded
                lat.append(time.perf_counter() - t)
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown()
    finally:
        server.stop()
    return len(lat) / sum(lat), sorted(lat)


def lockstep(steps: int) -> tuple[float, float, float]:
    from tribosim.config import load_config
    from tribosim.ros_run import run_ros

    cfg = load_config(ROOT / "config" / "paper.yaml")
    sim = cfg.simulation
    cfg.raw["simulation"] = {**cfg.raw["simulation"], "duration": steps * sim.time_step}
    cfg = type(cfg)(cfg.raw, cfg.path)
    name = f"bench_ros_{os.getpid()}"
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        res = run_ros(cfg, run_name=name, record=True, quiet=True)
        log = (res.run_dir / "shaft_dynamics.log").read_text()
    finally:
        os.chdir(cwd)
    if res.returncode != 0:
        raise SystemExit(f"lockstep run failed: {res.message}")
    m = re.search(r"done: (\d+) steps in ([0-9.]+) s", log)
    rate = int(m.group(1)) / float(m.group(2))
    for d in (ROOT / "bags" / name, ROOT / "out" / name):
        shutil.rmtree(d, ignore_errors=True)
    return rate, res.startup_s, res.wall_s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--pings", type=int, default=5000)
    ap.add_argument("--null-steps", type=int, default=10000, help="null-lockstep steps (0: skip)")
    a = ap.parse_args()
    ping, lat = ping_rate(a.pings)
    p50, p99 = lat[len(lat) // 2], lat[min(len(lat) - 1, math.ceil(0.99 * len(lat)))]
    print(f"raw ping   : {ping:8.0f} round trips/s  (median {p50 * 1e6:.0f} us, p99 {p99 * 1e6:.0f} us, "
          f"{a.pings} calls)")
    rate, startup, wall = lockstep(a.steps)
    print(f"lockstep   : {rate:8.0f} steps/s over ROS ({a.steps} steps, recording on)")
    print(f"ratio      : {rate / ping:8.2f} of the raw ping rate (target >= 0.50)")
    print(f"start-up   : {startup:8.2f} s from launch to the first step; whole run {wall:.1f} s")
    if a.null_steps > 0:
        from bench_ros_floor import report_null_lockstep

        ceiling = report_null_lockstep(a.null_steps)
        print(f"ceiling    : {ceiling / ping:8.2f} of the raw ping rate for the null lockstep; the "
              f"project's lockstep is {rate / ceiling:.2f} of it")


if __name__ == "__main__":
    main()
