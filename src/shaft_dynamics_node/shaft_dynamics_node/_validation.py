"""Validation helpers of the shaft package.

The error formatter (one ``section.field = value: message`` part per error) is the
bearing package's, shared by the shaft package and tribosim.
"""
from __future__ import annotations

from tribo_bearing_node._validation import format_validation_error  # noqa: F401 (re-export)


def section(raw: dict, name: str) -> dict:
    """Return ``raw[name]`` (dotted names allowed), ``{}`` when absent.

    Raises
    ------
    ValueError
        If the entry exists but is not a mapping.
    """
    node = raw
    for key in name.split("."):
        if node is None:
            return {}
        if not isinstance(node, dict):
            raise ValueError(f"{name} = {node!r}: expected a mapping")
        node = node.get(key)
    if node is None:
        return {}
    if not isinstance(node, dict):
        raise ValueError(f"{name} = {node!r}: expected a mapping of fields")
    return node
