"""The ROS 2 node publishing the excitation (motor torque, gear mesh forces).

The excitation model itself is ROS-free and shared (:mod:`tribo_common.excitation`):
the ROS shaft master evaluates it between exchanges and tribosim runs it in process;
this package holds only its ROS adapter, :mod:`excitation_node.ros.excitation`.
"""
