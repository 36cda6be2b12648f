"""``tribosim params``: the ``ros__parameters`` file for running the nodes by hand.

Example::

    tribosim params --speed 12500 --model lubricated --out params.yaml
    ros2 run tribo_bearing_node bearing_service --ros-args --params-file params.yaml

Writes the shared configuration (``--config``, default the preset; ``--speed`` in rpm
and ``--model`` override ``simulation``) as one ``/**: ros__parameters:`` document,
with ``use_sim_time: true`` and ``model``, that every node of the co-simulation reads
(the same document ``tribosim run --transport ros`` writes into ``out/<run>/params.yaml``).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from .options import add_config, add_operating_point, config_with_overrides
from .run import check_steps

# Function-level imports: yaml and the parameter-file writer are imported when the
# command runs (``tribosim --help`` imports every command module: tribosim.commands).


def configure(parser: argparse.ArgumentParser) -> None:
    add_config(parser)
    add_operating_point(parser)
    parser.add_argument("--out", default="params.yaml", metavar="FILE",
                        help="file to write (default params.yaml; '-' for stdout)")


def params_text(args: argparse.Namespace) -> str:
    """The YAML document for ``args`` (validated like ``tribosim run``)."""
    import yaml
    from tribo_common.ros.params import params_document

    cfg = config_with_overrides(args)
    check_steps(cfg.simulation)
    raw = dict(cfg.raw)
    raw["simulation"] = cfg.simulation.model_dump()
    doc = params_document(raw, extra={"use_sim_time": True, "model": cfg.simulation.model})
    return yaml.safe_dump(doc, sort_keys=False)


def run(args: argparse.Namespace) -> int:
    text = params_text(args)
    if args.out == "-":
        print(text, end="")
        return 0
    out = Path(args.out)
    out.write_text(text)
    print(f"wrote {out}; run each node with: ros2 run <package> <node> --ros-args "
          f"--params-file {out} (see README, running the nodes by hand)")
    return 0
