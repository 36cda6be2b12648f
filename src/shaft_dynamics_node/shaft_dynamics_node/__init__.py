"""Flexible Timoshenko finite-element shaft, modal analysis and implicit integrator.

``shaft_dynamics`` is the co-simulation master node (ROS 2 adapter).
"""
