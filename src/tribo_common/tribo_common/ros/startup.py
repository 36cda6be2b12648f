"""A node process's start: one line, never a traceback, when it cannot or should not go on.

Two things go wrong before a node serves, and both would end in a Python traceback of
15-50 lines:

- **a stop signal during start-up.** ``tribosim run`` stops its nodes with SIGINT when
  the user presses Ctrl-C, often while they still import rclpy and numba (1-2 s) or
  load their kernels. Python's default handler raised ``KeyboardInterrupt`` in the
  middle of an import. :func:`quiet_start`, called by a node module before its first
  heavy import, installs handlers that end the process at once with one line,
  ``<node>: stopped during start-up (SIGINT)``, exit code 128 + signal number; nothing
  is left to finalise then (no file written, the compile lock is an ``flock`` that the
  kernel releases). :func:`serving` ends that phase: from then on SIGINT raises
  ``KeyboardInterrupt`` (Python's default, which the spin loop turns into a clean
  shutdown) and SIGTERM does nothing here (rclpy's own handler, which chains to these,
  shuts the context down and the spin loop ends). :func:`preparing` brings the
  start-up handling back for work of the same kind later (a lifecycle configure).
- **a parameters file that rcl cannot read.** :func:`check_params_files` reads every
  ``--params-file`` of the ROS arguments before ``rclpy.init`` and names the file and
  what is wrong with it (missing, a folder, unreadable, not YAML, not a mapping);
  :func:`init_ros` also turns any other ``RCLError`` of ``rclpy.init`` into one line
  without rcl's source locations.

Only the standard library is imported at module level: the handlers must be in place
before rclpy's import.
"""
from __future__ import annotations

import contextlib
import re
import signal
import sys
from pathlib import Path

from tribo_common.fast_exit import exit_now

# Function-level imports: a node imports this module first, to call quiet_start before
# its heavy imports, so rclpy and yaml are imported by the functions that use them.

#: Exit code base of a process ended by a signal during start-up (128 + signal number).
SIGNAL_EXIT_BASE = 128

_phase = {"name": "", "serving": False, "doing": "start-up"}


def _on_signal(signum, _frame):
    if _phase["serving"]:
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        return                        # SIGTERM: rclpy's handler shuts the context down
    print(f"{_phase['name']}: stopped during {_phase['doing']} ({signal.Signals(signum).name})",
          file=sys.stderr, flush=True)
    exit_now(SIGNAL_EXIT_BASE + int(signum))


def quiet_start(name: str) -> None:
    """Until :func:`serving`: SIGINT or SIGTERM ends the process with one line on stderr
    (``<name>: stopped during start-up (SIGINT)``) and exit code 128 + signal number.

    Call it in the node's module before importing rclpy (the import is most of the
    start-up). rclpy's handlers, installed by ``rclpy.init``, chain to these.
    """
    _phase["name"] = name
    _phase["serving"] = False
    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)


def serving() -> None:
    """End the start-up phase: SIGINT raises ``KeyboardInterrupt`` (the spin loop's clean
    shutdown), SIGTERM is left to rclpy's handler. Changes no handler (a Python
    ``signal.signal`` after ``rclpy.init`` would replace rclpy's)."""
    _phase["serving"] = True


@contextlib.contextmanager
def preparing(doing: str):
    """Within the block, a serving node is preparing again (a lifecycle configure that
    loads its kernels, inside a service callback): a stop signal ends the process with
    one line, ``<node>: stopped during <doing> (SIGINT)``, as during start-up. (Raised
    inside the callback, ``KeyboardInterrupt`` made the executor log a FATAL line and
    the stack.) Without :func:`quiet_start` (a node built in a test process) it does
    nothing."""
    if not _phase["name"] or not _phase["serving"]:
        yield
        return
    _phase["serving"], _phase["doing"] = False, doing
    try:
        yield
    finally:
        _phase["serving"], _phase["doing"] = True, "start-up"


def params_files(args) -> list[str]:
    """The files of every ``--params-file FILE`` among the ROS arguments of ``args``
    (default ``sys.argv``).

    >>> params_files(["node", "--ros-args", "-p", "a:=1", "--params-file", "x.yaml", "--",
    ...               "--params-file", "not-ros.yaml"])
    ['x.yaml']
    >>> params_files(["node", "--params-file", "y.yaml"])
    []
    """
    argv = list(sys.argv if args is None else args)
    out, ros = [], False
    for i, arg in enumerate(argv):
        if arg == "--ros-args":
            ros = True
        elif arg == "--":
            ros = False
        elif ros and arg == "--params-file" and i + 1 < len(argv):
            out.append(argv[i + 1])
    return out


def check_params_file(path: str) -> None:
    """Raise ValueError naming ``path`` and what is wrong unless it is a readable YAML
    file whose document is a mapping (what rcl's parameter parser needs first)."""
    import yaml

    p = Path(path)
    where = f"--params-file {path!r}"
    if not p.exists():
        raise ValueError(f"{where}: no such file")
    if p.is_dir():
        raise ValueError(f"{where}: is a folder, expected a YAML file")
    try:
        text = p.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{where}: cannot be read ({getattr(exc, 'strerror', None) or exc})") \
            from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ValueError(f"{where}: not valid YAML{at}: {problem}") from None
    if not isinstance(doc, dict):
        raise ValueError(f"{where}: expected a mapping of node names to "
                         f"{{ros__parameters: ...}} (`tribosim params` writes one), got "
                         f"{type(doc).__name__ if doc is not None else 'an empty document'}")


def check_params_files(args=None) -> None:
    """:func:`check_params_file` of every ``--params-file`` of ``args``."""
    for path in params_files(args):
        check_params_file(path)


def rcl_error_text(exc: BaseException) -> str:
    """An ``RCLError`` message without rcl's source locations (``, at /project/...``).

    >>> rcl_error_text(RuntimeError("failed to initialize rcl: Couldn't parse params file: "
    ...     "'--params-file /x'. Error: bad, at /project/src/parse.c:841, at /project/a.c:4"))
    "failed to initialize rcl: Couldn't parse params file: '--params-file /x'. Error: bad"
    """
    text = " ".join(str(exc).split())
    return re.sub(r"(, at [^,]*:\d+)+\s*$", "", text)


def init_ros(name: str, args=None, **init_kwargs) -> int | None:
    """``rclpy.init(args=args, **init_kwargs)`` after :func:`check_params_files`.

    Returns None when rclpy is initialised, else the exit code (2) after printing
    ``<name>: configuration error: <what>`` on stderr, one line.
    """
    import rclpy

    try:
        check_params_files(args)
        rclpy.init(args=args, **init_kwargs)
    except ValueError as exc:
        print(f"{name}: configuration error: {exc}", file=sys.stderr, flush=True)
        return 2
    except Exception as exc:  # noqa: BLE001 - rclpy's RCLError (no public import path)
        if type(exc).__name__ != "RCLError":
            raise
        print(f"{name}: configuration error: {rcl_error_text(exc)}", file=sys.stderr,
              flush=True)
        return 2
    return None

