"""Launch the tribodynamic co-simulation on a full ROS 2 Jazzy install.

    ros2 launch tribosim cosim.launch.py params_file:=out/RUN/params.yaml model:=lubricated

``params_file`` is a ``ros__parameters`` document of the shared configuration, as
``tribosim run --transport ros`` writes into ``out/<run>/params.yaml`` (or
``tribosim params --out FILE``). The nodes, their packages, executables and own
parameters come from the run's node table, :data:`tribosim.launcher.nodes.NODES`, the one
``tribosim run --transport ros`` starts from. Recording: ``bag:=bags/RUN
config:=out/RUN/config.yaml`` adds the recorder (the master then waits for it);
``nodes:=bearing`` (comma-separated roles) starts only some nodes, the others running
on another host in the same ``namespace:=``. On machines without launch (PyPI
wheels), ``tribosim run --transport ros`` starts the same processes.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch_ros.actions import Node

from tribosim.launcher.nodes import (NODES, RunSettings, argument_text, dds_environment, local_servers,
                            parse_nodes)
from tribosim.launcher.run import ABSOLUTE_NAMES

ARGUMENTS = (
    ("params_file", None, "ros__parameters YAML of the run"),
    ("model", "lubricated", "bearing model: dry | lubricated"),
    ("bag", "", "record into this bag folder ('' = no recorder in the run)"),
    ("config", "", "effective configuration stored in the bag (with bag:=)"),
    ("nodes", "", "roles started here, comma-separated ('' = every node of the run)"),
    ("namespace", "", "the run's namespace ('' = none)"),
    ("timeout", "2.0", "master: peer silence time-out, s"),
    ("startup_timeout", "300.0", "master: start-up time-out, s"),
    ("result_file", "", "master: where to write result.npz ('' = none)"),
    ("roller_topic", "false", "master: also publish /roller_states (true | false)"),
)


def node_actions(context):
    """The run's Node actions from the node table, for the launch arguments given."""
    arg = {name: context.launch_configurations.get(name, default or "")
           for name, default, _ in ARGUMENTS}
    record = bool(arg["bag"])
    roles = parse_nodes(arg["nodes"] or None, record)
    run = RunSettings(model=arg["model"], record=record, timeout=float(arg["timeout"]),
                      startup_timeout=float(arg["startup_timeout"]),
                      result_file=arg["result_file"], bag=arg["bag"],
                      config_file=arg["config"], namespace=arg["namespace"],
                      local_servers=local_servers(roles),
                      roller_topic=arg["roller_topic"].lower() in ("true", "1", "yes"))
    ns = arg["namespace"]
    # the run's absolute names follow its namespace, as tribosim run remaps them
    remappings = [(name, ns + name) for name in ABSOLUTE_NAMES] if ns else []
    actions = []
    for role in roles:
        spec = NODES[role]
        node = Node(package=spec.package, executable=spec.executable, name=spec.node_name,
                    namespace=ns or None, remappings=remappings, output="screen",
                    additional_env=dds_environment(),
                    arguments=argument_text(spec, run),
                    parameters=[arg["params_file"], {"use_sim_time": True},
                                spec.parameters(run)])
        actions.append(node)
        if role == "master":    # the master ends the run: shut everything down when it exits
            actions.append(RegisterEventHandler(OnProcessExit(
                target_action=node, on_exit=[EmitEvent(event=Shutdown())])))
    return actions


def generate_launch_description():
    return LaunchDescription([
        *(DeclareLaunchArgument(name, description=text, **({} if default is None else
                                                            {"default_value": default}))
          for name, default, text in ARGUMENTS),
        OpaqueFunction(function=node_actions),
    ])
