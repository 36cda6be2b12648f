"""Driving a managed (lifecycle) node through its transitions, over its own services.

A ROS 2 managed node (``rclpy.lifecycle.LifecycleNode``) offers
``<node>/change_state`` (``lifecycle_msgs/srv/ChangeState``: a transition by id or
label, answered ``success`` true or false) and ``<node>/get_state``
(``lifecycle_msgs/srv/GetState``: the primary state's label). The bearing service is
one (docs/design/ros_protocol.md 14.14): ``tribosim run`` and ``tribosim rig`` start it
unconfigured and drive it with these.

``ChangeState`` carries no reason for a failure; the node logs it and publishes it on
``node_errors`` (``<node>: configure failed: <reason>``, :mod:`.executor`), which
:class:`LifecycleClient` reads to give the reason with the result.

- :class:`LifecycleClient` -- transitions from a node of the caller, spun by the
  caller's ``spin_once`` (a test's executor, the rig's);
- :class:`BringUp` -- configure then activate, in a thread with its own rclpy context
  (the launcher, beside its supervision of the processes).
"""
from __future__ import annotations

import threading
import time
from typing import Callable, Optional

import rclpy
from lifecycle_msgs.srv import ChangeState, GetState
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import String

from .executor import NODE_ERRORS_TOPIC, describe_exception, node_errors_qos

#: Transition labels of ``lifecycle_msgs/msg/Transition`` (rcl_lifecycle's names).
CONFIGURE, ACTIVATE, DEACTIVATE, CLEANUP, SHUTDOWN = (
    "configure", "activate", "deactivate", "cleanup", "shutdown")


class LifecycleError(RuntimeError):
    """A transition failed or a lifecycle service did not answer; the message says which
    and why."""


class LifecycleClient:
    """The lifecycle services of the managed node ``target`` (its fully qualified name,
    e.g. ``/tribosim_1a2b3c4d/bearing_service``), called from ``node``.

    ``spin_once(timeout_s)`` lets ``node``'s executor work while a call waits (default:
    ``time.sleep``, for a node spun by another thread).
    """

    def __init__(self, node, target: str,
                 spin_once: Optional[Callable[[float], None]] = None) -> None:
        self.node = node
        self.target = "/" + target.strip("/")
        self._spin_once = spin_once or time.sleep
        self._change = node.create_client(ChangeState, f"{self.target}/change_state")
        self._get = node.create_client(GetState, f"{self.target}/get_state")
        self._ChangeState, self._GetState = ChangeState, GetState
        namespace = self.target.rsplit("/", 1)[0]
        self.errors: list[str] = []
        self._errors = node.create_subscription(
            String, f"{namespace}/{NODE_ERRORS_TOPIC}", lambda m: self.errors.append(m.data),
            node_errors_qos())

    def _wait(self, done: Callable[[], bool], timeout: float,
              alive: Optional[Callable[[], bool]] = None) -> bool:
        deadline = time.monotonic() + timeout
        while not done():
            if time.monotonic() > deadline or (alive is not None and not alive()):
                return done()
            self._spin_once(0.02)
        return True

    def wait_for_services(self, timeout: float, alive=None) -> bool:
        """True once both services are offered (within ``timeout`` s, while ``alive()``)."""
        return self._wait(lambda: self._change.service_is_ready() and self._get.service_is_ready(),
                          timeout, alive)

    def _call(self, client, request, what: str, timeout: float, alive=None):
        if not self.wait_for_services(timeout, alive):
            raise LifecycleError(f"{self.target}: no lifecycle services ({what}) within {timeout:g} s")
        future = client.call_async(request)
        if not self._wait(future.done, timeout, alive):
            client.remove_pending_request(future)
            raise LifecycleError(f"{self.target}: {what} not answered within {timeout:g} s")
        return future.result()

    def state(self, timeout: float = 10.0, alive=None) -> str:
        """The node's primary state: ``unconfigured``, ``inactive``, ``active`` or
        ``finalized``."""
        return self._call(self._get, self._GetState.Request(), "get_state", timeout,
                          alive).current_state.label

    def change(self, transition: str, timeout: float = 60.0, alive=None) -> bool:
        """Ask for ``transition`` (label: configure, activate, deactivate, cleanup,
        shutdown); True when the node completed it. ``timeout`` covers the transition's
        own work (configure compiles or loads the kernels: seconds)."""
        request = self._ChangeState.Request()
        request.transition.label = transition
        return bool(self._call(self._change, request, transition, timeout, alive).success)

    def require(self, transition: str, timeout: float = 60.0, alive=None) -> None:
        """:meth:`change`, raising :class:`LifecycleError` with the node's reason (from
        ``node_errors``, waited for at most 2 s) when the transition fails."""
        seen = len(self.errors)
        if self.change(transition, timeout, alive):
            return
        prefix = f"{self.target.rsplit('/', 1)[1]}: {transition} failed"
        self._wait(lambda: any(e.startswith(prefix) for e in self.errors[seen:]), 2.0)
        reasons = [e for e in self.errors[seen:] if e.startswith(prefix)]
        raise LifecycleError(reasons[-1] if reasons else
                             f"{prefix} (state {self.state(5.0)!r}; the node's log says why)")

    def close(self) -> None:
        self.node.destroy_client(self._change)
        self.node.destroy_client(self._get)
        self.node.destroy_subscription(self._errors)


class BringUp:
    """Configure, then activate, the managed node ``target``, in a thread of its own with
    its own rclpy context: what a launcher does beside watching its processes.

    ``alive()`` (optional) ends the attempt once false (the node's process exited);
    ``timeout`` s covers the wait for the node's services and each transition (the
    kernels' compilation on a new machine is in configure). :attr:`error` is the reason
    of a failure ("" while none), :attr:`done` is set when it ended either way.
    """

    def __init__(self, target: str, timeout: float = 300.0,
                 alive: Optional[Callable[[], bool]] = None) -> None:
        self.target = target
        self.timeout = float(timeout)
        self.alive = alive
        self.error = ""
        self.done = threading.Event()
        self._stop = threading.Event()
        # _run imports nothing (its names are the module's): two threads importing rclpy
        # at once deadlock
        self._thread = threading.Thread(target=self._run, name="lifecycle-bring-up", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        context = Context()
        try:
            rclpy.init(context=context)
            node = rclpy.create_node("tribosim_lifecycle", context=context,
                                     start_parameter_services=False)
            executor = SingleThreadedExecutor(context=context)
            executor.add_node(node)
            client = LifecycleClient(node, self.target,
                                     lambda t: executor.spin_once(timeout_sec=t))

            def alive() -> bool:
                return not self._stop.is_set() and (self.alive is None or self.alive())
            try:
                for transition in (CONFIGURE, ACTIVATE):
                    client.require(transition, self.timeout, alive)
            finally:
                client.close()
                executor.shutdown()
                node.destroy_node()
        except Exception as exc:  # noqa: BLE001 - the reason is what the caller reports
            self.error = str(exc) if isinstance(exc, LifecycleError) else describe_exception(exc)
        finally:
            rclpy.try_shutdown(context=context)
            self.done.set()

    def close(self, timeout: float = 5.0) -> None:
        """Stop waiting and end the thread (joined at most ``timeout`` s)."""
        self._stop.set()
        self._thread.join(timeout=timeout)
