"""``tribosim bag``: inspect, export, plot, replay and verify MCAP recordings.

- ``info BAG``: topics, types, counts, rates, duration, simulated time span, the run's
  configuration, and whether the file is complete (an interrupted recording is
  reported INCOMPLETE and still listed up to its last complete chunk).
- ``export BAG --topic T [--fields F ...] --csv FILE``: one row per message (per call
  for a service event topic), arrays expanded, units in the column headers.
- ``plot BAG --topic T --field F [--field F ...] [--out FILE.png]``: time series.
- ``replay BAG [--rate R] [--topics T ...]``: republish onto ROS 2 with /clock.
- ``verify BAG [--service NAME]``: re-send the recorded bearing requests to a live
  service and compare; states how many of the exchanges the run made it compared.

Exit status: 0 = done (verify: PASS); 1 = verify FAIL (a response out of tolerance, or
nothing compared); 2 = bad input (unknown topic or field, missing file, no service);
3 = the bag is INCOMPLETE: it cannot be read to its end (cut short, corrupt, or not
closed by its recorder). Every action still reports or writes what could be read, and
says INCOMPLETE with the byte offset where reading stopped (on stderr; ``info`` in its
State line). A verify of an incomplete bag is never a PASS.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import sys
from pathlib import Path

# Function-level imports: the bag tools (mcap, numpy, matplotlib, rclpy; also through
# the recorder's names, tribosim.ros.recorder_node, which imports the bag writer) are
# imported by the actions that use them (``tribosim --help`` imports every command
# module: tribosim.commands).


#: Exit status of an action on a bag that cannot be read to its end (module notes).
EXIT_INCOMPLETE = 3
#: What every action's --help says about it.
INCOMPLETE_EPILOG = ("exit status 3: the bag is INCOMPLETE (cut short, corrupt, or not closed "
                     "by its recorder); what could be read is still used, and a line on "
                     "stderr names the byte offset where reading stopped")


def configure(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="bag_command", metavar="ACTION")
    sub.required = True

    def add(name: str, help_text: str, epilog: str = INCOMPLETE_EPILOG):
        return sub.add_parser(name, help=help_text, description=help_text, epilog=epilog)

    p = add("info", "what a bag holds and whether it is complete")
    p.add_argument("bag", help="bag directory or .mcap file")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--no-config", action="store_true", help="do not print the stored configuration")
    p.set_defaults(_bag=_info)

    p = add("export", "decoded messages of a topic as CSV rows")
    p.add_argument("bag")
    p.add_argument("--topic", required=True)
    p.add_argument("--fields", nargs="+", metavar="F",
                   help="columns to keep: names, field prefixes (y -> y[0], y[1]) or globs")
    p.add_argument("--csv", required=True, metavar="FILE")
    p.add_argument("--events", action="store_true",
                   help="service event topic: one row per event instead of per call")
    p.set_defaults(_bag=_export)

    p = add("plot", "time-series PNG of fields of a topic")
    p.add_argument("bag")
    p.add_argument("--topic", required=True)
    p.add_argument("--field", action="append", required=True, metavar="F",
                   help="field to plot, one subplot each (repeatable; y selects y[0], y[1])")
    p.add_argument("--out", metavar="FILE.png", help="output file (default: <topic>.png)")
    p.add_argument("--time", choices=["sim", "log"], default="sim",
                   help="x axis: simulated time (default) or receive time")
    p.add_argument("--si", action="store_true", help="plot in SI units (default: um, rpm, mm/s)")
    p.set_defaults(_bag=_plot)

    p = add("replay", "republish a recording onto ROS 2 with /clock")
    p.add_argument("bag")
    p.add_argument("--rate", type=float, default=1.0,
                   help="speed factor on the recorded receive times (<= 0: as fast as possible)")
    p.add_argument("--topics", nargs="+", metavar="T", help="topics to replay (default: all)")
    p.add_argument("--wait-subscribers", type=int, default=0, metavar="N",
                   help="before starting, wait until every topic has N subscribers")
    p.add_argument("--wait-timeout", type=float, default=30.0, help="bound of that wait, s (30)")
    p.add_argument("--no-clock", action="store_true", help="do not publish /clock")
    p.set_defaults(_bag=_replay)

    p = add("verify", "compare a live bearing service with the recorded responses",
          "exit status: 0 PASS (every exchange the run made compared, within tolerance), "
          "1 FAIL (a field out of tolerance, or nothing compared), 2 bad input, "
          "3 INCOMPLETE (the bag cannot be read to its end, or fewer exchanges are "
          "recorded than the run made): never a PASS")
    p.add_argument("bag")
    p.add_argument("--service", help="live service (default: the recorded one)")
    p.add_argument("--event-topic", help="recorded service event topic (default: found in the bag)")
    p.add_argument("--rtol", type=float, default=1e-9, help="relative tolerance (1e-9)")
    p.add_argument("--atol", type=float, default=0.0,
                   help="absolute tolerance, in each field's unit (0)")
    p.add_argument("--ignore", nargs="+", default=[], metavar="F",
                   help="response fields not compared, e.g. forces.film_iterations")
    p.add_argument("--max-requests", type=int, help="compare only the first N requests")
    p.add_argument("--timeout", type=float, default=30.0, help="wait for the service, s (30)")
    p.add_argument("--json", metavar="FILE", help="also write the result as JSON")
    p.set_defaults(_bag=_verify)


def run(args) -> int:
    from tribosim.bag.reader import BagReadError
    try:
        return int(args._bag(args) or 0)
    except BagReadError as exc:
        print(f"tribosim bag {args.bag_command}: error: {exc}", file=sys.stderr)
        return 2


# -- info -------------------------------------------------------------------------------
def _utc(ns: int | None) -> str:
    if ns is None:
        return "-"
    return _dt.datetime.fromtimestamp(ns * 1e-9, tz=_dt.timezone.utc).strftime("%Y-%m-%d %H:%M:%S.%f UTC")


def info_dict(summary) -> dict:
    """The facts ``bag info`` prints, as a JSON-able dict."""
    st = summary.status
    from tribosim.ros.recorder_node import CONFIG_ATTACHMENT, RUN_METADATA

    config = summary.attachment_text(CONFIG_ATTACHMENT)
    return {
        "path": str(summary.bag_dir or summary.mcap_path),
        "mcap_file": str(summary.mcap_path),
        "complete": summary.complete,
        "file_complete": st.complete,
        "metadata_yaml": summary.metadata_yaml is not None,
        "reason": st.reason,
        "damage": summary.damage,
        "bytes_valid": st.bytes_valid,
        "file_size": st.file_size,
        "chunks": st.chunks,
        "metadata_mismatches": summary.metadata_mismatches(),
        "message_count": summary.message_count,
        "start_time_ns": summary.start_time,
        "duration_ns": summary.duration,
        "sim_time_start": summary.sim_time_start,
        "sim_time_end": summary.sim_time_end,
        "topics": [{
            "name": t.topic, "type": t.type_name, "count": t.count,
            "rate_hz": t.rate, "first_log_time_ns": t.first_log_time,
            "last_log_time_ns": t.last_log_time,
            "first_sim_time": t.first_sim_time, "last_sim_time": t.last_sim_time,
            "type_hash": t.channel.type_hash,
        } for t in summary.topics.values()],
        "config": config,
        "run": summary.metadata.get(RUN_METADATA),
        "outcome": summary.outcome,
        "attachments": [a.name for a in summary.attachments],
    }


def _info(args) -> int:
    from tribosim.bag import Bag

    s = Bag(args.bag).summary()
    d = info_dict(s)
    done = 0 if s.complete else EXIT_INCOMPLETE
    if args.json:
        print(json.dumps(d, indent=2))
        return done
    size = d["file_size"]
    print(f"Bag:        {d['path']}  ({s.mcap_path.name}, {size / 1024:.1f} KiB)")
    if s.complete:
        state = "COMPLETE (closed by its writer"
        state += "; metadata.yaml matches the file)" if s.metadata_yaml is not None and \
            not d["metadata_mismatches"] else ")"
    else:
        state = f"INCOMPLETE: {s.damage}"
        if not s.status.complete:
            state += f" ({s.status.bytes_lost} bytes after the last complete record dropped)"
    print(f"State:      {state}")
    out = s.outcome
    if out is not None:
        print(f"Run:        {'ABORTED: ' if s.aborted else ''}{out.get('text', '')}")
    else:
        print("Run:        outcome not recorded (no tribosim.outcome record)")
    for m in d["metadata_mismatches"]:
        print(f"  metadata.yaml mismatch: {m}")
    print(f"Recorded:   {_utc(s.start_time)}, {s.duration * 1e-9:.3f} s of receive time")
    if s.sim_time_start is not None:
        src = "/clock" if "/clock" in s.topics and s.topics["/clock"].first_sim_time is not None \
            else "message stamps"
        print(f"Simulated:  {s.sim_time_start:.9g} .. {s.sim_time_end:.9g} s "
              f"({(s.sim_time_end - s.sim_time_start) * 1e3:.6g} ms, from {src})")
    run = d["run"] or {}
    if "exchange_every" in run:
        k = int(run["exchange_every"])
        print(f"Exchange:   every {k} step{'s' if k != 1 else ''} with the bearing "
              f"(communication step K = {k}; {'lockstep' if k == 1 else 'tangent-extrapolated in between'})")
    print(f"Messages:   {s.message_count}")
    print("Topics:")
    wn = max([len(t.topic) for t in s.topics.values()] + [5])
    wt = max([len(t.type_name) for t in s.topics.values()] + [4])
    for t in s.topics.values():
        rate = f"{t.rate:10.1f} msg/s" if t.rate is not None else " " * 16
        sim = ""
        if t.first_sim_time is not None and t.last_sim_time is not None:
            span = t.last_sim_time - t.first_sim_time
            sim = f"  sim {t.first_sim_time:.9g}..{t.last_sim_time:.9g} s"
            if t.count > 1 and span > 0:
                sim += f" ({(t.count - 1) / span:.6g} msg per simulated s)"
        print(f"  {t.topic:<{wn}}  {t.type_name:<{wt}}  {t.count:>8}  {rate}{sim}")
    run_meta = d["run"] or {}
    if run_meta:
        print("Run:        " + ", ".join(f"{k}={v}" for k, v in run_meta.items()
                                          if k not in ("topics",)))
    if d["config"] is None:
        print("Configuration: none stored in the bag")
    elif not args.no_config:
        print("Configuration (attachment config.yaml):")
        for line in d["config"].rstrip("\n").splitlines():
            print(f"  {line}")
    return done


# -- export / plot ----------------------------------------------------------------------
def warn_if_aborted(bag_path, command: str) -> bool:
    """Print a warning (stderr) when the bag states that its run was aborted; True if so."""
    return bag_warnings(bag_path, command)[0]


def bag_warnings(bag_path, command: str) -> tuple[bool, bool]:
    """Warn (stderr) when the bag states that its run was aborted, and when it cannot be
    read to its end (INCOMPLETE, with the byte offset where reading stopped).

    Returns (aborted, incomplete).
    """
    from tribosim.bag import Bag

    s = Bag(bag_path).summary()
    if s.aborted:
        print(f"tribosim bag {command}: warning: the recorded run did not complete: "
              f"{s.outcome.get('text', '')}", file=sys.stderr)
    if not s.complete:
        print(f"tribosim bag {command}: INCOMPLETE: {s.damage}; only what precedes it is "
              f"used (exit status {EXIT_INCOMPLETE})", file=sys.stderr)
    return s.aborted, not s.complete


def _export(args) -> int:
    from tribosim.bag import Bag
    from tribosim.bag.table import topic_table

    _, incomplete = bag_warnings(args.bag, "export")
    bag = Bag(args.bag)
    table = topic_table(bag, args.topic, events=args.events)
    n = table.to_csv(args.csv, args.fields)
    note = "  (bag INCOMPLETE: rows up to its last complete chunk)" if incomplete else ""
    print(f"wrote {n} rows of {args.topic} to {args.csv}{note}")
    return EXIT_INCOMPLETE if incomplete else 0


def _plot(args) -> int:
    from tribosim.bag import Bag
    from tribosim.bag.table import LOG_TIME, SIM_TIME, topic_table

    _, incomplete = bag_warnings(args.bag, "plot")
    table = topic_table(Bag(args.bag), args.topic)
    out = args.out or (args.topic.strip("/").replace("/", "_") + ".png")
    if args.time == "sim" and all(r.get(SIM_TIME) is None for r in table.rows):
        raise ValueError(f"--time sim: {args.topic} carries no simulated time; use --time log")
    cols = table.plot(args.field, out, time=SIM_TIME if args.time == "sim" else LOG_TIME, si=args.si,
                      title=f"{args.topic}  ({Path(args.bag).name})")
    print(f"wrote {out}: {len(cols)} series of {len(table)} messages"
          + ("  (bag INCOMPLETE: messages up to its last complete chunk)" if incomplete else ""))
    return EXIT_INCOMPLETE if incomplete else 0


# -- replay / verify --------------------------------------------------------------------
def _replay(args) -> int:
    from tribosim.bag.replay import replay

    _, incomplete = bag_warnings(args.bag, "replay")
    try:
        replay(args.bag, rate=args.rate, topics=args.topics, wait_subscribers=args.wait_subscribers,
               wait_timeout=args.wait_timeout, clock=not args.no_clock)
    except KeyboardInterrupt:
        return 130
    return EXIT_INCOMPLETE if incomplete else 0


def _verify(args) -> int:
    from tribosim.bag.verify import FAIL, INCOMPLETE, verify

    if args.max_requests is not None and args.max_requests < 1:
        raise ValueError(f"--max-requests = {args.max_requests!r}: expected >= 1")
    warn_if_aborted(args.bag, "verify")
    result = verify(args.bag, service=args.service, event_topic=args.event_topic, rtol=args.rtol,
                    atol=args.atol, ignore=args.ignore, timeout=args.timeout,
                    max_requests=args.max_requests)
    print(result.to_text())
    if args.json:
        with open(args.json, "w") as fh:
            fh.write(result.to_json())
    return {FAIL: 1, INCOMPLETE: EXIT_INCOMPLETE}.get(result.verdict, 0)
