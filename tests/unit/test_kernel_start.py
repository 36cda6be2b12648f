"""Compile once, and say so: the compile stamps and lock (tribo_common.numba_cache), a
process's kernel start (tribo_common.kernel_start), the one-step compile of a run
(tribosim.kernels) and what a failing or unwritable cache reports."""
from __future__ import annotations

import importlib
import io
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tribo_common import kernel_start, numba_cache
from tribo_common.kernel_start import KernelCompileError, start_kernels

BROKEN = '''
from numba import njit


@njit(cache=True)
def inner_kernel(x):
    return x.no_such_attribute + 1


@njit(cache=True)
def outer_kernel(x):
    return inner_kernel(x) * 2
'''


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """A fresh NUMBA_CACHE_DIR for the stamps and the lock (numba's own cache too)."""
    d = tmp_path / "numba_cache"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(d))
    return d


@pytest.fixture
def broken_kernel(tmp_path, monkeypatch):
    """``outer_kernel`` of a module whose ``inner_kernel`` (line 7) does not type."""
    (tmp_path / "broken_kernels.py").write_text(BROKEN)
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("broken_kernels", None)
    return importlib.import_module("broken_kernels").outer_kernel


def test_a_typing_error_names_the_kernel_its_line_and_the_caller(broken_kernel):
    from numba.core.errors import TypingError

    with pytest.raises(TypingError) as info:
        broken_kernel(1.0)
    text = numba_cache.compile_error_text(info.value)
    assert text.startswith("numba could not compile inner_kernel (")
    assert "broken_kernels.py:7" in text                    # the line that does not type
    assert "called from outer_kernel" in text and "broken_kernels.py:12" in text
    assert "no_such_attribute" in text                      # numba's reason
    assert "\n" not in text


def test_start_kernels_says_compiling_then_loading_and_names_a_failing_kernel(
        cache_dir, broken_kernel):
    fp = kernel_start.run_fingerprint()
    out = io.StringIO()
    calls = []
    start_kernels("node_a", lambda: calls.append(1), out=out)
    lines = out.getvalue().splitlines()
    assert lines[0].startswith("STATE compiling: numba kernels (only on a new machine")
    assert lines[-1].startswith("STATE loaded: numba kernels in ")
    assert calls == [1]
    numba_cache.mark_compiled("run", fp)        # what the launcher's compile step writes
    out = io.StringIO()
    start_kernels("node_a", lambda: None, out=out)
    assert out.getvalue().splitlines()[0] == "STATE loading: numba kernels from the cache"
    with pytest.raises(KernelCompileError, match=r"^node_b: numba could not compile "
                                                 r"inner_kernel \(.*broken_kernels\.py:7"):
        start_kernels("node_b", lambda: broken_kernel(1.0), out=io.StringIO())


def test_stamps_follow_the_fingerprint(cache_dir):
    assert not numba_cache.is_compiled("run", "abc")
    numba_cache.mark_compiled("run", "abc")
    assert numba_cache.is_compiled("run", "abc")
    assert not numba_cache.is_compiled("run", "abd")        # a source changed
    assert not numba_cache.is_compiled("embedded", "abc")   # another kernel set
    assert (cache_dir / "tribosim-run.compiled").read_text() == "abc"


def test_the_fingerprint_changes_with_a_source(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "kernel.py").write_text("A = 1\n")
    first = numba_cache.kernel_fingerprint([pkg])
    assert numba_cache.kernel_fingerprint([pkg]) == first
    (pkg / "kernel.py").write_text("A = 2\n")
    assert numba_cache.kernel_fingerprint([pkg]) != first


def _hold_the_lock():
    """A thread holding the compile lock until the returned event is set."""
    held = threading.Event()
    release = threading.Event()

    def holder():
        with numba_cache.compile_lock():
            held.set()
            release.wait(10)

    t = threading.Thread(target=holder)
    t.start()
    assert held.wait(10)
    return t, release


def test_the_compile_lock_makes_a_second_process_wait(cache_dir):
    t, release = _hold_the_lock()
    waited = []
    threading.Timer(0.3, release.set).start()
    t0 = time.monotonic()
    with numba_cache.compile_lock(on_wait=lambda: waited.append(time.monotonic())):
        got = time.monotonic()
    t.join()
    assert len(waited) == 1                   # said once that it waits
    assert got - t0 >= 0.25                   # and only got the lock once it was released


def test_the_compile_lock_times_out_naming_the_file(cache_dir):
    t, release = _hold_the_lock()
    try:
        with pytest.raises(TimeoutError, match="tribosim-compile.lock"):
            with numba_cache.compile_lock(timeout=0.2):
                pass
    finally:
        release.set()
        t.join()


def test_an_unwritable_cache_dir_moves_to_a_writable_one(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/proc/tribosim-no-such-cache")
    monkeypatch.setattr(numba_cache.tempfile, "gettempdir", lambda: str(tmp_path))
    note = numba_cache.ensure_writable_cache()
    fallback = tmp_path / f"tribosim-numba-cache-{os.getuid()}"
    assert note.startswith("NUMBA_CACHE_DIR=/proc/tribosim-no-such-cache cannot be written")
    assert str(fallback) in note and "set NUMBA_CACHE_DIR" in note
    assert os.environ["NUMBA_CACHE_DIR"] == str(fallback)
    assert numba_cache.ensure_writable_cache() is None      # now writable: nothing to say


def test_a_kernel_module_imports_and_caches_with_an_unwritable_cache_dir(tmp_path):
    # numba itself raises at the decorator ("no locator available") for such a folder;
    # the node packages move the cache first (their __init__), so the kernels load
    code = ("import tribo_bearing_node.contact as c, os;"
            "print(c.power_fit_coefficient(2.3e11, 0.01) > 0, os.environ['NUMBA_CACHE_DIR'])")
    env = {**os.environ, "NUMBA_CACHE_DIR": "/proc/tribosim-no-such-cache",
           "TMPDIR": str(tmp_path)}
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    ok, where = proc.stdout.split()
    assert ok == "True" and where == str(tmp_path / f"tribosim-numba-cache-{os.getuid()}")
    assert "cannot be written" in proc.stderr and "NUMBA_CACHE_DIR" in proc.stderr
    assert list(Path(where).rglob("*.nbi"))                 # the kernel was cached there


# ------------------------------------------------------------ tribosim.kernels
def test_ensure_kernels_compiles_once_per_fingerprint(cache_dir, monkeypatch):
    from tribosim import kernels

    calls = []
    monkeypatch.setattr(kernels, "groups", lambda k: [(f"group of {k}", lambda cfg: calls.append(k))])
    fp = ["fp1"]
    monkeypatch.setattr(kernels, "run_fingerprint", lambda: fp[0])
    out = io.StringIO()
    assert kernels.ensure_kernels(None, ("run", "embedded"), out=out) is True
    text = out.getvalue()
    assert calls == ["run", "embedded"]
    assert "compiling the numba kernels once (only on a new machine or after a source change" in text
    assert "[1/2] group of run ..." in text and "[2/2] done in" in text
    assert kernels.ensure_kernels(None, ("run", "embedded"), out=io.StringIO()) is False
    assert calls == ["run", "embedded"]                     # the stamps say compiled
    fp[0] = "fp2"                                           # a source changed
    assert kernels.ensure_kernels(None, ("run",), out=io.StringIO(), quiet=True) is True
    assert calls == ["run", "embedded", "run"]


def test_the_compile_command_offers_every_kernel_set():
    """``tribosim compile --set`` lists the sets without importing tribosim.kernels (which
    loads the configuration models at ``tribosim --help``): the two tuples must agree."""
    from tribosim import kernels
    from tribosim.commands import compile as compile_command

    assert compile_command.KERNEL_SETS == kernels.KERNEL_SETS
    assert all(kernels.groups(k) for k in compile_command.KERNEL_SETS)  # each one compiles


def test_a_kernel_that_does_not_compile_ends_the_command_naming_it(cache_dir, monkeypatch,
                                                                  broken_kernel, capsys):
    from tribosim import cli, kernels

    monkeypatch.setattr(kernels, "groups",
                        lambda k: [("broken", lambda cfg: broken_kernel(1.0))])
    assert cli.main(["compile", "--set", "run"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tribosim compile: error: numba could not compile inner_kernel (")
    assert "broken_kernels.py:7" in err
    assert not numba_cache.is_compiled("run", kernel_start.run_fingerprint())


def test_unknown_kernel_set_is_refused():
    from tribosim.kernels import groups

    with pytest.raises(ValueError, match=r"kernel set = 'all': expected one of \['run', 'embedded'\]"):
        groups("all")
