"""``tribosim run --transport ros``: the co-simulation as four ROS 2 processes.

Starts, each in its own process, the recorder (unless ``--no-record``), the bearing
service, the excitation publisher and the shaft master, all fed the same
``ros__parameters`` file generated from the shared configuration; waits for the
master to finish; stops the others cleanly (SIGINT, the recorder last so it
closes the bag with everything); prints the run summary.

Files of a run ``NAME``: ``bags/NAME/`` (metadata.yaml + .mcap) and
``out/NAME/`` (params.yaml, config.yaml, result.npz, the nodes' logs).

Isolation: every run gets its own namespace ``/tribosim_<8 hex digits>`` (the run
id): the nodes start with ``-r __ns:=...`` and the absolute names of the run
(``/clock``, the recorder's topics and status) are remapped into it, so two runs in
one ROS_DOMAIN_ID never see each other's messages; the master refuses to start when
a second server or publisher is on one of its names (:data:`EXIT_FOREIGN`).

Lifetime: the nodes die with the launcher (process groups + PR_SET_PDEATHSIG);
SIGTERM or SIGINT to the launcher stops every node (the master first, the recorder
last, so the bag is closed with everything) and the run exits 143 or 130. A node
that exits before the master is done is detected within 0.1 s and the run stops,
showing its last output lines. A peer the master declared silent (exit 3) gets 1 s
(:data:`DEAD_PEER_GRACE`) between SIGINT and SIGKILL instead of 10 s. The cause of a
stop the launcher makes (a node that exited, a signal to the launcher) replaces the
master's "stopped by SIGINT" on the terminal and in the bag's outcome.
"""
from __future__ import annotations

import datetime as _dt
import os
import re
import signal
import sys
import time
import uuid
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional, Sequence

import yaml
from tribo_common.kernel_start import STATE_PREFIX
from tribo_common.ros import READY_LINE, RESULTS_LINE, STEP0_LINE
from tribo_common.ros.params import params_document

from ..config import RPM, Config
from ..kernels import ensure_kernels
from .nodes import (NODES, RunSettings, argument_text, dds_environment, local_servers,
                    parameter_args, parse_nodes, run_roles)
from .processes import EXIT_NODE_EXITED, NodeProcess, executable, exit_text
from .side_process import SideProcess, join_quietly

# Function-level imports: the lifecycle bring-up, the status watch and the remote
# master's follower (rclpy) are imported where a ROS run uses them; the embedded run, the sweep and the rig import
# this module for its files and checks without loading ROS.

#: Where runs land, relative to the current directory.
BAGS_DIR = Path("bags")
OUT_DIR = Path("out")

#: Absolute names of a run that the launcher remaps into the run's namespace
#: (relative names follow ``__ns`` by themselves).
ABSOLUTE_NAMES = ("/clock", "/recorder/status", "/recorder/stop", "/excitation_state",
                  "/bearing_kinematics", "/roller_states", "/run_outcome",
                  "/compute_bearing_forces/_service_event")
#: Lines of a node's output forwarded to the terminal during a run.
_FORWARD = ("ERROR", "error", "FATAL", "Traceback", "WARN")

#: Exit code of a master that declared a peer silent (shaft_dynamics_node's
#: EXIT_PEER_TIMEOUT), and how its error names each peer (its PeerTimeout messages).
MASTER_PEER_TIMEOUT = 3
SILENT_PEER_TEXT = {"bearing_service": "bearing node went silent",
                    "excitation": "excitation node went silent"}
#: Grace before SIGKILL for a peer the master declared silent, s: it did not answer for
#: the run's --timeout already (a SIGSTOP'd node never handles the SIGINT at all), and a
#: server holds nothing that a clean shutdown would save. Other nodes get
#: NodeProcess.stop's default (10 s).
DEAD_PEER_GRACE = 1.0


def silent_peers(master_code: Optional[int], message: str) -> set[str]:
    """Node names the master declared silent (its exit code and error line).

    >>> sorted(silent_peers(3, "shaft_dynamics: ERROR: bearing node went silent: ..."))
    ['bearing_service']
    >>> silent_peers(4, "shaft_dynamics: ERROR: bearing node went silent: ...")
    set()
    """
    if master_code != MASTER_PEER_TIMEOUT:
        return set()
    return {name for name, text in SILENT_PEER_TEXT.items() if text in message}


def master_line(line: str, stop_cause: str) -> str:
    """A line of the master as the terminal shows it: once the launcher has stopped the
    run for ``stop_cause`` (it sends the master SIGINT), the master's "stopped by
    SIGINT" is the launcher's doing, and the line says so with the cause.

    >>> master_line("shaft_dynamics: ERROR: stopped by SIGINT", "excitation exited with code 2")
    'stopped by the launcher: excitation exited with code 2'
    >>> master_line("shaft_dynamics: ERROR: stopped by SIGINT", "")
    'shaft_dynamics: ERROR: stopped by SIGINT'
    """
    if stop_cause and line.endswith(f"ERROR: stopped by {signal.SIGINT.name}"):
        return f"stopped by the launcher: {stop_cause}"
    return line


def check_namespace(namespace: str) -> str:
    """A run namespace given by hand (``--namespace``): an absolute ROS namespace.

    >>> check_namespace("/tribosim_0a1b2c3d")
    '/tribosim_0a1b2c3d'
    >>> check_namespace("tribosim")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: --namespace = 'tribosim': expected an absolute ROS namespace such as ...
    """
    if not re.fullmatch(r"(/[A-Za-z_][A-Za-z0-9_]*)+", str(namespace)):
        raise ValueError(f"--namespace = {namespace!r}: expected an absolute ROS namespace such "
                         f"as /tribosim_0a1b2c3d (segments of letters, digits and _, not "
                         f"starting with a digit)")
    return namespace


def new_run_namespace() -> str:
    """A fresh run namespace, ``/tribosim_<8 hex digits>``."""
    return f"/tribosim_{uuid.uuid4().hex[:8]}"


def namespace_args(namespace: str) -> list[str]:
    """``--ros-args`` remapping rules that put a node and the run's names in ``namespace``.

    >>> namespace_args("/tribosim_1")[:4]
    ['-r', '__ns:=/tribosim_1', '-r', '/clock:=/tribosim_1/clock']
    """
    out = ["-r", f"__ns:={namespace}"]
    for name in ABSOLUTE_NAMES:
        out += ["-r", f"{name}:={namespace}{name}"]
    return out


class RunStopped(Exception):
    """SIGTERM (or SIGINT) to the launcher."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _raise_stopped(signum, _frame):
    raise RunStopped(signum)


def check_output_dirs(run_dir: Path, bag_dir: Optional[Path], out_option: str = "--out",
                      bag_option: str = "--bag") -> None:
    """Fail before any node starts when the run's folders cannot be written.

    Raises ValueError naming the option that chose the folder (``out_option`` for the
    run folder, ``bag_option`` for the bag's, e.g. ``"--bag '/data/b1'"``), the folder
    and the path in the way (a file, no permission), or the bag folder equal to the run
    folder.
    """
    if bag_dir is not None and run_dir.resolve() == bag_dir.resolve():
        raise ValueError(f"{out_option}: the run folder {str(run_dir)!r} would be the bag "
                         f"folder ({bag_option}); choose another --out or --bag")
    folders = [(out_option, "the run folder", run_dir)]
    if bag_dir is not None:
        folders.append((bag_option, "the bag folder", bag_dir))
    for option, what, d in folders:
        existing = d
        while not existing.exists():
            existing = existing.parent
        if not existing.is_dir():
            raise ValueError(f"{option}: {what} {str(d)!r} cannot be created: "
                             f"{str(existing)!r} is not a directory")
        if not os.access(existing, os.W_OK | os.X_OK):
            raise ValueError(f"{option}: {what} {str(d)!r} cannot be created: "
                             f"{str(existing)!r} is not writable")


def bag_folder(bag: Optional[str], run_name: str, bags_dir: Path = BAGS_DIR) -> Path:
    """The bag folder of a run: ``bags_dir/<bag>`` for a plain name, the path ``bag`` as
    given when it holds a ``/``, ``bags_dir/<run name>`` without ``bag``.

    >>> str(bag_folder(None, "r1")), str(bag_folder("b", "r1")), str(bag_folder("/d/b", "r1"))
    ('bags/r1', 'bags/b', '/d/b')
    """
    if bag is None:
        return Path(bags_dir) / run_name
    return Path(bag) if "/" in bag else Path(bags_dir) / bag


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
    run_dir.mkdir(parents=True, exist_ok=True)
    raw: dict[str, Any] = dict(config.raw)
    raw["simulation"] = config.simulation.model_dump()
    config_file = run_dir / "config.yaml"
    config_file.write_text(yaml.safe_dump(raw, sort_keys=False))
    params_file = run_dir / "params.yaml"
    params_file.write_text(yaml.safe_dump(params_document(raw), sort_keys=False))
    return config_file, params_file


def run_ros(config: Config, run_name: Optional[str] = None, record: bool = True,
            timeout: float = 2.0, quiet: bool = False, bag: Optional[str] = None,
            startup_timeout: float = 300.0, out_dir: Path = OUT_DIR,
            bags_dir: Path = BAGS_DIR, namespace: Optional[str] = None,
            nodes: Optional[Sequence[str]] = None,
            after_master: Optional[Callable[[Path], None]] = None,
            roller_topic: bool = False,
            while_running: Optional[Callable[[], None]] = None) -> RosRunResult:
    """Run the ROS co-simulation of ``config`` and wait for it (see module doc).

    ``after_master(result_file)`` (optional) runs in a thread as soon as the master has
    written ``result_file``: from the local master's ``RESULTS`` line, else at its exit
    with success; so while the master and then the other nodes shut down (about 1.5 s
    of a run here). It is joined before this function returns; an exception it raised
    is raised here when the run succeeded (a failed run reports its own failure, and
    the caller removes what ``after_master`` wrote).

    ``bag``: the bag's name or folder (:func:`bag_folder`; default the run's name).

    ``nodes``: the roles to start here (default all of the run, see
    :mod:`tribosim.launcher.nodes`); the others are expected from elsewhere (another host, same
    ROS_DOMAIN_ID, discovery range SUBNET), in the run's ``namespace``. Without the
    master here, the run ends when the remote master states the run's outcome.

    ``roller_topic``: the master also publishes ``/roller_states`` (the per-roller
    states are in the bag's response events either way; ros_protocol.md 14.13).

    ``while_running()`` (optional) runs in a thread from the master's first step, when
    the launcher only waits, and is joined before ``after_master`` (e.g. import what
    the result files need: matplotlib's import was 0.5-0.7 s of the run's tail after
    the master, docs/design/communication_step.md 16.8). It must not raise: it only
    prepares; the work it prepares reports its own errors.
    """
    local = parse_nodes(",".join(nodes) if nodes is not None else None, record)
    name = run_name or default_run_name(config)
    run_dir = Path(out_dir) / name
    bag_dir = bag_folder(bag, name, bags_dir) if record else None
    bag_option = f"--bag {bag!r}" if bag is not None else f"--name {name!r} (its bag)"
    if bag_dir is not None and bag_dir.exists():
        raise ValueError(f"{bag_option}: the bag {str(bag_dir)!r} already exists; choose "
                         f"another --bag NAME")
    check_output_dirs(run_dir, bag_dir, f"--out {str(out_dir)!r}", bag_option)
    namespace = namespace or new_run_namespace()
    config_file, params_file = write_run_files(config, run_dir)
    t0 = time.monotonic()
    if {"bearing", "master"} & set(local):
        # every kernel of the run's nodes compiled here, once, before they start (they
        # then load them: no two processes compile the same kernel at once)
        ensure_kernels(config, ("run",), quiet=quiet)
    result_file = run_dir / "result.npz"
    settings = RunSettings(model=config.simulation.model, record=record, timeout=timeout,
                           startup_timeout=startup_timeout, result_file=str(result_file),
                           bag=str(bag_dir or ""), config_file=str(config_file),
                           namespace=namespace, local_servers=local_servers(local),
                           roller_topic=roller_topic, bearing_autostart=False)
    ros_args = ["--ros-args", "--params-file", str(params_file), "-p", "use_sim_time:=true",
                *namespace_args(namespace)]
    first_step = [None]
    procs: list[NodeProcess] = []

    # the run's Fast DDS profile (tribosim.launcher.nodes) for this process's own participants
    # (the status watch) and, inherited, the nodes, unless the user chose a profiles file
    os.environ.update(dds_environment())

    watch = None                # made once the nodes are started
    bring_up = None             # the bearing service's configure + activate, when it is here
    results_ready = [False]     # the local master said its result file is complete
    stop_cause = [""]           # why the launcher stops the run, once it does

    def on_line(node: str, line: str) -> None:
        note_step0_line(node, line, first_step)
        is_master = node == NODES["master"].node_name
        if is_master and line == RESULTS_LINE:
            results_ready[0] = True
        if quiet:
            return
        if line.startswith(STATE_PREFIX):         # the node's start-up progress
            print(f"[{node}] {line[len(STATE_PREFIX):]}", flush=True)
        elif line == READY_LINE:
            print(f"[{node}] ready", flush=True)
        elif is_master and line not in (STEP0_LINE, RESULTS_LINE):
            print(f"[{node}] {master_line(line, stop_cause[0])}", flush=True)
        elif any(k in line for k in _FORWARD):
            print(f"[{node}] {line}", file=sys.stderr, flush=True)

    def start(node: str, argv: list[str]) -> NodeProcess:
        p = NodeProcess(node, argv, run_dir / f"{node}.log", on_line)
        procs.append(p)
        return p

    master = None
    preparing: list = [None]     # the thread of while_running, once started
    follow_up: list = [None]     # the thread of after_master, once started

    def start_preparing() -> None:
        if while_running is not None and preparing[0] is None:
            preparing[0] = SideProcess(while_running, mode="thread")

    def start_follow_up() -> None:
        if follow_up[0] is None and after_master is not None and result_file.is_file():
            join_quietly(preparing[0])
            follow_up[0] = SideProcess(lambda: after_master(result_file), mode="thread")

    rc, message, cause = 0, "", ""
    follower = None              # the remote master's follower, without a master here
    previous = signal.signal(signal.SIGTERM, _raise_stopped)
    try:
        if "recorder" in local:
            bag_dir.parent.mkdir(parents=True, exist_ok=True)
        if "master" not in local:       # before the local nodes (RemoteMasterFollower)
            from .ros.remote import RemoteMasterFollower

            follower = RemoteMasterFollower(namespace)
        for role in local:
            spec = NODES[role]
            start(spec.node_name, [executable(spec.executable), *argument_text(spec, settings),
                                   *ros_args, *parameter_args(spec, settings)])
        if "bearing" in local:          # a managed node: configured and activated from here
            bring_up = _bring_up(namespace, procs, startup_timeout)
        # step 0 is taken when the master's latched ~/status says "running" (or at its
        # STEP0 line): the start-up time and the phase of a failure come from it. The
        # watch is made after the nodes are started (its rclpy start, 0.15 s, then runs
        # beside theirs); the status is latched, so it cannot come too late for it.
        watch = _watch_first_step(namespace, first_step)
        master = next((p for p in procs if p.name == NODES["master"].node_name), None)
        missing = [r for r in run_roles(record) if r not in local]
        if missing and not quiet:
            print(remote_instructions(missing, namespace, config_file, record, timeout,
                                      startup_timeout), flush=True)
        if master is not None:
            # the result files are written from the master's RESULTS line on, while it
            # shuts down; if it then exits with an error, the caller
            # removes them (the run failed)
            rc, message, cause = _supervise(
                master, procs, first_step,
                hooks=[(lambda: first_step[0] is not None, start_preparing),
                       (lambda: results_ready[0], start_follow_up)])
            if rc == 0:
                start_follow_up()
        else:
            rc, message = follower.wait(procs, timeout, startup_timeout)
            cause = message.splitlines()[0] if message else ""
    except (KeyboardInterrupt, RunStopped) as exc:
        signum = exc.signum if isinstance(exc, RunStopped) else signal.SIGINT
        rc = 128 + int(signum)
        name = signal.Signals(signum).name
        message = f"stopped by {name}; every node was stopped"
        cause = f"the launcher got {name}"
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)   # finish the shutdown first
        if bring_up is not None:
            bring_up.close()
        stop_cause[0] = cause if rc else ""
        dead = silent_peers(master.returncode if master is not None else None, message)
        codes = _stop_all(procs, master, _RecorderStop(watch, namespace, bag_dir, rc, cause),
                          dead=dead)
        if follower is not None:
            follower.close()
        if watch is not None:
            watch.close()
        join_quietly(preparing[0])
        signal.signal(signal.SIGTERM, previous)
        if rc == 0 and follow_up[0] is not None:
            follow_up[0].join()        # raises what after_master raised
        join_quietly(follow_up[0])     # a failed run: its failure is the error to report
    wall = time.monotonic() - t0
    if rc == 0 and record and codes.get("recorder") not in (0, None):
        rc, message = 1, f"{exit_text('recorder', codes['recorder'])}: " + procs[0].tail(5)
    startup = (first_step[0] - t0) if first_step[0] is not None else float("nan")
    return RosRunResult(rc, run_dir, bag_dir, result_file, startup, wall, message)


def _bring_up(namespace: str, procs: list[NodeProcess], timeout: float):
    """Configure and activate the run's bearing service (a managed node started with
    ``autostart:=false``) through its lifecycle services, in a thread. A failure needs
    nothing here: the node logs it and reports it on ``node_errors``, which stops the
    master with the reason (exit 4)."""
    from tribo_common.ros.lifecycle import BringUp

    name = NODES["bearing"].node_name
    proc = next(p for p in procs if p.name == name)
    return BringUp(f"{namespace}/{name}", timeout, alive=lambda: proc.returncode is None)


def note_step0_line(node: str, line: str, first_step: list,
                    now: Callable[[], float] = time.monotonic) -> None:
    """Set ``first_step[0]`` (monotonic s) on the local master's ``STEP0`` stdout line,
    unless the status watch was first.

    The mark gives the run's start-up figure and the phase of a failure. The watch over
    ROS is the mark for every master; a master on this host also says it on its stdout,
    which needs no discovery: the watch missed the first step of a master that lived
    3 s (2 of 6 short runs of 0.005 s simulated), whose start-up was then unknown, and a
    node failing early in the run was reported as failing "during start-up".

    >>> mark = [None]
    >>> note_step0_line("excitation", "STEP0", mark); mark
    [None]
    >>> note_step0_line("shaft_dynamics", "STEP0", mark, now=lambda: 12.5); mark
    [12.5]
    >>> note_step0_line("shaft_dynamics", "STEP0", mark, now=lambda: 99.0); mark
    [12.5]
    """
    if node == NODES["master"].node_name and line == STEP0_LINE and first_step[0] is None:
        first_step[0] = now()


def _watch_first_step(namespace: str, first_step: list):
    """Watch the master's and the recorder's latched status topics; set ``first_step[0]``
    (monotonic s) when the master reports ``running`` (step 0 taken). Returns the watch
    (``close()`` it); the recorder's states serve :class:`_RecorderStop`."""
    from tribo_common.ros.status import RUNNING, StatusWatch, status_topic

    master_topic = status_topic(namespace, NODES["master"].node_name)

    def on_running(topic: str, when: float) -> None:
        if topic == master_topic and first_step[0] is None:
            first_step[0] = when

    return StatusWatch([master_topic, status_topic(namespace, NODES["recorder"].node_name)],
                       RUNNING, on_running)


class _RecorderStop:
    """How the launcher stops the recorder of a run that failed or was interrupted.

    A run stopped early (a node exited during start-up, a signal) may stop the
    recorder before it has even opened its bag; SIGINT then would leave no bag at all.
    So the launcher first waits (at most :attr:`OPEN_TIMEOUT` s, while the recorder
    lives) for the recorder's first status (its bag is open from then on), sends the
    cause on the run's ``/recorder/stop`` (the bag's outcome names it), and lets the
    recorder drain and close by itself (at most :attr:`CLOSE_TIMEOUT` s) before the
    SIGINT of :meth:`NodeProcess.stop`. A run that ended well: SIGINT at once, as before.
    """

    OPEN_TIMEOUT = 30.0   # s; the recorder's cold start is 1-3 s here
    CLOSE_TIMEOUT = 8.0   # s; drain (0.3 s quiet, at most 5 s) and close

    def __init__(self, watch, namespace: str, bag_dir: Optional[Path], rc: int,
                 cause: str) -> None:
        """``cause``: the run's cause of failure in one line (:func:`_supervise`)."""
        self.watch, self.namespace, self.bag_dir = watch, namespace, bag_dir
        self.cause = (cause.strip() or f"the run ended with exit code {rc}") if rc else ""

    def before_sigint(self, recorder: NodeProcess) -> None:
        from tribo_common.ros.status import STOPPING, status_topic

        if not self.cause or self.bag_dir is None or self.watch is None:
            return      # (no watch: the run stopped before its nodes were all started)
        topic = status_topic(self.namespace, NODES["recorder"].node_name)
        alive = lambda: recorder.returncode is None  # noqa: E731
        if not self.watch.wait(topic, self.OPEN_TIMEOUT, alive, state="*"):
            return      # exited or never came up: its log says why
        self.watch.publish_latched(f"{self.namespace}/recorder/stop",
                                   f"{self.bag_dir.name}\n{self.cause}")
        if self.watch.wait(topic, 2.0, alive, state=STOPPING):
            recorder.wait(self.CLOSE_TIMEOUT)


def _supervise(master: NodeProcess, procs: list[NodeProcess], first_step: list,
               hooks: Sequence[tuple[Callable[[], bool], Callable[[], None]]] = ()
               ) -> tuple[int, str, str]:
    """Wait for the master; stop at once when any node exits first.
    Each ``(condition, action)`` of ``hooks``: ``action()`` once, within 0.1 s of
    ``condition()`` becoming true while the master runs.

    Returns (rc, message, cause): the message for the user (with the node's last
    lines) and the cause in one line (for the bag's outcome, :class:`_RecorderStop`).
    """
    pending = list(hooks)
    while True:
        code = master.wait(0.1)
        if code is not None:
            break
        for hook in [h for h in pending if h[0]()]:
            pending.remove(hook)
            hook[1]()
        for p in procs:
            if p is not master and p.returncode is not None:
                phase = "during start-up" if first_step[0] is None else "during the run"
                cause = f"{exit_text(p.name, p.returncode)} {phase}"
                return EXIT_NODE_EXITED, f"{cause}; its last lines:\n{p.tail(10)}", cause
    if code == 0:
        return 0, "", ""
    if code < 0:
        last = "\n".join(x for x in master.tail(6).splitlines()
                         if x not in (STEP0_LINE, RESULTS_LINE))
        cause = (f"{exit_text('shaft_dynamics (the master)', code)} after start-up; the run "
                 f"ended early")
        return 128 - code, f"{cause}; its last lines:\n{last}", cause
    errors = [line for line in master.tail(30).splitlines() if "ERROR" in line]
    message = errors[-1] if errors else master.tail(5)
    return code, message, (message.splitlines() or [""])[0]


def _stop_all(procs: list[NodeProcess], master: Optional[NodeProcess],
              recorder_stop: Optional[_RecorderStop] = None, dead=()) -> dict:
    """Stop the master first (if still running), then the servers, the recorder last
    (after ``recorder_stop.before_sigint``, when given). A node of ``dead`` (names the
    master declared silent, :func:`silent_peers`) gets :data:`DEAD_PEER_GRACE` s
    between SIGINT and SIGKILL."""
    codes = {p.name: p.stop() for p in procs if p is master}
    codes.update(_stop_together([p for p in procs if p.name not in ("shaft_dynamics", "recorder")],
                                dead))
    for p in procs:
        if p.name == "recorder":
            if recorder_stop is not None:
                recorder_stop.before_sigint(p)
            codes[p.name] = p.stop()
    return codes


def _stop_together(procs: list[NodeProcess], dead=()) -> dict:
    """Stop ``procs`` at the same time (each shuts down on its own: one after the
    other, their shutdown times would add up on the run's tear-down); those named in ``dead``
    with the grace :data:`DEAD_PEER_GRACE`."""
    def stop(p: NodeProcess):
        return p.stop(DEAD_PEER_GRACE) if p.name in dead else p.stop()

    if len(procs) < 2:
        return {p.name: stop(p) for p in procs}
    with ThreadPoolExecutor(max_workers=len(procs)) as pool:
        codes = list(pool.map(stop, procs))
    return {p.name: c for p, c in zip(procs, codes)}


def remote_command(roles: Sequence[str], namespace: str, config_file: Path, record: bool,
                   timeout: float, startup_timeout: float) -> str:
    """The command that starts ``roles`` on another host and joins them to this run.

    The other host needs this run's effective configuration (``config_file``, copy it
    there under the same path or change ``--config``), the same ROS_DOMAIN_ID and
    ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET.

    >>> cmd = remote_command(["bearing"], "/tribosim_1", Path("out/r/config.yaml"), True, 2.0, 60.0)
    >>> cmd.split(" --")[:4]
    ['tribosim run', 'transport ros', 'nodes bearing', 'namespace /tribosim_1']
    >>> cmd.split(" --")[4:]
    ['config out/r/config.yaml', 'timeout 2.0', 'startup-timeout 60.0']
    """
    words = ["tribosim", "run", "--transport", "ros", "--nodes", ",".join(roles),
             "--namespace", namespace, "--config", str(config_file),
             "--timeout", str(float(timeout)), "--startup-timeout", str(float(startup_timeout))]
    if not record:
        words.append("--no-record")
    return " ".join(words)


def remote_instructions(roles: Sequence[str], namespace: str, config_file: Path, record: bool,
                        timeout: float, startup_timeout: float) -> str:
    """What the user must do on the other host (printed when ``--nodes`` leaves roles out)."""
    domain = os.environ.get("ROS_DOMAIN_ID", "0")
    return (f"waiting for {', '.join(roles)} from another host (start-up time-out "
            f"{startup_timeout:g} s); start {'it' if len(roles) == 1 else 'them'} there, with "
            f"this run's {config_file} copied over, ROS_DOMAIN_ID={domain} and "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET:\n  REMOTE: "
            + remote_command(roles, namespace, config_file, record, timeout, startup_timeout))


