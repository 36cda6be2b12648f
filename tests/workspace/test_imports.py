"""The project's import graph: no cycles (function-level imports included, where a cycle
hides from the interpreter until the function runs), and every module imports on its
own, in a fresh interpreter state, whatever was imported before it; ``tribosim --help``
loads none of the heavy dependencies."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("tribo_common", "tribo_bearing_node", "shaft_dynamics_node", "excitation_node",
            "tribosim")


def _modules() -> dict[str, Path]:
    """Dotted name -> file of every module of the five packages."""
    mods = {}
    for pkg in PACKAGES:
        base = ROOT / "src" / pkg
        for f in sorted((base / pkg).rglob("*.py")):
            parts = list(f.relative_to(base).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            mods[".".join(parts)] = f
    return mods


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """Project modules that ``name`` imports anywhere in its source (``TYPE_CHECKING``
    blocks excluded: they never run)."""
    tree = ast.parse(path.read_text())
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if is_pkg else name.split(".")[:-1]

    def type_checking(node) -> bool:
        return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)

    skip = {id(n) for t in ast.walk(tree) if type_checking(t) for n in ast.walk(t)}
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                pkg = here[:len(here) - node.level + 1]
                base = ".".join(pkg + ([node.module] if node.module else []))
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        for t in targets:
            while t and t not in known:
                t = t.rpartition(".")[0]
            if t and t != name:
                out.add(t)
    return out


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, comps, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in graph:
        if v not in index:
            visit(v)
    return comps


def _package_of(name: str) -> str:
    """A module's package prefix: ``a.b.c`` -> ``a.b`` (a package imports its children)."""
    return name.rpartition(".")[0]


def test_no_import_cycles():
    mods = _modules()
    known = set(mods)
    # a package's __init__ importing its own submodule and that submodule importing a
    # sibling through the package are one package, not a cycle: drop child -> parent
    # edges (importing ``pkg.x`` runs ``pkg/__init__`` first anyway)
    graph = {m: {t for t in _imports(m, f, known) if not m.startswith(t + ".")}
             for m, f in mods.items()}
    assert _cycles(graph) == []


def test_the_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []


def test_every_module_imports_on_its_own():
    names = [m for m in _modules() if not m.endswith("__main__")]
    code = (
        "import importlib, sys\n"
        f"names = {names!r}\n"
        f"roots = {PACKAGES!r}\n"
        "bad = []\n"
        "for n in names:\n"
        "    for k in [k for k in sys.modules if k.split('.')[0] in roots]:\n"
        "        del sys.modules[k]\n"
        "    try:\n"
        "        importlib.import_module(n)\n"
        "    except Exception as exc:\n"
        "        bad.append(f'{n}: {type(exc).__name__}: {exc}')\n"
        "print('\\n'.join(bad))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.strip() == "", proc.stdout


def private_imports(name: str, path: Path, known: set[str]) -> list[str]:
    """``from M import _x`` in module ``name`` where M is a project module and ``_x`` a
    private name of it (not a dunder; a private submodule of the importer's own package,
    such as ``from . import _trig``, is that package's business and allowed).

    >>> import tempfile
    >>> p = Path(tempfile.mkdtemp()) / "m.py"
    >>> _ = p.write_text("from tribosim.figures import _save, plot\\nfrom tribosim import _trig\\n")
    >>> private_imports("tribosim.m", p, {"tribosim", "tribosim.figures", "tribosim._trig"})
    ['tribosim.figures._save (line 1)']
    """
    is_pkg = path.name == "__init__.py"
    here = name.split(".") if is_pkg else name.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if not isinstance(node, ast.ImportFrom):
            continue
        base = node.module or ""
        if node.level:
            base = ".".join(here[:len(here) - node.level + 1] + ([node.module] if node.module else []))
        if base.split(".")[0] not in PACKAGES:
            continue
        for alias in node.names:
            n = alias.name
            if not n.startswith("_") or n.startswith("__"):
                continue
            own_submodule = f"{base}.{n}" in known and name.startswith(base + ".")
            if not own_submodule:
                found.append(f"{base}.{n} (line {node.lineno})")
    return found


def test_no_private_name_is_imported_across_modules():
    """What a module keeps private (a leading underscore) no other module imports: a
    name another module needs is public, with its docstring."""
    mods = _modules()
    known = set(mods)
    found = {name: private_imports(name, path, known) for name, path in mods.items()}
    assert {k: v for k, v in found.items() if v} == {}


#: What ``tribosim --help`` must not load: the commands import these when they run
#: (tribosim.commands), so that the help and a mistyped option answer at once.
HEAVY = ("numpy", "scipy", "numba", "pydantic", "matplotlib", "yaml", "mcap", "rclpy", "dask")


def _heavy_loaded_by(code: str) -> list[str]:
    """The modules of :data:`HEAVY` that ``code`` loads, run in a fresh interpreter."""
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {HEAVY!r} if m in sys.modules))\n"
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout.split()


def test_the_help_loads_no_heavy_dependency():
    assert _heavy_loaded_by("from tribosim.cli import build_parser\nbuild_parser()") == []


def test_the_help_check_sees_a_heavy_import():
    assert _heavy_loaded_by("import numpy") == ["numpy"]
