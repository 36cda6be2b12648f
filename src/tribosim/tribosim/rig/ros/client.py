"""The rig's client: one request per period, up to max(d, 1) outstanding, the latency
bridged by the newest answer's tangents (:mod:`tribosim.rig.session`).

The client takes the leanest rclpy path, as a rig written in Python would: no executor
and no futures in the loop; an rcl wait set over the service client wakes it at the
next slot or when an answer arrives (``send_request`` / ``take_response`` of the
client's handle, matched by sequence number); one request message, refilled per slot
from arrays prepared before the session; the garbage collector is off during the
session. The client uses the service's documented pipelining QoS
(``tribo_bearing_node.ros.bearing_service.CLIENT_QOS``, keep-all).

:class:`RigBearingNode` starts a bearing service of its own (its own namespace,
``autostart:=false``, rig mode, introspection off: the rig records its own exchanges)
and drives it through its lifecycle: per session, configure (the node's ``rig.period``
set through its parameter service first, so its diagnostics count that session only),
a few untimed exchanges while it is inactive (they match the response path), activate;
deactivate + cleanup before the next; shutdown at the end.
"""
from __future__ import annotations

import array
import gc
import math
import os
import time
import uuid
from pathlib import Path
from typing import Optional

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from tribo_interfaces.srv import ComputeBearingForces

from tribo_bearing_node.rig import STATUS_NAME
from tribo_common.cpu_time import own_cpu, process_cpu
from tribo_common.ros import realtime as rt_options
from tribo_common.ros.lifecycle import (ACTIVATE, CLEANUP, CONFIGURE, DEACTIVATE, SHUTDOWN,
                                        LifecycleClient)
from tribosim.config import DEFAULT_CONFIG, load_config
from tribosim.launcher.nodes import dds_environment
from tribosim.launcher.processes import NodeProcess, executable
from tribosim.launcher.run import write_run_files

from ..session import Extrapolator, RigPoint, SessionRecord, Trajectory

#: Steady-clock lead before the first slot, s (the loop's first wake-up).
LEAD = 0.05
#: Untimed exchanges before a session (the first answers of a new match come late).
WARM_UP = 20


class RigClient:
    """The rig's rclpy node, its service client and the wait set of the paced loop."""

    def __init__(self, service: str) -> None:
        # here, not at the top: importing the bearing node's module installs its start-up
        # signal handlers (quiet_start)
        from tribo_bearing_node.ros.bearing_service import CLIENT_QOS

        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(f"tribosim_rig_{uuid.uuid4().hex[:6]}",
                                      context=self.context, start_parameter_services=False)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.srv = ComputeBearingForces
        self.client = self.node.create_client(ComputeBearingForces, service,
                                              qos_profile=CLIENT_QOS)
        self.service = service
        self._ws = _rclpy.WaitSet(0, 0, 0, 1, 0, 0, self.context.handle)
        self.diagnostics: list = []

    def spin_once(self, timeout: float) -> None:
        self.executor.spin_once(timeout_sec=timeout)

    def spin_until(self, predicate, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                return False
            self.spin_once(0.02)
        return True

    def wait_for_service(self, timeout: float, alive=None) -> None:
        if not self.spin_until(lambda: self.client.service_is_ready()
                               or (alive is not None and not alive()), timeout) \
                or not self.client.service_is_ready():
            raise ValueError(f"--service {self.service!r}: no server within {timeout:g} s")

    def listen_to_diagnostics(self, topic: str) -> None:
        self.node.create_subscription(DiagnosticArray, topic, self.diagnostics.append, 10)

    def node_timing(self, hardware_id: str, requests: int, timeout: float = 5.0) -> dict:
        """The node's own rig timing (its /diagnostics) once it covers ``requests``."""
        def latest() -> dict:
            for arr in reversed(self.diagnostics):
                for st in arr.status:
                    if st.name == STATUS_NAME and st.hardware_id == hardware_id:
                        return {kv.key: kv.value for kv in st.values}
            return {}
        self.spin_until(lambda: latest().get("requests") == str(requests), timeout)
        return latest()

    # ---------------------------------------------------------------- the loop
    def warm_up(self, traj: Trajectory, count: int = WARM_UP, timeout: float = 30.0) -> None:
        """``count`` untimed exchanges, one at a time, before a session: the first
        answers of a new match come late (0.8 s here: the server's response writer
        matches the client's reader a moment after the service is seen). Any answer
        will do: the rig's own node gets them while still inactive (answered with its
        state, not counted in its rig timing)."""
        req = self.srv.Request()
        kin = req.kinematics
        kin.y, kin.z, kin.ydot, kin.zdot, kin.shaft_speed, kin.shaft_angle = (
            array.array("d", traj.state[0, r].tobytes()) for r in range(6))
        Resp = self.srv.Response
        handle = self.client.handle
        for k in range(count):
            kin.step = k
            seq = handle.send_request(req)
            deadline = time.monotonic() + timeout
            while True:
                header, _ = handle.take_response(Resp)
                if header is not None and header.request_id.sequence_number == seq:
                    break
                if time.monotonic() > deadline:
                    raise ValueError(f"--service {self.service!r}: no answer to a warm-up "
                                     f"request within {timeout:g} s")
                if header is None:
                    self._wait(0.05)

    def _wait(self, timeout: float) -> None:
        self._ws.clear_entities()
        self._ws.add_client(self.client.handle)
        self._ws.wait(max(0, int(timeout * 1e9)))

    def play(self, point: RigPoint, traj: Trajectory) -> SessionRecord:
        """One session at ``point`` over ``traj`` (looped), in real time."""
        nb = traj.n_bearings
        rec = SessionRecord.empty(point, nb)
        n_slots, period, limit, depth = point.requests, point.period, point.limit, point.depth
        length = len(traj)
        rows = [[array.array("d", traj.state[i, r].tobytes()) for r in range(6)]
                for i in range(length)]
        req = self.srv.Request()
        kin = req.kinematics
        kin.header.frame_id = "rig"
        Resp = self.srv.Response
        handle = self.client.handle
        ex = Extrapolator(nb)
        state = traj.state
        pending: dict[int, int] = {}        # sequence number -> slot
        newest = [-1]
        perf = time.perf_counter
        sent, answered, applied = rec.sent, rec.answered, rec.applied
        send_cost, take_cost, exact = rec.send_cost, rec.take_cost, rec.exact
        used_step, traj_index, status = rec.used_step, rec.traj_index, rec.status
        work_cost = rec.work_cost

        def take_all() -> None:
            while True:
                t = perf()
                header, resp = handle.take_response(Resp)
                if header is None:
                    return
                t_taken = perf()
                slot = pending.pop(header.request_id.sequence_number, None)
                f = resp.forces
                if slot is None:
                    continue
                answered[slot] = t_taken - t0
                take_cost[slot] = t_taken - t
                status[slot] = f.status
                if f.status in (0, 2):
                    force = np.column_stack((np.frombuffer(f.force_y), np.frombuffer(f.force_z)))
                    exact[slot] = force
                    if slot > newest[0]:
                        g = f.force_angle_gradient
                        ex.take(force, np.frombuffer(f.stiffness).reshape(nb, 2, 2),
                                np.frombuffer(f.damping).reshape(nb, 2, 2),
                                state[traj_index[slot]],
                                np.frombuffer(g).reshape(nb, 2) if len(g) else None)
                        newest[0] = slot
                work_cost[slot] = perf() - t_taken

        cpu0 = own_cpu()
        gc_was = gc.isenabled()
        gc.disable()
        t0 = perf() + LEAD
        try:
            for n in range(n_slots):
                slot_t = n * period
                while True:
                    now = perf() - t0
                    take_all()
                    if now >= slot_t:
                        break
                    self._wait(slot_t - now)
                i = n % length
                traj_index[n] = i
                if len(pending) < limit:
                    r = rows[i]
                    kin.y, kin.z, kin.ydot, kin.zdot, kin.shaft_speed, kin.shaft_angle = r
                    kin.step = n
                    kin.time = slot_t
                    kin.header.stamp.sec = int(slot_t)
                    kin.header.stamp.nanosec = int((slot_t % 1.0) * 1e9)
                    t = perf()
                    pending[handle.send_request(req)] = n
                    sent[n] = t - t0
                    send_cost[n] = perf() - t
                    if depth == 0:          # lockstep: wait for this answer until the next slot
                        end = slot_t + period
                        while n in pending.values():
                            now = perf() - t0
                            if now >= end:
                                break
                            self._wait(end - now)
                            take_all()
                if newest[0] >= 0:
                    t = perf()
                    applied[n] = ex.force(state[i])
                    used_step[n] = newest[0]
                    if np.isfinite(sent[n]):
                        work_cost[n] = (0.0 if math.isnan(work_cost[n]) else work_cost[n]) \
                            + perf() - t
            end = perf() + 2.0                   # the answers still outstanding
            while pending and perf() < end:
                self._wait(0.05)
                take_all()
        finally:
            if gc_was:
                gc.enable()
        rec.wall = perf() - t0
        rec.client_cpu = own_cpu() - cpu0
        return rec

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


class RigBearingNode:
    """A bearing service process of the rig's own, driven through its lifecycle.

    Parameters
    ----------
    config_file : Path
        The configuration the node serves (a bag's, or the preset).
    work : Path
        Where its parameters file and log go.
    model : str
    realtime : dict
        ``realtime.*`` parameters (fifo_priority, cpus) to start with (each session may
        set them anew before its configure).
    """

    NODE = "bearing_service"
    SERVICE = "rig_forces"

    def __init__(self, config_file: Path, work: Path, model: str,
                 realtime: Optional[dict] = None) -> None:
        self.namespace = f"/tribosim_rig_{uuid.uuid4().hex[:8]}"
        self.fqn = f"{self.namespace}/{self.NODE}"
        self.service = f"{self.namespace}/{self.SERVICE}"
        self.diagnostics_topic = f"{self.namespace}/diagnostics"
        work.mkdir(parents=True, exist_ok=True)
        _, params = write_run_files(load_config(config_file), work)
        rt = {"fifo_priority": 0, "cpus": "", **(realtime or {})}
        argv = [executable("bearing_service"), "--ros-args", "--params-file", str(params),
                "-r", f"__ns:={self.namespace}", "-r", f"/diagnostics:={self.diagnostics_topic}",
                "-p", f"model:={model}", "-p", f"service_name:={self.SERVICE}",
                "-p", "autostart:=false", "-p", "introspection:='off'",
                "-p", "rig.enabled:=true", "-p", "rig.period:=0.001",
                "-p", "rig.diagnostics_period:=0.5",
                "-p", f"realtime.fifo_priority:={int(rt['fifo_priority'])}",
                "-p", f"realtime.cpus:='{rt['cpus']}'"]
        os.environ.update(dds_environment())
        self.proc = NodeProcess(self.NODE, argv, work / "bearing_service.log")
        self.lifecycle = None
        self._set_params = None

    @property
    def pid(self) -> int:
        return self.proc.proc.pid

    def alive(self) -> bool:
        return self.proc.returncode is None

    def attach(self, rig: RigClient, timeout: float = 300.0) -> None:
        """The lifecycle and parameter clients on the rig's node."""
        self.lifecycle = LifecycleClient(rig.node, self.fqn, rig.spin_once)
        self._set_params = rig.node.create_client(SetParameters, f"{self.fqn}/set_parameters")
        self._rig = rig
        if not self.lifecycle.wait_for_services(timeout, self.alive):
            raise ValueError(f"{self.fqn}: no lifecycle services within {timeout:g} s; its "
                             f"log: {self.proc.tail(10)}")

    def set_parameters(self, values: dict) -> None:
        params = []
        for name, value in values.items():
            if isinstance(value, bool):
                v = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
            elif isinstance(value, int):
                v = ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=value)
            elif isinstance(value, float):
                v = ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=value)
            else:
                v = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=str(value))
            params.append(Parameter(name=name, value=v))
        if not self._rig.spin_until(self._set_params.service_is_ready, 30.0):
            raise ValueError(f"{self.fqn}: no parameter service")
        fut = self._set_params.call_async(SetParameters.Request(parameters=params))
        if not self._rig.spin_until(fut.done, 30.0):
            raise ValueError(f"{self.fqn}: set_parameters not answered")
        for p, r in zip(params, fut.result().results):
            if not r.successful:
                raise ValueError(f"{self.fqn}: parameter {p.name}: {r.reason}")

    def configure(self, period: float, parameters: Optional[dict] = None) -> None:
        """From any state: set ``rig.period`` (and ``parameters``: ``{name: value}`` of
        the node, e.g. ``realtime.fifo_priority``, ``introspection``), then configure (a new
        configure starts the node's rig timing afresh). Leaves it inactive."""
        state = self.lifecycle.state()
        if state == "active":
            self.lifecycle.require(DEACTIVATE)
            state = "inactive"
        if state == "inactive":
            self.lifecycle.require(CLEANUP)
        values = {"rig.period": float(period), **(parameters or {})}
        self.set_parameters(values)
        self.lifecycle.require(CONFIGURE, 300.0, self.alive)

    def activate(self) -> None:
        self.lifecycle.require(ACTIVATE)

    def stop(self) -> Optional[int]:
        """Shutdown transition (the process ends), else SIGINT."""
        if self.lifecycle is not None and self.alive():
            try:
                self.lifecycle.change(SHUTDOWN, 10.0, self.alive)
            except Exception:  # noqa: BLE001 - it is stopped by a signal below then
                pass
            self.proc.wait(5.0)
            self.lifecycle.close()
        return self.proc.stop(grace=5.0)


def run_sessions(points, traj: Trajectory, work: Path, model: str,
                 config_file: Optional[Path] = None, service: Optional[str] = None,
                 node_name: Optional[str] = None, node_parameters: Optional[list] = None,
                 client_realtime=None, progress=print) -> list[SessionRecord]:
    """Play every point of ``points`` in turn against a bearing node of the rig's own
    (default; serving ``config_file``, else the bag's configuration, else the preset),
    or against a running ``service`` (then ``node_name``, its fully qualified name, for
    its diagnostics; its lifecycle is left alone).

    ``node_parameters`` (optional): one ``{name: value}`` per point for the rig's own node
    (``realtime.fifo_priority``, ``realtime.cpus``, ``introspection``), set before its
    configure;
    ``client_realtime`` (optional): one ``RealtimeOptions`` per point (or one for all),
    applied to this process's threads for that session only (the node, started before,
    does not inherit them).
    """
    own = service is None
    node = None
    work.mkdir(parents=True, exist_ok=True)
    if own:
        if config_file is None and traj.config_text is not None:
            config_file = work / "rig_config.yaml"
            config_file.write_text(traj.config_text)
        if config_file is None:
            config_file = Path(DEFAULT_CONFIG)
        node = RigBearingNode(Path(config_file), work, model)
        service, node_name = node.service, node.fqn
    rig = RigClient(service)
    records = []
    if client_realtime is None or isinstance(client_realtime, rt_options.RealtimeOptions):
        client_realtime = [client_realtime] * len(points)
    try:
        if own:
            rig.listen_to_diagnostics(node.diagnostics_topic)
            node.attach(rig)
        elif node_name:
            rig.listen_to_diagnostics("/diagnostics")
        for k, point in enumerate(points):
            params = node_parameters[k] if node_parameters else None
            if own:
                node.configure(point.period, params)
            rig.wait_for_service(60.0, node.alive if own else None)
            rig.warm_up(traj)
            if own:
                node.activate()
            progress(f"rig: {point.label()}, {point.duration:g} s ({point.requests} slots) "
                     f"against {service} ...")
            cpu0 = process_cpu(node.pid) if own else None
            mine = client_realtime[k]
            applied = rt_options.apply(mine) if mine is not None and mine.any else None
            try:
                rec = rig.play(point, traj)
            finally:
                if applied is not None:
                    rt_options.restore(applied)
            if mine is not None and mine.any:
                rec.messages.append(f"client real-time: {mine.describe()}")
            if own:
                rec.node_cpu = process_cpu(node.pid) - cpu0
            if node_name:         # (a running node also counted the warm-up requests)
                rec.node_timing = rig.node_timing(
                    node_name, int(np.isfinite(rec.sent).sum()) + (0 if own else WARM_UP))
            if own and params:
                rec.messages.append("node: " + node_options_text(params))
            records.append(rec)
    finally:
        if node is not None:
            node.stop()
        rig.close()
    return records



def node_options_text(params: dict) -> str:
    """The node's non-default options of a session, in words.

    >>> node_options_text({"realtime.fifo_priority": 50, "realtime.cpus": "1",
    ...                    "introspection": "contents"})
    'SCHED_FIFO priority 50, CPUs [1], introspection contents'
    """
    rt = rt_options.RealtimeOptions.from_mapping({k[len("realtime."):]: v for k, v in params.items()
                                       if k.startswith("realtime.")})
    words = [rt.describe()] if rt.any else []
    if params.get("introspection", "off") != "off":
        words.append(f"introspection {params['introspection']}")
    return ", ".join(words) or "none"
