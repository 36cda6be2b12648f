"""Turn pydantic validation errors into one readable ``ValueError`` message.

The physics packages must not import :mod:`tribosim`, so this small formatter is
repeated here (same output format as ``tribosim.config.format_validation_error``):
one ``section.field = value: message`` part per error.
"""
from __future__ import annotations

from pydantic import ValidationError


def format_validation_error(exc: ValidationError, section: str = "") -> str:
    """One ``section.field = value: message`` part per error, joined by ``"; "``.

    Parameters
    ----------
    exc : pydantic.ValidationError
        The error raised by ``model_validate``.
    section : str
        Dotted prefix naming the configuration section (e.g. ``"shaft"``).

    Returns
    -------
    str
    """
    parts = []
    for err in exc.errors():
        loc = ".".join(str(p) for p in (section, *err["loc"]) if p != "")
        parts.append(f"{loc} = {err.get('input')!r}: {err['msg']}")
    return "; ".join(parts)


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
