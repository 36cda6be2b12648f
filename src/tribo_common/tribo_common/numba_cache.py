"""The numba cache policy of the project, and the helper that enforces it.

Policy (every kernel of every package follows it):

1. Kernels are ``numba.njit(cache=True)`` -- the bearing and film kernels with
   ``error_model="numpy"`` and no ``fastmath`` (tribo_bearing_node.race_force notes) --
   so a process loads machine code from the on-disk cache (``__pycache__`` beside the
   source, or ``$NUMBA_CACHE_DIR``) instead of compiling.
2. ``cache=True`` keys a dispatcher's cache on its defining file only. A jitted
   function that calls jitted functions of *other* modules, inlined or not (numba links
   the callee's code into the caller's cached object: the fused loop calls the bearing
   kernels, the integrator's step kernels, the recorders and the exchange kernels),
   must fingerprint those sources with :func:`invalidate_if_changed` at import,
   which flushes its cache when any of them changed (else it would silently run the old
   callees). Callers inside one module need nothing.
3. Nodes compile (or load) every kernel a request can reach before they announce
   ``ready`` (their warm-up), so no compilation happens inside a timed exchange; they
   do it under the machine's compile lock (:func:`compile_lock`), and a run's kernels
   are compiled once, in one step, before its processes start (``tribosim.kernels``,
   with the stamps :func:`mark_compiled` / :func:`is_compiled`;
   docs/design/compilation.md).
4. A cache folder that cannot be written is replaced by a writable one, with a note
   (:func:`ensure_writable_cache`); a compile failure is reported in one line naming
   the kernel and the source line (:func:`compile_error_text`).
"""
from __future__ import annotations

import contextlib
import hashlib
import os
import platform
import re
import sys
import tempfile
import time
from pathlib import Path
from typing import Iterable


def fingerprint(files: Iterable[Path]) -> str:
    """SHA-256 over the contents of ``files`` (sorted by path)."""
    h = hashlib.sha256()
    for f in sorted(Path(p) for p in files):
        h.update(str(f.name).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def invalidate_if_changed(dispatcher, files: Iterable[Path]) -> bool:
    """Flush ``dispatcher``'s cache if the sources it depends on changed.

    Returns True when the cache was flushed. Does nothing (False) when the
    dispatcher has no cache or the cache folder is not writable.
    """
    cache = getattr(dispatcher, "_cache", None)
    path = getattr(cache, "_cache_path", None)
    if cache is None or path is None:
        return False
    stamp = Path(path) / f"{dispatcher.py_func.__module__}.{dispatcher.py_func.__name__}.deps"
    fp = fingerprint(files)
    try:
        if stamp.is_file() and stamp.read_text() == fp:
            return False
        cache.flush()
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(fp)
    except OSError:
        return False
    return True


# ------------------------------------------------------------ where the cache lives
#: Folder of the project's compile stamps and lock when NUMBA_CACHE_DIR is not set
#: (numba's own default is ``__pycache__`` beside every source file).
_DEFAULT_STAMP_DIR = Path(__file__).resolve().parent / "__pycache__"


def _writable(folder: Path) -> str:
    """'' if files can be created in ``folder`` (made if missing), else why not."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".tribosim-probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    return ""


def ensure_writable_cache() -> str | None:
    """Make sure numba can write its cache; returns a note when it had to move it.

    A ``NUMBA_CACHE_DIR`` that cannot be written (read-only, or a path that cannot be
    made) would make every ``cache=True`` kernel raise at import; without it, numba
    caches beside the sources and, where those are read-only, in a user-wide folder.
    Either way, when the chosen folder cannot be written, the cache moves to a
    per-user folder under the temporary directory and the note says where and what to
    set to choose another (the caller prints it). Idempotent; called when the node
    packages are imported, before any kernel is defined.
    """
    chosen = os.environ.get("NUMBA_CACHE_DIR", "")
    if chosen:
        why = _writable(Path(chosen))
        if not why:
            return None
        what = f"NUMBA_CACHE_DIR={chosen} cannot be written ({why})"
    else:
        why = _writable(_DEFAULT_STAMP_DIR)
        user = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "numba"
        if not why or not _writable(user):
            return None
        what = f"the package folder {_DEFAULT_STAMP_DIR.parent} cannot be written ({why})"
    fallback = Path(tempfile.gettempdir()) / f"tribosim-numba-cache-{os.getuid()}"
    if _writable(fallback):
        return (f"{what}, and no writable folder was found for numba's cache: set "
                f"NUMBA_CACHE_DIR to a writable folder")
    os.environ["NUMBA_CACHE_DIR"] = str(fallback)
    if "numba" in sys.modules:          # numba read its configuration at import
        import numba.core.config  # numba is imported already (the condition above)

        numba.core.config.CACHE_DIR = str(fallback)
    return (f"{what}: caching the compiled kernels in {fallback} instead "
            f"(set NUMBA_CACHE_DIR to a writable folder to choose another)")


def stamp_dir() -> Path:
    """Folder of the compile stamps and the compile lock: NUMBA_CACHE_DIR if set, else
    ``tribo_common/__pycache__`` (beside numba's own cache files)."""
    chosen = os.environ.get("NUMBA_CACHE_DIR", "")
    return Path(chosen) if chosen else _DEFAULT_STAMP_DIR


# ------------------------------------------------------------ compile once, and say so
def kernel_fingerprint(package_dirs: Iterable[Path]) -> str:
    """What compiled kernels depend on: every ``.py`` source of ``package_dirs``, the
    numba and Python versions and this processor (numba's cache is per CPU)."""
    # numba and llvmlite here, not at the top: this module must be importable before numba
    # reads its configuration (ensure_writable_cache sets NUMBA_CACHE_DIR first)
    import llvmlite.binding as llvm
    import numba

    files = [f for d in package_dirs for f in Path(d).rglob("*.py")]
    extra = "|".join((numba.__version__, platform.python_version(),
                      llvm.get_host_cpu_name(), os.environ.get("NUMBA_CACHE_DIR", "")))
    return fingerprint(files) + ":" + hashlib.sha256(extra.encode()).hexdigest()


def is_compiled(name: str, fp: str) -> bool:
    """Whether the kernel set ``name`` was compiled (:func:`mark_compiled`) for ``fp``."""
    try:
        return (stamp_dir() / f"tribosim-{name}.compiled").read_text() == fp
    except OSError:
        return False


def mark_compiled(name: str, fp: str) -> None:
    """Record that the kernel set ``name`` is in the cache for fingerprint ``fp``."""
    try:
        d = stamp_dir()
        d.mkdir(parents=True, exist_ok=True)
        (d / f"tribosim-{name}.compiled").write_text(fp)
    except OSError:
        pass                            # no stamp: the next start loads the cache again


@contextlib.contextmanager
def compile_lock(timeout: float = 900.0, on_wait=None):
    """Hold the machine-wide compile lock (``flock`` on a file in :func:`stamp_dir`).

    The processes of a run compile (or load) their kernels one after another under it,
    so two processes never compile the same kernel at once on two cores: the second
    loads what the first wrote. ``on_wait()`` is called once if another process holds
    it. Without a writable stamp folder there is no lock (a warning-free no-op).
    """
    import fcntl  # POSIX only: here so that the module imports on any platform

    try:
        d = stamp_dir()
        d.mkdir(parents=True, exist_ok=True)
        handle = open(d / "tribosim-compile.lock", "a")   # noqa: SIM115 - held below
    except OSError:
        yield
        return
    try:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            if on_wait is not None:
                on_wait()
            deadline = time.monotonic() + timeout
            while True:
                try:
                    fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except BlockingIOError:
                    if time.monotonic() > deadline:
                        raise TimeoutError(
                            f"the numba compile lock {handle.name} was held for more than "
                            f"{timeout:g} s by another process") from None
                    time.sleep(0.1)
        yield
    finally:
        handle.close()                  # releases the lock


_FILE_DEF = re.compile(r'File "([^"]+)", line (\d+):\n\s*def (\w+)\(')
_FILE_LINE = re.compile(r'File "([^"]+)", line (\d+):')


def compile_error_text(exc: BaseException) -> str:
    """One line naming the kernel and the source line of a numba compile failure.

    numba's typing errors list the failing source location of every frame, innermost
    first, each with the ``def`` line of its function; this keeps the innermost one
    (the kernel that does not compile and its line), the outermost (the kernel that was
    called) and numba's reason.

    >>> from numba.core.errors import TypingError
    >>> e = TypingError("Failed in nopython mode pipeline (step: nopython frontend)\\n"
    ...     "Unknown attribute 'foo' of type float64\\n\\nFile \\"a.py\\", line 4:\\n"
    ...     "def inner(x):\\n    return x.foo\\n\\nDuring: typing\\n\\n"
    ...     "File \\"a.py\\", line 7:\\ndef outer(x):\\n    return inner(x)\\n")
    >>> compile_error_text(e)
    "numba could not compile inner (a.py:4; called from outer, a.py:7): Unknown attribute 'foo' of type float64"
    """
    text = str(exc)
    frames = _FILE_DEF.findall(text)
    reason = next((ln.strip() for ln in text.splitlines()
                   if ln.strip() and not ln.startswith("Failed in ")), type(exc).__name__)
    if not frames:
        where = _FILE_LINE.findall(text)
        loc = f" at {where[0][0]}:{where[0][1]}" if where else ""
        return f"numba could not compile a kernel{loc}: {reason}"
    f, line, name = frames[0]
    via = ""
    if len(frames) > 1 and frames[-1][2] != name:
        via = f"; called from {frames[-1][2]}, {frames[-1][0]}:{frames[-1][1]}"
    return f"numba could not compile {name} ({f}:{line}{via}): {reason}"
