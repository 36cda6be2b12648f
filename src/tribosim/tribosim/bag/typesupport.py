"""The generated Python class of a ROS 2 type name (what rclpy needs to subscribe,
publish or deserialise), without ``rosidl_runtime_py`` (not on PyPI).

Service parts are attributes of the service class: ``pkg/srv/Name_Event`` is
``pkg.srv.Name.Event`` (likewise ``_Request``, ``_Response``).
"""
from __future__ import annotations

import functools
import importlib

from .schema import normalize_type_name

_SERVICE_PARTS = {"_Request": "Request", "_Response": "Response", "_Event": "Event"}


@functools.lru_cache(maxsize=None)
def message_class(type_name: str) -> type:
    """``pkg/ns/Name`` (or ``pkg/Name``) -> its generated Python message class.

    Raises
    ------
    ValueError
        If the package or type is not importable.
    """
    pkg, ns, name = normalize_type_name(type_name).split("/")
    try:
        module = importlib.import_module(f"{pkg}.{ns}")
    except ImportError as exc:
        raise ValueError(f"type {type_name!r}: Python package {pkg}.{ns} not importable ({exc})") from None
    if hasattr(module, name):
        return getattr(module, name)
    for suffix, attr in _SERVICE_PARTS.items():
        if name.endswith(suffix) and hasattr(module, name[: -len(suffix)]):
            return getattr(getattr(module, name[: -len(suffix)]), attr)
    raise ValueError(f"type {type_name!r}: {pkg}.{ns} has no {name}")


@functools.lru_cache(maxsize=None)
def service_class(type_name: str) -> type:
    """``pkg/srv/Name`` -> the generated service class."""
    pkg, ns, name = normalize_type_name(type_name).split("/")
    try:
        return getattr(importlib.import_module(f"{pkg}.{ns}"), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"service type {type_name!r} not importable ({exc})") from None
