"""Lubricated (EHL) cylindrical roller bearing model and its ROS 2 service node.

The physics modules are pure Python/numba; ``bearing_service`` is the thin ROS adapter
returning race forces and tangent matrices per co-simulation step.
"""
