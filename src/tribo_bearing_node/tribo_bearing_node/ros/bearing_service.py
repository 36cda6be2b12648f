"""``bearing_service``: the lubricated bearing model as a managed ROS 2 service node.

Serves ``tribo_interfaces/srv/ComputeBearingForces`` for every bearing of the
request in one call. A thin adapter: parameters -> :class:`BearingModel`,
message -> :class:`BearingKinematicsSample`, the model's answer -> message.

A lifecycle node (``rclpy.lifecycle``, the ROS 2 managed-node state machine; driven
through ``~/change_state`` and read through ``~/get_state``):

- unconfigured: no service;
- configure: reads and checks the parameters below, builds the model, compiles or
  loads every kernel a request can reach (warm-up), creates the service, applies the
  real-time options; a failure leaves the node unconfigured, the reason logged and
  published on ``node_errors`` (``bearing_service: configure failed: <reason>``);
- inactive: the service answers every request with ``STATUS_ERROR`` naming the state;
- activate: serves (latched ``~/status`` ``ready``); deactivate: back to inactive;
- cleanup: the service and the model are gone (unconfigured); shutdown: finalized,
  and the process ends (exit code 0).

With ``autostart`` (default true) the node configures and activates itself at start
(a node started by hand, or by a launch file, serves as before; a configure failure
then ends the process with exit code 2). ``tribosim run`` and ``tribosim rig`` start it
with ``autostart:=false`` and drive the transitions.

Parameters (read at configure)
------------------------------
model : str
    ``dry`` or ``lubricated`` (default ``lubricated``).
service_name : str
    Default ``compute_bearing_forces``.
introspection : str
    Service introspection: ``contents`` (default: every request and response on
    ``<service>/_service_event``, what the recorder needs), ``metadata`` or ``off``
    (a rig that records its own exchanges: two DDS publications fewer per request).
max_abs_displacement : float
    Largest inner-race displacement (|y|, |z|) accepted, m (default 1e-4: fifty
    times the largest elastic approach of the preset).
max_abs_velocity : float
    Largest inner-race velocity (|ydot|, |zdot|) accepted, m/s (default 62.8:
    ``max_abs_displacement`` swept at 100 kHz; :mod:`tribo_bearing_node.validity`).
rig.enabled : bool
    Rig mode (default false): measure every request's service latency against
    ``rig.period`` (s) and publish the statistics on ``/diagnostics`` every
    ``rig.diagnostics_period`` s (steady clock) and in the log at shutdown. Other
    ``rig.*`` parameters: :class:`tribo_bearing_node.rig.RigParameters`; the contract a
    rig follows is in the package README.
realtime.fifo_priority, realtime.cpus
    Real-time options of the process (SCHED_FIFO priority 1..99, CPU affinity;
    default off): :mod:`tribo_common.ros.realtime`, with the privileges each
    needs.
autostart : bool
    Configure and activate at start (default true).

Parameter set by the node (at configure; empty when unconfigured)
-----------------------------------------------------------------
roller_set : float[]
    The served bearing's roller-set geometry, :mod:`tribo_common.roller_set` layout
    (Z, cage ratio 1, theta0 rad, clearance m, then cos/sin of 2 pi j/Z): what the
    master's contact rule and tracked-roller check read from the bearing that serves
    the run (it builds no bearing model of its own). Values set from outside are
    replaced at the next configure.
bearing.*, solids.*, lubricant.*, film_solver.*
    The sections of the shared configuration (``tribosim run`` generates them;
    see :mod:`tribo_common.ros.params`).

A request with bad content gets ``STATUS_BAD_INPUT`` and a message naming the
field and value (also an answer whose force exceeds the static load rating C_0); the
node keeps serving.
"""
from __future__ import annotations

from tribo_common.ros.startup import preparing, quiet_start

quiet_start("bearing_service")    # before the imports below: a Ctrl-C now is one line

# ruff: noqa: E402  (the imports follow quiet_start on purpose)
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.logging import get_logger
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.service_introspection import ServiceIntrospectionState
from tribo_interfaces.msg import BearingForces
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.bearing_exchange import STATUS_BAD_INPUT, STATUS_ERROR
from tribo_common.fast_exit import console_entry
from tribo_common.kernel_start import start_kernels
from tribo_common.ros import READY_LINE
from tribo_common.ros.conversions import forces_to_msg, kinematics_from_msg
from tribo_common.ros.executor import FailureReporter, describe_exception, run_node
from tribo_common.ros.params import sections_from_node, sections_or_preset
from tribo_common.ros import realtime
from tribo_common.ros.status import (FINALIZED, INACTIVE, READY, UNCONFIGURED,
                                     StatusPublisher)
from tribo_common.validation import require_positive

from ..parameters import BearingParameters
from ..rig import DIAGNOSTICS_TOPIC, STATUS_NAME, RigMonitor, RigParameters
from ..validity import MAX_ABS_DISPLACEMENT, MAX_ABS_VELOCITY, StateLimits, bounds_of, check_forces

BEARING_SECTIONS = ("bearing", "solids", "lubricant", "film_solver")

#: Name of the parameter in which the node states its roller set (module docstring).
ROLLER_SET = "roller_set"

#: QoS of the service event topic: reliable and deep enough that a recorder that
#: is a few hundred steps behind loses nothing; transient-local because only the
#: reader side (the recorder) can see that it matched this writer, and the writer
#: may match it a moment later: the first exchanges are kept for a late match.
SERVICE_EVENT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                               reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.TRANSIENT_LOCAL)

#: QoS of the service's request and response queues: reliable and KEEP_ALL, so the
#: server drops no request and no response, however many are outstanding (the
#: default services profile keeps the last 10: with 20 requests outstanding, 9 were
#: lost without a word). What a client must use: :data:`CLIENT_QOS`.
SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_ALL,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)

#: The QoS a client that keeps more than one request outstanding must give
#: ``create_client(..., qos_profile=CLIENT_QOS)``: KEEP_ALL for its request writer and
#: its response reader. rclpy's default (keep-last 10) drops the oldest responses that
#: arrive while the client is not taking them (100 calls at once got 57-91 answers) and
#: can replace requests not yet acknowledged; a keep-last depth at least the number
#: outstanding also loses nothing. One request at a time needs nothing special.
CLIENT_QOS = SERVICE_QOS

_INTROSPECTION = {"off": ServiceIntrospectionState.OFF,
                  "metadata": ServiceIntrospectionState.METADATA,
                  "contents": ServiceIntrospectionState.CONTENTS}


class BearingService(LifecycleNode):
    """The bearing force service node (a managed node: module docstring)."""

    def __init__(self, **kwargs):
        super().__init__("bearing_service",
                         automatically_declare_parameters_from_overrides=True, **kwargs)
        for name, default in (("model", "lubricated"), ("service_name", "compute_bearing_forces"),
                              ("introspection", "contents"),
                              ("max_abs_displacement", MAX_ABS_DISPLACEMENT),
                              ("max_abs_velocity", MAX_ABS_VELOCITY), ("autostart", True)):
            if not self.has_parameter(name):
                self.declare_parameter(name, default)
        if not self.has_parameter(ROLLER_SET):
            self.declare_parameter(ROLLER_SET, Parameter.Type.DOUBLE_ARRAY, ParameterDescriptor(
                description="the served roller set, tribo_common.roller_set layout "
                            "(set by the node at configure)"))
        self.failures = FailureReporter(self)
        self.node_status = StatusPublisher(self)     # latched ~/status (run_node leaves it)
        self.node_status.publish(UNCONFIGURED)
        self.requests = 0
        self.bad_requests = 0
        self.inactive_requests = 0
        self.active = False
        self.service = None
        self.model = None
        self.limits = None
        self.rig = None
        self._diagnostics = None
        self._realtime = None
        self.failure_reason = ""
        self.lifecycle_state = UNCONFIGURED
        self._autostart = bool(self.get_parameter("autostart").value)
        if self._autostart:       # a failure ends the process (run_node: exit code 2)
            if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
                raise ValueError(self.failure_reason)
            self.trigger_activate()

    # -------------------------------------------------------------- lifecycle
    def on_configure(self, state) -> TransitionCallbackReturn:
        """Parameters, validity checks, kernel warm-up, the service: inactive."""
        try:
            with preparing("configure"):    # a stop signal meanwhile: one line, exit 130
                self._configure()
        except Exception as exc:  # noqa: BLE001 - any failure leaves it unconfigured, said
            self._release()
            self.rig = None
            self.failure_reason = (str(exc) if isinstance(exc, (ValueError, KeyError))
                                   else describe_exception(exc))
            if not self._autostart:      # (autostarting: run_node prints it and exits 2)
                self.failures.report_reason("configure", self.failure_reason)
            self._set_state(UNCONFIGURED)
            return TransitionCallbackReturn.FAILURE
        self.failure_reason = ""
        self._set_state(INACTIVE)
        return TransitionCallbackReturn.SUCCESS

    def _set_state(self, state: str) -> None:
        """The lifecycle state reached, on the latched ``~/status`` (``ready`` = active)."""
        self.lifecycle_state = state
        self.node_status.publish(state)

    def _configure(self) -> None:
        # the bearing model's numba kernels are imported here, at configure: the node is
        # in the graph and unconfigured on its latched status before they load (start-up)
        from ..bearing import BearingModel

        p = {name: self.get_parameter(name).value for name in
             ("model", "service_name", "introspection", "max_abs_displacement",
              "max_abs_velocity")}
        # a command-line `introspection:=off` arrives as YAML false
        introspection = "off" if p["introspection"] is False else str(p["introspection"]).lower()
        if introspection not in _INTROSPECTION:
            raise ValueError(f"introspection = {p['introspection']!r}: expected one of "
                             f"{list(_INTROSPECTION)}")
        for name, unit in (("max_abs_displacement", "m"), ("max_abs_velocity", "m/s")):
            require_positive(name, p[name], unit)
        if not (isinstance(p["service_name"], str) and p["service_name"].strip()):
            raise ValueError(f"service_name = {p['service_name']!r}: expected a service name")
        rig = sections_from_node(self, ("rig",)).get("rig", {})
        rig_enabled = rig.pop("enabled", False)
        rig_params = RigParameters.from_mapping(rig)
        options = realtime.RealtimeOptions.from_mapping(
            sections_from_node(self, ("realtime",)).get("realtime", {}))
        params = BearingParameters.from_config(sections_or_preset(self, BEARING_SECTIONS))
        self.model = BearingModel(params, model=str(p["model"]))
        max_speed, self.max_load = bounds_of(params)
        self.limits = StateLimits(float(p["max_abs_displacement"]),
                                  float(p["max_abs_velocity"]), max_speed)
        self._warm_up(params)
        self._state_roller_set(self.model.roller_set.tolist())
        self.rig = RigMonitor(rig_params) if rig_enabled else None
        self.service = self.create_service(ComputeBearingForces, p["service_name"],
                                           self.on_request, qos_profile=SERVICE_QOS)
        self.service.configure_introspection(self.get_clock(), SERVICE_EVENT_QOS,
                                             _INTROSPECTION[introspection])
        self._response = ComputeBearingForces.Response()
        self._realtime = realtime.apply(options) if options.any else None
        self.get_logger().info(
            f"configured: {self.service.service_name} ({self.model.model} model, "
            f"introspection {introspection}"
            + (f", rig period {rig_params.period} s" if self.rig is not None else "")
            + (f", real-time: {options.describe()}" if options.any else "") + ")")

    def on_activate(self, state) -> TransitionCallbackReturn:
        """Serve; in rig mode publish the timing on /diagnostics."""
        if self.rig is not None:
            self.diagnostics_pub = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
            self._diagnostics = self.create_timer(
                self.rig.params.diagnostics_period,
                self.failures.guard("diagnostics", self.publish_diagnostics),
                clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.active = True
        self.lifecycle_state = "active"
        self.node_status.publish(READY)
        print(READY_LINE, flush=True)            # for people reading the log
        self.get_logger().info(f"serving {self.service.service_name} ({self.model.model} model)")
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state) -> TransitionCallbackReturn:
        """Stop serving: requests get STATUS_ERROR naming the state."""
        self.active = False
        self._stop_diagnostics()
        self._set_state(INACTIVE)
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state) -> TransitionCallbackReturn:
        """Remove the service and the model: unconfigured."""
        self._release()
        self.rig = None
        self._set_state(UNCONFIGURED)
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state) -> TransitionCallbackReturn:
        """From any state: stop serving, release everything: finalized. The process then
        ends (exit code 0) once the transition's answer is sent (0.2 s, steady clock)."""
        self.active = False
        self._stop_diagnostics()
        self._release()
        self._set_state(FINALIZED)
        self._exit_timer = self.create_timer(0.2, lambda: self.context.try_shutdown(),
                                             clock=Clock(clock_type=ClockType.STEADY_TIME))
        return TransitionCallbackReturn.SUCCESS

    def _stop_diagnostics(self) -> None:
        if self._diagnostics is not None:
            self.destroy_timer(self._diagnostics)
            self.destroy_publisher(self.diagnostics_pub)
            self._diagnostics = None

    def _release(self) -> None:
        if self.service is not None:
            self.destroy_service(self.service)
            self.service = None
        if self._realtime is not None:
            realtime.restore(self._realtime)
            self._realtime = None
        self.model = None
        self.limits = None
        self._state_roller_set([])

    def _state_roller_set(self, values: list[float]) -> None:
        """Set the ``roller_set`` parameter (module docstring) to ``values``."""
        self.set_parameters([Parameter(ROLLER_SET, Parameter.Type.DOUBLE_ARRAY, values)])

    def _warm_up(self, params) -> None:
        """Compile (or load from cache) every kernel a request can reach (both models,
        with and without roller states), under the machine's compile lock
        (:func:`tribo_common.numba_cache.compile_lock`), saying which it does."""
        from ..bearing import compile_kernels     # numba: at configure (see _configure)

        start_kernels("bearing_service", lambda: compile_kernels(params))

    # ------------------------------------------------------------- serving
    def publish_diagnostics(self) -> None:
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
        log = get_logger(f"{self.get_name()}.exit")
        log.info(f"served {self.requests} requests ({self.bad_requests} rejected"
                 + (f", {self.inactive_requests} while not active" if self.inactive_requests
                    else "") + ")")
        if self.rig is not None:
            log.info(self.rig.report().summary_line())
            print(f"rig timing: {self.rig.report().summary_line()}", flush=True)

    def on_request(self, request, response):
        """Evaluate the model; answer every failure with an error status, never raise.

        Bad input (ValueError: NaN, out-of-bounds speed, displacement or velocity,
        sizes, a force above C_0) gets STATUS_BAD_INPUT; a request while inactive
        STATUS_ERROR naming the state; any other exception STATUS_ERROR with its type
        and message, also reported on the node-errors topic (the master stops naming
        it). The answer is one preallocated response, refilled per request (rclpy
        serialises it before the next request is taken).
        """
        t_received = time.monotonic()
        self.requests += 1
        kin_msg = request.kinematics
        if not self.active:
            self.inactive_requests += 1
            return self._refusal(kin_msg, STATUS_ERROR,
                                 f"{self.get_name()}: {self.lifecycle_state} (lifecycle "
                                 f"state): not serving until activated")
        out = None
        try:
            kin = kinematics_from_msg(kin_msg)
            self.limits.check(kin)
            out = self.model.compute(kin, want_rollers=bool(request.want_rollers))
            check_forces(out.force, self.max_load)
        except ValueError as exc:
            self.bad_requests += 1
            self.get_logger().warning(f"step {kin_msg.step}: bad request: {exc}")
            response = self._refusal(kin_msg, STATUS_BAD_INPUT, str(exc))
        except Exception as exc:  # noqa: BLE001 - any failure becomes an error status
            self.bad_requests += 1
            self.failures.report(f"request of step {kin_msg.step}", exc)
            response = self._refusal(kin_msg, STATUS_ERROR,
                                     f"{self.get_name()}: {describe_exception(exc)}")
        else:
            response = self._response
            response.forces.header = kin_msg.header
            forces_to_msg(out, msg=response.forces)
        if self.rig is not None:
            self.rig.record(t_received, time.monotonic())
        return response

    @staticmethod
    def _refusal(kin_msg, status: int, message: str):
        response = ComputeBearingForces.Response()
        f = BearingForces()
        f.header = kin_msg.header
        f.step = kin_msg.step
        f.status, f.message = status, message
        response.forces = f
        return response


def main(args=None):
    return run_node(BearingService, "bearing_service", args)


#: The console script: :func:`main`, then a fast exit (tribo_common.fast_exit).
console_main = console_entry(main)


if __name__ == "__main__":
    console_main()
