"""A process's numba kernels at start-up: compiled once per machine, loaded after, said.

Every node compiles (or loads from numba's on-disk cache) the kernels it can reach
before it announces ``ready`` (:mod:`.numba_cache`, rule 3). :func:`start_kernels` does
that under the machine's compile lock, so the processes of a run never compile the same
kernel at the same time on two cores (the second loads what the first wrote), and says
what it does on stdout, one ``STATE`` line per phase, which the launcher shows as the
node's progress (docs/design/compilation.md):

    STATE loading: numba kernels from the cache
    STATE compiling: numba kernels (only on a new machine or after a source change)
    STATE waiting: for the compile lock (another process is compiling)
    STATE loaded: numba kernels in 1.4 s

A kernel that does not compile (a typing error after an edit) raises
:class:`KernelCompileError` naming the kernel and its source line.
"""
from __future__ import annotations

import contextlib
import importlib.util
import sys
import time
from pathlib import Path
from typing import Callable, TextIO

from .numba_cache import (compile_error_text, compile_lock, ensure_writable_cache,
                          is_compiled, kernel_fingerprint)

#: Packages whose sources the compiled kernels depend on (the kernels' own packages and
#: what they import); found without importing them.
KERNEL_PACKAGES = ("tribo_common", "tribo_bearing_node", "shaft_dynamics_node")

#: Prefix of the progress lines on stdout (read by ``tribosim.launch``).
STATE_PREFIX = "STATE "


class KernelCompileError(RuntimeError):
    """A numba kernel did not compile; the message names the kernel and the line."""


@contextlib.contextmanager
def compile_errors(prefix: str = ""):
    """Within the block, a numba compile failure becomes :class:`KernelCompileError`:
    ``prefix`` and one line naming the kernel and its source line
    (:func:`.numba_cache.compile_error_text`); other exceptions pass unchanged."""
    try:
        yield
    except Exception as exc:
        # here: the nodes import this module before numba's configuration is settled
        from numba.core.errors import NumbaError

        if isinstance(exc, NumbaError):
            raise KernelCompileError(prefix + compile_error_text(exc)) from None
        raise


def package_dirs(names=KERNEL_PACKAGES) -> list[Path]:
    """Source folders of the installed packages ``names`` (those that are installed)."""
    dirs = []
    for name in names:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.submodule_search_locations:
            dirs.extend(Path(p) for p in spec.submodule_search_locations)
    return dirs


def run_fingerprint() -> str:
    """Fingerprint of the kernels of a run (:func:`.numba_cache.kernel_fingerprint`)."""
    return kernel_fingerprint(package_dirs())


def say(state: str, detail: str, out: TextIO | None = None) -> None:
    """One progress line ``STATE <state>: <detail>``."""
    print(f"{STATE_PREFIX}{state}: {detail}", file=out or sys.stdout, flush=True)


def start_kernels(who: str, compile_fn: Callable[[], None], out: TextIO | None = None,
                  kernel_set: str = "run") -> float:
    """Run ``compile_fn`` (the process's warm-up) under the compile lock, saying whether
    it loads or compiles. Returns the seconds it took.

    ``kernel_set``: the stamp that says the kernels were compiled on this machine
    (``tribosim compile`` / the launcher writes it once every kernel of a run is in the
    cache); without it the line says "compiling".
    """
    note = ensure_writable_cache()
    if note:
        say("note", note, out)
    fp = run_fingerprint()
    if is_compiled(kernel_set, fp):
        say("loading", "numba kernels from the cache", out)
    else:
        say("compiling", "numba kernels (only on a new machine or after a source change; "
            "cached for later starts)", out)
    t0 = time.monotonic()
    with compile_errors(f"{who}: "), compile_lock(on_wait=lambda: say(
            "waiting", "for the compile lock (another process is compiling)", out)):
        compile_fn()
    took = time.monotonic() - t0
    say("loaded", f"numba kernels in {took:.1f} s", out)
    return took
