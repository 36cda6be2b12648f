"""Starting and stopping the co-simulation's node processes.

Each node runs as its own process in its own session (process group), so a
stop reaches everything it started, and with ``PR_SET_PDEATHSIG`` = SIGTERM, so a
launcher that dies (even by SIGKILL) takes its nodes with it: each gets SIGTERM,
shuts down cleanly (the recorder closes its bag). Used by ``tribosim run
--transport ros``, the ROS benchmark and the ROS tests' launcher. A process's output
is only logged: readiness comes over ROS, from the node's latched ``~/status``
(``tribo_common.ros.status.wait_for_state``), never from its stdout.
"""
from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path
from typing import Callable, Optional

#: Exit code of a run whose node (other than the master) exited before the end.
EXIT_NODE_EXITED = 6


def exit_text(name: str, code: Optional[int]) -> str:
    """How a process ended, in words.

    >>> exit_text("recorder", -9)
    'recorder was killed by SIGKILL'
    >>> exit_text("excitation", 2)
    'excitation exited with code 2'
    """
    if code is not None and code < 0:
        return f"{name} was killed by {signal.Signals(-code).name}"
    return f"{name} exited with code {code}"



def die_with_parent(sig: int = signal.SIGTERM) -> None:
    """In a child (``preexec_fn``): get ``sig`` when the parent thread ends (Linux prctl).

    The setting survives ``execve`` (the ROS wheels' bootstrap re-executes Python once).
    """
    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(sig))


def executable(name: str) -> str:
    """Path of a console script of this environment (next to the interpreter)."""
    candidate = Path(sys.executable).parent / name
    if candidate.is_file():
        return str(candidate)
    raise FileNotFoundError(f"console script {name!r} not found next to {sys.executable}; "
                            f"is the workspace installed (make setup)?")


class NodeProcess:
    """One node process; stdout/stderr lines go to a log file and optional callback."""

    def __init__(self, name: str, argv: list[str], log_path: Path,
                 on_line: Optional[Callable[[str, str], None]] = None,
                 env: Optional[dict] = None):
        self.name = name
        self.argv = argv
        self.log_path = log_path
        self.on_line = on_line
        self._log = open(log_path, "w", buffering=1)
        self.proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, start_new_session=True,
                                     preexec_fn=die_with_parent,
                                     env={**os.environ, **(env or {})})
        self._thread = threading.Thread(target=self._pump, daemon=True)
        self._thread.start()

    def _pump(self) -> None:
        for line in self.proc.stdout:
            line = line.rstrip("\n")
            self._log.write(line + "\n")
            if self.on_line:
                self.on_line(self.name, line)

    @property
    def returncode(self) -> Optional[int]:
        """Exit code (negative: killed by that signal), None while running."""
        return self.proc.poll()

    def wait(self, timeout: Optional[float] = None) -> Optional[int]:
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, grace: float = 10.0) -> Optional[int]:
        """SIGINT (clean shutdown), then SIGKILL to the group after ``grace`` s."""
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
            if self.wait(grace) is None:
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.wait(grace)
        self._thread.join(timeout=2.0)
        self._log.close()
        return self.proc.returncode

    def tail(self, n: int = 20) -> str:
        """The last ``n`` lines the process wrote (stdout and stderr), whatever they are."""
        if self.proc.poll() is not None:
            self._thread.join(timeout=1.0)   # exited: wait until its last lines are logged
        try:
            return "\n".join(self.log_path.read_text().splitlines()[-n:])
        except OSError:
            return ""
