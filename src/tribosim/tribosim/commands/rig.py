"""``tribosim rig``: play a hardware-in-the-loop rig against a bearing service.

Example (quiet machine; 60 s per rate, the issue's three targets)::

    tribosim rig --rate 1000,2000,5000 --depth 0,2,5 --duration 60 \
        --fifo 50 --node-cpus 1 --client-fifo 40 --client-cpus 0

The rig sends one request per period T = 1 / rate, in real time, with the kinematics of
a bag's recorded exchanges (default: the newest bag under ./bags; ``--bag PATH``) or of
a synthetic whirl orbit (``--orbit``), looped; it keeps up to max(d, 1) requests
outstanding and applies, at each slot, the newest answer extrapolated to the present
state with its tangents (F = F0 - K0 (q - q0) - C0 (qdot - qdot0) + G0 (angle -
angle0); d = 0 waits for each answer within the period). By default it starts a bearing service of its own
(the bag's configuration and model, introspection off, rig mode) and drives it
through its lifecycle; ``--service NAME [--node FQN]`` plays against a running one.

Prints, per (rate, depth): the round trip p50 / p99 / p99.9 / max, the answers later
than max(d, 1) T, the requests held back (max(d, 1) outstanding), the node's own
service time (its /diagnostics) and CPU per request, the client's time in send and
take and its CPU per request, and the force deviation against the lockstep (the exact
answer of every slot) and against the bag's recorded answers. Writes ``report.json``,
``report.md``, ``latency.png`` (histograms) and ``timings.npz`` (every slot's times)
under ``--out``.
"""
from __future__ import annotations

import argparse
import math
import os
from pathlib import Path

from tribo_common.ros.realtime import RealtimeOptions

from .options import add_config

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).


def _list(text: str, convert, name: str) -> list:
    try:
        return [convert(x) for x in str(text).split(",") if x.strip()]
    except ValueError:
        raise ValueError(f"{name} = {text!r}: expected a comma-separated list") from None


def configure(parser: argparse.ArgumentParser) -> None:
    src = parser.add_mutually_exclusive_group()
    src.add_argument("--bag", default=None, metavar="PATH",
                     help="bag whose recorded exchanges the rig plays (default: the newest "
                          "under ./bags)")
    src.add_argument("--orbit", action="store_true",
                     help="play a synthetic whirl orbit at the configuration's speed instead")
    parser.add_argument("--rate", default=None, metavar="HZ[,HZ...]",
                        help="rig rate(s), Hz (default 1000); or --period")
    parser.add_argument("--period", default=None, metavar="S[,S...]",
                        help="rig period(s), s, instead of --rate")
    parser.add_argument("--depth", default="0", metavar="D[,D...]",
                        help="pipelining depth(s): requests outstanding, 0 (lockstep, "
                             "default) .. 8; one per rate, or one for all")
    parser.add_argument("--duration", type=float, default=10.0, metavar="S",
                        help="real time per (rate, depth), s (default 10)")
    parser.add_argument("--service", default=None, metavar="NAME",
                        help="play against this running service instead of a node of the "
                             "rig's own")
    parser.add_argument("--node", default=None, metavar="FQN",
                        help="with --service: the serving node's fully qualified name, for "
                             "its /diagnostics (its rig mode must be on)")
    parser.add_argument("--model", choices=("dry", "lubricated"), default=None,
                        help="the rig's own node's model (default: the bag's, else "
                             "simulation.model)")
    add_config(parser, "configuration of the rig's own node with --orbit")
    parser.add_argument("--fifo", type=int, default=0, metavar="PRIO",
                        help="the rig's own node under SCHED_FIFO at this priority (needs "
                             "CAP_SYS_NICE or RLIMIT_RTPRIO; default 0 = off)")
    parser.add_argument("--node-cpus", default="", metavar="LIST",
                        help="CPU affinity of the rig's own node, e.g. 1 or 0,1")
    parser.add_argument("--client-fifo", type=int, default=0, metavar="PRIO",
                        help="the rig client itself under SCHED_FIFO at this priority (same "
                             "privileges; default 0 = off)")
    parser.add_argument("--client-cpus", default="", metavar="LIST",
                        help="CPU affinity of the rig client itself, e.g. 0 (with --node-cpus 1: "
                             "one CPU each)")
    parser.add_argument("--out", default="out/rig", metavar="DIR",
                        help="where report.json, report.md and latency.png go (default out/rig)")


def points_of(args: argparse.Namespace):
    """The (period, depth, duration) sessions of the options, validated."""
    from tribosim.rig.session import RigPoint, check_depth, check_period, check_rate

    if args.rate is not None and args.period is not None:
        raise ValueError("--rate and --period: give one of them")
    if args.period is not None:
        periods = [check_period(p) for p in _list(args.period, float, "--period")]
    else:
        periods = [check_rate(r) for r in _list(args.rate or "1000", float, "--rate")]
    depths = [check_depth(d) for d in _list(args.depth, int, "--depth")]
    if not periods:
        raise ValueError("--rate: expected at least one rate")
    if len(depths) == 1:
        depths *= len(periods)
    elif len(periods) == 1:
        periods *= len(depths)
    if len(depths) != len(periods):
        raise ValueError(f"--depth = {args.depth!r}: expected one depth, or one per rate "
                         f"({len(periods)})")
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise ValueError(f"--duration = {args.duration!r}: expected a finite time > 0 s")
    return [RigPoint(p, d, float(args.duration)) for p, d in zip(periods, depths)]


def run(args: argparse.Namespace) -> int:
    import yaml

    from tribosim.config import load_config
    from tribosim.rig import report
    from tribosim.rig.session import newest_bag, orbit, summarise, trajectory_from_bag

    points = points_of(args)
    if args.node and not args.service:
        raise ValueError("--node: only with --service (the rig's own node is known)")
    if args.service and (args.fifo or args.node_cpus):
        raise ValueError("--fifo, --node-cpus: only for the rig's own node (set realtime.* "
                         "on a running node yourself)")
    rt = {"fifo_priority": int(args.fifo), "cpus": str(args.node_cpus)}
    RealtimeOptions.from_mapping(rt)                     # names a bad value now
    if args.orbit:
        cfg = load_config(args.config)
        sim = cfg.simulation
        traj = orbit(sim.speed, sim.time_step * sim.exchange_every, 4000)
        config_file = cfg.path
        model = args.model or sim.model
    else:
        bag = Path(args.bag) if args.bag else newest_bag()
        traj = trajectory_from_bag(bag)
        config_file = None                   # the bag's own
        model = args.model or (yaml.safe_load(traj.config_text or "{}") or {}).get(
            "simulation", {}).get("model", "lubricated")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"rig: playing {traj.source}; model {model}; results in {out}", flush=True)
    load0 = " ".join(f"{x:.2f}" for x in os.getloadavg())
    from tribosim.rig.ros.client import run_sessions

    client_rt = RealtimeOptions.from_mapping({"fifo_priority": int(args.client_fifo),
                                              "cpus": str(args.client_cpus)})
    node_params = {f"realtime.{k}": v for k, v in rt.items()}
    records = run_sessions(points, traj, out, model, config_file=config_file,
                           client_realtime=client_rt, service=args.service,
                           node_name=args.node,
                           node_parameters=None if args.service else [node_params] * len(points))
    load1 = " ".join(f"{x:.2f}" for x in os.getloadavg())
    load = f"{load0} / {load1}"
    summaries = [summarise(r, traj) for r in records]
    text = report.table(summaries, load)
    print(text, flush=True)
    (out / "report.md").write_text(text + "\n")
    report.write_json(out / "report.json", summaries, {"load_average": load,
                                                       "source": traj.source, "model": model})
    report.histogram(out / "latency.png", records, summaries)
    report.write_timings(out / "timings.npz", records)
    print(f"rig: wrote {out / 'report.md'}, {out / 'report.json'}, {out / 'latency.png'}, "
          f"{out / 'timings.npz'}")
    return 0
