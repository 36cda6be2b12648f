"""The pipelined exchange over ROS 2 (``--exchange-delay d``): the master keeps up to d
requests outstanding and applies the answer of the exchange d exchanges earlier; the
ROS run equals the in-process run bit for bit for d = 1 and 2 with K = 1 and 10, and
the bag holds every request, the last d (answered, never applied) included.

The four runs start at once in the suite's ROS_DOMAIN_ID (one module fixture); the
bag is read for d = 2 only, so the d = 1 runs are not recorded (``--no-record``: one
process less each)."""
from __future__ import annotations

import pytest

from tribosim.cosim import CoSimulation
from tribosim.cosim_result import CoSimResult

from . import shared_runs

pytestmark = pytest.mark.ros

N_STEPS = 300
CASES = [(1, 1), (2, 1), (1, 10), (2, 10)]          # (d, K)
RECORDED = [(2, 1), (2, 10)]                        # the bag test's cases


@pytest.fixture(scope="module")
def delayed_runs(tmp_path_factory):
    work = tmp_path_factory.mktemp("delayed")
    runs = {f"d{d}_k{k}": {"duration": N_STEPS * shared_runs.TIME_STEP, "exchange_every": k,
                           "args": ["--exchange-delay", str(d),
                                    *([] if (d, k) in RECORDED else ["--no-record"])]}
            for d, k in CASES}
    return shared_runs.launch_runs(work, runs, timeout=600)


@pytest.mark.parametrize("delay,every", CASES, ids=lambda v: str(v))
def test_ros_run_equals_in_process_run_bit_for_bit(delayed_runs, delay, every):
    run = delayed_runs[f"d{delay}_k{every}"]
    assert run.returncode == 0, run.output[-3000:]
    cfg = run.cfg.with_overrides(exchange_delay=delay)
    ros = CoSimResult.from_npz(run.run_dir / "result.npz")
    assert ros.metadata["exchange_delay"] == delay
    sim = CoSimulation(cfg)
    local = sim.run(cfg.simulation.duration, path="fused")
    shared_runs.assert_identical_columns(ros.columns(), local.columns())
    assert ros.metadata["exchanges"] == sim.driver.exchange.exchanges == N_STEPS // every


@pytest.mark.parametrize("delay,every", RECORDED, ids=lambda v: str(v))
def test_the_bag_holds_every_request_and_its_answer(delayed_runs, delay, every):
    """One kinematics message, request and response per exchange (step 0's initial one
    and the last d, answered after the last step, included)."""
    from rclpy.serialization import deserialize_message
    from service_msgs.msg import ServiceEventInfo

    from .test_cosim_ros import _mcap, _raw_messages, get_message

    run = delayed_runs[f"d{delay}_k{every}"]
    kin, events = [], []
    for schema, channel, message in _raw_messages(_mcap(run.bag_dir)):
        msg = deserialize_message(message.data, get_message(schema.name))
        if channel.topic == "/bearing_kinematics":
            kin.append(msg.step)
        elif channel.topic.endswith("/_service_event"):
            body = msg.request[0].kinematics if msg.request else msg.response[0].forces
            events.append((body.step, msg.info.event_type))
    steps = list(range(0, N_STEPS + 1, every))
    assert sorted(kin) == steps
    static = int(CoSimResult.from_npz(run.run_dir / "result.npz").metadata["static_evaluations"])
    requests = [0] * static + steps           # step 0: the static solve's requests too
    for kind in (ServiceEventInfo.REQUEST_RECEIVED, ServiceEventInfo.RESPONSE_SENT):
        assert sorted(s for s, t in events if t == kind) == requests
