"""Lubricated (EHL) cylindrical roller bearing model and its ROS 2 service node (race forces and tangent matrices per co-simulation step)."""
