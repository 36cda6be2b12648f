"""ROS 2 type definitions for MCAP: ``ros2msg`` schema text and RIHS01 type hashes.

A recorded channel needs the full definition of its type (MCAP schema encoding
``ros2msg``) so that any reader can decode the CDR bytes without the interface
packages installed, and the type's RIHS01 hash (``topic_type_hash`` channel metadata,
``type_description_hash`` in ``metadata.yaml``) so that a reader can tell whether the
recorded type is the one it has.

Both come from what ``rosidl`` installs for every interface package:
``share/<pkg>/<msg|srv>/<Name>.json`` holds the type description of a type and of
every type it references (fields with numeric type ids) plus their hashes, and
``share/<pkg>/msg/<Name>.msg`` (``.srv``) the original text with comments and
constants.

Schema text layout (the rosbag2 / Foxglove convention)::

    <text of the top-level type>
    ================================================================================
    MSG: pkg/Dependency
    <text of the dependency>
    ...

each dependency once, depth-first in field order, named ``pkg/Name`` (never
``pkg/msg/Name``, which the Foxglove parser rejects). The text of a type is its
``.msg`` file (or its half of the ``.srv`` file) when installed, otherwise it is
generated from the type description -- which is the only source for the service
event types (``<Srv>_Event``: ``service_msgs/ServiceEventInfo info``,
``<Srv>_Request[<=1] request``, ``<Srv>_Response[<=1] response``).
Nothing here imports rclpy.
"""
from __future__ import annotations

import functools
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path

#: The separator line between definitions in a ros2msg schema (exactly 80 '=').
SEPARATOR = "=" * 80

#: Field type ids of ``type_description_interfaces/msg/FieldType`` (the value modulo 48)
#: and their ``.msg`` names. 1 = nested type; 19..22 are strings with a size.
_PRIMITIVE_NAMES = {
    2: "int8", 3: "uint8", 4: "int16", 5: "uint16", 6: "int32", 7: "uint32",
    8: "int64", 9: "uint64", 10: "float32", 11: "float64", 13: "char", 14: "wchar",
    15: "bool", 16: "byte", 17: "string", 18: "wstring",
}
_NESTED = 1
_LONG_DOUBLE = 12
_FIXED_STRING, _FIXED_WSTRING, _BOUNDED_STRING, _BOUNDED_WSTRING = 19, 20, 21, 22
#: Sequence kinds: type_id // 48.
_SINGLE, _ARRAY, _BOUNDED_SEQUENCE, _UNBOUNDED_SEQUENCE = 0, 1, 2, 3

_SERVICE_PARTS = ("_Request", "_Response", "_Event")


def normalize_type_name(type_name: str) -> str:
    """``pkg/Name`` or ``pkg/msg/Name`` -> ``pkg/msg/Name`` (the ROS 2 topic type form).

    >>> normalize_type_name("std_msgs/Header")
    'std_msgs/msg/Header'
    >>> normalize_type_name("tribo_interfaces/srv/ComputeBearingForces_Event")
    'tribo_interfaces/srv/ComputeBearingForces_Event'
    """
    parts = type_name.split("/")
    if len(parts) == 2 and all(parts):
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 3 and all(parts):
        return type_name
    raise ValueError(f"type name {type_name!r}: expected 'pkg/Name' or 'pkg/msg/Name'")


def short_type_name(type_name: str) -> str:
    """``pkg/ns/Name`` -> ``pkg/Name``, the form used after ``MSG:`` and in field types.

    >>> short_type_name("builtin_interfaces/msg/Time")
    'builtin_interfaces/Time'
    """
    pkg, _, name = normalize_type_name(type_name).split("/")
    return f"{pkg}/{name}"


def _prefixes() -> list[Path]:
    """Install prefixes to search: ``AMENT_PREFIX_PATH`` entries, then this Python's."""
    paths = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    paths.append(Path(sys.prefix))
    return paths


def share_directory(package: str) -> Path:
    """The ``share/<package>`` directory of an installed interface package.

    Raises
    ------
    LookupError
        If no prefix has it.
    """
    for prefix in _prefixes():
        d = prefix / "share" / package
        if d.is_dir():
            return d
    raise LookupError(f"interface package {package!r} not found under "
                      f"{[str(p) for p in _prefixes()]} (share/{package})")


@dataclass(frozen=True)
class FieldSpec:
    """One field of a type description.

    Attributes
    ----------
    name : str
    type_id : int
        ``type_description_interfaces/msg/FieldType`` id.
    capacity : int
        Array size or sequence bound (0 when unbounded / not an array).
    string_capacity : int
        Bound of a bounded string (0 when unbounded).
    nested_type_name : str
        ``pkg/ns/Name`` of a nested type, "" for primitives.
    default_value : str
        Default in ``.msg`` syntax, "" when none.
    """

    name: str
    type_id: int
    capacity: int
    string_capacity: int
    nested_type_name: str
    default_value: str

    @property
    def msg_type(self) -> str:
        """The field's type in ``.msg`` syntax, e.g. ``float64[]``, ``pkg/Name[<=1]``."""
        base_id, kind = self.type_id % 48, self.type_id // 48
        if base_id == _NESTED:
            base = short_type_name(self.nested_type_name)
        elif base_id in _PRIMITIVE_NAMES:
            base = _PRIMITIVE_NAMES[base_id]
        elif base_id in (_FIXED_STRING, _BOUNDED_STRING):
            base = f"string<={self.string_capacity}"
        elif base_id in (_FIXED_WSTRING, _BOUNDED_WSTRING):
            base = f"wstring<={self.string_capacity}"
        elif base_id == _LONG_DOUBLE:
            raise ValueError(f"field {self.name!r}: long double has no .msg equivalent")
        else:
            raise ValueError(f"field {self.name!r}: unknown field type id {self.type_id}")
        suffix = {_SINGLE: "", _ARRAY: f"[{self.capacity}]",
                  _BOUNDED_SEQUENCE: f"[<={self.capacity}]", _UNBOUNDED_SEQUENCE: "[]"}[kind]
        return base + suffix

    @property
    def msg_line(self) -> str:
        """The field as a ``.msg`` line: ``type name [default]``."""
        line = f"{self.msg_type} {self.name}"
        return f"{line} {self.default_value}" if self.default_value else line


@dataclass(frozen=True)
class TypeDescription:
    """The description of one type: its fields, its RIHS01 hash.

    Attributes
    ----------
    type_name : str
        ``pkg/ns/Name``.
    fields : tuple of FieldSpec
    type_hash : str
        ``RIHS01_<64 hex>``.
    """

    type_name: str
    fields: tuple[FieldSpec, ...]
    type_hash: str

    @property
    def dependencies(self) -> list[str]:
        """Nested types referenced by the fields, in field order, once each."""
        seen: list[str] = []
        for f in self.fields:
            if f.type_id % 48 == _NESTED and f.nested_type_name not in seen:
                seen.append(f.nested_type_name)
        return seen

    def generated_msg_text(self) -> str:
        """``.msg`` text generated from the description (fields only, no constants)."""
        return "\n".join(f.msg_line for f in self.fields) + "\n"


def _parse_description(raw: dict, hashes: dict[str, str]) -> TypeDescription:
    fields = tuple(
        FieldSpec(name=f["name"], type_id=int(f["type"]["type_id"]),
                  capacity=int(f["type"]["capacity"]),
                  string_capacity=int(f["type"]["string_capacity"]),
                  nested_type_name=f["type"]["nested_type_name"],
                  default_value=f.get("default_value", ""))
        for f in raw["fields"])
    return TypeDescription(raw["type_name"], fields, hashes.get(raw["type_name"], ""))


@functools.lru_cache(maxsize=None)
def _load_json(path: str) -> dict[str, TypeDescription]:
    """All type descriptions (top level and referenced) of one rosidl JSON file."""
    with open(path) as fh:
        doc = json.load(fh)
    hashes = {h["type_name"]: h["hash_string"] for h in doc.get("type_hashes", [])}
    msg = doc["type_description_msg"]
    out = {}
    for raw in [msg["type_description"], *msg["referenced_type_descriptions"]]:
        d = _parse_description(raw, hashes)
        out[d.type_name] = d
    return out


def _json_candidates(type_name: str) -> list[Path]:
    pkg, ns, name = normalize_type_name(type_name).split("/")
    share = share_directory(pkg)
    paths = [share / ns / f"{name}.json"]
    for part in _SERVICE_PARTS:
        if name.endswith(part):
            paths.append(share / ns / f"{name[: -len(part)]}.json")
    return paths


@functools.lru_cache(maxsize=None)
def type_description(type_name: str) -> TypeDescription:
    """The installed description of a type (``pkg/Name`` or ``pkg/ns/Name``).

    Service request, response and event types are found in their service's JSON.

    Raises
    ------
    LookupError
        If the interface package or the type is not installed.
    """
    full = normalize_type_name(type_name)
    for path in _json_candidates(full):
        if path.is_file():
            found = _load_json(str(path)).get(full)
            if found is not None:
                return found
    raise LookupError(f"type {full!r}: no type description installed "
                      f"(looked in {[str(p) for p in _json_candidates(full)]})")


def type_hash(type_name: str) -> str:
    """RIHS01 hash of an installed type, e.g. for ``topic_type_hash``.

    >>> type_hash("builtin_interfaces/msg/Time")
    'RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197'
    """
    return type_description(type_name).type_hash


def _srv_part_text(srv_file: Path, part: str) -> str | None:
    """The request (before ``---``) or response (after) half of a ``.srv`` file."""
    halves = [[]]
    for line in srv_file.read_text().splitlines():
        if line.strip() == "---":
            halves.append([])
        else:
            halves[-1].append(line)
    if len(halves) != 2:
        return None
    return "\n".join(halves[0 if part == "_Request" else 1]).strip("\n") + "\n"


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The ``.msg`` text of one type (no dependencies).

    The installed ``.msg`` file, or the request/response half of the ``.srv`` file,
    keeps comments and constants; otherwise (service events, or only the JSON
    installed) the text is generated from the type description.
    """
    pkg, ns, name = normalize_type_name(type_name).split("/")
    try:
        share = share_directory(pkg)
    except LookupError:
        share = None
    if share is not None:
        msg_file = share / ns / f"{name}.msg"
        if msg_file.is_file():
            return msg_file.read_text().rstrip("\n") + "\n"
        for part in ("_Request", "_Response"):
            srv_file = share / ns / f"{name[: -len(part)]}.srv"
            if name.endswith(part) and srv_file.is_file():
                text = _srv_part_text(srv_file, part)
                if text is not None:
                    return text
    return type_description(type_name).generated_msg_text()


def dependency_closure(type_name: str) -> list[str]:
    """Every type a type references, recursively, once each, depth-first in field order
    (``pkg/ns/Name``; the type itself excluded)."""
    order: list[str] = []
    root = normalize_type_name(type_name)

    def visit(name: str) -> None:
        for dep in type_description(name).dependencies:
            if dep != root and dep not in order:
                order.append(dep)
                visit(dep)

    visit(root)
    return order


@functools.lru_cache(maxsize=None)
def message_definition(type_name: str) -> str:
    """Full ``ros2msg`` schema text of a type: its text, then each dependency's.

    >>> lines = message_definition("rosgraph_msgs/msg/Clock").splitlines()
    >>> lines[lines.index(SEPARATOR) + 1]
    'MSG: builtin_interfaces/Time'
    """
    parts = [msg_text(type_name).rstrip("\n")]
    for dep in dependency_closure(type_name):
        parts.append(f"{SEPARATOR}\nMSG: {short_type_name(dep)}\n{msg_text(dep).rstrip()}")
    return "\n".join(parts) + "\n"
