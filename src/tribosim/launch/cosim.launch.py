"""Launch the tribodynamic co-simulation on a full ROS 2 Jazzy install.

    ros2 launch tribosim cosim.launch.py params_file:=out/RUN/params.yaml model:=lubricated

``params_file`` is a ``ros__parameters`` document of the shared configuration, as
``tribosim run --transport ros`` writes into ``out/<run>/params.yaml`` (or
``tribosim params --out FILE``). Recording: run ``ros2 run tribosim recorder --bag
bags/RUN --config out/RUN/config.yaml`` alongside, or ``ros2 bag record``. On machines
without launch (PyPI wheels), ``tribosim run --transport ros`` starts the same
processes.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, RegisterEventHandler
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    params_file = LaunchConfiguration("params_file")
    model = LaunchConfiguration("model")
    common = [params_file, {"use_sim_time": True}]
    master = Node(package="shaft_dynamics_node", executable="shaft_dynamics",
                  name="shaft_dynamics", output="screen",
                  parameters=[*common, {"model": model, "wait_for_recorder": False}])
    return LaunchDescription([
        DeclareLaunchArgument("params_file", description="ros__parameters YAML of the run"),
        DeclareLaunchArgument("model", default_value="lubricated",
                              description="bearing model: dry | lubricated"),
        Node(package="tribo_bearing_node", executable="bearing_service",
             name="bearing_service", output="screen",
             parameters=[*common, {"model": model}]),
        Node(package="excitation_node", executable="excitation", name="excitation",
             output="screen", parameters=[*common, {"expected_subscribers": 1}]),
        master,
        # the master ends the run: shut everything down when it exits
        RegisterEventHandler(OnProcessExit(target_action=master,
                                           on_exit=[EmitEvent(event=Shutdown())])),
    ])
