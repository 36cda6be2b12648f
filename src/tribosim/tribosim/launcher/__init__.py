"""Starting a ROS co-simulation and supervising its processes.

- :mod:`.run` -- ``run_ros``: the run's namespace, files and kernel compile step, its
  nodes started and supervised, how it ended;
- :mod:`.nodes` -- the one table of a run's nodes (also read by ``launch/cosim.launch.py``);
- :mod:`.processes` -- a node's process, its output and how it ended;
- :mod:`.side_process` -- work beside the run (the result files in a forked child or a
  thread);
- :mod:`.ros` -- the ROS side (the remote master's follower, for a run across hosts).
"""
