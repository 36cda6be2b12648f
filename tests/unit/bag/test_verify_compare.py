"""Field-by-field comparison of bearing responses (the core of ``bag verify``).

Expected deviations are computed by hand from the definitions in tribosim.bag.verify.
"""
from __future__ import annotations

import math
from types import SimpleNamespace as N

import pytest
from tribo_interfaces.srv import ComputeBearingForces

from tribosim.bag.verify import compare_responses, to_message


def response(fy=(-1500.0, 20.0), k=(1e8, 0.0, 0.0, 2e8), status=0, iters=(4, 4), rollers=0):
    r = ComputeBearingForces.Response()
    f = r.forces
    f.step = 7
    f.status = status
    f.force_y = list(fy)
    f.force_z = [0.0, 0.0]
    f.stiffness = list(k) * 2
    f.film_iterations = list(iters)
    f.film_converged = [True, True]
    if rollers:     # rows x bearings x 3 rollers: contact forces 1, 2, 3 N, the rest 0
        row = f.ROLLER_CONTACT_FORCE
        f.roller_count = 3
        f.roller_table = [float(j + 1) if r == row else 0.0
                          for r in range(f.ROLLER_ROWS) for _ in range(rollers) for j in range(3)]
    return r


def test_identical_responses_deviate_by_zero():
    d = compare_responses(response(), response())
    assert all(not v["exceeds"] for v in d.values())
    assert d["forces.force_y"]["abs"] == 0.0 and d["forces.force_y"]["rel"] == 0.0
    assert d["forces.status"]["exact"] and not d["forces.force_y"]["exact"]


def test_relative_deviation_is_against_the_fields_magnitude_at_the_step():
    # bearing 1's small component changes by 0.3 N; the field's magnitude is 1500 N
    d = compare_responses(response(), response(fy=(-1500.0, 20.3)), rtol=1e-9)
    assert math.isclose(d["forces.force_y"]["abs"], 0.3, rel_tol=1e-12)
    assert math.isclose(d["forces.force_y"]["rel"], 0.3 / 1500.0, rel_tol=1e-12)
    assert d["forces.force_y"]["exceeds"]
    assert not compare_responses(response(), response(fy=(-1500.0, 20.3)), rtol=1e-3)[
        "forces.force_y"]["exceeds"]
    # atol admits it too (both conditions must be exceeded)
    assert not compare_responses(response(), response(fy=(-1500.0, 20.3)), rtol=0.0, atol=0.5)[
        "forces.force_y"]["exceeds"]


def test_a_zero_field_that_becomes_nonzero_exceeds():
    d = compare_responses(response(fy=(0.0, 0.0)), response(fy=(0.0, 1e-12)))
    assert d["forces.force_y"]["rel"] == math.inf and d["forces.force_y"]["exceeds"]


def test_exact_fields_and_length_changes():
    d = compare_responses(response(), response(status=2, iters=(4, 5)))
    assert d["forces.status"]["exceeds"] and d["forces.status"]["abs"] == 2.0
    assert d["forces.film_iterations"]["exceeds"] and "forces.film_iterations[1]" in \
        d["forces.film_iterations"]["note"]
    d = compare_responses(response(fy=(-1.0, 2.0)), response(fy=(-1.0, 2.0, 3.0)))
    assert d["forces.force_y"]["exceeds"] and d["forces.force_y"]["note"] == "2 values recorded, 3 returned"


def test_ignored_fields_are_not_compared_and_rollers_group_over_bearings():
    d = compare_responses(response(iters=(4, 4)), response(iters=(9, 9)),
                          ignore=["forces.film_iterations"])
    assert "forces.film_iterations" not in d
    a, b = response(rollers=2), response(rollers=2)
    row, n = b.forces.ROLLER_CONTACT_FORCE, 2
    b.forces.roller_table[(row * n + 1) * 3 + 2] = 3.5      # bearing 1, roller 2: 3 -> 3.5 N
    d = compare_responses(a, b)
    assert d["forces.rollers.contact_force"]["abs"] == 0.5
    assert math.isclose(d["forces.rollers.contact_force"]["rel"], 0.5 / 3.0)


def test_nan_equal_to_nan_but_not_to_a_number():
    assert not compare_responses(response(fy=(math.nan, 1.0)), response(fy=(math.nan, 1.0)))[
        "forces.force_y"]["exceeds"]
    d = compare_responses(response(fy=(1.0, 1.0)), response(fy=(math.nan, 1.0)))
    assert d["forces.force_y"]["exceeds"] and d["forces.force_y"]["abs"] == math.inf


def test_a_request_decoded_with_the_bags_schema_becomes_todays_request():
    """to_message copies a request decoded from a bag (here as mcap-ros2 gives it:
    plain objects, lists) into the installed rclpy type, bit for bit, and names a field
    the recording lacks."""
    y = [1.0e-6 / 3.0, -2.5e-7]
    decoded = N(kinematics=N(header=N(stamp=N(sec=7, nanosec=999_999_999), frame_id="shaft"),
                             step=12345678901, time=1.0 / 3.0, y=y, z=[0.1, 0.2],
                             ydot=[0.0, 1e-300], zdot=[-0.0, 3.0], shaft_speed=[1309.0, 1309.0],
                             shaft_angle=[1e9, -1e-9]),
                want_rollers=True)
    got = to_message(decoded, ComputeBearingForces.Request)
    assert isinstance(got, ComputeBearingForces.Request) and got.want_rollers is True
    assert got.kinematics.step == 12345678901 and got.kinematics.header.stamp.nanosec == 999_999_999
    assert list(got.kinematics.y) == y and list(got.kinematics.shaft_angle) == [1e9, -1e-9]
    del decoded.kinematics.zdot
    with pytest.raises(ValueError, match=r"request\.kinematics\.zdot: not in the recorded"):
        to_message(decoded, ComputeBearingForces.Request)
