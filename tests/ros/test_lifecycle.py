"""The bearing service as a managed node, driven through its lifecycle services
(``~/change_state``, ``~/get_state``) as ``tribosim run`` and ``tribosim rig`` drive it.

One node process for the module, started unconfigured (``autostart:=false``) with a bad
``rig.period``; each test takes it to the state it needs (:func:`_goto`):

- unconfigured: no service;
- configure with a bad parameter: fails, the node stays unconfigured, the reason is in
  the failure's report (``node_errors``) and the log; fixed through the parameter
  service, configure succeeds;
- inactive: the service exists and answers every request with STATUS_ERROR naming the
  state; active: answers what the in-process model computes;
- deactivate, cleanup (the service is gone), shutdown (finalized, the process ends).
"""
from __future__ import annotations

import math
import time
from types import SimpleNamespace

import numpy as np
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from std_msgs.msg import String
from tribo_interfaces.msg import BearingForces
from tribo_interfaces.srv import ComputeBearingForces

from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.parameters import BearingParameters
from tribo_common.bearing_exchange import BearingKinematicsSample
from tribo_common.ros.conversions import forces_from_msg, kinematics_to_msg
from tribo_common.ros.lifecycle import LifecycleClient, LifecycleError
from tribo_common.ros.status import STATUS_QOS, status_topic
from tribosim.config import load_config
from tribosim.launcher.processes import executable
from tribosim.launcher.run import write_run_files

pytestmark = pytest.mark.ros

NS, NODE = "/lifecycle_test", "lc_bearing"
TARGET = f"{NS}/{NODE}"
SERVICE = f"{NS}/lc_forces"
SPEED = 12500 * 2 * math.pi / 60  # rad/s


@pytest.fixture(scope="module")
def managed(module_start_process, module_ros_node, tmp_path_factory):
    cfg = load_config()
    _, params = write_run_files(cfg, tmp_path_factory.mktemp("lifecycle"))
    proc = module_start_process([
        executable("bearing_service"), "--ros-args", "--params-file", str(params),
        "-p", "autostart:=false", "-p", "service_name:=lc_forces", "-p", "introspection:=off",
        "-p", "rig.enabled:=true", "-p", "rig.period:=-1.0", "-r", f"__node:={NODE}",
        "-r", f"__ns:={NS}"])
    node = module_ros_node
    spin_once = lambda t: node.executor_for_test.spin_once(timeout_sec=t)  # noqa: E731
    client = LifecycleClient(node, TARGET, spin_once)
    assert client.wait_for_services(120.0, alive=lambda: proc.proc.poll() is None), \
        "\n".join(proc.stderr_lines[-20:])
    forces = node.create_client(ComputeBearingForces, SERVICE)
    statuses: list[str] = []        # the node's latched ~/status, as it changes
    node.create_subscription(String, status_topic(NS, NODE), lambda msg: statuses.append(msg.data),
                             STATUS_QOS)
    set_params = node.create_client(SetParameters, f"{TARGET}/set_parameters")
    model = BearingModel(BearingParameters.from_config(cfg.raw), model="lubricated")
    return SimpleNamespace(proc=proc, node=node, client=client, forces=forces,
                           set_params=set_params, model=model, spin_once=spin_once,
                           statuses=statuses)


def _status_becomes(m, state: str, timeout: float = 30.0) -> bool:
    return _spin_until(m, lambda: bool(m.statuses) and m.statuses[-1] == state, timeout)


def _spin_until(m, predicate, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        m.spin_once(0.05)
    return True


_PATHS = {("unconfigured", "inactive"): ["configure"],
          ("unconfigured", "active"): ["configure", "activate"],
          ("inactive", "active"): ["activate"], ("inactive", "unconfigured"): ["cleanup"],
          ("active", "inactive"): ["deactivate"],
          ("active", "unconfigured"): ["deactivate", "cleanup"]}


def _goto(m, state: str) -> None:
    now = m.client.state()
    for transition in _PATHS.get((now, state), []):
        m.client.require(transition, timeout=120.0)
    assert m.client.state() == state


def _set_period(m, period: float) -> None:
    assert m.set_params.wait_for_service(timeout_sec=30.0)
    value = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=period)
    fut = m.set_params.call_async(SetParameters.Request(
        parameters=[Parameter(name="rig.period", value=value)]))
    assert _spin_until(m, fut.done, 30.0)
    assert fut.result().results[0].successful, fut.result().results[0].reason


def _kin(step: int) -> BearingKinematicsSample:
    z = np.zeros(2)
    return BearingKinematicsSample(step, step * 5e-6, np.array([2e-6, -1e-6]),
                                   np.array([1e-6, 3e-6]), np.array([1e-3, 0.0]), z,
                                   np.full(2, SPEED), np.full(2, 0.37 * step))


def _call(m, kin: BearingKinematicsSample) -> BearingForces:
    assert m.forces.wait_for_service(timeout_sec=30.0)
    fut = m.forces.call_async(ComputeBearingForces.Request(kinematics=kinematics_to_msg(kin)))
    assert _spin_until(m, fut.done, 30.0), "no answer"
    return fut.result().forces


def _offered(m) -> bool:
    """A server on the bearing service (the graph also lists this node's own client)."""
    return m.forces.service_is_ready()


def test_unconfigured_offers_no_service(managed):
    m = managed
    _goto(m, "unconfigured")
    # the node is in the graph (its lifecycle services are), the bearing service is not
    assert any(name == f"{TARGET}/change_state" for name, _ in m.node.get_service_names_and_types())
    assert not _offered(m)
    assert _status_becomes(m, "unconfigured"), m.statuses


def test_a_failed_configure_leaves_it_unconfigured_with_the_reason(managed):
    m = managed
    _goto(m, "unconfigured")
    _set_period(m, -1.0)
    with pytest.raises(LifecycleError) as failed:
        m.client.require("configure", timeout=120.0)
    reason = str(failed.value)
    assert reason.startswith(f"{NODE}: configure failed: rig.period = -1.0"), reason
    assert m.client.state() == "unconfigured"
    assert not _offered(m)
    # ...and in the node's log
    assert _spin_until(m, lambda: any("configure failed: rig.period = -1.0" in x
                                      for x in m.proc.stderr_lines), 10.0), m.proc.stderr_lines
    # fixed through the parameter service, the same node configures
    _set_period(m, 1e-3)
    assert m.client.change("configure", timeout=120.0)
    assert m.client.state() == "inactive"


def test_inactive_answers_with_an_error_naming_its_state(managed):
    m = managed
    _set_period(m, 1e-3)
    _goto(m, "inactive")
    assert _spin_until(m, lambda: _offered(m), 10.0)
    answer = _call(m, _kin(3))
    assert answer.status == BearingForces.STATUS_ERROR
    assert answer.message == f"{NODE}: inactive (lifecycle state): not serving until activated"
    assert answer.step == 3 and len(answer.force_y) == 0


def test_active_serves_what_the_model_computes(managed):
    m = managed
    _set_period(m, 1e-3)
    _goto(m, "active")
    assert _status_becomes(m, "ready"), m.statuses
    kin = _kin(4)
    got = forces_from_msg(_call(m, kin))
    ref = m.model.compute(kin)
    assert got.status == BearingForces.STATUS_OK and got.step == 4
    np.testing.assert_array_equal(got.force, ref.force)       # float64 end to end
    np.testing.assert_array_equal(got.stiffness, ref.stiffness)
    np.testing.assert_array_equal(got.damping, ref.damping)


def test_configured_it_states_its_roller_set_as_the_master_reads_it(managed):
    """The ``roller_set`` parameter, read the way the ROS master reads it (its contact
    rule's geometry: the master builds no bearing model), is the model's roller set."""
    from shaft_dynamics_node.ros.providers import served_roller_set

    m = managed
    _set_period(m, 1e-3)
    _goto(m, "active")
    got = served_roller_set(m.node, m.node.executor_for_test, TARGET, 30.0)
    assert got is not None
    np.testing.assert_array_equal(got, m.model.roller_set)     # float64 end to end
    assert int(got[0]) == m.model.roller_count


def test_deactivate_cleanup_and_shutdown(managed):
    m = managed
    _set_period(m, 1e-3)
    _goto(m, "active")
    m.client.require("deactivate")
    assert m.client.state() == "inactive"
    assert _call(m, _kin(5)).status == BearingForces.STATUS_ERROR
    m.client.require("cleanup")
    assert m.client.state() == "unconfigured"
    assert _spin_until(m, lambda: not _offered(m), 10.0), "the service outlived cleanup"
    from shaft_dynamics_node.ros.providers import served_roller_set

    assert served_roller_set(m.node, m.node.executor_for_test, TARGET, 30.0) is None  # no model
    m.client.require("shutdown")
    assert _status_becomes(m, "finalized"), m.statuses
    assert m.proc.proc.wait(timeout=30) == 0        # finalized: the process ends
    out = "\n".join(m.proc.stderr_lines)
    assert "while not active)" in out, out[-2000:]
