"""CommunicationStepExcitation: the master's local excitation, checked against the
node's samples at the multiples of K (sampled per step or taken from the table)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tribo_common.excitation.excitation_model import Excitation
from shaft_dynamics_node.communication_step_excitation import CommunicationStepExcitation
from tribosim.config import load_config

H = 5e-6   # s


class Remote:
    """The excitation node: the same model, recording which steps were asked for."""

    def __init__(self, model, offset: float = 0.0):
        self.model, self.offset, self.asked = model, offset, []

    def sample(self, step, time):
        self.asked.append(step)
        s = self.model.sample(step, time)
        return dataclasses.replace(s, force_y=s.force_y + self.offset) if self.offset else s


@pytest.fixture(scope="module")
def model():
    return Excitation.from_config(load_config().raw)


def test_sample_checks_the_node_at_multiples_of_k_only(model):
    remote = Remote(model)
    exc = CommunicationStepExcitation(remote, model, 5)
    for k in range(1, 13):
        assert exc.sample(k, k * H) == model.sample(k, k * H)
    assert remote.asked == [5, 10]


def test_verify_steps_checks_the_multiples_of_k_in_the_range(model):
    remote = Remote(model)
    exc = CommunicationStepExcitation(remote, model, 5)
    exc.verify_steps(7, 23, lambda k: k * H)      # steps 7 .. 22
    assert remote.asked == [10, 15, 20]
    exc.verify_steps(25, 26, lambda k: k * H)
    assert remote.asked == [10, 15, 20, 25]


def test_evaluate_is_the_local_model_bit_for_bit(model):
    exc = CommunicationStepExcitation(Remote(model), model, 10)
    steps = np.arange(40)
    ser = exc.evaluate(steps * H, steps)
    for k in (0, 1, 9, 10, 39):
        s = model.sample(k, k * H)
        assert (ser.force_y[k], ser.force_z[k], ser.torque_x[k]) == \
            (s.force_y, s.force_z, s.torque_x)


def test_a_different_node_excitation_stops_the_run_naming_the_step(model):
    exc = CommunicationStepExcitation(Remote(model, offset=1.0), model, 5, KeyError)
    exc.verify_steps(1, 5, lambda k: k * H)       # no multiple of 5: nothing asked
    with pytest.raises(KeyError, match=r"step 5 differs from the master's model in "
                                       r"force_y \(") as err:
        exc.verify_steps(1, 6, lambda k: k * H)
    assert "force_z" not in str(err.value)        # only the fields that differ are named


def test_every_physical_field_is_compared(model):
    """A node whose motor torque alone differs (the pinion forces equal) is refused."""

    class TorqueOff(Remote):
        def sample(self, step, time):
            s = super().sample(step, time)
            return dataclasses.replace(s, motor_torque=s.motor_torque * (1 + 1e-15) + 1e-12)

    exc = CommunicationStepExcitation(TorqueOff(model), model, 5, KeyError)
    with pytest.raises(KeyError, match=r"step 5 differs from the master's model in "
                                       r"motor_torque \(") as err:
        exc.sample(5, 5 * H)
    assert "force_y" not in str(err.value)


def test_roller_states_from_the_response_serialise_as_the_driver_builds_them():
    """The master publishes /roller_states from the response's own roller table: the
    same values as the message built from the decoded answer, also after a CDR round
    trip. (Decoded values, not raw bytes: rclpy's CDR bytes carry uninitialised
    alignment padding, so two equal messages can serialise to different bytes.)"""
    from rclpy.serialization import deserialize_message, serialize_message
    from tribo_interfaces.msg import RollerStatesStamped
    from shaft_dynamics_node.ros.shaft_dynamics import ShaftDynamicsMaster
    from tribosim.composition.local_models import inprocess_driver
    from tribo_common.bearing_exchange import BearingKinematicsSample
    from tribo_common.ros.conversions import (forces_from_msg, forces_to_msg,
                                              roller_states_message)

    driver = inprocess_driver(load_config().raw)
    z = np.array([2e-7, 1e-7])
    kin = BearingKinematicsSample(10, 10 * H, z, 0.5 * z, np.zeros(2), np.zeros(2),
                                  np.full(2, driver.speed), np.full(2, 0.3))
    response = forces_to_msg(driver.local_bearing_model().compute(kin, want_rollers=True))
    mine = ShaftDynamicsMaster.roller_message(driver, 10, response)
    reference = roller_states_message(10, driver.integrator.time_of(10),
                                      forces_from_msg(response))
    assert mine.roller_count == driver.local_bearing_model().roller_count
    assert len(mine.roller_table) == 7 * 2 * mine.roller_count
    assert mine == reference
    assert deserialize_message(serialize_message(mine), RollerStatesStamped) == reference
