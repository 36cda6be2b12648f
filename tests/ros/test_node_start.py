"""A node that cannot or should not go on at start-up says so in one line, never with a
traceback (tribo_common.ros.startup):

- a stop signal while it imports rclpy, builds itself or loads its kernels (what Ctrl-C
  on ``tribosim run`` does to its nodes): ``<node>: stopped during start-up (SIGINT)``,
  exit code 130; also during a configure driven through the lifecycle services;
- a ``--params-file`` that is missing or not YAML: ``<node>: configuration error:
  --params-file '<file>': <what>``, exit code 2.

Each process is held at a chosen import by a ``sitecustomize`` hook, so the signal
arrives in the phase under test however loaded the machine is.
"""
from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tribosim.launcher.processes import executable

pytestmark = pytest.mark.ros

HOOK = '''import os, sys, time
_MOD = os.environ.get("TRIBOSIM_TEST_HOLD_IMPORT")
if _MOD:
    import importlib.abc

    class _Hold(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name == _MOD:
                sys.meta_path.remove(self)
                sys.stderr.write("HOLD " + name + "\\n")
                sys.stderr.flush()
                time.sleep(120)
            return None
    sys.meta_path.insert(0, _Hold())
'''


@pytest.fixture(scope="module")
def hold_env(tmp_path_factory):
    """The environment of a process held at an import (``TRIBOSIM_TEST_HOLD_IMPORT``)."""
    hook = tmp_path_factory.mktemp("hold")
    (hook / "sitecustomize.py").write_text(HOOK)
    path = os.pathsep.join(p for p in (str(hook), os.environ.get("PYTHONPATH", "")) if p)
    return lambda module: {"PYTHONPATH": path, "TRIBOSIM_TEST_HOLD_IMPORT": module}


def _wait_held(proc, timeout=120.0, spin_once=time.sleep) -> None:
    deadline = time.monotonic() + timeout
    while not any(x.startswith("HOLD ") for x in proc.stderr_lines):
        assert proc.proc.poll() is None and time.monotonic() < deadline, \
            f"never reached the held import: {proc.stderr_lines[-20:]}"
        spin_once(0.05)


def _stopped(proc) -> tuple[int, list[str]]:
    """SIGINT; the exit code and every line the process wrote after the hook's."""
    code = proc.stop(grace=60.0)
    for t in proc._pumps:
        t.join(timeout=5.0)
    lines = [x for x in list(proc.lines.queue) + proc.stderr_lines
             if x.strip() and not x.startswith(("HOLD ", "STATE ", "[INFO]"))]
    return code, lines


@pytest.mark.parametrize("node, module", [
    ("bearing_service", "rclpy"),                      # the import before anything
    ("excitation", "rclpy"),
    ("shaft_dynamics", "rclpy"),
    # the model and its kernels, imported at configure (autostart: in start-up)
    ("bearing_service", "tribo_bearing_node.bearing"),
])
def test_a_signal_during_start_up_is_one_line(start_process, hold_env, node, module):
    proc = start_process([executable(node)], env=hold_env(module))
    _wait_held(proc)
    code, lines = _stopped(proc)
    assert code == 128 + signal.SIGINT, lines
    assert lines == [f"{node}: stopped during start-up (SIGINT)"], lines


def test_a_signal_while_the_master_loads_its_kernels_is_its_runs_stop(start_process, hold_env):
    """The master's driver and kernels are imported at its kernel start, once the node
    is built and its own stop handlers are on: the stop is the run's (one line, the
    outcome stated, exit code 130)."""
    proc = start_process([executable("shaft_dynamics")],
                         env=hold_env("shaft_dynamics_node.cosim_driver"))
    _wait_held(proc)
    code, lines = _stopped(proc)
    assert code == 128 + signal.SIGINT, lines
    assert lines == ["shaft_dynamics: ERROR: stopped by SIGINT"], lines


def test_a_signal_during_a_driven_configure_is_one_line(start_process, hold_env, ros_node):
    """The launcher's way: the node starts unconfigured, the model and its kernels are
    imported and warmed up inside the configure transition (a service callback), and
    Ctrl-C arrives there."""
    from lifecycle_msgs.srv import ChangeState

    from tribo_common.ros.lifecycle import LifecycleClient

    proc = start_process([executable("bearing_service"), "--ros-args", "-p", "autostart:=false",
                          "-r", "__node:=held_bearing", "-r", "__ns:=/held"],
                         env=hold_env("tribo_bearing_node.bearing"))
    spin_once = lambda t: ros_node.executor_for_test.spin_once(timeout_sec=t)  # noqa: E731
    client = LifecycleClient(ros_node, "/held/held_bearing", spin_once)
    assert client.wait_for_services(120.0, alive=lambda: proc.proc.poll() is None)
    request = ChangeState.Request()
    request.transition.label = "configure"
    client._change.call_async(request)          # answered only after the warm-up
    _wait_held(proc, spin_once=spin_once)
    code, lines = _stopped(proc)
    client.close()
    assert code == 128 + signal.SIGINT, "\n".join(lines)
    assert lines == ["bearing_service: stopped during configure (SIGINT)"], "\n".join(lines)


@pytest.mark.parametrize("node, content, what", [
    ("bearing_service", None, "no such file"),
    ("bearing_service", "a: [1,\n  b: {", "not valid YAML at line"),
    ("excitation", "- 1\n- 2\n", "expected a mapping of node names"),
    ("shaft_dynamics", None, "no such file"),
])
def test_a_bad_params_file_is_one_line(tmp_path, node, content, what):
    path = tmp_path / "params.yaml"
    if content is not None:
        path.write_text(content)
    r = subprocess.run([executable(node), "--ros-args", "--params-file", str(path)],
                       capture_output=True, text=True, timeout=120)
    lines = [x for x in (r.stdout + r.stderr).splitlines() if x.strip()]
    assert r.returncode == 2, lines
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"{node}: configuration error: --params-file '{path}': {what}"), \
        lines
    assert Path(path).exists() == (content is not None)
