"""Option groups that several commands share, each defined once (one name, default and
help text): the configuration file, the operating point (``params``, ``run``), the
worker pool (``sweep``, ``calibrate``), the time step and the progress bar.

Imports nothing heavy (``tribosim --help`` builds every command's parser).
"""
from __future__ import annotations

import argparse
import re
import sys

# Function-level imports: the configuration models (pydantic) are imported when a
# command runs (``tribosim --help`` builds every command's parser).


def add_config(parser: argparse.ArgumentParser,
               what: str = "configuration file") -> None:
    """``--config FILE`` (default: the paper preset)."""
    parser.add_argument("--config", default=None, metavar="FILE",
                        help=f"{what} (default: the paper preset)")


def add_operating_point(parser: argparse.ArgumentParser) -> None:
    """``--speed RPM``, ``--model``, ``--duration S``: overrides of ``simulation``."""
    parser.add_argument("--speed", type=float, default=None, metavar="RPM",
                        help="shaft speed, rpm (default simulation.speed)")
    parser.add_argument("--model", choices=("dry", "lubricated"), default=None,
                        help="bearing model (default simulation.model)")
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="simulated time, s (default simulation.duration)")


def add_time_step(parser: argparse.ArgumentParser) -> None:
    """``--time-step S`` (default ``simulation.time_step``)."""
    parser.add_argument("--time-step", type=float, default=None, metavar="S",
                        help="integration time step, s (default simulation.time_step)")


def add_pool(parser: argparse.ArgumentParser, what: str = "points") -> None:
    """``--workers N`` and ``--scheduler WHERE``: where the ``what`` run."""
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help="worker processes (default: the CPU count; 0: in this process)")
    parser.add_argument("--scheduler", default="process", metavar="WHERE",
                        help=f"where the {what} run: 'process' (default: a local process "
                             "pool), 'local' (a Dask LocalCluster of --workers processes) "
                             "or the address of a running Dask scheduler, e.g. "
                             "tcp://host:8786 (its workers; --workers is not used)")


def add_no_progress(parser: argparse.ArgumentParser) -> None:
    """``--no-progress``."""
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar (it is drawn only when stdout and stderr "
                             "are terminals)")


def progress_enabled(args: argparse.Namespace) -> bool:
    """Whether to draw the progress bar: not ``--no-progress``, and stdout and stderr
    (where the bar is drawn) both terminals. Redirected to a file or a pipe, a bar
    would write a line per update into the log."""
    return (not getattr(args, "no_progress", False) and sys.stdout.isatty()
            and sys.stderr.isatty())


#: Options that override a field: (field named in errors, option, unit at the edge,
#: the field's SI value per unit of the option), by the option's ``dest``.
OVERRIDES = {
    "speed": ("simulation.speed", "--speed", "rpm", None),          # None: RPM
    "duration": ("simulation.duration", "--duration", "s", 1.0),
    "time_step": ("simulation.time_step", "--time-step", "s", 1.0),
    "exchange_every": ("simulation.exchange_every", "--exchange-every", "", 1.0),
    "exchange_delay": ("simulation.exchange_delay", "--exchange-delay", "", 1.0),
}


def option_errors(text: str, options: dict[str, tuple[str, object, str, float]]) -> str:
    """An error naming configuration fields, rewritten for the command line: each line
    about a field an option set names the option, its value in the option's unit, and
    what was expected in that unit, then the field in brackets.

    ``options``: field -> (option, value as given, unit, SI value per unit). A
    bound of pydantic's ("Input should be greater than 0.5236") is converted to the
    option's unit; any other expectation is kept as the field's check wrote it.

    >>> option_errors("simulation.speed = -0.5235987755982988: Input should be greater than 0",
    ...               {"simulation.speed": ("--speed", -5.0, "rpm", 0.10471975511965977)})
    '--speed = -5.0 rpm: expected > 0 rpm (simulation.speed)'
    >>> option_errors("a.b = 2: expected b in (0, 1)", {"a.b": ("--b", 2, "", 1.0)})
    '--b = 2: expected b in (0, 1) (a.b)'
    """
    words = {"greater than or equal to": ">=", "greater than": ">",
             "less than or equal to": "<=", "less than": "<"}
    bound = re.compile(r"Input should be (greater than or equal to|greater than|"
                       r"less than or equal to|less than) (\S+)$")
    out = []
    for line in text.splitlines():
        name, sep, rest = line.partition(" = ")
        if not sep or name not in options or ": " not in rest:
            out.append(line)
            continue
        option, value, unit, scale = options[name]
        expected = rest.split(": ", 1)[1]
        m = bound.match(expected)
        if m:
            limit = float(m.group(2)) / scale
            expected = f"expected {words[m.group(1)]} {limit:.6g}{' ' + unit if unit else ''}"
        out.append(f"{option} = {value}{' ' + unit if unit else ''}: {expected} ({name})")
    return "\n".join(out)


def config_with_overrides(args: argparse.Namespace):
    """The configuration of ``args.config`` with the operating point's overrides
    (``speed`` rpm, ``model``, ``duration`` s, ``time_step`` s, ``exchange_every``,
    ``exchange_delay`` where the command has them): a new validated Config. A bad value is named as the option
    that gave it, in its unit (``--speed = -5.0 rpm: expected > 0 rpm
    (simulation.speed)``), :func:`option_errors`."""
    from tribosim.config import RPM, load_config

    speed = getattr(args, "speed", None)
    cfg = load_config(args.config)
    given = {}
    for dest, (name, option, unit, scale) in OVERRIDES.items():
        value = getattr(args, dest, None)
        if value is not None:
            given[name] = (option, value, unit, RPM if scale is None else scale)
    try:
        return cfg.with_overrides(
            speed=speed * RPM if speed is not None else None, model=getattr(args, "model", None),
            duration=getattr(args, "duration", None), time_step=getattr(args, "time_step", None),
            exchange_every=getattr(args, "exchange_every", None),
            exchange_delay=getattr(args, "exchange_delay", None))
    except ValueError as exc:
        raise ValueError(option_errors(str(exc), given)) from None
