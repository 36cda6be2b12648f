"""The ``tribosim`` command: the user's entry point to the co-simulation.

Each subcommand lives in :mod:`tribosim.commands` as a module with
``configure(parser)`` and ``run(args) -> int``.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

from tribo_common.fast_exit import exit_now
from tribo_common.kernel_start import KernelCompileError

#: (name, module, one-line help) of every subcommand, in --help order.
SUBCOMMANDS = [
    ("bearing", "tribosim.commands.bearing", "quasi-static bearing analysis at one load and speed"),
    ("modes", "tribosim.commands.modes", "natural frequencies and Campbell diagram of the shaft on its bearings"),
    ("run", "tribosim.commands.run", "run the co-simulation (in-process or over ROS 2)"),
    ("sweep", "tribosim.commands.sweep", "speed sweep and operating envelopes, dry vs lubricated"),
    ("calibrate", "tribosim.commands.calibrate", "fit configuration fields to target headline figures"),
    ("bag", "tribosim.commands.bag", "inspect, export, plot, replay and verify MCAP recordings"),
    ("rig", "tribosim.commands.rig", "play a hardware-in-the-loop rig against a bearing service"),
    ("params", "tribosim.commands.params", "write the ros__parameters file for running the nodes by hand"),
    ("compile", "tribosim.commands.compile", "compile every numba kernel once on this machine"),
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="tribosim",
        description="Tribodynamic co-simulation of a flexible shaft on lubricated "
                    "(EHL) cylindrical roller bearings, in-process or as ROS 2 nodes.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, module_name, help_text in SUBCOMMANDS:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue
        p = sub.add_parser(name, help=help_text, description=help_text)
        module.configure(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    try:
        return int(args._run(args) or 0)
    except BrokenPipeError:
        # the reader went away (``tribosim bag info BAG | head -1``): not an error
        _silence_stdout()
        return 0
    except (ValueError, FileNotFoundError) as exc:
        print(f"tribosim {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KernelCompileError as exc:
        print(f"tribosim {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"tribosim {args.command}: error: {os_error_text(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        # Ctrl-C where the command has no handler of its own (imports, the compile step
        # before a ROS run's nodes start): one line, the shell's code for SIGINT
        print(f"tribosim {args.command}: interrupted", file=sys.stderr)
        return 130


def os_error_text(exc: OSError) -> str:
    """An OSError in one line, naming the path: ``cannot write 'out/x': No space left``.

    >>> os_error_text(PermissionError(13, "Permission denied", "out/run"))
    "'out/run': Permission denied"
    """
    what = exc.strerror or str(exc)
    if exc.filename is not None:
        return f"{str(exc.filename)!r}: {what}"
    return what


def _silence_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null so the exit flush does not fail."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except OSError:
        pass


#: Set by a command whose process has nothing left to finalise when it returns (the ROS
#: launcher: its nodes stopped, its files written and closed, its ROS context shut
#: down); the console script then leaves at once (tribo_common.fast_exit: Python's
#: finalisation would otherwise lengthen ``make run`` after its last line).
_FAST_EXIT = [False]


def request_fast_exit() -> None:
    """Ask the console script to leave without the interpreter's finalisation."""
    _FAST_EXIT[0] = True


def console_main() -> None:
    """The ``tribosim`` console script: :func:`main`, then its exit code (at once when
    the command asked for it, :func:`request_fast_exit`)."""
    code = main()
    if _FAST_EXIT[0]:
        exit_now(code)
    sys.exit(code)


if __name__ == "__main__":
    console_main()
