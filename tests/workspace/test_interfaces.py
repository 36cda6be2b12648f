"""The interface package: it imports, its fields carry the documented types and
units, and every message round-trips through rclpy's CDR serialisation."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from tribo_interfaces.msg import BearingForces, BearingKinematics, ExcitationState
from tribo_interfaces.srv import ComputeBearingForces

MSG_DIR = Path(__file__).resolve().parents[2] / "msg_defs"


def _kinematics() -> BearingKinematics:
    k = BearingKinematics()
    k.header.stamp.sec = 1
    k.header.stamp.nanosec = 250_000_000
    k.header.frame_id = "shaft"
    k.step = 250_000
    k.time = 1.25
    k.y = [1.0e-6, -2.5e-6]
    k.z = [math.pi * 1e-7, 0.0]
    k.ydot = [1e-3, -1e-3]
    k.zdot = [0.0, 5e-4]
    k.shaft_speed = [1308.996938995747] * 2
    k.shaft_angle = [1636.2461737446838] * 2
    return k


def _forces() -> BearingForces:
    f = BearingForces()
    f.step = 7
    f.status = BearingForces.STATUS_NOT_CONVERGED
    f.message = "bearing 1: film iteration reached 50 iterations"
    f.force_y = [-1500.25, 12.0]
    f.force_z = [-0.1, 3.0e3]
    f.stiffness = list(np.arange(8.0) * 1e8)
    f.damping = list(np.arange(8.0) * 1e3)
    f.film_iterations = [3, 50]
    f.film_converged = [True, False]
    f.min_film_thickness = [1.2e-6, 4.15e-6]
    f.max_contact_force = [800.0, 1e-3]
    f.roller_count = 17
    f.roller_table = list(np.linspace(0.0, 1.0, 7 * 2 * 17) * 3.0)
    return f


def _assert_same(a, b):
    """Field-by-field comparison of decoded values (CDR bytes carry uninitialised
    padding, so bytes are never compared)."""
    assert type(a) is type(b)
    for field in a.get_fields_and_field_types():
        va, vb = getattr(a, field), getattr(b, field)
        if hasattr(va, "get_fields_and_field_types"):
            _assert_same(va, vb)
        elif isinstance(va, list) and va and hasattr(va[0], "get_fields_and_field_types"):
            assert len(va) == len(vb)
            for xa, xb in zip(va, vb):
                _assert_same(xa, xb)
        else:
            assert list(np.atleast_1d(va)) == list(np.atleast_1d(vb)), field


@pytest.mark.parametrize("make", [_kinematics, _forces])
def test_round_trip_through_cdr(make):
    msg = make()
    back = deserialize_message(serialize_message(msg), type(msg))
    _assert_same(msg, back)


def test_excitation_state_round_trip():
    e = ExcitationState()
    e.step, e.time = 3, 1.5e-5
    e.shaft_speed, e.shaft_angle = 2199.114857512855, 0.033
    e.motor_torque_mean, e.motor_torque = 24.555, 25.1
    e.mesh_force_tangential, e.mesh_force_radial = 722.2, 262.9
    e.force_y, e.force_z, e.torque_x = 722.2, 262.9, 25.1
    back = deserialize_message(serialize_message(e), ExcitationState)
    _assert_same(e, back)


def test_float64_values_cross_exactly():
    """The ROS and in-process co-simulations must agree bit for bit: float64 fields
    carry every bit of a double, including subnormals and signed zeros."""
    k = BearingKinematics()
    values = [5e-324, -0.0, 1.0 / 3.0, np.nextafter(1.0, 2.0), 1.7976931348623157e308]
    k.y = values
    back = deserialize_message(serialize_message(k), BearingKinematics)
    assert [v.hex() for v in back.y] == [float(v).hex() for v in values]


def test_service_type_carries_request_and_response():
    req = ComputeBearingForces.Request()
    req.kinematics = _kinematics()
    req.want_rollers = True
    back = deserialize_message(serialize_message(req), ComputeBearingForces.Request)
    _assert_same(req, back)
    resp = ComputeBearingForces.Response()
    resp.forces = _forces()
    _assert_same(resp, deserialize_message(serialize_message(resp), ComputeBearingForces.Response))


def test_status_constants():
    assert (BearingForces.STATUS_OK, BearingForces.STATUS_BAD_INPUT,
            BearingForces.STATUS_NOT_CONVERGED) == (0, 1, 2)
    from tribo_common import bearing_exchange as interface
    assert interface.STATUS_OK == BearingForces.STATUS_OK
    assert interface.STATUS_BAD_INPUT == BearingForces.STATUS_BAD_INPUT
    assert interface.STATUS_NOT_CONVERGED == BearingForces.STATUS_NOT_CONVERGED


@pytest.mark.parametrize("path", sorted(MSG_DIR.glob("*/*.*sg")) + sorted(MSG_DIR.glob("srv/*.srv")))
def test_every_field_states_its_unit_or_meaning(path):
    """Every field line of the interface files carries a comment (unit or meaning)."""
    for line in path.read_text().splitlines():
        code = line.split("#", 1)[0].strip()
        if code and code != "---" and "=" not in code.split()[-1]:
            assert "#" in line, f"{path.name}: field without a comment: {line!r}"
