"""Leaving a finished process at once (``tribo_common.fast_exit``), in child processes:

- the exit code is ``main``'s; what Python and C wrote to stdout (buffered, into a
  pipe) is all there; atexit handlers do not run (the finalisation is skipped);
- an exception out of ``main`` leaves the usual way (traceback, code 1), and so does a
  ``SystemExit`` (``--help``);
- the node and ``tribosim`` console scripts go through it.
"""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _child(body: str) -> subprocess.CompletedProcess:
    code = textwrap.dedent("""
        import atexit, ctypes, sys
        from tribo_common.fast_exit import console_entry
        atexit.register(lambda: print("ATEXIT", flush=True))
        libc = ctypes.CDLL(None)
    """) + textwrap.dedent(body)
    # without PYTHONUNBUFFERED (set on these machines): with it, Python makes C's stdout
    # unbuffered too, and a lost flush could not show
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, env=env)


def test_the_code_and_every_buffered_line_survive_and_atexit_is_skipped():
    r = _child("""
        def main():
            print("python line")                 # block-buffered: stdout is a pipe
            libc.printf(b"c line\\n")              # C stdio, buffered too
            return 3
        console_entry(main)()
    """)
    assert r.returncode == 3, r.stderr
    assert "python line" in r.stdout and "c line" in r.stdout
    assert "ATEXIT" not in r.stdout


def test_none_from_main_is_exit_code_zero():
    assert _child("console_entry(lambda: None)()").returncode == 0


@pytest.mark.parametrize("body, code, text", [
    ("def main():\n    raise RuntimeError('boom')\nconsole_entry(main)()", 1, "RuntimeError: boom"),
    ("def main():\n    raise SystemExit(4)\nconsole_entry(main)()", 4, ""),
])
def test_an_exception_leaves_the_usual_way(body, code, text):
    r = _child(body)
    assert r.returncode == code
    assert text in r.stderr
    assert "ATEXIT" in r.stdout      # the ordinary exit: finalisation ran


@pytest.mark.parametrize("script, target", [
    ("shaft_dynamics", "shaft_dynamics_node.ros.shaft_dynamics import console_main"),
    ("bearing_service", "tribo_bearing_node.ros.bearing_service import console_main"),
    ("excitation", "excitation_node.ros.excitation import console_main"),
    ("recorder", "tribosim.ros.recorder_node import console_main"),
    ("tribosim", "tribosim.cli import console_main"),
])
def test_the_console_scripts_exit_through_it(script, target):
    text = (Path(sys.executable).parent / script).read_text()
    assert f"from {target}" in text


def test_tribosim_without_a_command_exits_the_ordinary_way():
    """No command asked for the fast exit: code 2, the help printed."""
    r = subprocess.run([str(Path(sys.executable).parent / "tribosim")], capture_output=True,
                       text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 2 and "usage: tribosim" in r.stdout
