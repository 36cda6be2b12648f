"""Proving a bearing node equivalent to a recorded one (``tribosim bag verify``).

Every ``ComputeBearingForces`` request recorded on the service event topic is sent,
in recorded order and one at a time (a model with state between calls sees the same
sequence), to a live service; each answer is compared with the recorded response,
field by field.

Deviation of a field at a step (a field = a response field with its indices dropped,
e.g. ``forces.force_y`` over both bearings, ``forces.rollers.contact_force`` over all
rollers (a row of the roller table, named by ``flatten.TABLE_FIELDS``):

- absolute: ``max_i |new_i - rec_i|`` (in the field's unit);
- relative: the absolute deviation divided by ``max_i |rec_i|``, the field's magnitude
  at that step (so a component crossing zero does not inflate it).

A floating-point field exceeds the tolerance when its absolute deviation is above
``atol`` AND its relative deviation above ``rtol`` (defaults 0 and 1e-9: the same
implementation answers bit-identically, float64 end to end). Integer, boolean and text
fields (status, step, film iterations, film convergence, message) must match exactly;
a length change fails the field. Reported are the maximum deviations per field and the
first step that exceeds, and how many of the exchanges the run made were compared (the
run's count: the recorder's ``metadata.yaml``, which survives damage to the ``.mcap``
file, :func:`exchanges_of_the_run`). The verdict:

- FAIL: a field exceeds at some step, or nothing was compared in a complete bag;
- INCOMPLETE: nothing exceeds, but the bag cannot be read to its end (cut short,
  corrupt, not closed by its recorder: :attr:`tribosim.bag.summary.BagSummary.damage`,
  with the byte offset), or fewer exchanges were compared than the run made (e.g. a
  request without a recorded response); never a pass;
- PASS: every exchange the run made (the first ``max_requests`` of them, when given)
  compared, every field within tolerance.

The recorded events are decoded with the bag's own schema, so a bag recorded before an
interface change (the per-roller states as one message per bearing, ros_protocol.md
14.13) is verified against today's node: each recorded request is copied field by
field into the installed request type (:func:`to_message`). A response field that the
recorded interface does not have (added since, e.g. ``contact_stress_table``) is not
compared.
"""
from __future__ import annotations

import json
import math
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from typing import Any, Iterable

from .flatten import (TABLE_FIELDS, field_group, field_names, flatten, is_message, matches,
                      type_key)
from .reader import Bag
from .service_events import service_calls
from .typesupport import service_class

EVENT_SUFFIX = "/_service_event"


@dataclass
class FieldDeviation:
    """Deviation statistics of one response field over all compared steps.

    Attributes
    ----------
    field : str
    unit : str
    exact : bool
        Compared for equality (integers, booleans, text) rather than with tolerances.
    max_abs, max_rel : float
        Largest absolute (unit of the field) and relative (1) deviation.
    n_exceed : int
        Steps at which the field exceeded the tolerance.
    first_exceed_step : int or None
    note : str
        E.g. a length mismatch.
    """

    field: str
    unit: str = ""
    exact: bool = False
    max_abs: float = 0.0
    max_rel: float = 0.0
    n_exceed: int = 0
    first_exceed_step: int | None = None
    note: str = ""


#: The verdicts of a verification (module notes).
PASS, FAIL, INCOMPLETE = "PASS", "FAIL", "INCOMPLETE"


@dataclass
class VerifyResult:
    """Outcome of a verification run.

    Attributes
    ----------
    n_recorded : int
        Recorded requests read from the bag (before ``max_requests``).
    n_compared : int
        Requests re-sent and compared with their recorded response.
    n_without_response : int
        Recorded requests skipped because their response is not recorded.
    n_run : int or None
        Exchanges (requests) the run made, from the recorder's ``metadata.yaml`` (its
        event count on the topic over the event types per call); None when unknown.
    run_source : str
        How ``n_run`` was found.
    max_requests : int or None
        ``--max-requests``: only the first N were to be compared.
    damage : str or None
        Why the bag cannot be read to its end, with the byte offset (None: complete).
    read_to, file_size : int or None
        Of a damaged bag: the byte where reading stopped, and the file's size, bytes.
    outcome : str
        How the recorded run ended, as the bag states it ("" when not recorded).
    """

    service: str
    event_topic: str
    rtol: float
    atol: float
    n_recorded: int = 0
    n_compared: int = 0
    n_without_response: int = 0
    n_run: int | None = None
    run_source: str = ""
    max_requests: int | None = None
    damage: str | None = None
    read_to: int | None = None
    file_size: int | None = None
    outcome: str = ""
    fields: dict[str, FieldDeviation] = field(default_factory=dict)
    first_exceed_step: int | None = None
    first_exceed_fields: list[str] = field(default_factory=list)
    wall_s: float = 0.0

    @property
    def n_expected(self) -> int:
        """Exchanges a PASS must have compared: those the run made (the recorded ones
        when that number is unknown), at most ``max_requests``."""
        n = self.n_run if self.n_run is not None else self.n_recorded
        return min(n, self.max_requests) if self.max_requests is not None else n

    @property
    def verdict(self) -> str:
        """FAIL: a field exceeded the tolerance, or nothing was compared in a complete
        bag; INCOMPLETE: nothing exceeded, but the bag cannot be read to its end or
        fewer exchanges were compared than the run made; PASS otherwise."""
        if self.first_exceed_step is not None:
            return FAIL
        if self.damage is not None:
            return INCOMPLETE
        if self.n_compared == 0:
            return FAIL
        if self.n_compared < self.n_expected:
            return INCOMPLETE
        return PASS

    @property
    def passed(self) -> bool:
        return self.verdict == PASS

    def _of_the_run(self) -> str:
        if self.n_run is not None:
            return f"of the {self.n_run} exchanges the run made"
        return f"of the {self.n_recorded} recorded exchanges (how many the run made is unknown)"

    def to_text(self) -> str:
        lines = [f"verify {self.event_topic} against {self.service}: {self.n_compared} "
                 f"{self._of_the_run()} compared in {self.wall_s:.2f} s "
                 f"(rtol {self.rtol:g}, atol {self.atol:g})"]
        lines.append(f"  the run: {self.run_source}; the bag holds {self.n_recorded} readable "
                     f"recorded requests" + (f"; its outcome: {self.outcome}" if self.outcome else ""))
        if self.max_requests is not None:
            lines.append(f"  --max-requests {self.max_requests}: only the first "
                         f"{self.max_requests} are compared")
        if self.n_without_response:
            lines.append(f"  {self.n_without_response} recorded requests had no recorded response "
                         f"(skipped)")
        if self.damage is not None:
            lines.append(f"  the bag is INCOMPLETE: {self.damage}")
        names = {f.field: (f"{f.field} ({f.unit})" if f.unit else f.field) for f in self.fields.values()}
        w = max([len(n) for n in names.values()] + [5])
        if self.fields:
            lines.append(f"  {'field':<{w}}  {'max abs dev':>12}  {'max rel dev':>11}  "
                         f"{'exceeds':>7}  first step")
        for f in self.fields.values():
            rel = "exact" if f.exact else f"{f.max_rel:.3e}"
            first = "" if f.first_exceed_step is None else str(f.first_exceed_step)
            lines.append(f"  {names[f.field]:<{w}}  {f.max_abs:>12.3e}  {rel:>11}  {f.n_exceed:>7}  {first}"
                         f"{('  ' + f.note) if f.note else ''}")
        verdict = self.verdict
        if verdict == PASS:
            limited = (f" (--max-requests {self.max_requests})"
                       if self.max_requests is not None and self.n_compared < (
                           self.n_run if self.n_run is not None else self.n_recorded) else "")
            lines.append(f"PASS: {self.n_compared} {self._of_the_run()} compared{limited}, "
                         f"every response within tolerance")
        elif verdict == FAIL and self.first_exceed_step is None:
            lines.append("FAIL: no exchange was compared")
        elif verdict == FAIL:
            lines.append(f"FAIL: first step exceeding the tolerance: {self.first_exceed_step} "
                         f"({', '.join(self.first_exceed_fields)})")
        else:
            why = ((f"the bag cannot be read past byte {self.read_to} of {self.file_size}"
                    if self.read_to != self.file_size else f"the bag is not complete ({self.damage})")
                   if self.damage is not None
                   else f"only {self.n_compared} of the {self.n_expected} exchanges to compare "
                        f"were compared")
            lines.append(f"INCOMPLETE: {why}; {self.n_compared} {self._of_the_run()} compared"
                         + (", every one within tolerance" if self.n_compared else "")
                         + ": not a pass")
        return "\n".join(lines)

    def to_json(self) -> str:
        d = asdict(self)
        d["passed"] = self.passed
        d["verdict"] = self.verdict
        d["n_expected"] = self.n_expected
        return json.dumps(d, indent=2, default=str)


def _is_float(v: Any) -> bool:
    return isinstance(v, float)


def compare_responses(recorded: Any, new: Any, rtol: float = 1e-9, atol: float = 0.0,
                      ignore: Iterable[str] = ()) -> dict[str, dict[str, Any]]:
    """Compare two decoded responses field by field.

    Returns ``{field: {"abs": float, "rel": float, "exceeds": bool, "exact": bool,
    "unit": str, "note": str}}`` (see the module docstring for the definitions).

    >>> from types import SimpleNamespace as N
    >>> d = compare_responses(N(f=[100.0, 0.0], s=0), N(f=[100.0, 1e-6], s=0), rtol=1e-9)
    >>> d["f"]["abs"], d["f"]["rel"], d["f"]["exceeds"], d["s"]["exceeds"]
    (1e-06, 1e-08, True, False)
    """
    ignore = list(ignore)
    ru: dict[str, str] = {}
    nu: dict[str, str] = {}
    rec = flatten(recorded, "", ru)
    cur = flatten(new, "", nu)
    added = added_fields(recorded, new)
    groups: dict[str, list[str]] = {}
    for c in list(rec) + [c for c in cur if c not in rec]:
        if ignore and matches(c, ignore):
            continue
        if c not in rec and added and matches(c, added):
            continue                    # a field the recorded interface does not have
        groups.setdefault(field_group(c), []).append(c)
    out = {}
    for g, cols in groups.items():
        note = ""
        missing = [c for c in cols if c not in rec or c not in cur]
        if missing:
            n_rec = sum(c in rec for c in cols)
            n_new = sum(c in cur for c in cols)
            out[g] = {"abs": math.inf, "rel": math.inf, "exceeds": True, "exact": False,
                      "unit": ru.get(cols[0], nu.get(cols[0], "")),
                      "note": f"{n_rec} values recorded, {n_new} returned"}
            continue
        is_float = all(_is_float(rec[c]) or _is_float(cur[c]) for c in cols)
        if is_float:
            a = [float(rec[c]) for c in cols]
            b = [float(cur[c]) for c in cols]
            dev = 0.0
            for x, y in zip(a, b):
                if math.isnan(x) and math.isnan(y):
                    continue
                d = abs(x - y)
                dev = max(dev, d if not math.isnan(d) else math.inf)
            scale = max((abs(x) for x in a if not math.isnan(x)), default=0.0)
            rel = dev / scale if scale > 0 else (0.0 if dev == 0 else math.inf)
            exceeds = dev > atol and rel > rtol
            out[g] = {"abs": dev, "rel": rel, "exceeds": exceeds, "exact": False,
                      "unit": ru.get(cols[0], ""), "note": note}
        else:
            differ = [c for c in cols if rec[c] != cur[c]]
            dev = 0.0
            for c in differ:
                if isinstance(rec[c], (int, float)) and isinstance(cur[c], (int, float)):
                    dev = max(dev, abs(float(rec[c]) - float(cur[c])))
                else:
                    dev = math.inf
            out[g] = {"abs": dev, "rel": math.nan if not differ else math.inf,
                      "exceeds": bool(differ), "exact": True, "unit": ru.get(cols[0], ""),
                      "note": (f"{differ[0]}: recorded {rec[differ[0]]!r}, got {cur[differ[0]]!r}"
                               if differ else "")}
    return out


def added_fields(recorded: Any, new: Any, prefix: str = "") -> list[str]:
    """Column prefixes of the fields that ``new``'s type has and ``recorded``'s lacks
    (nested messages followed; a table field by its column group, TABLE_FIELDS).

    >>> from types import SimpleNamespace as N
    >>> added_fields(N(a=1, m=N(x=1)), N(a=1, b=2, m=N(x=1, y=2)))
    ['b', 'm.y']
    """
    out: list[str] = []
    have = set(field_names(recorded))
    tkey = type_key(new)
    for name in field_names(new):
        if name not in have:
            table = TABLE_FIELDS.get(f"{tkey}.{name}")
            out.append(prefix + (table[1] if table else name))
            continue
        a, b = getattr(recorded, name), getattr(new, name)
        if is_message(a) and is_message(b):
            out += added_fields(a, b, f"{prefix}{name}.")
    return out


def find_event_topic(bag: Bag, service: str | None = None) -> str:
    """The recorded ``<service>/_service_event`` topic to verify against.

    Looked up among the file's channels, and, when the file cannot be read to its end,
    among the topics of its ``metadata.yaml`` too (a damaged file may end before the
    channel's record).

    Raises
    ------
    ValueError
        No service event topic (the bag's damage named when it has one), or several and
        none chosen.
    """
    summary = bag.summary()
    events = {c.topic for c in bag.channels.values()
              if c.topic.endswith(EVENT_SUFFIX) and c.type_name.endswith("_Event")}
    if summary.damage is not None:
        for entry in (summary.metadata_yaml or {}).get("topics_with_message_count") or []:
            tm = entry.get("topic_metadata") or {}
            if str(tm.get("name", "")).endswith(EVENT_SUFFIX) and str(tm.get("type", "")).endswith("_Event"):
                events.add(tm["name"])
    events = sorted(events)
    if service is not None:
        want = service.rstrip("/") + EVENT_SUFFIX
        if not want.startswith("/"):
            want = "/" + want
        if want in events:
            return want
    if len(events) == 1:
        return events[0]
    if events:
        raise ValueError(f"bag {str(bag.mcap_path)!r}: service event topics {events}: name one "
                         f"with --event-topic")
    if summary.damage is not None:
        raise ValueError(f"bag {str(bag.mcap_path)!r} is damaged and names no service event "
                         f"topic: {summary.damage}")
    raise ValueError(f"bag {str(bag.mcap_path)!r}: no service event topic recorded (was "
                     f"introspection on?)")


def exchanges_of_the_run(summary, topic: str, kinds: set[int], n_read: int
                         ) -> tuple[int | None, str]:
    """How many exchanges (requests) the run made on ``topic``, and how that is known.

    From ``metadata.yaml``, which the recorder writes when it closes the bag and which
    survives damage to the ``.mcap`` file: its event count on the topic divided by the
    event types per call (each call is recorded once per type: 2 for a server's
    introspection, the bearing service's; rounded up, as the last request of an aborted
    run may lack its response). Without ``metadata.yaml``, a complete file's own count
    (``n_read``), else unknown (None).

    >>> from types import SimpleNamespace as N
    >>> s = N(recorded_count=lambda t: 802, status=N(complete=False))
    >>> exchanges_of_the_run(s, "/a/_service_event", {1, 2}, 178)[0]
    401
    >>> s = N(recorded_count=lambda t: None, status=N(complete=True))
    >>> exchanges_of_the_run(s, "/a/_service_event", {1, 2}, 5)
    (5, 'every request in the file (complete; no metadata.yaml)')
    """
    total = summary.recorded_count(topic)
    if total is not None:
        per = len(kinds) if kinds else 2
        assumed = "" if kinds else " (assumed: no event readable)"
        return (math.ceil(total / per),
                f"{math.ceil(total / per)} exchanges (metadata.yaml: {total} events on {topic}, "
                f"{per} per exchange{assumed})")
    if summary.status.complete:
        return n_read, "every request in the file (complete; no metadata.yaml)"
    return None, "its exchange count is unknown (no metadata.yaml: the recorder did not close the bag)"


@contextmanager
def ros_service_caller(cls: type, service: str, timeout: float, call_timeout: float):
    """A function ``call(request, k) -> response`` that sends one request to ``service``
    (a live ROS service of type ``cls``) and waits for its answer, in its own rclpy
    context (created here, shut down on exit).

    Raises
    ------
    ValueError
        The service is not available within ``timeout`` s, or a call gets no answer
        within ``call_timeout`` s.
    """
    # rclpy only for a live service: verify's comparison runs without ROS (a caller given)
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node("tribosim_bag_verify", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        client = node.create_client(cls, service)
        if not client.wait_for_service(timeout_sec=timeout):
            raise ValueError(f"--service {service!r}: not available within {timeout} s")

        def call(request: Any, k: int) -> Any:
            fut = client.call_async(request)
            deadline = time.monotonic() + call_timeout
            while not fut.done():
                if time.monotonic() > deadline:
                    raise ValueError(f"--service {service!r}: no answer to request {k} within "
                                     f"{call_timeout} s")
                executor.spin_once(timeout_sec=0.01)
            return fut.result()

        yield call
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)


def verify(bag_path, service: str | None = None, event_topic: str | None = None,
           rtol: float = 1e-9, atol: float = 0.0, ignore: Iterable[str] = (),
           timeout: float = 30.0, call_timeout: float = 10.0, max_requests: int | None = None,
           progress=None, caller=None) -> VerifyResult:
    """Re-send the recorded requests to ``service`` and compare (module docstring).

    ``service`` defaults to the recorded service (the event topic without its
    suffix). ``caller(cls, service, timeout, call_timeout)`` is a context manager
    giving ``call(request, k) -> response`` (default None: :func:`ros_service_caller`,
    a live ROS service). A bag that holds no readable request because it is damaged is
    reported (verdict INCOMPLETE) without contacting the service.

    Raises
    ------
    ValueError
        No event topic, no recorded request in a complete bag, bad tolerances, or the
        service is not available within ``timeout`` s or a call gets no answer within
        ``call_timeout`` s.
    """
    if not (rtol >= 0 and atol >= 0):
        raise ValueError(f"tolerances rtol = {rtol!r}, atol = {atol!r}: expected >= 0")
    if max_requests is not None and max_requests < 1:
        raise ValueError(f"max_requests = {max_requests!r}: expected >= 1")
    bag = Bag(bag_path)             # the bag's own schema (module docstring)
    summary = bag.summary()
    topic = event_topic or find_event_topic(bag, service)
    service = service or topic[: -len(EVENT_SUFFIX)]
    outcome = (summary.outcome or {}).get("text", "")
    ch = next((c for c in bag.channels.values() if c.topic == topic), None)
    if ch is None:
        if summary.damage is None and summary.recorded_count(topic) is None:
            raise ValueError(f"--event-topic {topic!r}: not in the bag")
        n_run, source = exchanges_of_the_run(summary, topic, set(), 0)
        return VerifyResult(service, topic, rtol, atol, n_run=n_run, run_source=source,
                            max_requests=max_requests, outcome=outcome, **_damage_of(summary))
    srv_type = ch.type_name[: -len("_Event")]
    exchanges, kinds = service_calls(bag, topic)
    n_run, source = exchanges_of_the_run(summary, topic, kinds, len(exchanges))
    result = VerifyResult(service, topic, rtol, atol, n_recorded=len(exchanges), n_run=n_run,
                          run_source=source, max_requests=max_requests, outcome=outcome,
                          **_damage_of(summary))
    if not exchanges:
        if summary.damage is not None:
            return result
        raise ValueError(f"{topic}: no recorded request with contents (introspection CONTENTS needed)")
    if max_requests is not None:
        exchanges = exchanges[:max_requests]
    cls = service_class(srv_type)
    with (caller or ros_service_caller)(cls, service, timeout, call_timeout) as call:
        t0 = time.monotonic()
        for k, ex in enumerate(exchanges):
            if ex.response is None:
                result.n_without_response += 1
                continue
            new = call(to_message(ex.request, cls.Request), k)
            step = _step_of(ex.request, k)
            for g, d in compare_responses(ex.response, new, rtol, atol, ignore).items():
                f = result.fields.setdefault(g, FieldDeviation(g, d["unit"], d["exact"]))
                f.max_abs = max(f.max_abs, d["abs"])
                if not (isinstance(d["rel"], float) and math.isnan(d["rel"])):
                    f.max_rel = max(f.max_rel, d["rel"])
                if d["exceeds"]:
                    f.n_exceed += 1
                    if f.first_exceed_step is None:
                        f.first_exceed_step = step
                        f.note = f.note or d["note"]
                    if result.first_exceed_step is None or result.first_exceed_step == step:
                        result.first_exceed_step = step
                        result.first_exceed_fields.append(g)
            result.n_compared += 1
            if progress is not None:
                progress(k)
        result.wall_s = time.monotonic() - t0
    return result


def _damage_of(summary) -> dict[str, Any]:
    """The :class:`VerifyResult` fields that describe a damaged bag (None when complete)."""
    if summary.damage is None:
        return {}
    return {"damage": summary.damage, "read_to": summary.status.bytes_valid,
            "file_size": summary.status.file_size}


def to_message(decoded: Any, cls: type, path: str = "request") -> Any:
    """An instance of the rclpy message class ``cls`` with the field values of
    ``decoded`` (a message decoded with a bag's schema), field by field and nested
    messages recursively.

    Raises
    ------
    ValueError
        ``decoded`` lacks a field of ``cls`` (names it: the bag's layout differs).
    """
    out = cls()
    for name in cls.get_fields_and_field_types():
        if not hasattr(decoded, name):
            raise ValueError(f"{path}.{name}: not in the recorded message (recorded with "
                             f"another layout of {cls.__module__.split('.')[0]}/{cls.__name__})")
        value, default = getattr(decoded, name), getattr(out, name)
        if hasattr(type(default), "get_fields_and_field_types"):
            value = to_message(value, type(default), f"{path}.{name}")
        elif isinstance(default, list) and value and is_message(value[0]):
            raise ValueError(f"{path}.{name}: sequences of messages are not copied")
        elif not isinstance(value, (bool, int, float, str)):
            value = list(value)
        setattr(out, name, value)
    return out


def _step_of(request: Any, k: int) -> int:
    kin = getattr(request, "kinematics", None)
    step = getattr(kin, "step", None) if kin is not None else None
    return int(step) if step is not None else k
