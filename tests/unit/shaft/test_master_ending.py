"""How the ROS master names the end of a run (``ros.shaft_dynamics.ending_of``): every
ending gets its own reason and exit code, and a stop signal wins over the exception
it arrived as."""
from __future__ import annotations

import signal

import pytest
from rclpy.executors import ExternalShutdownException

from shaft_dynamics_node.ros.providers import PeerError, PeerTimeout
from shaft_dynamics_node.ros.shaft_dynamics import (EXIT_FOREIGN, EXIT_INTERNAL,
                                                     EXIT_PEER_ERROR, EXIT_PEER_TIMEOUT,
                                                     ForeignEndpoint, StopRequested,
                                                     ending_of)


@pytest.mark.parametrize("exc, reason, code", [
    (ForeignEndpoint("2 servers on /s"), "foreign endpoint: 2 servers on /s", EXIT_FOREIGN),
    (PeerTimeout("bearing node went silent"), "bearing node went silent", EXIT_PEER_TIMEOUT),
    (PeerError("bearing service failed on step 3"), "bearing service failed on step 3",
     EXIT_PEER_ERROR),
    (StopRequested("stopped by SIGTERM"), "stopped by SIGTERM", 130),
    (KeyboardInterrupt(), "stopped (shutdown)", 130),
    (ExternalShutdownException(), "stopped (shutdown)", 130),
    (ZeroDivisionError("float division by zero"),
     "shaft_dynamics failed: ZeroDivisionError: float division by zero", EXIT_INTERNAL),
])
def test_each_ending_has_its_reason_and_code(exc, reason, code):
    assert ending_of(exc, []) == (reason, code)


def test_a_stop_signal_disguised_by_the_executor_is_still_the_cause():
    # what the master's handler raises inside rclpy's C++ executor reaches the run as
    # pybind11's conversion error (seen in CI: "shaft_dynamics failed: RuntimeError:
    # Unable to convert call argument '0' ..." after a SIGINT)
    disguised = RuntimeError("Unable to convert call argument '0' to Python object")
    assert ending_of(disguised, [signal.SIGINT]) == ("stopped by SIGINT", 130)
    assert ending_of(disguised, [signal.SIGTERM, signal.SIGINT]) == ("stopped by SIGTERM", 130)
    # without a signal the same error is the master's own failure
    assert ending_of(disguised, [])[1] == EXIT_INTERNAL
    # a peer's failure keeps its own code even after a signal
    assert ending_of(PeerError("x"), [signal.SIGINT]) == ("x", EXIT_PEER_ERROR)
