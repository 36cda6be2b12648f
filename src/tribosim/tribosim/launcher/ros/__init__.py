"""The launcher's ROS side: what needs an rclpy context (tests/workspace/test_ros_boundary.py)."""
