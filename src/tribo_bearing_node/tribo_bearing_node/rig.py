"""Rig mode of the bearing service: timing statistics against a real-time period.

In rig mode a test rig (or its bridge) sends ``ComputeBearingForces`` requests at its own
rate in real time, one every ``period`` seconds, and needs each answer before it sends
the next. The node measures, per request,

- the service latency ``L = t_done - t_received`` (s): from entering the request
  callback to returning the response -- the part of the round trip the node owns
  (the transport adds about 0.2 ms between processes on one machine; a rig measures
  its own round trip);
- the arrival interval ``t_received[n] - t_received[n-1]`` (s): the rate the rig
  really sends at.

A **deadline miss** is a request with ``L > period``: its answer was not ready when the
rig's next request was due. A **late arrival** is an interval above
``late_factor * period`` (the rig, or the transport, fell behind; not the node's fault,
reported separately). Latency percentiles (median, p99) are exact over the last
``window`` requests; count, mean, maximum and the miss counters cover the whole session.

The diagnostics content (:meth:`RigMonitor.report` -> :class:`RigReport`) maps onto a
``diagnostic_msgs/msg/DiagnosticStatus`` (level, name, message, hardware_id, values)
that the node publishes on :data:`DIAGNOSTICS_TOPIC` every ``diagnostics_period`` s and
logs at shutdown. Nothing here imports ROS; all times in seconds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from tribo_common.validation import format_validation_error

#: Where the node publishes its rig diagnostics (diagnostic_msgs/msg/DiagnosticArray).
DIAGNOSTICS_TOPIC = "/diagnostics"
#: DiagnosticStatus levels (diagnostic_msgs/msg/DiagnosticStatus OK, WARN, ERROR).
OK, WARN, ERROR = 0, 1, 2
STATUS_NAME = "bearing_service: rig timing"


class RigParameters(BaseModel):
    """Rig mode settings (ROS parameters ``rig.*`` of the bearing service).

    Attributes
    ----------
    period : float
        The rig's request period, s: the deadline of every answer.
    diagnostics_period : float
        Interval between diagnostics publications, s.
    window : int
        Requests over which median and p99 are computed.
    late_factor : float
        An arrival interval above ``late_factor * period`` counts as a late arrival, 1.
    warn_miss_fraction, error_miss_fraction : float
        Deadline-miss fractions above which the status is WARN, ERROR, 1.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    period: float = Field(1.0e-3, gt=0.0, le=10.0, allow_inf_nan=False)
    diagnostics_period: float = Field(1.0, gt=0.0, allow_inf_nan=False)
    window: int = Field(100_000, ge=10)
    late_factor: float = Field(1.5, gt=1.0, allow_inf_nan=False)
    warn_miss_fraction: float = Field(0.0, ge=0.0, le=1.0, allow_inf_nan=False)
    error_miss_fraction: float = Field(0.01, ge=0.0, le=1.0, allow_inf_nan=False)

    @classmethod
    def from_mapping(cls, values: dict[str, Any], section: str = "rig") -> RigParameters:
        """Validate ``{name: value}`` (e.g. the node's ``rig.*`` parameters without the
        prefix); errors read ``rig.period = -1: ...``."""
        try:
            return cls.model_validate(dict(values))
        except ValidationError as exc:
            raise ValueError(format_validation_error(exc, section)) from None


class LatencyStatistics:
    """Latency samples: exact percentiles over a sliding window, totals over all.

    >>> s = LatencyStatistics(window=100)
    >>> for k in range(1, 101):
    ...     s.add(k * 1e-3)
    >>> round(s.median, 6), round(s.p99, 6), s.max, s.count
    (0.0505, 0.09901, 0.1, 100)
    """

    def __init__(self, window: int = 100_000):
        if window < 1:
            raise ValueError(f"window = {window!r}: expected >= 1")
        self._buf = np.empty(window, dtype=np.float64)
        self._n = 0           # samples ever added
        self._sum = 0.0
        self._max = -math.inf

    def add(self, latency: float) -> None:
        """Add one latency, s."""
        self._buf[self._n % self._buf.size] = latency
        self._n += 1
        self._sum += latency
        if latency > self._max:
            self._max = latency

    def _window(self) -> np.ndarray:
        return self._buf[: min(self._n, self._buf.size)]

    @property
    def count(self) -> int:
        return self._n

    @property
    def mean(self) -> float:
        """Mean over all samples, s (NaN when empty)."""
        return self._sum / self._n if self._n else math.nan

    @property
    def max(self) -> float:
        """Maximum over all samples, s (NaN when empty)."""
        return self._max if self._n else math.nan

    def percentile(self, q: float) -> float:
        """q-th percentile (0..100) over the window, linear interpolation, s."""
        return self.percentiles((q,))[0]

    def percentiles(self, qs) -> list[float]:
        """Several percentiles over the window in one pass (one partition of the window:
        the diagnostics run in the node's executor between requests, where each
        partition of 100,000 samples delays the next answer), s."""
        w = self._window()
        return [float(v) for v in np.percentile(w, list(qs))] if w.size else [math.nan] * len(qs)

    @property
    def median(self) -> float:
        return self.percentile(50.0)

    @property
    def p99(self) -> float:
        return self.percentile(99.0)


@dataclass(frozen=True)
class RigReport:
    """Timing of a rig session so far (the diagnostics content).

    Attributes
    ----------
    period : float
        s.
    requests : int
    latency_median, latency_p99 : float
        Over the last ``window`` requests, s.
    latency_mean, latency_max : float
        Over all requests, s.
    deadline_misses : int
        Requests whose latency exceeded the period.
    miss_fraction : float
        deadline_misses / requests, 1.
    max_consecutive_misses : int
    worst_overrun : float
        Largest ``latency - period`` of a miss, s (0 when none).
    late_arrivals : int
        Arrival intervals above ``late_factor * period``.
    mean_interval : float
        Mean arrival interval, s (NaN below two requests).
    level : int
        OK, WARN or ERROR.
    message : str
    """

    period: float
    requests: int
    latency_median: float
    latency_p99: float
    latency_mean: float
    latency_max: float
    deadline_misses: int
    miss_fraction: float
    max_consecutive_misses: int
    worst_overrun: float
    late_arrivals: int
    mean_interval: float
    level: int
    message: str

    def key_values(self) -> list[tuple[str, str]]:
        """``DiagnosticStatus.values`` as (key, value) strings; units in the keys."""
        def s(x: float) -> str:
            return "nan" if math.isnan(x) else f"{x:.6e}"
        return [
            ("period (s)", s(self.period)),
            ("requests", str(self.requests)),
            ("latency median (s)", s(self.latency_median)),
            ("latency p99 (s)", s(self.latency_p99)),
            ("latency mean (s)", s(self.latency_mean)),
            ("latency max (s)", s(self.latency_max)),
            ("deadline misses", str(self.deadline_misses)),
            ("deadline miss fraction", s(self.miss_fraction)),
            ("max consecutive misses", str(self.max_consecutive_misses)),
            ("worst overrun (s)", s(self.worst_overrun)),
            ("late arrivals", str(self.late_arrivals)),
            ("mean arrival interval (s)", s(self.mean_interval)),
        ]

    def summary_line(self) -> str:
        """One line for the shutdown log (latencies in ms)."""
        def ms(x: float) -> str:
            return "nan" if math.isnan(x) else f"{x * 1e3:.3f}"
        return (f"rig timing: {self.requests} requests, latency median {ms(self.latency_median)} ms, "
                f"p99 {ms(self.latency_p99)} ms, max {ms(self.latency_max)} ms; "
                f"{self.deadline_misses} deadline misses against {ms(self.period)} ms "
                f"({100 * self.miss_fraction:.3g} %, worst overrun {ms(self.worst_overrun)} ms, "
                f"{self.max_consecutive_misses} in a row); {self.late_arrivals} late arrivals")


class RigMonitor:
    """Per-request timing of the bearing service in rig mode.

    Call :meth:`record` once per request with the monotonic times (s) of entering
    and leaving the request callback; :meth:`report` gives the diagnostics content.

    >>> m = RigMonitor(RigParameters(period=1e-3))
    >>> for n, latency in enumerate([2e-4, 3e-4, 1.5e-3, 2e-4]):
    ...     _ = m.record(n * 1e-3, n * 1e-3 + latency)
    >>> r = m.report()
    >>> r.deadline_misses, r.level, round(r.worst_overrun, 9)
    (1, 2, 0.0005)
    """

    def __init__(self, params: RigParameters | None = None):
        self.params = params or RigParameters()
        self.latency = LatencyStatistics(self.params.window)
        self.misses = 0
        self.consecutive = 0
        self.max_consecutive = 0
        self.worst_overrun = 0.0
        self.late_arrivals = 0
        self._first_arrival: float | None = None
        self._last_arrival: float | None = None

    def record(self, t_received: float, t_done: float) -> bool:
        """Account one request (monotonic times, s); True if it missed its deadline."""
        if not (math.isfinite(t_received) and math.isfinite(t_done)) or t_done < t_received:
            raise ValueError(f"t_received = {t_received!r}, t_done = {t_done!r}: expected finite "
                             f"times with t_done >= t_received")
        p = self.params.period
        if self._last_arrival is not None and t_received - self._last_arrival > self.params.late_factor * p:
            self.late_arrivals += 1
        if self._first_arrival is None:
            self._first_arrival = t_received
        self._last_arrival = t_received
        latency = t_done - t_received
        self.latency.add(latency)
        missed = latency > p
        if missed:
            self.misses += 1
            self.consecutive += 1
            self.max_consecutive = max(self.max_consecutive, self.consecutive)
            self.worst_overrun = max(self.worst_overrun, latency - p)
        else:
            self.consecutive = 0
        return missed

    def report(self) -> RigReport:
        """The timing so far, with its diagnostics level and message."""
        n = self.latency.count
        frac = self.misses / n if n else 0.0
        interval = ((self._last_arrival - self._first_arrival) / (n - 1)) if n >= 2 else math.nan
        if n == 0:
            level, message = OK, "no request yet"
        elif frac > self.params.error_miss_fraction:
            level = ERROR
            message = f"{self.misses} of {n} answers later than the {self.params.period * 1e3:g} ms period"
        elif frac > self.params.warn_miss_fraction:
            level = WARN
            message = f"{self.misses} of {n} answers later than the {self.params.period * 1e3:g} ms period"
        else:
            level, message = OK, f"every answer within the {self.params.period * 1e3:g} ms period"
        median, p99 = self.latency.percentiles((50.0, 99.0))
        return RigReport(
            period=self.params.period, requests=n, latency_median=median,
            latency_p99=p99, latency_mean=self.latency.mean,
            latency_max=self.latency.max, deadline_misses=self.misses, miss_fraction=frac,
            max_consecutive_misses=self.max_consecutive, worst_overrun=self.worst_overrun,
            late_arrivals=self.late_arrivals, mean_interval=interval, level=level, message=message)
