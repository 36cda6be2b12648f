"""``tribosim compile``: compile every numba kernel once on this machine.

Example::

    tribosim compile            # the kernels of a ROS run and of in-process runs
    tribosim compile --force    # again, even if this machine has them

``tribosim run`` does this by itself before it starts a run's processes; run it by hand
on a new host (the other side of a run across hosts, a Dask worker's machine) or after
editing a kernel, so that the next start only loads. Prints what it compiles and how
long each group took, or that the kernels are up to date (docs/design/compilation.md).
"""
from __future__ import annotations

import argparse

from tribo_common.kernel_start import run_fingerprint
from tribo_common.numba_cache import mark_compiled

from .options import add_config

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).

#: The kernel sets, as ``tribosim.kernels.KERNEL_SETS`` (not imported here: it loads the
#: configuration models; tests/unit/test_kernel_start.py checks that the two agree).
KERNEL_SETS = ("run", "embedded")


def configure(parser: argparse.ArgumentParser) -> None:
    add_config(parser)
    parser.add_argument("--set", dest="sets", action="append", choices=KERNEL_SETS,
                        default=None,
                        help="kernel set: run (the ROS run's nodes) or embedded (in-process "
                             "runs, sweeps); repeatable (default both)")
    parser.add_argument("--force", action="store_true",
                        help="compile even if this machine's stamp says they are compiled")


def run(args: argparse.Namespace) -> int:
    from tribosim.config import load_config
    from tribosim.kernels import ensure_kernels

    cfg = load_config(args.config)
    sets = tuple(args.sets or KERNEL_SETS)
    if args.force:
        for k in sets:
            mark_compiled(k, "")
    if not ensure_kernels(cfg, sets):
        print(f"tribosim: the numba kernels ({', '.join(sets)}) are compiled on this machine "
              f"and up to date ({run_fingerprint()[:12]})")
    return 0
