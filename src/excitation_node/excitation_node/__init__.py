"""PMSM torque ripple and spur-gear mesh force excitation and its ROS 2 publisher node."""
