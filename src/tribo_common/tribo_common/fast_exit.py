"""Leaving a process at once when it has nothing left to finalise.

A ROS process of a run (a node, or the ``tribosim run --transport ros`` launcher) has,
when its ``main`` returns, shut down its ROS context (rclpy finalises its logging with
it), written and closed its files and joined its threads. What CPython's interpreter
finalisation still does after that -- freeing the modules and the native objects of
numba, LLVM and Fast DDS -- takes a sizeable fraction of a second per process, and it
lies on the run's tear-down path: the master's exit starts the servers' shutdown, the
servers' the recorder's, and the launcher's ends ``make run``
(docs/design/communication_step.md 16.8). :func:`exit_now` skips it.
"""
from __future__ import annotations

import ctypes
import os
import sys
from typing import Callable, NoReturn, Optional


def exit_now(code: int) -> NoReturn:
    """Flush Python's and C's standard streams, then ``os._exit(code)`` (no atexit
    handlers, no finalisers: only for a process whose work is done and closed)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):      # closed or broken: nothing more to say
            pass
    try:
        ctypes.CDLL(None).fflush(None)     # C stdio (rcutils' console logging)
    except (OSError, AttributeError):      # no C library to load: nothing buffered there
        pass
    os._exit(code)


def console_entry(main: Callable[[], Optional[int]]) -> Callable[[], NoReturn]:
    """The console script of a ROS process: a function that runs ``main()``, then
    :func:`exit_now` with its exit code. An exception out of ``main`` (and a
    ``SystemExit``, e.g. ``--help``) leaves the usual way, with its traceback."""
    def console_main() -> NoReturn:
        exit_now(int(main() or 0))
    return console_main
