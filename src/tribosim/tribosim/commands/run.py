"""``tribosim run``: run the co-simulation, in-process (``embedded``) or over ROS 2.

Example::

    tribosim run --transport embedded --speed 12500 --model lubricated --duration 0.05

Speed in rpm at the edge. The embedded transport runs :class:`tribosim.cosim.
CoSimulation` (fused numba loop by default, ``--path provider`` for the per-step
provider protocol the ROS transport uses) and writes into ``<out>/<run name>/``:
``timeseries.csv`` (+ ``timeseries_rollers.csv``), ``result.npz``, ``result.png``
and ``summary.json``; it prints the steady-state summary (last half of the run).
``--transport ros`` starts the ROS 2 nodes (``tribosim.launcher.run``).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import inspect
import math
import os
import sys
import threading
from pathlib import Path

from tribo_common.units import RPM
from tribosim.cli import request_fast_exit
from tribosim.launcher.nodes import parse_nodes
from tribosim.launcher.side_process import SideProcess, join_quietly

from .options import add_config, add_operating_point, add_time_step, config_with_overrides

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).


#: Defaults of the ROS transport's time-outs, s.
DEFAULT_TIMEOUT = 2.0
DEFAULT_STARTUP_TIMEOUT = 300.0
#: Options that only the ROS transport uses (dest -> option), and those only the
#: embedded one uses: given with the other transport, they are refused.
ROS_ONLY = {"bag": "--bag", "no_record": "--no-record", "roller_topic": "--roller-topic",
            "timeout": "--timeout", "startup_timeout": "--startup-timeout", "nodes": "--nodes",
            "namespace": "--namespace"}
EMBEDDED_ONLY = {"path": "--path", "progress": "--progress"}


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--transport", choices=("embedded", "ros"), default="embedded",
                        help="in-process (embedded, default) or ROS 2 nodes (ros)")
    add_operating_point(parser)
    add_time_step(parser)
    parser.add_argument("--exchange-every", type=int, default=None, metavar="K",
                        help="communication step: exchange with the bearing every K steps, "
                             "its tangent model in between (default simulation.exchange_every;"
                             " 1 = lockstep)")
    parser.add_argument("--exchange-delay", type=int, default=None, metavar="D",
                        help="pipelined exchange: apply the answer of the exchange D "
                             "exchanges earlier, extrapolated, while up to D requests are "
                             "outstanding (default simulation.exchange_delay; 0 = lockstep; "
                             "linearly implicit mode only)")
    add_config(parser)
    parser.add_argument("--out", default="out", metavar="DIR",
                        help="output folder (default out/); files go to DIR/NAME/")
    parser.add_argument("--name", default=None, metavar="NAME",
                        help="run name, a plain name (default <timestamp>_<model>_<rpm>rpm)")
    parser.add_argument("--path", choices=("auto", "fused", "provider"), default="auto",
                        help="embedded: fused numba loop or per-step providers (default auto)")
    parser.add_argument("--steady-fraction", type=float, default=0.5, metavar="F",
                        help="summary over the last F of the run (default 0.5)")
    parser.add_argument("--progress", action="store_true", help="embedded: show a progress bar")
    parser.add_argument("--bag", default=None, metavar="NAME",
                        help="ros: record into bags/NAME/, or into the folder NAME when it "
                             "holds a '/' (e.g. /data/bags/run1); default: bags/<run name>")
    parser.add_argument("--no-record", action="store_true",
                        help="ros: do not record a bag")
    parser.add_argument("--roller-topic", action="store_true",
                        help="ros: the master also publishes /roller_states (the per-roller "
                             "states are in the bag's service events either way)")
    parser.add_argument("--timeout", type=float, default=None, metavar="S",
                        help=f"ros: peer silence timeout, s (default {DEFAULT_TIMEOUT:g})")
    parser.add_argument("--startup-timeout", type=float, default=None, metavar="S",
                        help=f"ros: time the master waits for every peer at start-up, s "
                             f"(default {DEFAULT_STARTUP_TIMEOUT:g}: a cold numba cache "
                             f"compiles for minutes)")
    parser.add_argument("--nodes", default=None, metavar="LIST",
                        help="ros: start only these nodes here (comma-separated subset of "
                             "recorder,bearing,excitation,master; default all) and wait for "
                             "the others from another host; prints the command for them")
    parser.add_argument("--namespace", default=None, metavar="NS",
                        help="ros: join the run with this namespace (its identity, "
                             "/tribosim_<8 hex>) instead of a new one")


#: Fewest integration steps a run may have (a steady-state summary needs a few).
MIN_STEPS = 3


def _given(args: argparse.Namespace, dest: str) -> bool:
    """Whether an option was given (its value differs from the parser's "not given")."""
    value = getattr(args, dest, None)
    return value not in (None, False) and not (dest == "path" and value == "auto")


def check_options(args: argparse.Namespace) -> None:
    """Validate the options before any work starts (ValueError names option and value).

    Every option takes effect or is refused: one that the chosen transport does not
    use (:data:`ROS_ONLY`, :data:`EMBEDDED_ONLY`), ``--bag`` with ``--no-record`` or
    with ``--nodes`` that leave the recorder to another host, a ``--name`` that is a
    path.
    """
    for name in ("timeout", "startup_timeout", "duration", "time_step"):
        value = getattr(args, name, None)
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"--{name.replace('_', '-')} = {value!r}: expected a finite "
                             f"value > 0 s")
    transport = getattr(args, "transport", "embedded")
    unused = EMBEDDED_ONLY if transport == "ros" else ROS_ONLY
    given = [opt for dest, opt in unused.items() if _given(args, dest)]
    if given:
        other = "embedded" if transport == "ros" else "ros"
        raise ValueError(f"{'/'.join(given)} with --transport {transport}: "
                         f"{'it applies' if len(given) == 1 else 'they apply'} only to "
                         f"--transport {other}; expected --transport {other}, or "
                         f"{'it' if len(given) == 1 else 'them'} left out")
    name = getattr(args, "name", None)
    if name is not None and (not name or "/" in name or name in (".", "..")):
        raise ValueError(f"--name = {name!r}: expected a plain run name (no '/'); the run's "
                         f"folder is chosen with --out, the bag's with --bag")
    bag = getattr(args, "bag", None)
    if bag is not None and (not bag or bag.endswith("/") or Path(bag).name in (".", "..")):
        raise ValueError(f"--bag = {bag!r}: expected a bag name, or the path of the bag "
                         f"folder to create")
    if transport == "ros":
        from tribosim.launcher.run import check_namespace

        roles = parse_nodes(getattr(args, "nodes", None), not getattr(args, "no_record", False))
        if bag is not None and getattr(args, "no_record", False):
            raise ValueError(f"--bag {bag!r} with --no-record: a run without a recorder "
                             f"writes no bag; expected one of the two")
        if bag is not None and "recorder" not in roles:
            raise ValueError(f"--bag {bag!r} with --nodes {args.nodes!r}: the recorder runs "
                             f"on another host and names its bag there; expected --bag "
                             f"left out here")
        if getattr(args, "namespace", None) is not None:
            check_namespace(args.namespace)
    f = args.steady_fraction
    if not (math.isfinite(f) and 0.0 < f < 1.0):
        raise ValueError(f"--steady-fraction = {f!r}: expected a fraction in (0, 1)")


def check_steps(sim) -> None:
    """The run must have at least MIN_STEPS steps of simulation.time_step."""
    n = sim.duration / sim.time_step
    if n < MIN_STEPS - 1e-9:
        raise ValueError(f"--duration = {sim.duration!r} s: expected at least {MIN_STEPS} time "
                         f"steps of {sim.time_step!r} s (>= {MIN_STEPS * sim.time_step:.3g} s)")


def run(args: argparse.Namespace) -> int:
    check_options(args)
    cfg = config_with_overrides(args)
    _warn_dry_exchange(cfg)
    check_steps(cfg.simulation)
    if args.transport == "ros":
        return _run_ros(cfg, args)
    from tribosim.cosim import CoSimulation
    from tribosim.kernels import ensure_kernels

    sim = cfg.simulation
    name = args.name or (f"{_dt.datetime.now().strftime('%Y%m%d_%H%M%S')}_{sim.model}_"
                         f"{sim.speed / RPM:.0f}rpm")
    run_dir = Path(args.out) / name
    _check_out_dir(run_dir)
    # on a new machine: compile the run's kernels first, saying so (tribosim.kernels)
    ensure_kernels(cfg, ("run",) if args.path == "provider" else ("embedded",))
    cs = CoSimulation(cfg)
    print(f"embedded co-simulation: {sim.model} model, {sim.speed / RPM:.0f} rpm, "
          f"{sim.duration} s in steps of {sim.time_step} s, {cs.driver.system.n_dof} shaft DOFs, "
          f"exchange with the bearing every {sim.exchange_every} steps")
    res = cs.run(sim.duration, progress=args.progress, path=args.path)
    _write_results(res, run_dir, args.steady_fraction)
    print(res.summary_text(args.steady_fraction))
    print(f"({res.metadata['path']} path) results written to {run_dir}/: timeseries.csv, "
          f"timeseries_rollers.csv, result.npz, result.png, summary.json")
    return 0


def _warn_dry_exchange(cfg) -> None:
    """The accuracy study keeps each model within 1 % of the lockstep up to the K that
    ``exchange_every: auto`` takes for it at the run's exchange delay
    (``tribo_common.simulation.auto_exchange_every``, docs/design/communication_step.md):
    say so when a run exchanges less often."""
    from tribo_common.simulation import auto_exchange_every

    sim = cfg.simulation
    largest = auto_exchange_every(sim.model, sim.exchange_delay)
    if sim.exchange_every > largest:
        delay = f" at exchange delay d = {sim.exchange_delay}" if sim.exchange_delay else ""
        print(f"note: {sim.model} model with exchange_every = {sim.exchange_every}{delay}: "
              f"envelopes may deviate by more than 1 % from the lockstep (accuracy study: "
              f"the {sim.model} model stays within 1 % up to K = {largest}{delay}); use "
              f"--exchange-every {largest} or less for reference results", flush=True)


def _run_ros(cfg, args: argparse.Namespace) -> int:
    try:
        from tribosim.launcher.run import run_ros
    except ImportError as exc:
        print(f"tribosim run: error: --transport ros is not available ({exc}); "
              f"use --transport embedded", file=sys.stderr)
        return 2
    first = next(iter(inspect.signature(run_ros).parameters), "")
    if first == "args":                      # a launcher that parses the namespace itself
        return int(run_ros(args) or 0)
    print(f"ROS co-simulation: exchange with the bearing every {cfg.simulation.exchange_every} "
          f"steps (simulation.exchange_every / --exchange-every)", flush=True)
    record = not args.no_record
    written: list = []      # the run's CoSimResult, once its files are written

    def write_files(result_file: Path) -> None:
        """The result files, written while the servers and the recorder shut down."""
        from tribosim.cosim_result import CoSimResult

        res = CoSimResult.from_npz(result_file)
        _write_results(res, result_file.parent, args.steady_fraction, npz=False)
        written.append(res)

    result = run_ros(cfg, run_name=args.name, bag=args.bag, record=record,
                     timeout=DEFAULT_TIMEOUT if args.timeout is None else args.timeout,
                     out_dir=Path(args.out),
                     startup_timeout=(DEFAULT_STARTUP_TIMEOUT if args.startup_timeout is None
                                      else args.startup_timeout), namespace=args.namespace,
                     nodes=parse_nodes(args.nodes, record), after_master=write_files,
                     roller_topic=args.roller_topic, while_running=prepare_result_files)
    # nodes stopped, files written, the status watch's ROS context shut down: nothing
    # is left for the interpreter's finalisation (tribosim.cli.request_fast_exit)
    request_fast_exit()
    if result.returncode != 0:
        if written:         # the master succeeded but another node failed at the end
            _remove_results(result.run_dir)
        print(f"tribosim run: ROS co-simulation failed (exit {result.returncode}): "
              f"{result.message}")
        return int(result.returncode)
    if result.message:                      # the remote master's outcome
        print(f"run outcome: {result.message}")
    startup = f" (start-up {result.startup_s:.2f} s)" if math.isfinite(result.startup_s) else ""
    print(f"ROS co-simulation done in {result.wall_s:.2f} s{startup};"
          f" results in {result.run_dir}" + (f", bag {result.bag_dir}" if result.bag_dir else ""))
    if not written and result.result_file.is_file():    # a remote master's run
        write_files(result.result_file)
    if written:
        print(written[0].summary_text(args.steady_fraction))
        print(f"results written to {result.run_dir}/: timeseries.csv, timeseries_rollers.csv, "
              f"result.npz, result.png, summary.json, params.yaml, config.yaml, node logs")
        if result.bag_dir:
            print(f"bag: {result.bag_dir}/ (inspect with: tribosim bag info {result.bag_dir})")
    return 0


def prepare_result_files() -> None:
    """Import what :func:`_write_results` needs (the result type, matplotlib with its
    Agg backend and pyplot: a large part of a second) while a ROS run steps and the
    launcher only waits, instead of after the master, where the result files are the
    run's tail.

    The calling thread first lowers its own priority (Linux: nice 19 for this thread
    only), so the import takes only the CPU the nodes leave idle: at normal priority it
    competes with them and slows the stepping (docs/design/communication_step.md 16.8).
    A failed import is left to the result files to report.
    """
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), 19)
    except (AttributeError, OSError):       # not Linux: the import at normal priority
        pass
    try:
        from tribosim.cosim_result import CoSimResult  # noqa: F401 - imported for later

        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401 - imported for later
    except Exception:  # noqa: BLE001 - preparation only: the figure reports its own error
        pass


def _check_out_dir(run_dir: Path) -> None:
    """Fail before the run when its folder cannot be written (names the path)."""
    from tribosim.launcher.run import check_output_dirs

    check_output_dirs(run_dir, None, out_option=f"--out {str(run_dir.parent)!r}")


#: The result files of a run, in the order they are written.
RESULT_FILES = ("timeseries.csv", "timeseries_rollers.csv", "result.npz", "result.png",
                "summary.json")


def _remove_results(run_dir: Path) -> None:
    """Remove the files :func:`_write_results` writes, except the master's result.npz."""
    for f in RESULT_FILES:
        if f != "result.npz":
            (run_dir / f).unlink(missing_ok=True)


def _write_results(res, run_dir: Path, steady_fraction: float, npz: bool = True) -> None:
    """The files of a run, whatever its transport (``npz=False``: ``result.npz`` is
    there already, the ROS master's, which ``res`` was read from).

    On an OSError (disk full, permission) the files this call created are removed --
    a partial CSV is worse than none -- and the error propagates (the CLI names the path).
    """
    run_dir.mkdir(parents=True, exist_ok=True)
    before = {f: (run_dir / f).exists() for f in RESULT_FILES}
    try:
        # the CSVs (Python formatting) in a forked child, beside the figure (matplotlib):
        # both hold the GIL, so not threads
        csv = SideProcess(lambda: res.to_csv(run_dir / "timeseries.csv"))
        try:
            if npz:
                res.to_npz(run_dir / "result.npz")
            res.plot(run_dir / "result.png")
            res.write_summary_json(run_dir / "summary.json", steady_fraction)
        except BaseException:
            join_quietly(csv)      # the first error is the one reported
            raise
        csv.join()
    except OSError:
        for f in RESULT_FILES:
            if not before[f]:     # files that were there before (the master's) stay
                (run_dir / f).unlink(missing_ok=True)
        raise
