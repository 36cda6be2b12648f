"""Suite-wide isolation of ROS 2 traffic.

Every ROS test (and every node process it starts, which inherits the environment)
runs in its own DDS domain with discovery restricted to localhost, so parallel runs
on one machine and other ROS systems on the network never see each other. Set
before any rclpy context exists, i.e. at collection time. Under pytest-xdist
(pytest.ini: two workers) each worker process has a domain of its own, so the tests
of one worker never see the nodes of the other's.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

# the test doubles (tests/doubles.py) are imported as `doubles` by tests in any folder
sys.path.insert(0, str(Path(__file__).resolve().parent))


def _domain_id() -> int:
    """This process's ROS_DOMAIN_ID: ``TRIBOSIM_TEST_DOMAIN_ID`` if set, else derived
    from the pid of the pytest run (for an xdist worker: of the xdist controller, its
    parent), so two suites running at once pick different domains; plus the xdist
    worker's number (``gw<n>``).

    Domain ids 1..100 are valid for Fast DDS on Linux without port clashes; with W
    workers, the run's pid picks one of 100 // W blocks of W consecutive ids."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")
    index = int(worker[2:]) if worker.startswith("gw") else 0
    given = os.environ.get("TRIBOSIM_TEST_DOMAIN_ID")
    if given:
        return int(given) + index
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")) if worker else 1
    run_pid = os.getppid() if worker else os.getpid()
    return 1 + (run_pid % max(1, 100 // workers)) * workers + index


os.environ["ROS_DOMAIN_ID"] = str(_domain_id())
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_STATIC_PEERS", None)
os.environ.pop("ROS_LOCALHOST_ONLY", None)
