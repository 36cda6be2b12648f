"""The run's graph as the ROS shaft master sees it: its peers' start-up, the endpoints
that belong to the run, and the served bearing's roller set.

:class:`RunGraph` is a mixin of :class:`.shaft_dynamics.ShaftDynamicsMaster` (an rclpy
node with the run's publishers, its service client and the peers' latched statuses):
the start-up wait for every endpoint of the run (docs/design/ros_protocol.md 14.3), the
check that no node outside the run serves or publishes on its names (14.10), and the
roller set of the bearing that serves the run (read from that node's ``roller_set``
parameter).
"""
from __future__ import annotations

import time

from rclpy.node import NodeNameNonExistentError

from tribo_common.kernel_start import say
from tribo_common.ros import FOLLOWER_NODE_PREFIX

from .providers import (ROLLER_SET_PARAMETER, PeerError, PeerTimeout, RosExcitationProvider,
                        served_roller_set, spin_until)


class ForeignEndpoint(PeerError):
    """A node outside this run serves or publishes on one of its names."""


#: ROS node name of the run's recorder (tribosim.launcher.nodes); its latched status is
#: ``recorder/status`` in the run's namespace, the launcher's ``/recorder/status`` remapped.
RECORDER_NODE = "recorder"
#: The start-up condition of the recorder's readiness (waited for last).
RECORDER_WAIT = "the recorder's ready status"

#: What rmw reports as the node of an endpoint whose node information is not yet known.
UNKNOWN_NODE_NAME = "_NODE_NAME_UNKNOWN_"


class RunGraph:
    """Start-up waits, foreign-endpoint checks and the served roller set (module notes).

    Uses of the master: ``service_name``, ``client``, ``clock_pub``, ``kin_pub``,
    ``outcome_pub``, ``roller_pub``/``roller_topic``, ``peers_ready``, ``peer_failure``,
    ``wait_for_recorder``, ``startup_timeout``, ``timeout`` and ``_param``.
    """

    def check_foreign_endpoints(self) -> None:
        """Refuse to run when a node outside this run serves or publishes on its names.

        Each name of the run has exactly one writer: the bearing service, the
        excitation node, this master. A second one is another run in the same
        ROS_DOMAIN_ID and namespace (or a stray node), whose messages would mix in.
        """
        service = self.service_name
        n_servers = self.count_services(service)
        if n_servers > 1:
            names = self._server_names(service, n_servers)
            raise ForeignEndpoint(f"{n_servers} servers on {service} ({', '.join(names)}); "
                                  f"expected 1, this run's "
                                  f"{self._param('bearing_node', 'bearing_service')}")
        rollers = ((self.roller_pub.topic_name, 1, "this master") if self.roller_topic else
                   (self.resolve_topic_name("roller_states"), 0,
                    "none: this master's roller_states_topic is off"))
        for topic, expected, owner in (
                (self.resolve_topic_name("excitation_state"), 1, "the excitation node"),
                (self.clock_pub.topic_name, 1, "this master"),
                (self.kin_pub.topic_name, 1, "this master"), rollers):
            infos = self.get_publishers_info_by_topic(topic)
            if len(infos) > expected:
                names = self._publisher_names(topic, infos)
                raise ForeignEndpoint(f"{len(infos)} publishers on {topic} ({', '.join(names)});"
                                      f" expected {expected}, {owner}")

    def _node_serves(self, name: str, ns: str, service: str) -> bool:
        """True if node ``ns``/``name`` is seen serving ``service`` (fully qualified)."""
        try:
            served = self.get_service_names_and_types_by_node(name, ns)
        except NodeNameNonExistentError:          # not in the graph (yet)
            return False
        return any(srv == service for srv, _types in served)

    def _server_names(self, service: str, count: int, settle: float = 2.0) -> list[str]:
        """Full node names of ``service``'s servers, waiting up to ``settle`` s until
        ``count`` are named (a node's name can be discovered after its endpoints)."""
        deadline = time.monotonic() + settle
        while True:
            names = sorted(f"{ns.rstrip('/')}/{name}"
                           for name, ns in self.get_node_names_and_namespaces()
                           if self._node_serves(name, ns, service))
            if len(names) >= count or time.monotonic() >= deadline:
                return names
            time.sleep(0.05)

    def _publisher_names(self, topic: str, infos, settle: float = 2.0) -> list[str]:
        """Full node names of ``topic``'s publishers, waiting up to ``settle`` s for names.

        An endpoint can be discovered before its node's name (the participant's node
        information arrives separately): rmw then reports ``_NODE_NAME_UNKNOWN_``. The
        graph is updated by the middleware's own threads, so re-reading it suffices.
        """
        deadline = time.monotonic() + settle
        while (any(i.node_name == UNKNOWN_NODE_NAME for i in infos)
               and time.monotonic() < deadline):
            time.sleep(0.05)
            infos = self.get_publishers_info_by_topic(topic) or infos
        return sorted(f"{i.node_namespace.rstrip('/')}/{i.node_name}" for i in infos)

    # -- discovery -------------------------------------------------------------------
    def wait_for_peers(self, executor, excitation: RosExcitationProvider) -> None:
        """Block until every endpoint of the run has matched (no sleep-and-hope)."""
        n_rec = 1 if self.wait_for_recorder else 0
        conditions = [(f"{name}'s ready status", lambda n=name: self.peers_ready[n])
                      for name in self.peers_ready if name != RECORDER_NODE]
        conditions += [
            self._bearing_condition(),
            self._excitation_condition(excitation),
            # excitation + bearing service (use_sim_time) + recorder subscribe to /clock.
            # The bearing's /clock match also gives its response writer time to match
            # this client: starting without it, the first response was lost (measured).
            (f"{2 + n_rec} /clock subscribers", lambda: self.clock_pub.get_subscription_count() >= 2 + n_rec),
            (f"{n_rec} kinematics subscribers", lambda: self.kin_pub.get_subscription_count() >= n_rec),
        ]
        if self.roller_topic:
            conditions.append((f"{n_rec} roller-state subscribers",
                               lambda: self.roller_pub.get_subscription_count() >= n_rec))
        if self.wait_for_recorder:
            conditions.append((RECORDER_WAIT, lambda: self.peers_ready[RECORDER_NODE]))
        deadline = time.monotonic() + self.startup_timeout
        for what, cond in conditions:
            if not (cond() or self.peer_failure):
                say("waiting", f"for {what}")    # the launcher shows the master's progress
            ok = spin_until(executor, lambda c=cond: c() or self.peer_failure,
                            max(0.0, deadline - time.monotonic()))
            if self.peer_failure:
                raise PeerError(self.peer_failure)
            if not ok:
                detail = self._recorder_wait_detail() if what == RECORDER_WAIT else ""
                raise PeerTimeout(f"start-up: {what} not discovered within "
                                  f"{self.startup_timeout} s{detail}")
        self._wait_for_followers(executor)
        self.check_foreign_endpoints()

    def _wait_for_followers(self, executor) -> None:
        """With a peer on another host (not among this master's local servers), wait up
        to ``timeout`` s for the outcome subscription of that host's launcher
        (``FOLLOWER_NODE_PREFIX``): it learns the run's end only from the latched outcome,
        which a run shorter than its discovery would otherwise end before it matched (the
        master gone, the follower waited out its time-outs). A peer started by hand (a
        rig) has no follower: then the wait ends after ``timeout`` s."""
        remote = [n for n in (str(self._param("bearing_node", "bearing_service")),
                              str(self._param("excitation_node", "excitation")))
                  if n not in self.peers_ready]
        if not remote:
            return
        topic = self.outcome_pub.topic_name

        def followed() -> bool:
            return any(i.node_name.startswith(FOLLOWER_NODE_PREFIX)
                       for i in self.get_subscriptions_info_by_topic(topic))
        if not followed():
            say("waiting", f"for the launcher of {', '.join(remote)} on {topic} "
                           f"(at most {self.timeout:g} s)")
            spin_until(executor, followed, self.timeout)

    def _recorder_wait_detail(self) -> str:
        """Why the recorder may not be ready, for the start-up time-out's message.

        Of the recorded topics, this master's own have their publisher and the
        excitation's was waited for before; the bearing's service events exist only
        with its introspection on, so they are the one to check; else the recorder's
        log names what it waits for."""
        event_topic = f"{self.service_name}/_service_event"
        if self.count_publishers(event_topic) == 0:
            return (f": no publisher on {event_topic}, which the recorder waits for (is "
                    f"the bearing service's introspection off? recording needs "
                    f"introspection:=contents)")
        return ": the recorder's log names the topics it still waits for"

    def _own_endpoint_condition(self, param: str, default: str, what: str, matched,
                                owns):
        """(what, condition) of the start-up wait for a peer's endpoint.

        When the peer node (parameter ``param``, default ``default``) is one of the
        servers started beside this master (``wait_for_nodes``), the endpoint must be
        that node's, seen in the graph (``owns(name, namespace)``): any matching endpoint
        (``matched()``) let a stray that was up first stand in for it, and the
        foreign-endpoint check right after could then run before the run's own endpoint
        was discovered (a stray excitation node passed unrefused once in a CI run).
        Otherwise (the peer on another host, a rig), any matching endpoint.
        """
        name = str(self._param(param, default))
        if name not in self.peers_ready:
            return what, matched
        ns = self.get_namespace()
        return (f"{what} of {ns.rstrip('/')}/{name}",
                lambda: matched() and owns(name, ns))

    def _excitation_condition(self, excitation: RosExcitationProvider):
        """Start-up wait for the excitation publisher (:meth:`_own_endpoint_condition`;
        parameter ``excitation_node``, default ``excitation``)."""
        topic = excitation.subscription.topic_name

        def owns(name: str, ns: str) -> bool:
            return any(i.node_name == name and i.node_namespace == ns
                       for i in self.get_publishers_info_by_topic(topic))
        return self._own_endpoint_condition(
            "excitation_node", "excitation", "the excitation publisher",
            lambda: excitation.subscription.get_publisher_count() >= 1, owns)

    def _bearing_condition(self):
        """Start-up wait for the bearing service (:meth:`_own_endpoint_condition`;
        parameter ``bearing_node``, default ``bearing_service``)."""
        service = self.service_name
        return self._own_endpoint_condition(
            "bearing_node", "bearing_service", "the bearing service " + service,
            self.client.service_is_ready,
            lambda name, ns: self._node_serves(name, ns, service))

    def take_roller_set(self, executor, driver) -> None:
        """Give ``driver`` the served bearing's roller set: the ``roller_set`` parameter
        of the node that serves the run's service (``bearing_service``'s, set at its
        configure). A server without it (a stand-in of another law, a rig) leaves it
        unknown: then the contact rule cannot run (PeerError naming the node), and the
        tracked roller is not checked."""
        names = self._server_names(self.service_name, 1)
        values = (served_roller_set(self, executor, names[0], self.timeout) if names
                  else None)
        server = names[0] if names else f"the server of {self.service_name}"
        if values:
            try:
                driver.use_roller_set(values)
            except ValueError as exc:
                raise PeerError(f"{server}'s {ROLLER_SET_PARAMETER} parameter: {exc}") from exc
        elif driver.run_params.exchange_contact_rule:
            raise PeerError(f"simulation.exchange_contact_rule = true needs the served "
                            f"bearing's roller set: {server} states no "
                            f"{ROLLER_SET_PARAMETER} parameter (tribo_common.roller_set "
                            f"layout); set exchange_contact_rule: false for this bearing")
