"""The rig bench's figures as text, JSON and a latency histogram (PNG)."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np


def _shown(x, text) -> str:
    """``text(x)``, or "-" for a figure that is missing (None) or not measured (NaN)."""
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else text(x)


def _ms(x) -> str:
    return _shown(x, lambda v: f"{v * 1e3:.3f}")


def _us(x) -> str:
    return _shown(x, lambda v: f"{v * 1e6:.0f}")


def _pct(x) -> str:
    return _shown(x, lambda v: f"{100 * v:.3g} %")


def node_service_time(timing: dict) -> tuple[float, float, float]:
    """(median, p99, max) of the node's own service latency from its diagnostics, s."""
    def f(key):
        try:
            return float(timing[key])
        except (KeyError, TypeError, ValueError):
            return math.nan
    return f("latency median (s)"), f("latency p99 (s)"), f("latency max (s)")


def table(summaries: Sequence[dict], load: str = "") -> str:
    """A markdown table, one row per session, and the client's share underneath."""
    head = ("| rate | d | slots | round trip p50 / p99 / p99.9 / max, ms | late (> max(d,1) T) "
            "| held back | node service p50 / p99 / max, ms | node CPU / request, us "
            "| client in send + take, us | client CPU / request, us "
            "| deviation vs lockstep (max, rms) | vs bag (max, rms) | real-time options |")
    rows = [head, "|" + "---|" * (head.count("|") - 1)]
    for s in summaries:
        p, rt = s["point"], s["round_trip_s"]
        node = node_service_time(s.get("node_timing") or {})
        dev, bag = s["deviation_vs_lockstep"], s.get("deviation_vs_bag")
        client = (s["client_send_s"]["mean"] or 0.0) + (s["client_take_s"]["mean"] or 0.0)
        rows.append(
            f"| {p['rate_hz']:g} Hz | {p['depth']} | {s['slots']} | {_ms(rt['p50'])} / "
            f"{_ms(rt['p99'])} / {_ms(rt['p99.9'])} / {_ms(rt['max'])} | "
            f"{s['late']} ({_pct(s['late_fraction'])}) | {s['held_back']} | "
            f"{_ms(node[0])} / {_ms(node[1])} / {_ms(node[2])} | "
            f"{_us(s.get('node_cpu_per_request_s'))} | {_us(client)} | "
            f"{_us(s['client_cpu_per_request_s'])} | {_pct(dev['max_rel'])}, {_pct(dev['rms_rel'])} | "
            + (f"{_pct(bag['max_rel'])}, {_pct(bag['rms_rel'])} |" if bag else "- |")
            + f" {'; '.join(s.get('messages') or []) or 'none'} |")
    if load:
        rows.append(f"\nload average (1, 5, 15 min) before / after: {load}")
    return "\n".join(rows)


def write_json(path: Path, summaries: Sequence[dict], extra: dict[str, Any]) -> None:
    def clean(x):
        if isinstance(x, float) and not math.isfinite(x):
            return None
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        return x
    path.write_text(json.dumps(clean({**extra, "sessions": list(summaries)}), indent=2) + "\n")


def write_timings(path: Path, records) -> None:
    """Every session's per-slot times (s from its start) and costs, ``.npz``: ``sent_k``,
    ``answered_k``, ``send_cost_k``, ``take_cost_k`` and ``period_k``, ``depth_k`` for
    session k (NaN: held back, or no answer)."""
    arrays = {}
    for k, r in enumerate(records):
        arrays.update({f"sent_{k}": r.sent, f"answered_{k}": r.answered,
                       f"send_cost_{k}": r.send_cost, f"take_cost_{k}": r.take_cost,
                       f"period_{k}": np.float64(r.point.period),
                       f"depth_{k}": np.int64(r.point.depth)})
    np.savez_compressed(path, **arrays)


def histogram(path: Path, records, summaries: Sequence[dict]) -> None:
    """Round-trip histograms of every session (log round trip, log count), each with its
    deadline."""
    import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    every = [((r.answered - r.sent) * 1e3) for r in records]
    every = np.concatenate([x[np.isfinite(x) & (x > 0)] for x in every] or [np.ones(1)])
    lo = max(float(every.min()) * 0.9, 1e-3) if every.size else 1e-2
    hi = max(float(every.max()), max(1e3 * s["point"]["deadline_s"] for s in summaries)) * 1.1
    bins = np.logspace(np.log10(lo), np.log10(hi), 120)     # one set for every session
    for rec, s in zip(records, summaries):
        rtt = (rec.answered - rec.sent) * 1e3
        rtt = rtt[np.isfinite(rtt)]
        if not rtt.size:
            continue
        line = ax.hist(rtt, bins=bins, histtype="step", log=True,
                       label=f"{s['point']['rate_hz']:g} Hz, d = {s['point']['depth']} "
                             f"(p50 {_ms(s['round_trip_s']['p50'])} ms, "
                             f"late {_pct(s['late_fraction'])})")[2][0]
        ax.axvline(1e3 * s["point"]["deadline_s"], color=line.get_edgecolor(), ls="--", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("round trip, ms (dashed: the deadline max(d, 1) T)")
    ax.set_ylabel("answers")
    ax.set_title("rig round trip against the bearing service")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
