"""ROS-backed providers for the shaft integrator: the same
:class:`~tribo_common.bearing_exchange.BearingForceProvider` and
:class:`~tribo_common.excitation_exchange.ExcitationProvider` protocols the in-process
co-simulation uses, implemented over a service client and a topic.

Both wait by spinning the owning node's executor (from the calling thread) and
raise :class:`PeerTimeout` naming the silent peer after ``timeout`` seconds.
"""
from __future__ import annotations

import time as _time

from rcl_interfaces.srv import GetParameters
from rclpy.parameter import parameter_value_to_python
from tribo_interfaces.msg import ExcitationState
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.ros.excitation_conversions import excitation_from_msg
from tribo_common.excitation_exchange import ExcitationSample
from tribo_common.ros.conversions import forces_from_msg, kinematics_to_msg
from tribo_common.bearing_exchange import (
    STATUS_BAD_INPUT,
    STATUS_ERROR,
    BearingForcesSample,
    BearingKinematicsSample,
)


class PeerTimeout(RuntimeError):
    """A peer node did not answer in time; the message names it."""


class PeerError(RuntimeError):
    """A peer answered with an error status (or reported a failure)."""


def _no_failure() -> str | None:
    return None


def raise_if_failed(failure) -> None:
    """Raise PeerError with the text of a peer's failure report, if there is one."""
    text = failure()
    if text:
        raise PeerError(text)


def spin_until(executor, done, timeout: float) -> bool:
    """Spin ``executor`` until ``done()`` or ``timeout`` s elapse; True if done."""
    if done():
        return True
    deadline = _time.monotonic() + timeout
    while True:
        executor.spin_once(timeout_sec=min(0.05, max(0.0, deadline - _time.monotonic())))
        if done():
            return True
        if _time.monotonic() >= deadline:
            return False


#: Parameter of the bearing node that states its roller set (``tribo_bearing_node.ros.
#: bearing_service``, ``tribo_common.roller_set`` layout).
ROLLER_SET_PARAMETER = "roller_set"


def served_roller_set(node, executor, server: str, timeout: float) -> list[float] | None:
    """The roller set node ``server`` (full name) states in its ``roller_set``
    parameter, read through its parameter service; None when it declares none, has no
    parameter service or does not answer within ``timeout`` s (a stand-in, a rig)."""
    client = node.create_client(GetParameters, f"{server}/get_parameters")
    try:
        if not spin_until(executor, client.service_is_ready, timeout):
            return None
        future = client.call_async(GetParameters.Request(names=[ROLLER_SET_PARAMETER]))
        if not (spin_until(executor, future.done, timeout) and future.result()):
            return None
        found = future.result().values          # empty: no such parameter
        return (parameter_value_to_python(found[0]) or None) if found else None
    finally:
        node.destroy_client(client)


class RosExcitationProvider:
    """Excitation by step index from the ``excitation_state`` topic."""

    def __init__(self, node, executor, topic: str, qos, timeout: float, failure=_no_failure):
        self.executor = executor
        self.timeout = timeout
        self.failure = failure   # () -> text of a peer's failure report, or None
        self.buffer: dict[int, ExcitationSample] = {}
        self.wait_time = 0.0  # s spent waiting for excitation messages
        self.subscription = node.create_subscription(ExcitationState, topic, self._on_msg, qos)

    def _on_msg(self, msg) -> None:
        self.buffer[int(msg.step)] = excitation_from_msg(msg)

    def sample(self, step: int, time: float) -> ExcitationSample:
        t0 = _time.perf_counter()
        ok = spin_until(self.executor, lambda: step in self.buffer or self.failure(),
                        self.timeout)
        self.wait_time += _time.perf_counter() - t0
        raise_if_failed(self.failure)
        if not ok:
            raise PeerTimeout(
                f"excitation node went silent: no ExcitationState for step {step} on "
                f"{self.subscription.topic_name} within {self.timeout} s")
        sample = self.buffer.pop(step)
        if abs(sample.time - time) > 1e-12 * max(1.0, abs(time)):
            raise PeerError(f"excitation step {step} has time {sample.time!r} s, expected "
                            f"{time!r} s (time_step mismatch between nodes?)")
        return sample


class RosBearingProvider:
    """Bearing forces from the ``ComputeBearingForces`` service, one call per step;
    publishes the kinematics of every step on the way."""

    def __init__(self, node, executor, client, kinematics_publisher, timeout: float,
                 failure=_no_failure):
        self.failure = failure   # () -> text of a peer's failure report, or None
        self.node = node
        self.executor = executor
        self.client = client
        self.publisher = kinematics_publisher
        self.timeout = timeout
        # one request object for the run, refilled each step (call_async serialises
        # it before returning, so reuse is safe)
        self.request = ComputeBearingForces.Request()
        self.request.kinematics.header.frame_id = "shaft"
        self.publish_time = 0.0  # s in converting and publishing the kinematics
        self.call_time = 0.0     # s from sending the request to having the decoded answer
        self.last_response = None  # BearingForces message of the last answer

    def compute(self, kinematics: BearingKinematicsSample,
                want_rollers: bool = False) -> BearingForcesSample:
        return self.result(self.submit(kinematics, want_rollers))

    def static_requests(self) -> "StaticRequests":
        """This service for the static solve's Newton iterations: the requests without the
        kinematics publish (they are not steps of the run; the bag holds them as step-0
        service events)."""
        return StaticRequests(self)

    def submit(self, kinematics: BearingKinematicsSample, want_rollers: bool = False,
               publish: bool = True):
        """Publish the kinematics (unless not ``publish``) and send the request without
        waiting: the handle :meth:`result` takes (a pipelined run keeps up to
        ``exchange_delay`` of them)."""
        t0 = _time.perf_counter()
        request = self.request
        kinematics_to_msg(kinematics, msg=request.kinematics)
        request.want_rollers = bool(want_rollers)
        # the kinematics are published before the request: published while the bearing
        # node computes, they compete with it for the CPU
        if publish:
            self.publisher.publish(request.kinematics)
        future = self.client.call_async(request)
        self.publish_time += _time.perf_counter() - t0  # conversion, send and publish
        return future, int(kinematics.step)

    def result(self, handle) -> BearingForcesSample:
        """Wait for the answer of a :meth:`submit` (spinning the executor)."""
        future, step = handle
        t1 = _time.perf_counter()
        ok = spin_until(self.executor, lambda: future.done() or self.failure(), self.timeout)
        if not future.done():
            self.client.remove_pending_request(future)
            raise_if_failed(self.failure)
        if not ok:
            raise PeerTimeout(
                f"bearing node went silent: {self.client.srv_name} did not answer step "
                f"{step} within {self.timeout} s")
        self.last_response = future.result().forces
        forces = forces_from_msg(self.last_response)
        self.call_time += _time.perf_counter() - t1
        if forces.status == STATUS_BAD_INPUT:
            raise PeerError(f"bearing service rejected step {step}: {forces.message}")
        if forces.status == STATUS_ERROR:
            raise PeerError(f"bearing service failed on step {step}: {forces.message}")
        return forces


class StaticRequests:
    """The bearing service as the static solve's provider (:meth:`RosBearingProvider.
    static_requests`): ``compute`` sends the request without publishing the kinematics."""

    def __init__(self, provider: RosBearingProvider):
        self.provider = provider

    def compute(self, kinematics: BearingKinematicsSample,
                want_rollers: bool = False) -> BearingForcesSample:
        p = self.provider
        return p.result(p.submit(kinematics, want_rollers, publish=False))
