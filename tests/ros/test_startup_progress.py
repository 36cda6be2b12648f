"""What the launcher prints while a run starts (docs/design/compilation.md 19.3): each
node's kernel start and readiness, the peers it waits for, and no warning while all is
well. On the session's shared lockstep run (tests/ros/shared_runs.py)."""
from __future__ import annotations

import pytest

pytestmark = pytest.mark.ros


def _index(lines: list[str], text: str) -> int:
    hits = [i for i, line in enumerate(lines) if text in line]
    assert hits, f"no line with {text!r} in:\n" + "\n".join(lines[:60])
    return hits[0]


def test_the_launcher_says_what_each_node_does_and_warns_of_nothing(lockstep_run):
    lines = lockstep_run.output.splitlines()
    # the compile step ran before the nodes (or found the kernels compiled), so the
    # nodes with kernels load them, under the lock, before they say ready
    for node in ("bearing_service", "shaft_dynamics"):
        loading = _index(lines, f"[{node}] loading: numba kernels from the cache")
        loaded = _index(lines, f"[{node}] loaded: numba kernels in ")
        assert loading < loaded
    for node in ("bearing_service", "excitation", "recorder"):
        _index(lines, f"[{node}] ready")
    assert _index(lines, "[bearing_service] loaded: numba kernels in ") < \
        _index(lines, "[bearing_service] ready")
    # the peers waited for are named, as progress, not as a warning
    assert _index(lines, "[recorder] waiting: for a publisher on ") < \
        _index(lines, "[recorder] ready")
    start = [ln for ln in lines[:_index(lines, "all peers matched")]]
    assert not [ln for ln in start if "WARN" in ln or "ERROR" in ln or "Traceback" in ln]
    assert not [ln for ln in lines if "not ready after" in ln]
