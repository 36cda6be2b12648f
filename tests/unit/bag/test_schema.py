"""ros2msg schema text and type hashes generated from the installed interfaces.

Reference for decoding: rclpy's own serializer (what the nodes put on the wire) --
every schema must let mcap-ros2-support decode rclpy's bytes to the same values.
Reference for the JSON -> .msg mapping: the installed .msg files, parsed by the
rosidl parser that mcap-ros2-support vendors.
"""
from __future__ import annotations

import math
import re

import pytest
from mcap_ros2._vendor.rosidl_adapter.parser import parse_message_string
from rclpy.serialization import serialize_message

from tribosim.bag import schema
from tribosim.bag.flatten import flatten
from tribosim.bag.reader import ros2msg_decoder
from tribosim.bag.typesupport import message_class

RUN_TYPES = [
    "rosgraph_msgs/msg/Clock",
    "tribo_interfaces/msg/ExcitationState",
    "tribo_interfaces/msg/BearingKinematics",
    "tribo_interfaces/msg/RollerStatesStamped",
    "tribo_interfaces/msg/BearingForces",
    "tribo_interfaces/srv/ComputeBearingForces_Event",
    "tribo_interfaces/srv/ComputeBearingForces_Request",
    "tribo_interfaces/srv/ComputeBearingForces_Response",
    "std_msgs/msg/Header",
    "std_msgs/msg/String",
    "service_msgs/msg/ServiceEventInfo",
]
MSG_FILES = [t for t in RUN_TYPES if "/msg/" in t]


class _Schema:
    def __init__(self, name, text):
        self.name, self.data, self.encoding = name, text.encode(), "ros2msg"


class _Channel:
    topic, message_encoding = "/t", "cdr"


def decode(type_name: str, data: bytes):
    return ros2msg_decoder(_Schema(type_name, schema.message_definition(type_name)), _Channel())(data)


def sample(type_name: str):
    """A message of the type with non-default values in every field."""
    from rosgraph_msgs.msg import Clock
    from tribo_interfaces.msg import (BearingForces, BearingKinematics, ExcitationState,
                                      RollerStatesStamped)
    from tribo_interfaces.srv import ComputeBearingForces

    def kin():
        k = BearingKinematics(step=12345678901, time=1.0 / 3.0)
        k.header.stamp.sec, k.header.stamp.nanosec = 7, 999_999_999
        k.header.frame_id = "shaft"
        k.y, k.z = [1.0e-6, -2.5e-7], [math.pi, -0.0]
        k.ydot, k.zdot = [1e-300, -1e300], [0.1, 0.2]
        k.shaft_speed, k.shaft_angle = [2199.1, 2199.1], [1e9, -1e-9]
        return k

    def rollers(msg):
        """7 rows x 2 bearings x 17 rollers, every value its own."""
        msg.roller_count = 17
        msg.roller_table = [(r + 1) * 10.0 ** (r - 3) + 1e-3 * b + 1e-6 * j ** 2
                            for r in range(7) for b in range(2) for j in range(17)]
        return msg

    def forces():
        f = BearingForces(step=99, status=2, message="capped at 50 iterations")
        f.header.stamp.sec = 1
        f.force_y, f.force_z = [-1500.25, 3.0], [7.5, -8.0]
        f.stiffness = [1e8, -2e6, 3e6, 4e8] * 2
        f.damping = [1e3, 2.0, 3.0, 4e3] * 2
        f.film_iterations = [4, 4294967295]
        f.film_converged = [True, False]
        f.min_film_thickness = [4.15e-6, 1e-9]
        f.max_contact_force = [800.0, 0.0]
        return rollers(f)

    if type_name == "rosgraph_msgs/msg/Clock":
        c = Clock()
        c.clock.sec, c.clock.nanosec = -3, 5
        return c
    if type_name == "tribo_interfaces/msg/ExcitationState":
        e = ExcitationState(step=3, time=1.5e-5, shaft_speed=2199.0, shaft_angle=0.033,
                            motor_torque_mean=24.5, motor_torque=25.0, mesh_force_tangential=1441.2,
                            mesh_force_radial=524.6, force_y=1441.2, force_z=524.6, torque_x=-25.0)
        e.header.frame_id = "shaft"
        return e
    if type_name == "tribo_interfaces/msg/BearingKinematics":
        return kin()
    if type_name == "tribo_interfaces/msg/RollerStatesStamped":
        return rollers(RollerStatesStamped(step=10))
    if type_name == "tribo_interfaces/msg/BearingForces":
        return forces()
    if type_name.endswith("_Request"):
        return ComputeBearingForces.Request(kinematics=kin(), want_rollers=True)
    if type_name.endswith("_Response"):
        return ComputeBearingForces.Response(forces=forces())
    if type_name.endswith("_Event"):
        ev = ComputeBearingForces.Event()
        ev.info.event_type = 2
        ev.info.sequence_number = -42
        ev.info.client_gid = list(range(200, 216))
        ev.info.stamp.sec = 1_797_000_000
        ev.response = [ComputeBearingForces.Response(forces=forces())]
        return ev
    cls = message_class(type_name)
    return cls()


@pytest.mark.parametrize("type_name", RUN_TYPES)
def test_schema_decodes_rclpy_bytes_to_the_same_values(type_name):
    msg = sample(type_name)
    decoded = decode(type_name, serialize_message(msg))
    assert flatten(decoded) == flatten(msg)


def test_service_event_with_request_decodes():
    from tribo_interfaces.srv import ComputeBearingForces
    ev = ComputeBearingForces.Event()
    ev.info.event_type = 1
    ev.request = [sample("tribo_interfaces/srv/ComputeBearingForces_Request")]
    decoded = decode("tribo_interfaces/srv/ComputeBearingForces_Event", serialize_message(ev))
    assert len(decoded.request) == 1 and len(decoded.response) == 0
    assert list(decoded.request[0].kinematics.y) == [1.0e-6, -2.5e-7]
    assert decoded.request[0].want_rollers is True


@pytest.mark.parametrize("type_name", RUN_TYPES)
def test_layout_of_the_schema_text(type_name):
    text = schema.message_definition(type_name)
    sections = text.split("\n" + "=" * 80 + "\n")
    # separator lines are exactly 80 '=' and nothing else uses 3 or more '=' at line start
    assert all(len(line) == 80 for line in text.splitlines() if line.startswith("==="))
    names = [s.splitlines()[0] for s in sections[1:]]
    assert all(re.fullmatch(r"MSG: [a-z_]+/[A-Za-z0-9_]+", n) for n in names), names
    assert len(names) == len(set(names)), "a dependency appears twice"
    # the first section is the type's own text
    assert sections[0].rstrip("\n") == schema.msg_text(type_name).rstrip("\n")


def test_event_schema_lists_every_nested_type_once():
    text = schema.message_definition("tribo_interfaces/srv/ComputeBearingForces_Event")
    names = re.findall(r"^MSG: (\S+)$", text, flags=re.MULTILINE)
    assert sorted(names) == sorted([
        "service_msgs/ServiceEventInfo", "builtin_interfaces/Time",
        "tribo_interfaces/ComputeBearingForces_Request", "tribo_interfaces/BearingKinematics",
        "std_msgs/Header", "tribo_interfaces/ComputeBearingForces_Response",
        "tribo_interfaces/BearingForces"])
    first = text.split("\n" + "=" * 80 + "\n")[0].splitlines()
    assert first == ["service_msgs/ServiceEventInfo info",
                     "tribo_interfaces/ComputeBearingForces_Request[<=1] request",
                     "tribo_interfaces/ComputeBearingForces_Response[<=1] response"]


def _fields(pkg, name, text):
    spec = parse_message_string(pkg, name, text)
    out = []
    for f in spec.fields:
        t = f.type
        base = t.type if t.is_primitive_type() else f"{t.pkg_name}/{t.type}"
        if base == "char":          # .msg 'char' is uint8 on the wire and in the description
            base = "uint8"
        suffix = ""
        if t.is_array:
            suffix = (f"[{t.array_size}]" if t.is_fixed_size_array() else
                      f"[<={t.array_size}]" if t.is_upper_bound else "[]")
        out.append((f.name, base + suffix))
    return out


@pytest.mark.parametrize("type_name", MSG_FILES)
def test_text_generated_from_the_description_has_the_msg_files_fields(type_name):
    pkg, _, name = type_name.split("/")
    from_file = _fields(pkg, name, schema.msg_text(type_name))
    generated = _fields(pkg, name, schema.type_description(type_name).generated_msg_text())
    assert generated == from_file


@pytest.mark.parametrize("type_id, cap, scap, nested, expected", [
    (11, 0, 0, "", "float64"), (155, 0, 0, "", "float64[]"), (59, 3, 0, "", "float64[3]"),
    (107, 5, 0, "", "float64[<=5]"), (51, 16, 0, "", "uint8[16]"), (17, 0, 0, "", "string"),
    (21, 0, 8, "", "string<=8"), (69, 2, 8, "", "string<=8[2]"), (15, 0, 0, "", "bool"),
    (1, 0, 0, "std_msgs/msg/Header", "std_msgs/Header"),
    (97, 1, 0, "pkg/srv/S_Request", "pkg/S_Request[<=1]"),
    (145, 0, 0, "pkg/msg/M", "pkg/M[]"), (16, 0, 0, "", "byte"), (9, 0, 0, "", "uint64"),
])
def test_field_type_ids_map_to_msg_syntax(type_id, cap, scap, nested, expected):
    f = schema.FieldSpec("x", type_id, cap, scap, nested, "")
    assert f.msg_type == expected


def test_long_double_and_unknown_ids_are_rejected():
    with pytest.raises(ValueError, match="long double"):
        _ = schema.FieldSpec("x", 12, 0, 0, "", "").msg_type
    with pytest.raises(ValueError, match="unknown field type id 47"):
        _ = schema.FieldSpec("x", 47, 0, 0, "", "").msg_type


def test_type_hashes_are_rihs01_and_distinct():
    hashes = {t: schema.type_hash(t) for t in RUN_TYPES}
    assert all(re.fullmatch(r"RIHS01_[0-9a-f]{64}", h) for h in hashes.values())
    assert len(set(hashes.values())) == len(hashes)


def test_unknown_types_and_bad_names():
    with pytest.raises(ValueError, match="expected 'pkg/Name'"):
        schema.normalize_type_name("Header")
    with pytest.raises(LookupError, match="no_such_pkg"):
        schema.type_description("no_such_pkg/msg/X")
    with pytest.raises(LookupError, match="tribo_interfaces/msg/Nope"):
        schema.type_description("tribo_interfaces/Nope")
