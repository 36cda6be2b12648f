"""Turning pydantic validation errors into the project's ``ValueError`` messages.

Every message part reads ``section.field = value: what was expected`` so a user
can find the offending line of the YAML file. The shaft package and tribosim use
this formatter too (physics packages must not import tribosim, which depends on them).
"""
from __future__ import annotations

import math

from pydantic import ValidationError


def format_validation_error(exc: ValidationError, section: str = "") -> str:
    """One ``section.field = value: message`` part per error, joined by ``"; "``.

    Parameters
    ----------
    exc : pydantic.ValidationError
        The error raised by ``model_validate``.
    section : str
        Dotted prefix (the YAML section), may be empty.

    Returns
    -------
    str
    """
    parts = []
    for err in exc.errors():
        loc = ".".join(str(p) for p in (section, *err["loc"]) if p != "")
        value = err.get("input")
        msg = err["msg"]
        # pydantic prefixes messages of plain ValueErrors raised in validators
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        parts.append(f"{loc} = {value!r}: {msg}")
    return "; ".join(parts)


def require_finite(name: str, value: float) -> float:
    """Return ``float(value)`` or raise ``ValueError`` naming ``name`` if not finite.

    >>> require_finite("speed", 2.0)
    2.0
    """
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r}: expected a finite number")
    return v
