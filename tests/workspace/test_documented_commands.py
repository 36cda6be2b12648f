"""Every ``tribosim`` command the documentation shows is one the CLI accepts, and every
documented run exchanges at most as seldom as the accuracy study admits for its model
(``exchange_every: auto``'s K, the largest within 1 % of the lockstep:
docs/design/communication_step.md), so no example shows results the README calls
inaccurate (the dry model at the lubricated model's K = 10).
"""
from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from tribosim.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md")),
        *sorted((ROOT / "src").glob("*/README.md")), ROOT / "bags" / "README.md"]


def documented_commands() -> list[tuple[str, list[str]]]:
    """(where, argv after ``tribosim``) of every ``tribosim ...`` command line in a shell
    block or a ``make run RUN_ARGS="..."`` of the documentation."""
    out = []
    for path in DOCS:
        text = path.read_text()
        for block in re.findall(r"```(?:sh|bash)?\n(.*?)```", text, flags=re.S):
            for line in block.replace("\\\n", " ").splitlines():
                line = line.split(" #")[0].strip()
                if re.match(r"tribosim [a-z]", line):
                    out.append((f"{path.relative_to(ROOT)}: {line}", shlex.split(line)[1:]))
        for args in re.findall(r'make run RUN_ARGS="([^"]*)"', text):
            out.append((f"{path.relative_to(ROOT)}: make run {args}", ["run", *shlex.split(args)]))
    return out


COMMANDS = documented_commands()


def test_the_documentation_shows_commands():
    assert len(COMMANDS) > 20 and any(argv[0] == "run" for _, argv in COMMANDS)


@pytest.mark.parametrize("where, argv", COMMANDS, ids=[w for w, _ in COMMANDS])
def test_a_documented_command_is_accepted(where, argv):
    args = build_parser().parse_args(argv)      # SystemExit on an unknown option
    if args.command != "run":
        return
    from tribosim.commands.options import config_with_overrides
    from tribosim.commands.run import check_options

    from tribo_common.simulation import auto_exchange_every

    check_options(args)
    sim = config_with_overrides(args).simulation
    assert sim.exchange_every <= auto_exchange_every(sim.model, sim.exchange_delay), \
        f"{where}: the {sim.model} model at K = {sim.exchange_every}"
