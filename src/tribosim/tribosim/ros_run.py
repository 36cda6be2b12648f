"""``tribosim run --transport ros``: the co-simulation as four ROS 2 processes.

Starts, each in its own process, the recorder (unless ``--no-record``), the bearing
service, the excitation publisher and the shaft master, all fed the same
``ros__parameters`` file generated from the shared configuration; waits for the
master to finish; stops the others cleanly (SIGINT, the recorder last so it
closes the bag with everything); prints the run summary.

Files of a run ``NAME``: ``bags/NAME/`` (metadata.yaml + .mcap) and
``out/NAME/`` (params.yaml, config.yaml, result.npz, the nodes' logs).
"""
from __future__ import annotations

import datetime as _dt
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

import yaml

from .config import RPM, Config
from .processes import NodeProcess, executable

#: Where runs land, relative to the current directory.
BAGS_DIR = Path("bags")
OUT_DIR = Path("out")


@dataclass
class RosRunResult:
    """Outcome of a ROS co-simulation run."""

    returncode: int
    run_dir: Path
    bag_dir: Optional[Path]
    result_file: Path
    startup_s: float      # launcher start to the master's first step, s
    wall_s: float         # whole run, s
    message: str = ""


def default_run_name(config: Config) -> str:
    sim = config.simulation
    rpm = sim.speed / RPM
    stamp = _dt.datetime.now().strftime("%Y%m%d_%H%M%S")
    return f"{stamp}_{sim.model}_{rpm:.0f}rpm"


def write_run_files(config: Config, run_dir: Path) -> tuple[Path, Path]:
    """The effective configuration and the ros__parameters document of a run."""
    from tribo_bearing_node.ros_params import params_document

    run_dir.mkdir(parents=True, exist_ok=True)
    raw: dict[str, Any] = dict(config.raw)
    raw["simulation"] = config.simulation.model_dump()
    config_file = run_dir / "config.yaml"
    config_file.write_text(yaml.safe_dump(raw, sort_keys=False))
    params_file = run_dir / "params.yaml"
    params_file.write_text(yaml.safe_dump(params_document(raw), sort_keys=False))
    return config_file, params_file


def run_ros(config: Config, run_name: Optional[str] = None, record: bool = True,
            timeout: float = 2.0, quiet: bool = False,
            startup_timeout: float = 60.0, out_dir: Path = OUT_DIR,
            bags_dir: Path = BAGS_DIR) -> RosRunResult:
    """Run the ROS co-simulation of ``config`` and wait for it (see module doc)."""
    name = run_name or default_run_name(config)
    run_dir = Path(out_dir) / name
    bag_dir = Path(bags_dir) / name if record else None
    if bag_dir is not None and bag_dir.exists():
        raise ValueError(f"bag {str(bag_dir)!r} already exists: choose another --bag NAME")
    config_file, params_file = write_run_files(config, run_dir)
    result_file = run_dir / "result.npz"
    model = config.simulation.model
    ros_args = ["--ros-args", "--params-file", str(params_file), "-p", "use_sim_time:=true"]
    t0 = time.monotonic()
    first_step = [None]
    procs: list[NodeProcess] = []

    def on_line(node: str, line: str) -> None:
        if node == "shaft_dynamics" and line.startswith("STEP0") and first_step[0] is None:
            first_step[0] = time.monotonic()
        if quiet:
            return
        if node == "shaft_dynamics" and not line.startswith("STEP0"):
            print(f"[{node}] {line}", flush=True)
        elif "ERROR" in line or "error" in line:
            print(f"[{node}] {line}", file=sys.stderr, flush=True)

    def start(node: str, argv: list[str]) -> NodeProcess:
        p = NodeProcess(node, argv, run_dir / f"{node}.log", on_line)
        procs.append(p)
        return p

    master = None
    try:
        if record:
            bag_dir.parent.mkdir(parents=True, exist_ok=True)
            start("recorder", [executable("recorder"), "--bag", str(bag_dir),
                               "--config", str(config_file), *ros_args])
        start("bearing_service", [executable("bearing_service"), *ros_args,
                                  "-p", f"model:={model}"])
        start("excitation", [executable("excitation"), *ros_args,
                             "-p", f"expected_subscribers:={2 if record else 1}"])
        master = start("shaft_dynamics", [
            executable("shaft_dynamics"), *ros_args, "-p", f"model:={model}",
            "-p", f"timeout:={float(timeout)}", "-p", f"wait_for_recorder:={str(record).lower()}",
            "-p", f"result_file:={result_file}",
            "-p", f"startup_timeout:={float(startup_timeout)}"])
        rc = master.wait()
    except KeyboardInterrupt:
        rc = 130
    finally:
        # the master first (if still running), then the servers, the recorder last
        order = [p for p in procs if p is master] + \
                [p for p in procs if p.name not in ("shaft_dynamics", "recorder")] + \
                [p for p in procs if p.name == "recorder"]
        codes = {p.name: p.stop() for p in order}
    wall = time.monotonic() - t0
    message = "" if rc == 0 else (master.tail(5) if master else "")
    if rc == 0 and record and codes.get("recorder") not in (0, None):
        rc, message = 1, f"recorder exited with {codes['recorder']}: " + procs[0].tail(5)
    startup = (first_step[0] - t0) if first_step[0] else float("nan")
    return RosRunResult(rc, run_dir, bag_dir, result_file, startup, wall, message)
