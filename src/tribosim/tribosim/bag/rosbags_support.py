"""Reading our bags with ``rosbags``, the pure-Python rosbag2 library (an optional
dependency of tribosim: ``pip install rosbags``; 0.11.9 is pinned in requirements.txt).

Use ``rosbags.rosbag2.Reader`` with the type store of :func:`rosbags_typestore`::

    from rosbags.rosbag2 import Reader
    from tribosim.bag import rosbags_typestore

    with Reader("bags/run1") as reader:
        store = rosbags_typestore(reader)
        for connection, log_time, raw in reader.messages():
            msg = store.deserialize_cdr(raw, connection.msgtype)

Why a type store of our own, and why not ``rosbags.highlevel.AnyReader`` (rosbags
0.11.9, docs/design/bag_layout.md 13.3): the service-event channel's type is
``tribo_interfaces/srv/ComputeBearingForces_Event``, as rosbag2 names it. rosbags
parses its definition but registers the parsed type as
``tribo_interfaces/srv/msg/ComputeBearingForces_Event`` (``normalize_msgtype`` inserts
``msg/`` unless the parent is ``msg`` or ``action``), so the connection's own name is
unknown to the store. :func:`rosbags_typestore` registers each connection's types and
the connection's name as an alias of the parsed one. ``AnyReader`` cannot be given
that store: it builds its own from the bag's definitions (its ``default_typestore`` is
used only for a bag without definitions, and ours has them), and while opening it
checks each connection's RIHS01 hash under the connection's name, which raises
``KeyError: 'tribo_interfaces/srv/ComputeBearingForces_Event'`` before any message is
read. Every other channel's type is registered as named; the service events are the
only ones affected.
"""
from __future__ import annotations

import os
from typing import Any

from .reader import Bag


def _definitions(source: Any) -> list[tuple[str, str]]:
    """(type name, ros2msg definition text) of every channel of ``source``."""
    connections = getattr(source, "connections", None)
    if connections is not None:              # an open rosbags reader
        return [(c.msgtype, c.msgdef.data) for c in connections]
    bag = Bag(source)
    bag.read_all_records()
    names = {c.type_name for c in bag.channels.values()}
    return [(s.name, s.data.decode()) for s in bag.schemas.values()
            if s.encoding == "ros2msg" and s.name in names]


def rosbags_typestore(source: str | os.PathLike | Any):
    """A ``rosbags`` type store holding every channel's type under its own name.

    Parameters
    ----------
    source : path or rosbags reader
        A bag directory or ``.mcap`` file (its schemas are read with
        :class:`tribosim.bag.Bag`), or an open ``rosbags.rosbag2.Reader`` (its
        connections' definitions).

    Returns
    -------
    rosbags.typesys.store.Typestore
        Pass it to rosbags: ``store.deserialize_cdr(raw, connection.msgtype)``.

    Raises
    ------
    ModuleNotFoundError
        rosbags is not installed.
    """
    # rosbags is an optional dependency: imported when a type store is asked for
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    from rosbags.typesys.msg import normalize_msgtype

    store = get_typestore(Stores.EMPTY)
    for name, text in _definitions(source):
        types = get_types_from_msg(text, name)
        parsed = normalize_msgtype(name)
        if parsed != name:           # pkg/srv/X_Event: also under the channel's name
            types[name] = types[parsed]
        store.register(types)
    return store
