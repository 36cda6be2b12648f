"""ROS parameters <-> the nested sections of the shared configuration.

The launcher writes the whole shared configuration as one ``ros__parameters`` YAML
(``/**: {ros__parameters: {bearing: {...}, lubricant: {...}, ...}}``); a node created
with ``automatically_declare_parameters_from_overrides=True`` then holds dotted
parameters (``bearing.contact.slices``) which :func:`sections_from_node` folds back
into the nested dict that the physics packages' ``from_config`` constructors read.
"""
from __future__ import annotations

from typing import Any, Iterable

import yaml

from ..preset import PRESET_ENV, preset_file  # noqa: F401 (PRESET_ENV: the name nodes document)


def nest(flat: dict[str, Any]) -> dict[str, Any]:
    """Dotted names -> nested dicts.

    >>> nest({"bearing.contact.slices": 20, "bearing.roller_count": 17, "model": "dry"})
    {'bearing': {'contact': {'slices': 20}, 'roller_count': 17}, 'model': 'dry'}
    """
    out: dict[str, Any] = {}
    for name, value in flat.items():
        *parents, leaf = name.split(".")
        d = out
        for p in parents:
            d = d.setdefault(p, {})
        d[leaf] = value
    return out


def flatten(nested: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested dicts -> dotted names (inverse of :func:`nest`).

    >>> flatten({"a": {"b": 1, "c": {"d": [1.0, 2.0]}}})
    {'a.b': 1, 'a.c.d': [1.0, 2.0]}
    """
    out: dict[str, Any] = {}
    for key, value in nested.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def sections_from_node(node, sections: Iterable[str]) -> dict[str, Any]:
    """The given top-level sections of the node's parameters, as nested dicts."""
    flat = {}
    for section in sections:
        for name, param in node.get_parameters_by_prefix(section).items():
            value = param.value
            if isinstance(value, (list, tuple)) or hasattr(value, "tolist"):
                value = list(value)
            flat[f"{section}.{name}"] = value
    return nest(flat)


def _without_nulls(nested: dict[str, Any]) -> dict[str, Any]:
    return {k: _without_nulls(v) if isinstance(v, dict) else v
            for k, v in nested.items() if v is not None}


def params_document(raw_config: dict[str, Any], node_name: str = "/**",
                    extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """A ``ros__parameters`` document holding the shared configuration (and extras).

    A field set to null (an optional field left unset, e.g.
    ``shaft.pinion_section_diameter``) is left out: a ROS parameter has no null value,
    and the node's configuration model gives the absent field its default, None.

    >>> params_document({"shaft": {"seat_length": 0.017, "pinion_section_diameter": None}})
    {'/**': {'ros__parameters': {'shaft': {'seat_length': 0.017}}}}
    """
    params = _without_nulls(dict(raw_config))
    params.update(extra or {})
    return {node_name: {"ros__parameters": params}}


def sections_or_preset(node, sections: Iterable[str]) -> dict[str, Any]:
    """:func:`sections_from_node`, or the preset's sections when the node got none.

    A node started by hand (``ros2 run pkg node``) without ``--params-file`` runs on
    the preset; with a parameters file, its sections are used as given (the physics
    packages' validation names any missing field).
    """
    sections = tuple(sections)
    raw = sections_from_node(node, sections)
    if raw:
        return raw
    path = preset_file()
    if path is None or not path.is_file():
        raise ValueError(f"{node.get_name()}: no parameters of the sections {list(sections)} and "
                         f"no preset configuration found ({PRESET_ENV} unset, tribosim's "
                         f"data/paper.yaml absent); pass --ros-args --params-file FILE (`tribosim params` "
                         f"writes one)")
    data = yaml.safe_load(path.read_text()) or {}
    node.get_logger().info(f"no parameters given: using the preset {path} (use_sim_time on)")
    from rclpy.parameter import Parameter  # rclpy here: the launcher writes parameter files without ROS

    # the nodes of a run share the master's simulated clock (what `tribosim params` sets)
    node.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, True)])
    return {k: data[k] for k in sections if k in data}
