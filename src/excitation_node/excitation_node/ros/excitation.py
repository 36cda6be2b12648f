"""``excitation``: publishes the excitation (motor torque, gear mesh forces; the model
:class:`tribo_common.excitation.excitation_model.Excitation`) for each step of the
simulation clock on ``excitation_state``.

The excitation does not depend on the shaft state, so the node runs ahead of the
master by at most ``window`` steps: it publishes step k once the simulation clock
(``/clock``, published by the master) has reached step k - window. Messages carry
their step index; the master consumes them by index. The topic is reliable with a
history depth larger than the window, so nothing is dropped.

Parameters
----------
motor.*, gear.*, simulation.*
    Sections of the shared configuration (``simulation.speed`` rad/s,
    ``simulation.time_step`` s, ``simulation.duration`` s).
window : int
    Steps published ahead of the clock (default 200).
publish_every : int
    Publish every N-th step only (default ``simulation.exchange_every``: with a
    communication step of K steps the master needs the node's excitation at the
    exchanges' grid and evaluates the same model in between).
expected_subscribers : int
    Publishing starts only when this many subscriptions have matched (the master,
    plus the recorder when recording); default 1.
"""
from __future__ import annotations

from tribo_common.ros.startup import quiet_start

quiet_start("excitation")         # before the imports below: a Ctrl-C now is one line

# ruff: noqa: E402  (the imports follow quiet_start on purpose)
import math

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMsg
from tribo_interfaces.msg import ExcitationState

from tribo_common.excitation.excitation_model import Excitation
from tribo_common.fast_exit import console_entry
from tribo_common.ros.excitation_conversions import excitation_to_msg
from tribo_common.ros.executor import FailureReporter, run_node
from tribo_common.ros.params import sections_or_preset

EXCITATION_SECTIONS = ("motor", "gear", "simulation")


def excitation_qos(window: int) -> QoSProfile:
    """Reliable, keep-last deeper than the run-ahead window (no message can be evicted)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(1000, 2 * window),
                      reliability=ReliabilityPolicy.RELIABLE)


CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                       reliability=ReliabilityPolicy.RELIABLE)


def step_count(duration: float, time_step: float) -> int:
    """Number of integration steps of a run (the last one ends at or after duration).

    >>> step_count(0.2, 5e-6)
    40000
    >>> step_count(1e-5, 3e-6)
    4
    """
    return max(1, math.ceil(duration / time_step - 1e-9))


class ExcitationPublisher(Node):
    def __init__(self, **kwargs):
        super().__init__("excitation", automatically_declare_parameters_from_overrides=True,
                         **kwargs)
        raw = sections_or_preset(self, EXCITATION_SECTIONS)
        self.excitation = Excitation.from_config(raw)
        sim = raw.get("simulation", {})
        self.time_step = float(sim["time_step"])
        # steps 0..n_steps inclusive: the step ending at t_N needs the excitation at t_N
        self.last_step = step_count(float(sim["duration"]), self.time_step)
        self.window = int(self._param("window", 200))
        # communication step: the master needs the node's excitation every K-th step
        # (it evaluates the same model in between, shaft_dynamics_node.exchange)
        self.publish_every = int(self._param("publish_every",
                                             int(sim.get("exchange_every", 1))))
        if not 1 <= self.publish_every <= self.window:
            raise ValueError(f"publish_every = {self.publish_every}: expected 1 to window = "
                             f"{self.window} steps")
        self.expected = int(self._param("expected_subscribers", 1))
        self.next_step = 0
        self.clock_step = -1
        self.started = False
        self.pub = self.create_publisher(ExcitationState, "excitation_state",
                                         excitation_qos(self.window))
        # a failing callback is reported on the node-errors topic, never lost
        self.failures = FailureReporter(self)
        self.create_subscription(ClockMsg, "/clock",
                                 self.failures.guard("/clock callback", self.on_clock), CLOCK_QOS)
        # discovery is polled on the steady clock (sim time stands still until /clock)
        self.discovery_timer = self.create_timer(
            0.005, self.failures.guard("discovery timer", self.check_discovery),
            clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _param(self, name, default):
        if not self.has_parameter(name):
            self.declare_parameter(name, default)
        return self.get_parameter(name).value

    def check_discovery(self) -> None:
        if self.pub.get_subscription_count() >= self.expected:
            self.discovery_timer.cancel()
            self.started = True
            self.get_logger().info(f"{self.pub.get_subscription_count()} subscribers matched; "
                                   f"publishing steps 0..{self.last_step}")
            self.publish_ahead()

    def on_clock(self, msg: ClockMsg) -> None:
        t = msg.clock.sec + 1e-9 * msg.clock.nanosec
        self.clock_step = max(self.clock_step, int(round(t / self.time_step)))
        if self.started:
            self.publish_ahead()

    def publish_ahead(self) -> None:
        """Publish every step up to clock step + window (and not beyond the run)."""
        limit = min(self.last_step, self.clock_step + self.window)
        while self.next_step <= limit:
            k = self.next_step
            self.pub.publish(excitation_to_msg(self.excitation.sample(k, k * self.time_step)))
            self.next_step += self.publish_every


def main(args=None):
    return run_node(ExcitationPublisher, "excitation", args)


#: The console script: :func:`main`, then a fast exit (tribo_common.fast_exit).
console_main = console_entry(main)


if __name__ == "__main__":
    console_main()
