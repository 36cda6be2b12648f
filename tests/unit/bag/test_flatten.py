"""Column names and units of flattened messages.

The units table is checked against the comments of the installed .msg files, the
interface's own statement of its units.
"""
from __future__ import annotations

import re

import pytest
from tribo_interfaces.msg import BearingForces, BearingKinematics

from tribosim.bag import schema
from tribosim.bag.flatten import UNITS, field_group, flatten, header, matches

TRIBO_MSGS = ["ExcitationState", "BearingKinematics", "BearingForces", "RollerStates",
              "RollerStatesStamped"]


def msg_comments(name: str) -> dict[str, str]:
    """field -> comment of the installed tribo_interfaces/msg/<name>.msg."""
    out = {}
    for line in schema.msg_text(f"tribo_interfaces/msg/{name}").splitlines():
        m = re.match(r"^\s*([\w/\[\]<=]+)\s+(\w+)\s*(?:#\s*(.*))?$", line)
        if m and "=" not in m.group(1):
            out[m.group(2)] = m.group(3) or ""
    return out


@pytest.mark.parametrize("name", TRIBO_MSGS)
def test_units_agree_with_the_msg_comments(name):
    comments = msg_comments(name)
    for key, unit in UNITS.items():
        if key.startswith(f"tribo_interfaces/{name}."):
            field = key.split(".", 1)[1]
            assert field in comments, key
            assert re.search(rf",\s*{re.escape(unit)}(\s|\(|$)", comments[field]), \
                f"{key}: unit {unit!r} not stated in '{comments[field]}'"


@pytest.mark.parametrize("name", TRIBO_MSGS)
def test_every_float_field_has_a_unit(name):
    desc = schema.type_description(f"tribo_interfaces/msg/{name}")
    for f in desc.fields:
        if f.type_id % 48 in (10, 11):      # float32 / float64, single or array
            assert f"tribo_interfaces/{name}.{f.name}" in UNITS, f"{name}.{f.name} has no unit"


def test_columns_of_kinematics_and_forces():
    k = BearingKinematics(step=4, time=2e-5, y=[1.0, 2.0], z=[3.0, 4.0])
    k.header.stamp.nanosec = 20_000
    units = {}
    cols = flatten(k, "", units)
    assert list(cols)[:6] == ["header.stamp", "header.frame_id", "step", "time", "y[0]", "y[1]"]
    assert cols["header.stamp"] == 2e-5 and cols["y[1]"] == 2.0
    assert units["y[0]"] == "m" and units["time"] == "s" and units["step"] == ""
    f = BearingForces(stiffness=[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0], film_converged=[True, False])
    units = {}
    cols = flatten(f, "forces.", units)
    assert cols["forces.stiffness[0,yz]"] == 2.0 and cols["forces.stiffness[1,zy]"] == 7.0
    assert units["forces.stiffness[1,zz]"] == "N/m"
    assert cols["forces.film_converged[1]"] is False


def test_headers_groups_and_selection():
    assert header("force_y[0]", "N") == "force_y[0] (N)"
    assert field_group("forces.rollers[1].angle[16]") == "forces.rollers.angle"
    assert field_group("forces.stiffness[0,yy]") == "forces.stiffness"
    assert matches("y[1]", ["y"]) and not matches("ydot[1]", ["y"])
    assert matches("forces.rollers[0].angle[3]", ["forces.rollers.angle"])
    assert matches("shaft_speed[0]", ["shaft_*"]) and not matches("step", ["shaft_*"])
