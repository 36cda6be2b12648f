"""``shaft_dynamics``: the co-simulation master node.

Owns simulated time: integrates the flexible shaft with the linearly implicit
scheme, with one bearing service call per exchange (every step at K = 1, every
``simulation.exchange_every`` = K steps otherwise; docs/design/communication_step.md),
publishes ``/clock`` every ``clock_decimation`` steps (default every 10 exchanges, K = 1:
10 steps; and after the last step; the other nodes run with ``use_sim_time``; the
messages carry their own exact times) and ``bearing_kinematics`` every exchange.
The per-roller states travel once: in the bearing's response to the exchanges at least
``simulation.roller_decimation`` steps apart (the bag keeps them in the service's
response events). With the parameter ``roller_states_topic`` (default false;
``tribosim run --roller-topic``) the master also publishes them on ``roller_states``
(a publish per roller exchange on the master's critical path: docs/design/ros_protocol.md
14.13).

Lockstep protocol (K = 1), per step n:
  1. take the excitation of the step from ``excitation_state`` by step index
     (the excitation node runs at most ``window`` steps ahead of ``/clock``);
  2. predict the seat kinematics, publish them, call ``compute_bearing_forces``;
  3. solve the step with the returned forces and tangents, publish ``/clock``.
All topics are reliable with history depths above the run-ahead window. The
run starts only when discovery has matched every publisher, subscriber and the
service (and the recorder has reported ready); a peer silent for ``timeout``
seconds (default 2) stops the master with an error naming it (exit code 3).

Communication step (``simulation.exchange_every`` = K > 1, ``.exchange``): steps 2
and the kinematics publish happen on exchange steps only (every K steps, or early
by the adaptive rule); in between the driver extrapolates the bearing's tangent
model. The excitation node then publishes every K-th step and the master
evaluates the same excitation model in between (checked against the node at
every K-th step); ``/clock`` is published on exchange steps at least
``clock_decimation`` steps apart (and after the last step).

The integrator is the same object and the same step function as in the
in-process co-simulation; only the providers differ (ROS instead of direct
calls), so the time histories are identical.
"""
from __future__ import annotations

from tribo_common.ros.startup import quiet_start

quiet_start("shaft_dynamics")     # before the imports below: a Ctrl-C now is one line

# ruff: noqa: E402  (the imports follow quiet_start on purpose)
import signal
import sys
import time

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import String
from tribo_interfaces.msg import BearingKinematics, RollerStatesStamped
from tribo_interfaces.srv import ComputeBearingForces

from rclpy.signals import SignalHandlerOptions

from tribo_common.excitation.excitation_model import Excitation
from tribo_common.fast_exit import console_entry
from tribo_common.kernel_start import start_kernels
from tribo_common.ros import RESULTS_LINE, STEP0_LINE
from tribo_common.ros.executor import (NODE_ERRORS_TOPIC, describe_exception, node_errors_qos,
                                       wants_help)
from tribo_common.ros.params import sections_or_preset
from tribo_common.ros.stamps import set_stamp
from tribo_common.ros.startup import init_ros
from tribo_common.ros.status import READY, RUNNING, StatusPublisher
from tribo_common.simulation import SimulationParameters

from ..communication_step_excitation import CommunicationStepExcitation
from .providers import PeerError, PeerTimeout, RosBearingProvider, RosExcitationProvider
from .run_graph import RECORDER_NODE, ForeignEndpoint, RunGraph



def local_driver(raw: dict, model: str | None):
    """The master's driver: the shaft, its integrator and, for the steps between
    exchanges (K > 1), the configured excitation model (``tribo_common.excitation``). It
    builds no bearing model: the static initial state is solved with the served bearing
    and the contact rule takes that bearing's roller set (``ShaftDynamicsMaster.run``)."""
    # the driver's numba kernels are imported here, at the kernel start: the node is in
    # the graph, its status latched, before they load (start-up time)
    from ..cosim_driver import build_driver

    run = SimulationParameters.from_config(raw, model=model)
    return build_driver(raw, model, excitation_model=Excitation.from_config(raw, speed=run.speed))


MASTER_SECTIONS = ("shaft", "gear", "motor", "simulation", "integrator", "bearing", "solids",
                   "lubricant", "film_solver")

CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                       reliability=ReliabilityPolicy.RELIABLE)
STEP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                      reliability=ReliabilityPolicy.RELIABLE)
STATUS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)

EXIT_PEER_TIMEOUT = 3
EXIT_PEER_ERROR = 4
EXIT_FOREIGN = 5        # another run's (or a stray) node serves or publishes on this run's names
EXIT_INTERNAL = 1       # an exception of the master itself

#: Steps between checks for foreign endpoints during a run (discovery of a stray node
#: can take seconds, so the check at start-up alone can miss it); and once at the end.
FOREIGN_CHECK_STEPS = 2000

#: /clock by default every this many exchanges (K = 1: every 10 steps, the lockstep's
#: rate; K = 10: every 100 steps), at most CLOCK_MAX_STEPS steps apart. Each /clock is
#: delivered to three nodes (excitation, bearing, recorder), on the master's critical
#: path: one per exchange would be a sizeable share of an exchange at K = 10.
CLOCK_EXCHANGES = 10
CLOCK_MAX_STEPS = 100


def clock_decimation_for(every: int, requested: int = 0) -> int:
    """Steps between two /clock messages: ``requested`` if > 0, else CLOCK_EXCHANGES
    communication steps of ``every`` structural steps, capped at CLOCK_MAX_STEPS.

    >>> clock_decimation_for(1), clock_decimation_for(5), clock_decimation_for(20)
    (10, 50, 100)
    >>> clock_decimation_for(5, requested=10)
    10
    """
    if requested > 0:
        return int(requested)
    return min(CLOCK_MAX_STEPS, CLOCK_EXCHANGES * int(every))


#: Latched topic (inside the run's namespace) on which the master states how the run
#: ended: "completed N of N steps" or "aborted at step K of N: <reason>" (the recorder
#: stores it in the bag).
OUTCOME_TOPIC = "run_outcome"


class StopRequested(Exception):
    """SIGTERM/SIGINT arrived: end the run, state it, exit non-zero."""


class ShaftDynamicsMaster(RunGraph, Node):
    def __init__(self, **kwargs):
        super().__init__("shaft_dynamics", automatically_declare_parameters_from_overrides=True,
                         **kwargs)
        self.raw = sections_or_preset(self, MASTER_SECTIONS)
        self.model = str(self._param("model", self.raw.get("simulation", {}).get("model",
                                                                                 "lubricated")))
        self.timeout = float(self._param("timeout", 2.0))
        # s; covers the peers' first-run numba compilation (25-80 s measured on a cold
        # cache, 2 loaded cores); a peer that dies is reported at once by the launcher,
        # so this only bounds a peer that hangs (same default as tribosim.launcher.run)
        self.startup_timeout = float(self._param("startup_timeout", 300.0))
        self.wait_for_recorder = bool(self._param("wait_for_recorder", False))
        self.result_file = str(self._param("result_file", ""))
        # 0 (default): every CLOCK_EXCHANGES exchanges, capped (clock_decimation_for)
        self.clock_decimation = int(self._param("clock_decimation", 0))
        # the excitation node runs at most `window` (default 200) steps ahead of /clock:
        # a clock coarser than that would stall the lockstep until the timeout
        if not 0 <= self.clock_decimation <= CLOCK_MAX_STEPS:
            raise ValueError(f"clock_decimation = {self.clock_decimation}: expected 1 to "
                             f"{CLOCK_MAX_STEPS} steps (below the excitation node's run-ahead "
                             f"window), or 0 for every {CLOCK_EXCHANGES} exchanges")
        service = str(self._param("service_name", "compute_bearing_forces"))
        self.clock_pub = self.create_publisher(ClockMsg, "/clock", CLOCK_QOS)
        self.kin_pub = self.create_publisher(BearingKinematics, "bearing_kinematics", STEP_QOS)
        # the per-roller states are in the bearing's response (and its recorded event):
        # republished only on request (ros_protocol.md 14.13)
        self.roller_topic = bool(self._param("roller_states_topic", False))
        self.roller_pub = (self.create_publisher(RollerStatesStamped, "roller_states", STEP_QOS)
                           if self.roller_topic else None)
        self.client = self.create_client(ComputeBearingForces, service)
        # fully qualified (the client's srv_name is the name as given, maybe relative)
        self.service_name = self.resolve_service_name(service)
        # the run's servers started beside this master (the launcher names them): their
        # latched ready status is waited for, so a stray node on the run's names cannot
        # stand in for one that is still starting (it is then refused: two publishers);
        # the recorder's too when recording (waited for last, once every writer matched)
        names = str(self._param("wait_for_nodes", "") or "")
        self.peers_ready = {n.strip(): False for n in names.split(",") if n.strip()}
        if self.wait_for_recorder:
            self.peers_ready[RECORDER_NODE] = False
        for name in self.peers_ready:
            self.create_subscription(String, f"{name}/status", self._on_peer_status(name),
                                     STATUS_QOS)
        self._setup_failure_reports()
        self.node_status = StatusPublisher(self)

    def _param(self, name, default):
        if not self.has_parameter(name):
            self.declare_parameter(name, default)
        return self.get_parameter(name).value

    def _on_peer_status(self, name: str):
        def on_status(msg: String) -> None:
            if msg.data == READY:
                self.peers_ready[name] = True
        return on_status

    # -- failures and outcome ------------------------------------------------------------
    def _setup_failure_reports(self) -> None:
        """Peers' failure reports in, the run's outcome out (both latched)."""
        self.peer_failure = None
        self.steps_done = 0
        self.n_steps = 0
        self.create_subscription(String, NODE_ERRORS_TOPIC, self._on_node_error,
                                 node_errors_qos())
        self.outcome_pub = self.create_publisher(String, OUTCOME_TOPIC, STATUS_QOS)

    def _on_node_error(self, msg: String) -> None:
        if self.peer_failure is None:
            self.peer_failure = msg.data

    def failure(self):
        """The first failure a peer reported (text naming node and cause), or None."""
        return self.peer_failure

    def publish_outcome(self, reason: str = "") -> str:
        """State how the run ended on OUTCOME_TOPIC; returns the text."""
        if not reason:
            text = f"completed {self.steps_done} of {self.n_steps} steps"
        else:
            text = f"aborted at step {self.steps_done + 1} of {self.n_steps}: {reason}"
        try:
            if self.context.ok():
                self.outcome_pub.publish(String(data=text))
                self.outcome_pub.wait_for_all_acked(Duration(seconds=1.0))
        except Exception:  # noqa: BLE001 - shutting down: the launcher reports it instead
            pass
        return text

    def publish_clock(self, t: float) -> None:
        msg = ClockMsg()
        set_stamp(msg.clock, t)
        self.clock_pub.publish(msg)

    def flush(self) -> None:
        """Wait until every subscriber acknowledged what was published (reliable QoS)."""
        for pub in (self.kin_pub, self.roller_pub, self.clock_pub):
            if pub is not None:
                pub.wait_for_all_acked(Duration(seconds=5.0))

    # -- communication step ----------------------------------------------------------
    def clock_due(self, driver, step: int, last_clock: int) -> bool:
        """/clock on exchange steps at least ``clock_decimation`` steps after the last
        one (default :func:`clock_decimation_for`: K = 1 every 10th step, as the
        lockstep; K > 1 every 10 exchanges)."""
        return (driver.exchange.last_step == step
                and step - last_clock >= clock_decimation_for(driver.exchange_every,
                                                              self.clock_decimation))

    @staticmethod
    def communication_step_excitation(driver, excitation):
        """K = 1: the node's sample of every step; K > 1: the configured model at
        every step, checked against the node's every K-th step (``.exchange``)."""
        if driver.exchange_every == 1:
            return excitation
        local = driver.configured_excitation()
        return CommunicationStepExcitation(excitation, local, driver.exchange_every, PeerError)

    @staticmethod
    def roller_message(driver, step: int, response) -> RollerStatesStamped:
        """``roller_states`` of an exchange from the bearing's response message itself
        (its ``roller_table`` and ``contact_stress_table`` as received: the same values
        as ``driver.roller_message``, without converting them to arrays and back)."""
        msg = RollerStatesStamped()
        set_stamp(msg.header.stamp, driver.integrator.time_of(step))
        msg.header.frame_id = "shaft"
        msg.step = int(step)
        msg.roller_count = response.roller_count
        msg.roller_table = response.roller_table
        msg.contact_stress_row_count = response.contact_stress_row_count
        msg.contact_stress_table = response.contact_stress_table
        return msg

    # -- the run ---------------------------------------------------------------------
    def run(self, executor) -> int:
        excitation = RosExcitationProvider(
            self, executor, "excitation_state",
            QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=2000,
                       reliability=ReliabilityPolicy.RELIABLE), self.timeout, self.failure)
        bearings = RosBearingProvider(self, executor, self.client, self.kin_pub, self.timeout,
                                      self.failure)
        made = {}

        def build_and_warm() -> None:
            made["driver"] = local_driver(self.raw, self.model)
            made["driver"].warm_up_exchange()

        start_kernels(self.get_name(), build_and_warm)
        driver = made["driver"]
        step_excitation = self.communication_step_excitation(driver, excitation)
        self.n_steps = driver.n_steps
        self.wait_for_peers(executor, excitation)
        log = self.get_logger()
        log.info(f"all peers matched; running {driver.n_steps} steps of {driver.time_step} s, "
                 f"exchange every {driver.exchange_every} steps")
        self.node_status.publish(RUNNING)    # latched ~/status: the launcher waits on it
        print(STEP0_LINE, flush=True)   # for people, and the local launcher's step-0 mark
        self.publish_clock(0.0)

        last = driver.n_steps
        clock_at = [0]
        foreign_at = [0]

        def after_step(n, t, forces):
            self.steps_done = n
            if n - foreign_at[0] >= FOREIGN_CHECK_STEPS:     # n advances by K per exchange
                self.check_foreign_endpoints()
                foreign_at[0] = n
            if self.clock_due(driver, n, clock_at[0]) or n == last:
                self.publish_clock(t)
                clock_at[0] = n
            if self.roller_topic and forces is not None and forces.rollers:
                # the exchange the roller states belong to (with a delay, an earlier one)
                self.roller_pub.publish(self.roller_message(driver, forces.step,
                                                            bearings.last_response))

        self.take_roller_set(executor, driver)
        t0, cpu0 = time.monotonic(), time.process_time()
        # the static initial state with the served bearing's forces and tangents, so the
        # run starts where the serving implementation says
        driver.run(bearings, step_excitation, after_step,
                   static_bearings=bearings.static_requests())
        wall = time.monotonic() - t0
        cpu = time.process_time() - cpu0   # the master's CPU (all its threads), s
        self.flush()
        self.check_foreign_endpoints()   # discovery can lag: a stray seen late still fails the run
        if self.result_file:
            driver.save(self.result_file)
        self.publish_outcome()
        n = driver.n_steps
        print(f"exchange every {driver.exchange_every} steps: {driver.exchange.exchanges} "
              f"exchanges ({driver.exchange.early_exchanges} early)", flush=True)
        print(f"done: {n} steps in {wall:.2f} s ({n / wall:.0f} steps/s); per step: "
              f"bearing call {1e6 * bearings.call_time / n:.0f} us, kinematics publish "
              f"{1e6 * bearings.publish_time / n:.0f} us, excitation wait "
              f"{1e6 * excitation.wait_time / n:.0f} us, rest "
              f"{1e6 * (wall - bearings.call_time - bearings.publish_time - excitation.wait_time) / n:.0f} us"
              f"; master CPU {1e6 * cpu / n:.0f} us per step, "
              f"{1e6 * cpu / max(1, driver.exchange.exchanges):.0f} us per exchange",
              flush=True)
        if self.result_file:
            print(RESULTS_LINE, flush=True)  # the file is complete: the local launcher
        return 0                            # writes the result files from it


#: Signals that asked this master to stop, in arrival order (``_raise_stop``).
STOP_SIGNALS: list[int] = []


def _raise_stop(signum, _frame):
    STOP_SIGNALS.append(signum)
    raise StopRequested(f"stopped by {signal.Signals(signum).name}")


def ending_of(exc: BaseException, stop_signals: list[int] | None = None) -> tuple[str, int]:
    """(outcome reason, exit code) of a run that ended with ``exc``.

    A stop signal decides the ending even when its exception arrives disguised:
    raised by the handler while rclpy's C++ executor was converting a callback's
    argument, StopRequested surfaces as pybind11's ``RuntimeError: Unable to convert
    call argument ...``, which would otherwise be reported as the master's own failure.

    Examples
    --------
    >>> ending_of(RuntimeError("Unable to convert call argument '0'"), [2])
    ('stopped by SIGINT', 130)
    >>> ending_of(RuntimeError("boom"), [])[1]
    1
    """
    stop_signals = STOP_SIGNALS if stop_signals is None else stop_signals
    if isinstance(exc, ForeignEndpoint):
        return f"foreign endpoint: {exc}", EXIT_FOREIGN
    if isinstance(exc, PeerTimeout):
        return str(exc), EXIT_PEER_TIMEOUT
    if isinstance(exc, PeerError):
        return str(exc), EXIT_PEER_ERROR
    if isinstance(exc, StopRequested):
        return str(exc), 130
    if stop_signals:
        return f"stopped by {signal.Signals(stop_signals[0]).name}", 130
    if isinstance(exc, (KeyboardInterrupt, ExternalShutdownException)):
        return "stopped (shutdown)", 130
    return f"shaft_dynamics failed: {describe_exception(exc)}", EXIT_INTERNAL


def main(args=None):
    if wants_help(args):
        print(__doc__)
        return 0
    failed = init_ros("shaft_dynamics", args, signal_handler_options=SignalHandlerOptions.NO)
    if failed is not None:
        return failed
    try:       # a signal meanwhile: one line, exit 128 + signal (tribo_common.ros.startup)
        node = ShaftDynamicsMaster()
    except (ValueError, KeyError, OSError) as exc:
        print(f"shaft_dynamics: configuration error: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    # our handlers from now on: a signal ends the run with its outcome stated, then
    # shuts down (rclpy has none: SignalHandlerOptions.NO)
    signal.signal(signal.SIGTERM, _raise_stop)
    signal.signal(signal.SIGINT, _raise_stop)
    executor = EventsExecutor()
    executor.add_node(node)
    rc = 0
    try:
        rc = node.run(executor)
    except (Exception, KeyboardInterrupt) as exc:  # noqa: BLE001 - every ending, named
        reason, rc = ending_of(exc)
        _fail(node, reason)
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)   # shutting down: finish it
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
    return rc


def _fail(node, reason: str) -> None:
    """Print the error (stderr, one line) and state the aborted outcome."""
    print(f"shaft_dynamics: ERROR: {reason}", file=sys.stderr, flush=True)
    node.publish_outcome(reason)


#: The console script: :func:`main`, then a fast exit (tribo_common.fast_exit).
console_main = console_entry(main)


if __name__ == "__main__":
    console_main()
