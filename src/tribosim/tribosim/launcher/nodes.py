"""The nodes of a ROS co-simulation run: one table, read by every way of starting them.

``tribosim run --transport ros`` (:mod:`tribosim.launcher.run`) and the launch file
(``launch/cosim.launch.py``) both build their processes from :data:`NODES`, so the
topology (which nodes, which package and console script, which parameters) is written
once. A node is named by its *role* on the command line (``--nodes
master,excitation,recorder``); its ROS node name is :attr:`NodeSpec.node_name`.

Parameters beyond the shared ``ros__parameters`` file are built by
:meth:`NodeSpec.parameters` from a :class:`RunSettings` of plain values: the
launcher turns them into ``-p name:=value``, the launch file (which resolves its
arguments first, in an ``OpaqueFunction``) passes them to ``launch_ros.actions.Node``.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional

@dataclass(frozen=True)
class RunSettings:
    """What a run's nodes need besides the shared parameters file.

    Attributes
    ----------
    model : str
        Bearing model, ``dry`` or ``lubricated``.
    record : bool
        Whether the run has a recorder (wherever it runs): the excitation node waits
        for one more subscriber and the master for the recorder's ready status.
    timeout : float
        Peer silence time-out of the master, s.
    startup_timeout : float
        Time the master waits for every peer at start-up, s.
    result_file : str
        Where the master writes ``result.npz`` ('' for none).
    bag, config_file : str
        The recorder's bag folder and the effective configuration it stores.
    namespace : str
        The run's namespace (its identity), stored in the bag's metadata.
    local_servers : str
        Node names of the servers started beside the master (comma-separated): the
        master waits for their ready status (``wait_for_nodes``); '' for none.
    roller_topic : bool
        Whether the master also publishes the per-roller states on ``/roller_states``
        (``roller_states_topic``; default False: they are recorded once, in the bearing
        service's response events, docs/design/ros_protocol.md 14.13).
    bearing_autostart : bool
        Whether the bearing service (a managed node) configures and activates itself
        (``autostart``; default True, e.g. the launch file); ``tribosim run`` drives
        its transitions instead (False; ros_protocol.md 14.14).
    """

    model: str = "lubricated"
    record: bool = True
    timeout: float = 2.0
    startup_timeout: float = 300.0
    result_file: str = ""
    bag: str = ""
    config_file: str = ""
    namespace: str = ""
    local_servers: str = ""
    roller_topic: bool = False
    bearing_autostart: bool = True


@dataclass(frozen=True)
class NodeSpec:
    """One node of the run: where it comes from and its own parameters."""

    role: str                 # name on the command line (--nodes)
    node_name: str            # ROS node name
    package: str              # ROS package (launch file, ``ros2 run``)
    executable: str           # console script
    build: Callable[[RunSettings], dict]
    description: str
    build_args: Callable[[RunSettings], list] = lambda run: []

    def parameters(self, run: RunSettings) -> dict:
        """The node's parameters beyond the shared file, for the run ``run``."""
        return self.build(run)

    def arguments(self, run: RunSettings) -> list:
        """Command-line arguments before ``--ros-args``."""
        return self.build_args(run)


def _recorder(run: RunSettings) -> dict:
    return {}


def _recorder_args(run: RunSettings) -> list:
    # here: the recorder's module imports the bag writer (mcap), which `tribosim --help`
    # (through tribosim.commands.run) must not load
    from tribosim.ros.recorder_node import ROLLER_STATES_TOPIC

    config = ["--config", run.config_file] if run.config_file else []
    rollers = ["--optional-topic", ":".join(ROLLER_STATES_TOPIC)] if run.roller_topic else []
    return ["--bag", run.bag, *config, "--meta", f"namespace={run.namespace}", *rollers]


def _bearing(run: RunSettings) -> dict:
    return {"model": run.model, "autostart": bool(run.bearing_autostart)}


def _excitation(run: RunSettings) -> dict:
    return {"expected_subscribers": 2 if run.record else 1}


def _master(run: RunSettings) -> dict:
    own = {"wait_for_nodes": run.local_servers} if run.local_servers else {}
    return {"model": run.model, "timeout": float(run.timeout),
            "wait_for_recorder": bool(run.record), "result_file": str(run.result_file),
            "startup_timeout": float(run.startup_timeout),
            "roller_states_topic": bool(run.roller_topic), **own}


def local_servers(roles) -> str:
    """The ``local_servers`` of a run whose ``roles`` start here: the bearing service and
    the excitation node among them, by node name.

    >>> local_servers(("recorder", "bearing", "excitation", "master"))
    'bearing_service,excitation'
    >>> local_servers(("master",))
    ''
    """
    return ",".join(NODES[r].node_name for r in roles if r in ("bearing", "excitation"))


#: The run's nodes, by role, in start-up order.
NODES: dict[str, NodeSpec] = {s.role: s for s in (
    NodeSpec("recorder", "recorder", "tribosim", "recorder", _recorder,
             "MCAP recorder of every exchange", _recorder_args),
    NodeSpec("bearing", "bearing_service", "tribo_bearing_node", "bearing_service", _bearing,
             "lubricated/dry bearing service"),
    NodeSpec("excitation", "excitation", "excitation_node", "excitation", _excitation,
             "torque-ripple and gear-mesh excitation publisher"),
    NodeSpec("master", "shaft_dynamics", "shaft_dynamics_node", "shaft_dynamics", _master,
             "FE shaft master that steps the run"),
)}
#: Roles in start-up order: the recorder first (it must see every message), the master
#: last (it waits for the others and ends the run).
ROLES = tuple(NODES)


def run_roles(record: bool) -> tuple[str, ...]:
    """The roles a run has: all four, or without the recorder (``--no-record``)."""
    return tuple(r for r in ROLES if record or r != "recorder")


def parse_nodes(text: Optional[str], record: bool = True) -> tuple[str, ...]:
    """The roles of ``--nodes`` (comma-separated), in start-up order.

    ``None`` means every node of the run. Raises ValueError naming the option, the
    value and what was expected.

    >>> parse_nodes("master, excitation,recorder")
    ('recorder', 'excitation', 'master')
    >>> parse_nodes(None, record=False)
    ('bearing', 'excitation', 'master')
    """
    roles = run_roles(record)
    if text is None:
        return roles
    names = [n.strip() for n in str(text).split(",")]
    if not any(names):
        raise ValueError(f"--nodes = {text!r}: expected at least one of {', '.join(ROLES)} "
                         f"(comma-separated)")
    for n in names:
        if n not in NODES:
            raise ValueError(f"--nodes = {text!r}: unknown node {n!r}; expected a "
                             f"comma-separated subset of {', '.join(ROLES)}")
        if n not in roles:
            raise ValueError(f"--nodes = {text!r}: {n!r} is not part of a run without a "
                             f"recorder (--no-record); expected a subset of {', '.join(roles)}")
    if len(set(names)) != len(names):
        raise ValueError(f"--nodes = {text!r}: a node is named twice; expected each of "
                         f"{', '.join(roles)} at most once")
    return tuple(r for r in roles if r in names)


def argument_text(spec: NodeSpec, run: RunSettings) -> list[str]:
    """:meth:`NodeSpec.arguments` as strings.

    >>> argument_text(NODES["recorder"], RunSettings(bag="b", config_file="c", namespace="/n"))
    ['--bag', 'b', '--config', 'c', '--meta', 'namespace=/n']
    """
    return [str(a) for a in spec.arguments(run)]


def ros_value(value: Any) -> str:
    """A parameter value as the right-hand side of ``-p name:=value`` (YAML).

    >>> [ros_value(v) for v in (True, 2.0, 3, "lubricated")]
    ['true', '2.0', '3', 'lubricated']
    """
    if isinstance(value, bool):
        return str(value).lower()
    return str(value)


def parameter_args(spec: NodeSpec, run: RunSettings) -> list[str]:
    """``-p name:=value`` arguments of ``spec``'s own parameters.

    >>> parameter_args(NODES["excitation"], RunSettings(record=False))
    ['-p', 'expected_subscribers:=1']
    """
    out: list[str] = []
    for name, value in spec.parameters(run).items():
        out += ["-p", f"{name}:={ros_value(value)}"]
    return out


#: Environment variables through which Fast DDS finds an XML profiles file (2.x; 3.x).
DDS_PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


def dds_profiles_file():
    """The run's Fast DDS profiles file (package data ``tribosim/data/fastdds_profiles.xml``:
    reliable writers' heartbeat every 50 ms, so the end-of-run acknowledgement wait takes
    0.03 s instead of about 1 s; 20 initial participant announcements 50 ms apart, so a
    participant started among busy ones is discovered at once;
    ``docs/design/ros_protocol.md`` 14.3)."""
    return Path(__file__).resolve().parents[1] / "data" / "fastdds_profiles.xml"


def dds_environment(environ: Optional[dict] = None) -> dict[str, str]:
    """Variables to add to a node's environment: the run's DDS profile, unless the user
    already chose a profiles file (either variable set), which is then left alone.

    >>> dds_environment({"FASTRTPS_DEFAULT_PROFILES_FILE": "/etc/mine.xml"})
    {}
    >>> sorted(dds_environment({}))
    ['FASTRTPS_DEFAULT_PROFILES_FILE']
    """
    environ = os.environ if environ is None else environ
    if any(environ.get(v) for v in DDS_PROFILE_VARIABLES):
        return {}
    return {DDS_PROFILE_VARIABLES[0]: str(dds_profiles_file())}
