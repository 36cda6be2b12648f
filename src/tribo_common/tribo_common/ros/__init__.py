"""The ROS side shared by every node package: stamps, spinning, parameter files, status.

Everything under a ``ros/`` subpackage may import ROS; nothing outside may
(``tests/workspace/test_ros_boundary.py``).
"""

#: The master's stdout lines its local launcher acts on (docs/design/ros_protocol.md
#: 14.3): step 0 taken (the start-up mark when the status watch was later), and the
#: result file complete (the launcher writes the result files from it while the master
#: shuts down). Plain strings: importing them imports no ROS.
STEP0_LINE = "STEP0"
READY_LINE = "READY"
RESULTS_LINE = "RESULTS"

#: Name prefix of the node by which a launcher on another host follows a run's remote
#: master (``tribosim.launcher.ros.remote``: ``<prefix><pid>``, subscribed to the run's
#: latched outcome); the master waits for it at start-up when a peer is remote
#: (``shaft_dynamics_node.ros.run_graph``), so a short run's outcome reaches it.
FOLLOWER_NODE_PREFIX = "launcher_"
