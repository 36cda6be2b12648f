"""The service calls recorded in a bag: request/response pairs matched from the
``<service>/_service_event`` topic (``service_msgs/msg/ServiceEventInfo``), as service
introspection publishes them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .reader import Bag

#: service_msgs/msg/ServiceEventInfo event types.
REQUEST_SENT, REQUEST_RECEIVED, RESPONSE_SENT, RESPONSE_RECEIVED = 0, 1, 2, 3


@dataclass
class ServiceExchange:
    """One recorded service call: request and response, matched by client and sequence.

    Attributes
    ----------
    sequence_number : int
    client_gid : bytes
    request, response : decoded messages (response None if it was not recorded)
    request_log_time, response_log_time : int or None
        ns.
    """

    sequence_number: int
    client_gid: bytes
    request: Any
    response: Any
    request_log_time: int | None
    response_log_time: int | None


def service_exchanges(bag: Bag, topic: str) -> list[ServiceExchange]:
    """Request/response pairs from a ``<service>/_service_event`` topic, in request order.

    Server-side events (REQUEST_RECEIVED, RESPONSE_SENT) are used when present,
    else client-side ones (REQUEST_SENT, RESPONSE_RECEIVED); events without contents
    (introspection in METADATA mode) give no exchange.
    """
    return service_calls(bag, topic)[0]


def service_calls(bag: Bag, topic: str) -> tuple[list[ServiceExchange], set[int]]:
    """:func:`service_exchanges`, and the event types recorded on the topic (one event of
    each per call: {REQUEST_RECEIVED, RESPONSE_SENT} for a server's introspection, all
    four when the client's is on too)."""
    server: dict[tuple, ServiceExchange] = {}
    client: dict[tuple, ServiceExchange] = {}
    kinds: set[int] = set()
    for m in bag.messages([topic]):
        ev = m.message
        info = ev.info
        kinds.add(int(info.event_type))
        key = (bytes(bytearray(int(b) & 0xFF for b in info.client_gid)), int(info.sequence_number))
        if info.event_type in (REQUEST_RECEIVED, RESPONSE_SENT):
            table = server
        else:
            table = client
        ex = table.get(key)
        if ex is None:
            ex = table[key] = ServiceExchange(key[1], key[0], None, None, None, None)
        if info.event_type in (REQUEST_SENT, REQUEST_RECEIVED) and len(ev.request) == 1:
            ex.request, ex.request_log_time = ev.request[0], m.log_time
        elif info.event_type in (RESPONSE_SENT, RESPONSE_RECEIVED) and len(ev.response) == 1:
            ex.response, ex.response_log_time = ev.response[0], m.log_time
    table = server if any(e.request is not None for e in server.values()) else client
    out = [e for e in table.values() if e.request is not None]
    out.sort(key=lambda e: (e.request_log_time, e.sequence_number))
    return out, kinds
