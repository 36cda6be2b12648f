"""``bearing_service``: the lubricated bearing model as a ROS 2 service.

Serves ``tribo_interfaces/srv/ComputeBearingForces`` for every bearing of the
request in one call. A thin adapter: parameters -> :class:`BearingModel`,
message -> :class:`BearingKinematicsSample`, the model's answer -> message.

Parameters
----------
model : str
    ``dry`` or ``lubricated`` (default ``lubricated``).
service_name : str
    Default ``compute_bearing_forces``.
introspection : str
    Service introspection: ``contents`` (default: every request and response on
    ``<service>/_service_event``, what the recorder needs), ``metadata`` or ``off``.
max_abs_displacement : float
    Largest inner-race displacement (|y|, |z|) accepted, m (default 1e-4: fifty
    times the largest elastic approach of the preset; anything beyond is a broken
    peer, not a bearing state).
rig.enabled : bool
    Rig mode (default false): measure every request's service latency against
    ``rig.period`` (s) and publish the statistics (median, p99, max, deadline
    misses) on ``/diagnostics`` every ``rig.diagnostics_period`` s (steady clock)
    and in the log at shutdown. Other ``rig.*`` parameters: see
    :class:`tribo_bearing_node.rig.RigParameters`; the contract a rig follows is in
    the package README.
bearing.*, solids.*, lubricant.*, film_solver.*
    The sections of the shared configuration (``tribosim run`` generates them;
    see :mod:`tribo_common.ros.params`).

A request with bad content gets ``STATUS_BAD_INPUT`` and a message naming the
field and value; the node keeps serving. Service introspection (contents) puts
every request and response on ``<service>/_service_event`` for the recorder.
"""
from __future__ import annotations

import time

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.service_introspection import ServiceIntrospectionState
from tribo_interfaces.msg import BearingForces
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.ros.conversions import forces_to_msg, kinematics_from_msg
from tribo_common.bearing_exchange import STATUS_BAD_INPUT, STATUS_ERROR
from tribo_common.fast_exit import console_entry
from tribo_common.ros.executor import FailureReporter, describe_exception, run_node
from tribo_common.ros.params import sections_from_node, sections_or_preset
from ..validity import MAX_ABS_DISPLACEMENT, bounds_of, check_displacement, check_speed

BEARING_SECTIONS = ("bearing", "solids", "lubricant", "film_solver")

#: QoS of the service event topic: reliable and deep enough that a recorder that
#: is a few hundred steps behind loses nothing; transient-local because only the
#: reader side (the recorder) can see that it matched this writer, and the writer
#: may match it a moment later: the first exchanges are kept for a late match.
SERVICE_EVENT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                               reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.TRANSIENT_LOCAL)


#: QoS of the service's request and response queues: reliable and KEEP_ALL, so that a
#: client may have any number of requests outstanding and none is dropped (the
#: default services profile keeps the last 10: with 20 requests outstanding, 9 were
#: lost without a word). The rig contract (package README) is one request per client
#: at a time; KEEP_ALL makes more than that slower, never lossy.
SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)


class BearingService(Node):
    """The bearing force service node."""

    def __init__(self, **kwargs):
        super().__init__("bearing_service",
                         automatically_declare_parameters_from_overrides=True, **kwargs)
        from ..bearing import BearingModel
        from ..parameters import BearingParameters

        self.model_name = self._param("model", "lubricated")
        service_name = self._param("service_name", "compute_bearing_forces")
        self.max_abs_displacement = float(self._param("max_abs_displacement",
                                                     MAX_ABS_DISPLACEMENT))
        params = BearingParameters.from_config(sections_or_preset(self, BEARING_SECTIONS))
        self.model = BearingModel(params, model=self.model_name)
        self.max_speed, _ = bounds_of(params)
        self.failures = FailureReporter(self)
        self._warm_up(params)
        self.service = self.create_service(ComputeBearingForces, service_name, self.on_request,
                                           qos_profile=SERVICE_QOS)
        introspection = self._param("introspection", "contents")
        # a command-line `introspection:=off` arrives as YAML false
        introspection = "off" if introspection is False else str(introspection).lower()
        states = {"off": ServiceIntrospectionState.OFF,
                  "metadata": ServiceIntrospectionState.METADATA,
                  "contents": ServiceIntrospectionState.CONTENTS}
        if introspection not in states:
            raise ValueError(f"introspection = {introspection!r}: expected one of {list(states)}")
        self.service.configure_introspection(self.get_clock(), SERVICE_EVENT_QOS,
                                             states[introspection])
        self.requests = 0
        self.bad_requests = 0
        self.rig = self._make_rig_monitor()
        self.get_logger().info(f"serving {self.service.service_name} ({self.model_name} model)")

    def _param(self, name: str, default):
        if not self.has_parameter(name):
            self.declare_parameter(name, default)
        return self.get_parameter(name).value

    def _make_rig_monitor(self):
        """A RigMonitor and its diagnostics timer when ``rig.enabled``, else None."""
        from ..rig import RigMonitor, RigParameters

        rig = sections_from_node(self, ("rig",)).get("rig", {})
        if not rig.pop("enabled", False):
            return None
        monitor = RigMonitor(RigParameters.from_mapping(rig))
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.clock import Clock, ClockType

        from ..rig import DIAGNOSTICS_TOPIC

        self.diagnostics_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        self.create_timer(monitor.params.diagnostics_period,
                          self.failures.guard("diagnostics", self.publish_diagnostics),
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"rig mode: period {monitor.params.period} s")
        return monitor

    def publish_diagnostics(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        from ..rig import STATUS_NAME

        report = self.rig.report()
        status = DiagnosticStatus(level=bytes([report.level]), name=STATUS_NAME,
                                  message=report.message, hardware_id=self.get_fully_qualified_name(),
                                  values=[KeyValue(key=k, value=v) for k, v in report.key_values()])
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_pub.publish(msg)

    def on_exit(self) -> None:
        """The node's totals, logged after its context has shut down (SIGINT): through a
        logger of its own, not the node's, whose rosout publisher is gone by then
        (rcl would print "Failed to publish log message to rosout")."""
        from rclpy.logging import get_logger

        log = get_logger(f"{self.get_name()}.exit")
        log.info(f"served {self.requests} requests ({self.bad_requests} rejected)")
        if self.rig is not None:
            log.info(self.rig.report().summary_line())
            print(f"rig timing: {self.rig.report().summary_line()}", flush=True)

    def _warm_up(self, params) -> None:
        """Compile (or load from cache) every kernel a request can reach, before READY
        (both models, with and without roller states), under the machine's compile lock
        (:func:`tribo_common.numba_cache.compile_lock`), saying which it does."""
        from tribo_common.kernel_start import start_kernels

        from ..bearing import compile_kernels

        start_kernels("bearing_service", lambda: compile_kernels(params))

    def on_request(self, request, response):
        """Evaluate the model; answer every failure with an error status, never raise.

        Bad input (ValueError: NaN, out-of-bounds speed or displacement, sizes) gets
        STATUS_BAD_INPUT; any other exception STATUS_ERROR with its type and message,
        also reported on the node-errors topic (the master stops naming it).
        """
        t_received = time.monotonic()
        self.requests += 1
        kin_msg = request.kinematics
        try:
            kin = kinematics_from_msg(kin_msg)
            check_displacement(kin, self.max_abs_displacement)
            check_speed("kinematics.shaft_speed", kin.shaft_speed, self.max_speed)
            out = self.model.compute(kin, want_rollers=bool(request.want_rollers))
            response.forces.header = kin_msg.header
            forces_to_msg(out, msg=response.forces)
        except Exception as exc:  # noqa: BLE001 - any failure becomes an error status
            self.bad_requests += 1
            f = BearingForces()
            f.header = kin_msg.header
            f.step = kin_msg.step
            if isinstance(exc, ValueError):
                f.status, f.message = STATUS_BAD_INPUT, str(exc)
                self.get_logger().warning(f"step {kin_msg.step}: bad request: {f.message}")
            else:
                f.status = STATUS_ERROR
                f.message = f"{self.get_name()}: {describe_exception(exc)}"
                self.failures.report(f"request of step {kin_msg.step}", exc)
            response.forces = f
        if self.rig is not None:
            self.rig.record(t_received, time.monotonic())
        return response


def main(args=None):
    return run_node(BearingService, "bearing_service", args)


#: The console script: :func:`main`, then a fast exit (tribo_common.fast_exit).
console_main = console_entry(main)


if __name__ == "__main__":
    console_main()
