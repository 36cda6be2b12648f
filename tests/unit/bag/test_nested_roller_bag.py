"""A bag recorded before the roller table (tests/data/bags/nested_rollers: 20 steps of
the preset at K = 10, recorded by commit 251b2a8, whose BearingForces carried one
RollerStates message per bearing; ros_protocol.md 14.13).

- it reads with its own schema, and its per-roller columns are the ones today's table
  gives: today's in-process model, with the recording's configuration (its
  config.yaml attachment) asked the recorded requests, flattens to the same columns
  and values (the physics did not change with the layout);
- ``bag replay`` refuses its service events (recorded bytes of the old layout under
  today's type) and keeps its other topics.

If the model's physics changes on purpose, the value comparison here stops holding for
this old recording; its column comparison still must.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tribosim.bag.flatten import flatten
from tribosim.bag import Bag, service_exchanges
from tribosim.bag.replay import check_recorded_layout
from tribosim.bag.verify import added_fields, compare_responses

BAG = Path(__file__).resolve().parents[2] / "data" / "bags" / "nested_rollers"
EVENTS = "/compute_bearing_forces/_service_event"
#: Fields of BearingForces added after the recording (their columns are today's only).
ADDED_FIELDS = ("force_angle_gradient[", "contact_stress[")


@pytest.fixture(scope="module")
def exchanges():
    return service_exchanges(Bag(BAG), EVENTS)


def test_the_old_bag_reads_with_its_own_schema(exchanges):
    with_rollers = [ex for ex in exchanges if len(ex.response.forces.rollers)]
    assert [ex.request.kinematics.step for ex in exchanges] == [0, 10, 20]
    assert [ex.request.kinematics.step for ex in with_rollers] == [10, 20]
    cols = flatten(with_rollers[0].response, "response.")
    rollers = with_rollers[0].response.forces.rollers
    assert cols["response.forces.rollers[1].bearing_index"] == 1
    assert cols["response.forces.rollers[1].contact_force[16]"] == rollers[1].contact_force[16]


def test_todays_model_gives_the_recorded_columns_and_values(exchanges):
    from tribo_bearing_node.bearing import BearingModel
    from tribo_bearing_node.parameters import BearingParameters
    from tribo_common.ros.conversions import forces_to_msg
    from tribo_common.bearing_exchange import BearingKinematicsSample
    import yaml

    # the configuration the bag was recorded with (its config.yaml attachment): the
    # preset's calibrated values have moved since, the physics has not
    raw = yaml.safe_load(Bag(BAG).summary().attachment_text("config.yaml"))
    model = BearingModel(BearingParameters.from_config(raw), model="lubricated")
    for ex in exchanges:
        k = ex.request.kinematics
        kin = BearingKinematicsSample(int(k.step), float(k.time), *(
            np.array(getattr(k, f), dtype=float)
            for f in ("y", "z", "ydot", "zdot", "shaft_speed", "shaft_angle")))
        msg = forces_to_msg(model.compute(kin, want_rollers=bool(ex.request.want_rollers)))
        msg.header.stamp.sec = ex.response.forces.header.stamp.sec
        msg.header.stamp.nanosec = ex.response.forces.header.stamp.nanosec
        msg.header.frame_id = ex.response.forces.header.frame_id
        recorded = flatten(ex.response.forces, "")
        today = flatten(msg, "")
        # the fields BearingForces gained after the recording, not in the old bag
        added = [c for c in today if c.startswith(ADDED_FIELDS)]
        assert added and [c for c in today if c not in added] == list(recorded), k.step
        deviations = compare_responses(ex.response.forces, msg, rtol=0.0)
        assert not [g for g, d in deviations.items()
                    if d["exceeds"] and not g.startswith(tuple(f[:-1] for f in ADDED_FIELDS))
                    ], k.step
        if ex.request.want_rollers:     # the contact stress table: added, not compared
            assert any(c.startswith("contact_stress[") for c in added)
            assert "contact_stress" in added_fields(ex.response.forces, msg)
        if ex.request.want_rollers:
            assert any(c.startswith("rollers[1].lambda_ratio[") for c in today)


def test_replay_refuses_the_old_layout_and_keeps_the_rest():
    bag = Bag(BAG)
    bag.read_all_records()
    channels = {c.topic: c for c in bag.channels.values()}
    with pytest.raises(ValueError, match=r"_service_event: recorded as .*type hash RIHS01_"):
        check_recorded_layout(channels[EVENTS])
    for topic in ("/bearing_kinematics", "/excitation_state", "/clock"):
        check_recorded_layout(channels[topic])
