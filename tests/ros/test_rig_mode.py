"""Rig mode of the bearing service: a rig sends kinematics at its own rate; the node
publishes latency statistics and deadline misses on /diagnostics and logs them at
shutdown."""
from __future__ import annotations

import math
import time

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.ros.conversions import kinematics_to_msg
from tribo_common.bearing_exchange import BearingKinematicsSample
from tribo_common.ros.status import status_topic
from tribo_bearing_node.rig import DIAGNOSTICS_TOPIC, ERROR, OK, STATUS_NAME
from tribosim.config import load_config
from tribosim.launcher.processes import executable
from tribosim.launcher.run import write_run_files

pytestmark = pytest.mark.ros
N_REQUESTS = 60


def _rig_session(start_process, ros_node, spin, tmp_path, period):
    _, params = write_run_files(load_config(), tmp_path)
    proc = start_process([executable("bearing_service"), "--ros-args", "--params-file",
                          str(params), "-p", "service_name:=/rig_bearing", "-p", "rig.enabled:=true",
                          "-p", f"rig.period:={period}", "-p", "rig.diagnostics_period:=0.1"])
    proc.wait_ready(status_topic("", "bearing_service"), timeout=120)
    reports = []
    ros_node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, reports.append, 10)
    client = ros_node.create_client(ComputeBearingForces, "/rig_bearing")
    assert client.wait_for_service(timeout_sec=30.0)
    z = np.zeros(2)
    speed = np.full(2, 12500 * 2 * math.pi / 60)
    for step in range(N_REQUESTS):     # the rig's own pace: one request per 2 ms
        t0 = time.monotonic()
        kin = BearingKinematicsSample(step, step * 2e-3, np.array([1e-6, -1e-6]), z, z, z,
                                      speed, speed * step * 2e-3)
        fut = client.call_async(ComputeBearingForces.Request(kinematics=kinematics_to_msg(kin)))
        assert spin(ros_node, fut.done, 10.0)
        while time.monotonic() - t0 < 2e-3:
            ros_node.executor_for_test.spin_once(timeout_sec=0.0005)

    def values():
        for arr in reversed(reports):
            for st in arr.status:
                if st.name == STATUS_NAME:
                    return st, {kv.key: kv.value for kv in st.values}
        return None, {}

    assert spin(ros_node, lambda: values()[1].get("requests") == str(N_REQUESTS), 10.0), \
        f"no diagnostics covering {N_REQUESTS} requests: {values()[1]}"
    status, kv = values()
    proc.stop()
    return status, kv, proc


def test_rig_statistics_on_diagnostics(start_process, ros_node, spin, tmp_path):
    status, kv, proc = _rig_session(start_process, ros_node, spin, tmp_path, period=0.05)
    median, p99, mx = (float(kv[k]) for k in ("latency median (s)", "latency p99 (s)",
                                             "latency max (s)"))
    assert 0.0 < median <= p99 <= mx < 0.05     # a bearing evaluation is far below 50 ms
    assert kv["deadline misses"] == "0" and status.level == bytes([OK])
    assert 1.5e-3 < float(kv["mean arrival interval (s)"]) < 0.05
    out = "\n".join(proc.lines.queue)
    assert "rig timing:" in out, out[-2000:]


def test_deadline_misses_reported(start_process, ros_node, spin, tmp_path):
    # a 1 us period no evaluation can meet: every request misses its deadline
    status, kv, _ = _rig_session(start_process, ros_node, spin, tmp_path, period=1e-6)
    assert kv["deadline misses"] == str(N_REQUESTS)
    assert kv["max consecutive misses"] == str(N_REQUESTS)
    assert status.level == bytes([ERROR])
    assert float(kv["worst overrun (s)"]) > 0.0
