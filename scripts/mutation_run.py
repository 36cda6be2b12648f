"""A short mutation run: does the test suite notice a one-token bug in a module?

Usage::

    .venv/bin/python scripts/mutation_run.py [--root DIR] [--per-group N] [--seed S]
                                            [--groups bag,config,...] [--json FILE]

For each group of plain-Python modules (:data:`GROUPS`: bag tools, configuration, sweep
post-processing, excitation, launcher) it draws ``N`` mutation sites at random (seeded)
among every site of the group's modules and, one at a time, writes the mutated module
over the original, runs the group's tests (``pytest -x``, the module's doctests
included) and restores the original. A mutant is *caught* when the tests fail (or
error, or time out), a *survivor* when they pass. The mutations, one token each:

- a comparison flipped at its boundary (``<`` <-> ``<=``, ``>`` <-> ``>=``, ``==`` <->
  ``!=``), ``and`` <-> ``or``, ``+`` <-> ``-``, ``*`` <-> ``/``, ``not x`` -> ``x``;
- a number changed (``n`` -> ``n + 1`` for an integer, ``x`` -> ``1.5 x`` for a float,
  ``0.0`` -> ``1.0``), ``True`` <-> ``False``;
- a pydantic bound's kind flipped (``Field(gt=...)`` <-> ``ge``, ``lt`` <-> ``le``).

``--root`` runs the same over another checkout of the repository (e.g. an exported
older commit: its modules are put first on PYTHONPATH, so its code and its tests run).
``--replay FILE --same-as DIR`` runs the mutants of an earlier run's JSON whose module
is the same text in this checkout as in ``DIR`` (the earlier checkout), so the same
mutants meet two versions of the tests. Prints one line per mutant and a table per
group; ``--json`` writes them.
"""
from __future__ import annotations

import argparse
import ast
import json
import os
import random
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

#: group -> (modules, tests), paths relative to the repository root; tests that do not
#: exist in the checkout are left out.
GROUPS: dict[str, tuple[list[str], list[str]]] = {
    "bag": ([f"src/tribosim/tribosim/bag/{m}.py" for m in
             ("reader", "verify", "flatten", "table", "writer", "qos")]
            + ["src/tribosim/tribosim/commands/bag.py"],
            ["tests/unit/bag"]),
    "config": (["src/tribosim/tribosim/config.py", "src/tribo_common/tribo_common/simulation.py",
                "src/tribosim/tribosim/commands/options.py", "src/tribosim/tribosim/commands/run.py"],
               ["tests/unit/test_config.py", "tests/unit/test_validators.py",
                "tests/unit/test_config_bounds.py", "tests/unit/test_run_options.py",
                "tests/unit/test_nodes.py"]),
    "sweep": ([f"src/tribosim/tribosim/sweep/{m}.py" for m in
               ("steady_state", "resonance", "envelope", "result", "headline", "grid")],
              ["tests/unit/sweep"]),
    "excitation": ([f"src/tribo_common/tribo_common/excitation/{m}.py" for m in
                    ("parameters", "gear", "motor", "mesh_stiffness", "tabulated", "series")],
                   ["tests/unit/excitation", "tests/unit/test_config_bounds.py"]),
    "launcher": ([f"src/tribosim/tribosim/launcher/{m}.py" for m in
                  ("nodes", "processes", "run", "side_process")],
                 ["tests/unit/test_nodes.py", "tests/unit/test_launcher_tail.py",
                  "tests/unit/test_side_process.py", "tests/unit/test_launcher_stop.py"]),
}

_FLIP = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt, ast.Eq: ast.NotEq,
         ast.NotEq: ast.Eq}
_BINOP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult}
_BOUND = {"gt": "ge", "ge": "gt", "lt": "le", "le": "lt"}


@dataclass
class Site:
    """One mutation: the ``index``-th candidate node of ``module`` and what it becomes."""

    module: str
    index: int
    line: int
    what: str


def _docstring_nodes(tree: ast.AST) -> set[int]:
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = getattr(node, "body", [])
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                out.add(id(body[0].value))
    return out


def _candidates(tree: ast.AST) -> list[tuple[ast.AST, str]]:
    """(node, description) of every mutable site, in a stable order."""
    skip = _docstring_nodes(tree)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            for i, op in enumerate(node.ops):
                if type(op) in _FLIP:
                    out.append((node, f"cmp{i}:{type(op).__name__}->{_FLIP[type(op)].__name__}"))
        elif isinstance(node, ast.BoolOp):
            out.append((node, f"boolop:{type(node.op).__name__}"))
        elif isinstance(node, ast.BinOp) and type(node.op) in _BINOP:
            out.append((node, f"binop:{type(node.op).__name__}->{_BINOP[type(node.op)].__name__}"))
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
            out.append((node, "not:dropped"))
        elif isinstance(node, ast.Constant) and id(node) not in skip:
            v = node.value
            if isinstance(v, bool):
                out.append((node, f"const:{v}->{not v}"))
            elif isinstance(v, int):
                out.append((node, f"const:{v}->{v + 1}"))
            elif isinstance(v, float):
                out.append((node, f"const:{v!r}->{(v * 1.5) if v else 1.0!r}"))
        elif isinstance(node, ast.keyword) and node.arg in _BOUND:
            out.append((node, f"bound:{node.arg}->{_BOUND[node.arg]}"))
    return out


def _mutate(tree: ast.AST, index: int) -> str:
    """Source of ``tree`` with its ``index``-th candidate mutated (the tree is changed)."""
    node, what = _candidates(tree)[index]
    kind = what.split(":", 1)[0]
    if kind.startswith("cmp"):
        i = int(kind[3:])
        node.ops[i] = _FLIP[type(node.ops[i])]()
    elif kind == "boolop":
        node.op = ast.Or() if isinstance(node.op, ast.And) else ast.And()
    elif kind == "binop":
        node.op = _BINOP[type(node.op)]()
    elif kind == "not":
        for parent in ast.walk(tree):
            for field, value in ast.iter_fields(parent):
                if value is node:
                    setattr(parent, field, node.operand)
                elif isinstance(value, list) and any(v is node for v in value):
                    setattr(parent, field, [node.operand if v is node else v for v in value])
    elif kind == "const":
        v = node.value
        node.value = (not v) if isinstance(v, bool) else (v + 1 if isinstance(v, int)
                                                           else (v * 1.5 if v else 1.0))
    elif kind == "bound":
        node.arg = _BOUND[node.arg]
    return ast.unparse(ast.fix_missing_locations(tree))


def sites(root: Path, modules: list[str]) -> list[Site]:
    out = []
    for m in modules:
        path = root / m
        if not path.is_file():
            continue
        tree = ast.parse(path.read_text())
        for i, (node, what) in enumerate(_candidates(tree)):
            out.append(Site(m, i, getattr(node, "lineno", 0), what))
    return out


def run_tests(root: Path, tests: list[str], module: str, timeout: float) -> tuple[str, float]:
    """'caught' / 'survived' / 'timeout' and the seconds it took."""
    env = dict(os.environ)
    src = [str(root / "src" / p) for p in ("tribosim", "tribo_common", "excitation_node",
                                           "tribo_bearing_node", "shaft_dynamics_node")]
    env["PYTHONPATH"] = os.pathsep.join(src + [env.get("PYTHONPATH", "")])
    argv = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
            "--durations=0", "-o", "addopts=--import-mode=importlib --doctest-modules",
            *[t for t in tests if (root / t).exists()], *module.split()]
    t0 = time.monotonic()
    try:
        r = subprocess.run(argv, cwd=root, env=env, capture_output=True, text=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", time.monotonic() - t0
    return ("survived" if r.returncode == 0 else "caught"), time.monotonic() - t0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--root", default=str(Path(__file__).resolve().parents[1]))
    p.add_argument("--per-group", type=int, default=12)
    p.add_argument("--seed", type=int, default=37)
    p.add_argument("--groups", default=",".join(GROUPS))
    p.add_argument("--timeout", type=float, default=600.0, help="per mutant, s")
    p.add_argument("--json", default=None)
    p.add_argument("--replay", default=None, help="JSON of an earlier run")
    p.add_argument("--same-as", default=None, help="the earlier run's checkout")
    args = p.parse_args(argv)
    root = Path(args.root).resolve()
    results = []
    if args.replay:
        earlier = json.loads(Path(args.replay).read_text())
        other = Path(args.same_as).resolve()
        for r in earlier:
            path = root / r["module"]
            if not path.is_file() or path.read_text() != (other / r["module"]).read_text():
                continue
            s = Site(r["module"], r["index"], r["line"], r["what"])
            original = path.read_text()
            try:
                path.write_text(_mutate(ast.parse(original), s.index))
                verdict, took = run_tests(root, GROUPS[r["group"]][1], s.module, args.timeout)
            finally:
                path.write_text(original)
            results.append({"group": r["group"], **asdict(s), "verdict": verdict,
                            "seconds": took, "before": r["verdict"]})
            print(f"{r['group']:10s} {r['verdict']:8s} -> {verdict:8s} {took:6.1f} s  "
                  f"{s.module}:{s.line}  {s.what}", flush=True)
        caught = (sum(r["before"] != "survived" for r in results),
                  sum(r["verdict"] != "survived" for r in results))
        print(f"\n{len(results)} mutants of unchanged modules: caught {caught[0]} before, "
              f"{caught[1]} now")
        if args.json:
            Path(args.json).write_text(json.dumps(results, indent=2))
        return 0
    for group in args.groups.split(","):
        modules, tests = GROUPS[group]
        # baseline: every module of the group rewritten unmutated (ast.unparse) passes
        originals = {m: (root / m).read_text() for m in modules if (root / m).is_file()}
        try:
            for m, text in originals.items():
                (root / m).write_text(ast.unparse(ast.parse(text)))
            verdict, took = run_tests(root, tests, " ".join(originals), args.timeout)
        finally:
            for m, text in originals.items():
                (root / m).write_text(text)
        print(f"{group:10s} baseline {verdict} in {took:.1f} s", flush=True)
        if verdict != "survived":
            print(f"{group}: the unmutated modules fail their tests; group skipped")
            continue
        pool = sites(root, modules)
        chosen = random.Random(f"{args.seed}:{group}").sample(pool, min(args.per_group, len(pool)))
        for s in chosen:
            path = root / s.module
            original = path.read_text()
            try:
                path.write_text(_mutate(ast.parse(original), s.index))
                verdict, took = run_tests(root, tests, s.module, args.timeout)
            finally:
                path.write_text(original)
            results.append({"group": group, **asdict(s), "verdict": verdict, "seconds": took})
            print(f"{group:10s} {verdict:8s} {took:6.1f} s  {s.module}:{s.line}  {s.what}",
                  flush=True)
    print("\ngroup       mutants  caught  survived")
    for group in args.groups.split(","):
        rs = [r for r in results if r["group"] == group]
        caught = sum(r["verdict"] != "survived" for r in rs)
        print(f"{group:10s}  {len(rs):7d}  {caught:6d}  {len(rs) - caught:8d}")
    total = len(results)
    caught = sum(r["verdict"] != "survived" for r in results)
    print(f"{'all':10s}  {total:7d}  {caught:6d}  {total - caught:8d}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
