"""The master's start-up wait for the bearing service takes the run's own server only.

``ShaftDynamicsMaster._bearing_condition`` against a real ROS graph: two stand-in
bearing servers (tests/ros/peers/fake_bearing_peer.py) in one namespace, a stray that
is up first and the run's own ``bearing_service``. While only the stray serves, the
service is "ready" for the master's client, yet the wait must go on when the run's
bearing node is a local server (``wait_for_nodes``); with the bearing on another host
(not in ``wait_for_nodes``) any server does (docs/design/ros_protocol.md 14.3).
"""
from __future__ import annotations

import sys
from pathlib import Path

from tribo_common.ros.status import status_topic

PEERS = Path(__file__).parent / "peers"

NS = "/tribosim_probe01"


class _Probe:
    """The master's start-up conditions on the test's node, in the run's namespace."""

    def __init__(self, node, local_servers: dict[str, bool]):
        from shaft_dynamics_node.ros.shaft_dynamics import ShaftDynamicsMaster
        from tribo_interfaces.srv import ComputeBearingForces

        self._master = ShaftDynamicsMaster
        self.node = node
        self.peers_ready = local_servers
        self.client = node.create_client(ComputeBearingForces, f"{NS}/compute_bearing_forces")
        self.service_name = node.resolve_service_name(self.client.srv_name)

    def condition(self):
        return self._master._bearing_condition(self)

    def serves(self, name: str) -> bool:
        return self._master._node_serves(self, name, NS, f"{NS}/compute_bearing_forces")

    # what the master's methods use of the node
    def _own_endpoint_condition(self, *args):
        return self._master._own_endpoint_condition(self, *args)

    def _node_serves(self, *args):
        return self._master._node_serves(self, *args)

    def _param(self, _name, default):
        return default

    def get_namespace(self) -> str:
        return NS

    def get_service_names_and_types_by_node(self, name: str, ns: str):
        return self.node.get_service_names_and_types_by_node(name, ns)


def _server(start_process, name: str):
    p = start_process([sys.executable, str(PEERS / "fake_bearing_peer.py"),
                       "compute_bearing_forces", "1e8", "100", "--no-introspection",
                       "--ros-args", "-r", f"__ns:={NS}", "-r", f"__node:={name}"],
                      status_topic=status_topic(NS, name))
    p.wait_ready(timeout=60)
    return p


def test_a_stray_server_does_not_stand_in_for_the_runs_own(ros_node, start_process, spin):
    local = _Probe(ros_node, {"bearing_service": False})   # the run's bearing is local
    remote = _Probe(ros_node, {})                           # the bearing on another host
    _server(start_process, "stray_bearing")
    # the stray is matched and seen in the graph by name: the only server there is
    assert spin(ros_node, lambda: local.client.service_is_ready()
                and local.serves("stray_bearing"), 30.0)
    what, cond = local.condition()
    assert not cond()
    assert what == f"the bearing service {NS}/compute_bearing_forces of {NS}/bearing_service"
    assert remote.condition()[1]()                          # any server, for a remote bearing
    _server(start_process, "bearing_service")
    assert spin(ros_node, cond, 30.0)
    assert local.serves("stray_bearing") and local.serves("bearing_service")
