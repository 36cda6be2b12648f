"""A rig session: its settings, the kinematics it plays, the latency bridge, its figures.

A rig runs at its own period T (s). At each slot n (time n T from the start) it
measures the inner-race kinematics q(n), v(n), sends request n, and applies a force
at once. With a pipelining depth d it may keep up to max(d, 1) requests outstanding:

- d = 0 (lockstep): it waits for answer n until the next slot and applies it; an answer
  later than T is late, and the slot applies the newest answer it has, extrapolated;
- d >= 1: it applies, at slot n, the newest answer it has (from exchange n - d or later
  when nothing is late), extrapolated to the present state with that answer's tangents,

      F(n) = F0 - K0 (q(n) - q0) - C0 (v(n) - v0) + G0 (angle(n) - angle0)   (E1)

  (:func:`shaft_dynamics_node.exchange.kernel_extrapolate`, the co-simulation's
  communication-step kernel, and its shaft-angle term; F0, K0, C0, G0 the answer's
  force N, stiffness N/m, damping N s/m and ``force_angle_gradient`` N/rad (the angle
  term only when the answer carries it), q0, v0, angle0 the state it was asked for).
  Answer n is late when it arrives more than d T after request n was sent: the slot
  n + d then extrapolates from an older answer, over more steps.

A slot finding max(d, 1) requests outstanding sends none (counted as *held back*;
never silently: the figure is in the report). The node queues whatever arrives (its
request queue is keep-all), so a held-back request is the rig's decision, not a loss.

Figures of a session (:func:`summarise`): round trip p50, p99, p99.9 and max (s), the
fraction of answers later than max(d, 1) T, requests held back, the client's own
time per request (send and take, s) and CPU per request, and the force deviation of
the applied forces against the exact answer of every slot (the lockstep) and against
the bag's recorded answers: max |F_applied - F_ref| over the slots, relative to the
largest |F_ref| of the session (1).

Nothing here imports ROS.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

import numpy as np

from shaft_dynamics_node.exchange import X_F, X_Q, X_V, kernel_extrapolate
from tribo_common.simulation import MAX_EXCHANGE_DELAY
from tribosim.bag import Bag, service_exchanges
from tribosim.bag.verify import find_event_topic

#: Largest pipelining depth: the co-simulation's ``simulation.exchange_delay`` bound, one
#: limit on the requests outstanding for every client of the service.
MAX_DEPTH = MAX_EXCHANGE_DELAY
#: Shortest rig period accepted, s (100 kHz: an rclpy round trip alone is ~0.3 ms).
MIN_PERIOD = 1.0e-5
#: Longest rig period accepted, s (the node's rig.period bound).
MAX_PERIOD = 10.0


def check_period(value: Any, name: str = "--period") -> float:
    """A rig period: a finite number, MIN_PERIOD <= T <= MAX_PERIOD s.

    >>> check_period(1e-3)
    0.001
    >>> check_period(float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: --period = nan: expected a finite period 1e-05 .. 10 s
    """
    try:
        t = float(value)
    except (TypeError, ValueError):
        t = math.nan
    if not (math.isfinite(t) and MIN_PERIOD <= t <= MAX_PERIOD):
        shown = float(value) if isinstance(value, (int, float)) else value
        raise ValueError(f"{name} = {shown!r}: expected a finite period {MIN_PERIOD:g} .. "
                         f"{MAX_PERIOD:g} s")
    return t


def check_rate(value: Any, name: str = "--rate") -> float:
    """A rig rate in Hz -> its period, s (the same bounds, as 1/T).

    >>> check_rate(2000)
    0.0005
    >>> check_rate(-5)
    Traceback (most recent call last):
    ...
    ValueError: --rate = -5.0: expected a finite rate 0.1 .. 100000 Hz
    """
    try:
        f = float(value)
    except (TypeError, ValueError):
        f = math.nan
    if not (math.isfinite(f) and 1.0 / MAX_PERIOD <= f <= 1.0 / MIN_PERIOD):
        raise ValueError(f"{name} = {f!r}: expected a finite rate {1 / MAX_PERIOD:g} .. "
                         f"{1 / MIN_PERIOD:g} Hz")
    return 1.0 / f


def check_depth(value: Any, name: str = "--depth") -> int:
    """A pipelining depth: an integer 0 .. MAX_DEPTH.

    >>> check_depth(2)
    2
    >>> check_depth(-1)
    Traceback (most recent call last):
    ...
    ValueError: --depth = -1: expected an integer 0 (lockstep) .. 8 (requests outstanding)
    """
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if not ok or not 0 <= int(value) <= MAX_DEPTH:
        raise ValueError(f"{name} = {value!r}: expected an integer 0 (lockstep) .. "
                         f"{MAX_DEPTH} (requests outstanding)")
    return int(value)


@dataclass(frozen=True)
class RigPoint:
    """One session's settings: period ``period`` (s), depth ``depth``, ``duration`` (s)."""

    period: float
    depth: int
    duration: float

    def __post_init__(self):
        check_period(self.period)
        check_depth(self.depth)
        if not (math.isfinite(self.duration) and self.duration >= 10 * self.period):
            raise ValueError(f"--duration = {self.duration!r}: expected a finite time of at "
                             f"least ten periods ({10 * self.period:g} s)")

    @property
    def requests(self) -> int:
        """Slots of the session (one request each, unless held back)."""
        return int(round(self.duration / self.period))

    @property
    def deadline(self) -> float:
        """An answer later than this after its request is late, s: max(d, 1) T."""
        return max(self.depth, 1) * self.period

    @property
    def limit(self) -> int:
        """Requests outstanding at most: max(d, 1)."""
        return max(self.depth, 1)

    def label(self) -> str:
        """``1000 Hz, d = 0``."""
        return f"{1.0 / self.period:g} Hz, d = {self.depth}"


@dataclass
class Trajectory:
    """The kinematics a rig plays, one row per exchange, in the request's frame (SI).

    Attributes
    ----------
    state : ndarray (N, 6, n_b)
        y, z (m), ydot, zdot (m/s), shaft speed (rad/s), shaft angle (rad) per bearing.
    forces : ndarray (N, n_b, 2) or None
        The recorded answers' forces (N), a bag's; None for a synthetic orbit.
    source : str
    config_text : str or None
        The recorded run's configuration (a bag's attachment), for the node.
    """

    state: np.ndarray
    forces: Optional[np.ndarray]
    source: str
    config_text: Optional[str] = None

    def __len__(self) -> int:
        return int(self.state.shape[0])

    @property
    def n_bearings(self) -> int:
        return int(self.state.shape[2])


def trajectory_from_bag(path) -> Trajectory:
    """The recorded requests (kinematics) and responses (forces) of a bag's bearing
    service events, in request order, and the bag's configuration. Of several requests
    of one step (the static solve's Newton iterates, all of step 0, before step 0's own
    evaluation) the last is the step's: the iterates are not states of the run.

    Raises ValueError when the bag holds no exchange with contents, or an exchange
    whose answer was not OK (a rig would not replay a failed run).
    """
    bag = Bag(path)
    topic = find_event_topic(bag)
    exchanges = [e for e in service_exchanges(bag, topic) if e.response is not None]
    last = {int(e.request.kinematics.step): i for i, e in enumerate(exchanges)}
    exchanges = [e for i, e in enumerate(exchanges) if last[int(e.request.kinematics.step)] == i]
    if not exchanges:
        raise ValueError(f"--bag {str(path)!r}: no recorded exchange with a response on {topic}")
    state, forces = [], []
    for e in exchanges:
        k, f = e.request.kinematics, e.response.forces
        if int(f.status) not in (0, 2):
            raise ValueError(f"--bag {str(path)!r}: the recorded answer of step {k.step} has "
                             f"status {f.status} ({f.message}): not a run to replay")
        state.append([list(k.y), list(k.z), list(k.ydot), list(k.zdot), list(k.shaft_speed),
                      list(k.shaft_angle)])
        forces.append(np.column_stack([list(f.force_y), list(f.force_z)]))
    return Trajectory(np.asarray(state, dtype=np.float64), np.asarray(forces, dtype=np.float64),
                      f"bag {path} ({len(exchanges)} exchanges)",
                      bag.summary().attachment_text("config.yaml"))


def orbit(speed: float, step_time: float, n: int, n_bearings: int = 2,
          centre: tuple[float, float] = (0.3e-6, 0.1e-6), radius: float = 0.1e-6) -> Trajectory:
    """A synchronous whirl of every seat: y = y_c + r cos(w t), z = z_c + r sin(w t),
    t = k ``step_time`` (s), w = ``speed`` (rad/s), with its velocities and the shaft
    angle w t. The default centre and radius (m) are those of the preset's seats at
    12,500 rpm (0.2-0.44 um, 0.06-0.14 um)."""
    t = np.arange(n) * float(step_time)
    phase = float(speed) * t
    cols = [centre[0] + radius * np.cos(phase), centre[1] + radius * np.sin(phase),
            -radius * speed * np.sin(phase), radius * speed * np.cos(phase),
            np.full(n, float(speed)), phase]
    state = np.repeat(np.stack(cols, axis=1)[:, :, None], n_bearings, axis=2)
    return Trajectory(state, None, f"orbit ({n} exchanges of {step_time:g} s, r = {radius:g} m)")


def newest_bag(folder: Path = Path("bags")) -> Path:
    """The most recent bag under ``folder`` (by its metadata.yaml's time)."""
    bags = sorted((p.parent for p in Path(folder).glob("*/metadata.yaml")),
                  key=lambda p: (p / "metadata.yaml").stat().st_mtime)
    if not bags:
        raise ValueError(f"no bag under {str(folder)!r}: give --bag PATH (`tribosim run "
                         f"--transport ros` records one) or --orbit")
    return bags[-1]


class Extrapolator:
    """(E1) for the rig: the newest answer, extrapolated to a state.

    ``take(answer_force, stiffness, damping, state, angle_gradient)`` keeps an answer
    (force (n_b, 2) N, stiffness and damping (n_b, 2, 2), the (6, n_b) state it answers,
    dF/d(shaft angle) (n_b, 2) N/rad or None); ``force(state)`` is the force (n_b, 2) at
    another state.

    >>> ex = Extrapolator(1)
    >>> s0 = np.zeros((6, 1)); s1 = s0.copy(); s1[0, 0] = 1e-6
    >>> ex.take(np.array([[-10.0, 0.0]]), np.array([[[1e8, 0.0], [0.0, 1e8]]]),
    ...         np.zeros((1, 2, 2)), s0)
    >>> ex.force(s1).tolist()
    [[-110.0, 0.0]]
    """

    def __init__(self, n_bearings: int) -> None:
        m = 2 * n_bearings
        self._kernel = kernel_extrapolate
        self._rows = (X_F, X_Q, X_V)
        self.xs = np.zeros((3, m))
        self.K0 = np.zeros((n_bearings, 2, 2))
        self.C0 = np.zeros((n_bearings, 2, 2))
        self._q = np.empty(m)
        self._v = np.empty(m)
        self._F = np.empty(m)
        self.G0: Optional[np.ndarray] = None
        self.angle0 = np.zeros(n_bearings)
        self.force(np.zeros((6, n_bearings)))   # load the kernel now, not in the first slot

    def take(self, force: np.ndarray, stiffness: np.ndarray, damping: np.ndarray,
             state: np.ndarray, angle_gradient: Optional[np.ndarray] = None) -> None:
        x_f, x_q, x_v = self._rows
        self.xs[x_f] = np.asarray(force).reshape(-1)
        self.xs[x_q] = np.asarray(state[0:2]).T.reshape(-1)     # (y0, z0, y1, z1, ...)
        self.xs[x_v] = np.asarray(state[2:4]).T.reshape(-1)
        self.K0[...] = stiffness
        self.C0[...] = damping
        self.G0 = None if angle_gradient is None else np.array(angle_gradient).reshape(-1, 2)
        self.angle0 = np.array(state[5])

    def force(self, state: np.ndarray) -> np.ndarray:
        self._q[:] = state[0:2].T.reshape(-1)
        self._v[:] = state[2:4].T.reshape(-1)
        self._kernel(self.xs, self.K0, self.C0, self._q, self._v, self._F)
        out = self._F.reshape(-1, 2).copy()
        if self.G0 is not None:
            out += self.G0 * (state[5] - self.angle0)[:, None]
        return out


@dataclass
class SessionRecord:
    """What the client measured, per slot n (arrays of length ``requests``).

    Times are monotonic s from the session's start; NaN where not applicable.

    Attributes
    ----------
    sent : slot's send time (NaN: held back)
    answered : arrival (take) time of the slot's answer (NaN: none)
    send_cost, take_cost : the client's own time in send_request and take_response
        (rclpy: serialise and write, take and convert to Python), s
    work_cost : the rig's own work on the slot's answer and force (NumPy views, the
        extrapolation kernel), s
    applied : force applied at the slot (n_b, 2), N (NaN before the first answer)
    exact : the slot's own answer's force (the lockstep's), N
    used_step : step of the answer the slot applied (-1: none yet)
    traj_index : the trajectory row the slot played
    status : answer status per slot (-1: none)
    """

    point: RigPoint
    sent: np.ndarray
    answered: np.ndarray
    send_cost: np.ndarray
    take_cost: np.ndarray
    work_cost: np.ndarray
    applied: np.ndarray
    exact: np.ndarray
    used_step: np.ndarray
    traj_index: np.ndarray
    status: np.ndarray
    wall: float = 0.0
    client_cpu: float = 0.0
    node_cpu: Optional[float] = None
    node_timing: dict = field(default_factory=dict)
    messages: list = field(default_factory=list)

    @classmethod
    def empty(cls, point: RigPoint, n_bearings: int) -> "SessionRecord":
        n = point.requests
        nan = lambda *shape: np.full(shape, np.nan)  # noqa: E731
        return cls(point, nan(n), nan(n), nan(n), nan(n), nan(n), nan(n, n_bearings, 2),
                   nan(n, n_bearings, 2), np.full(n, -1, np.int64), np.zeros(n, np.int64),
                   np.full(n, -1, np.int64))


def _percentiles(x: np.ndarray) -> dict[str, float]:
    x = x[np.isfinite(x)]
    if not x.size:
        return {k: math.nan for k in ("p50", "p99", "p99.9", "max", "mean")}
    return {"p50": float(np.percentile(x, 50)), "p99": float(np.percentile(x, 99)),
            "p99.9": float(np.percentile(x, 99.9)), "max": float(x.max()),
            "mean": float(x.mean())}


def deviation(applied: np.ndarray, reference: np.ndarray, mask: np.ndarray) -> dict[str, float]:
    """Largest and RMS |applied - reference| over the slots of ``mask`` (N), and both
    relative to the largest |reference| (1); NaN without a slot."""
    a, r = applied[mask], reference[mask]
    ok = np.isfinite(a).all(axis=(1, 2)) & np.isfinite(r).all(axis=(1, 2))
    a, r = a[ok], r[ok]
    if not len(a):
        return {"max_abs": math.nan, "rms_abs": math.nan, "max_rel": math.nan,
                "rms_rel": math.nan, "slots": 0}
    d = np.linalg.norm(a - r, axis=2)
    scale = float(np.linalg.norm(r, axis=2).max())
    return {"max_abs": float(d.max()), "rms_abs": float(np.sqrt((d ** 2).mean())),
            "max_rel": float(d.max() / scale) if scale else math.nan,
            "rms_rel": float(np.sqrt((d ** 2).mean()) / scale) if scale else math.nan,
            "slots": int(len(a))}


def summarise(rec: SessionRecord, traj: Trajectory) -> dict[str, Any]:
    """The figures of a finished session (module docstring), SI units."""
    p = rec.point
    sent = np.isfinite(rec.sent)
    answered = sent & np.isfinite(rec.answered)
    rtt = rec.answered - rec.sent
    late = answered & (rtt > p.deadline)
    never = sent & ~answered
    n_sent = int(sent.sum())
    # deviation over slots whose applied answer comes from the same pass of the
    # trajectory (a bag replayed in a loop jumps back at its end)
    length = len(traj)
    used = rec.used_step
    same_pass = (used >= 0) & ((used // length) == (np.arange(p.requests) // length))
    against_bag = None
    if traj.forces is not None:
        against_bag = deviation(rec.applied, traj.forces[rec.traj_index], same_pass)
    client = np.nansum(rec.send_cost) + np.nansum(rec.take_cost)
    slots = np.arange(p.requests) * p.period
    return {
        "point": {"rate_hz": 1.0 / p.period, "period_s": p.period, "depth": p.depth,
                  "duration_s": p.duration, "deadline_s": p.deadline},
        "slots": p.requests, "sent": n_sent, "held_back": int(p.requests - n_sent),
        "answered": int(answered.sum()), "unanswered": int(never.sum()),
        "not_ok": int(((rec.status != 0) & (rec.status != 2) & answered).sum()),
        "round_trip_s": _percentiles(rtt[answered]),
        "late": int(late.sum()), "late_fraction": float(late.sum() / n_sent) if n_sent else math.nan,
        "client_send_s": _percentiles(rec.send_cost[sent]),
        "client_take_s": _percentiles(rec.take_cost[answered]),
        "client_work_s": _percentiles(rec.work_cost[sent]),
        "send_lateness_s": _percentiles(rec.sent[sent] - slots[sent]),
        "client_time_per_request_s": float(client / n_sent) if n_sent else math.nan,
        "client_cpu_per_request_s": float(rec.client_cpu / n_sent) if n_sent else math.nan,
        "node_cpu_per_request_s": (float(rec.node_cpu / n_sent) if rec.node_cpu is not None
                                   and n_sent else None),
        "node_timing": rec.node_timing,
        "deviation_vs_lockstep": deviation(rec.applied, rec.exact, same_pass),
        "deviation_vs_bag": against_bag,
        "wall_s": rec.wall, "source": traj.source, "messages": list(rec.messages),
    }
