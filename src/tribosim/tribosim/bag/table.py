"""A topic of a bag as a table: one row per message (or per service call), named
columns with units; CSV export and time-series plots.

Every table starts with ``log_time (ns)`` (receive time, ns since the Unix epoch) and
``sim_time (s)`` (the simulated time the message carries, empty if none), then the
flattened fields (:mod:`.flatten`). A service event topic (``.../_service_event``)
gives one row per call -- request and response side by side, columns
``request.*`` and ``response.*`` -- unless ``events=True`` asks for one row per event.
"""
from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from typing import Any, Iterable

import numpy as np

from .flatten import DISPLAY_UNITS, flatten, header, matches
from .reader import Bag, sim_time_of
from .service_events import service_exchanges

LOG_TIME, SIM_TIME = "log_time", "sim_time"


@dataclass
class BagTable:
    """Rows of one topic.

    Attributes
    ----------
    topic : str
    columns : list of str
        Column names in order (without units).
    units : dict
        Column name -> unit ("" when none).
    rows : list of dict
        Column name -> value; a column missing from a row is empty in the CSV.
    labels : dict
        Column name -> legend label of a plot (per-bearing columns name the bearing:
        ``y, bearing 0 (motor side)``); the column name when absent.
    """

    topic: str
    columns: list[str]
    units: dict[str, str]
    rows: list[dict[str, Any]] = field(default_factory=list)
    labels: dict[str, str] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.rows)

    def column(self, name: str) -> np.ndarray:
        """Values of one column (NaN where a row lacks it), as float if possible."""
        if name not in self.units:
            raise ValueError(f"column {name!r}: not in the table of {self.topic}; "
                             f"columns are {self.columns[:12]}{'...' if len(self.columns) > 12 else ''}")
        values = [r.get(name, math.nan) for r in self.rows]
        try:
            return np.array([math.nan if v is None else v for v in values], dtype=float)
        except (TypeError, ValueError):
            return np.array(values, dtype=object)

    def select(self, patterns: Iterable[str] | None) -> list[str]:
        """Columns matched by ``patterns`` (all when None), time columns first.

        Raises
        ------
        ValueError
            If a pattern selects nothing.
        """
        if not patterns:
            return list(self.columns)
        patterns = list(patterns)
        for p in patterns:
            if not any(matches(c, [p]) for c in self.columns):
                raise ValueError(f"--fields {p!r}: matches no column of {self.topic}; columns "
                                 f"include {self.columns[:16]}")
        return [LOG_TIME, SIM_TIME] + [c for c in self.columns
                                       if c not in (LOG_TIME, SIM_TIME) and matches(c, patterns)]

    def to_csv(self, path: str | os.PathLike, fields: Iterable[str] | None = None) -> int:
        """Write the table (or the selected columns) as CSV; floats at full precision
        (``repr``, so they read back bit-identical). Returns the row count."""
        cols = self.select(fields)
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow([header(c, self.units.get(c, "")) for c in cols])
            for r in self.rows:
                w.writerow(["" if r.get(c) is None else _fmt(r.get(c)) for c in cols])
        return len(self.rows)

    def plot(self, fields: list[str], path: str | os.PathLike, time: str = SIM_TIME,
             si: bool = False, title: str | None = None) -> list[str]:
        """Time-series PNG: one subplot per entry of ``fields`` (each may select several
        columns, e.g. ``y`` -> ``y[0]``, ``y[1]``, whose legend names the bearing: ``y,
        bearing 0 (motor side)``). Metres, rad/s and m/s are shown in um, rpm and mm/s
        unless ``si``. Returns the columns plotted."""
        import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        if not fields:
            raise ValueError("--field: give at least one field to plot")
        groups = []
        for f in fields:
            cols = [c for c in self.columns if c not in (LOG_TIME, SIM_TIME) and matches(c, [f])]
            if not cols:
                raise ValueError(f"--field {f!r}: matches no column of {self.topic}; columns "
                                 f"include {self.columns[:16]}")
            groups.append((f, cols))
        x = self.column(time)
        if time == LOG_TIME:
            x = (x - np.nanmin(x)) * 1e-9
            xlabel = "receive time from first message (s)"
        else:
            xlabel = "simulated time (s)"
        fig, axes = plt.subplots(len(groups), 1, sharex=True, squeeze=False,
                                 figsize=(8.0, 2.4 * len(groups) + 0.8))
        plotted = []
        for ax, (f, cols) in zip(axes[:, 0], groups):
            unit = self.units.get(cols[0], "")
            label_unit, factor = (unit, 1.0) if si else DISPLAY_UNITS.get(unit, (unit, 1.0))
            for c in cols:
                y = self.column(c)
                if y.dtype == object:
                    raise ValueError(f"--field {c!r}: not numeric")
                ax.plot(x, y * factor, lw=0.9, label=self.labels.get(c, c))
                plotted.append(c)
            ax.set_ylabel(header(f, label_unit))
            ax.grid(True, alpha=0.3)
            if len(cols) > 1:
                ax.legend(fontsize=7, ncol=min(4, len(cols)))
        axes[-1, 0].set_xlabel(xlabel)
        fig.suptitle(title or self.topic)
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        plt.close(fig)
        return plotted


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return repr(v)
    return str(v)


def is_service_event_topic(bag: Bag, topic: str) -> bool:
    ch = next((c for c in bag.channels.values() if c.topic == topic), None)
    return ch is not None and ch.type_name.endswith("_Event") and "/srv/" in ch.type_name


def topic_table(bag: Bag, topic: str, events: bool = False) -> BagTable:
    """The table of one topic of ``bag`` (see the module docstring).

    Raises
    ------
    ValueError
        If the bag has no such topic.
    """
    bag.read_all_records()
    topics = sorted({c.topic for c in bag.channels.values()})
    if topic not in topics:
        raise ValueError(f"--topic {topic!r}: not in the bag; topics are {topics}")
    units: dict[str, str] = {LOG_TIME: "ns", SIM_TIME: "s"}
    columns: dict[str, None] = {LOG_TIME: None, SIM_TIME: None}
    labels: dict[str, str] = {}
    rows = []
    if is_service_event_topic(bag, topic) and not events:
        units.update({"sequence_number": "", "response_log_time": "ns"})
        columns.update({"sequence_number": None, "response_log_time": None})
        for ex in service_exchanges(bag, topic):
            row = {LOG_TIME: ex.request_log_time, "sequence_number": ex.sequence_number,
                   "response_log_time": ex.response_log_time}
            row[SIM_TIME] = sim_time_of(ex.request)
            u: dict[str, str] = {}
            row.update(flatten(ex.request, "request.", u, labels))
            if ex.response is not None:
                row.update(flatten(ex.response, "response.", u, labels))
            for c in u:
                columns.setdefault(c, None)
            units.update(u)
            rows.append(row)
    else:
        for m in bag.messages([topic]):
            u = {}
            row = {LOG_TIME: m.log_time, SIM_TIME: m.sim_time}
            row.update(flatten(m.message, "", u, labels))
            for c in u:
                columns.setdefault(c, None)
            units.update(u)
            rows.append(row)
    return BagTable(topic, list(columns), units, rows, labels)
