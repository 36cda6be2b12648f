"""A miniature ROS run for the recorder and bag tests.

Publishes, per step i (time t = i dt, dt = 5 us), /clock, /excitation_state and
/bearing_kinematics, calls the bearing service with the step's kinematics, and every
``--roller-every`` steps publishes /roller_states -- the run's topics with the run's QoS.
Kinematics: y_b = 1e-6 (b + 1) sin(0.1 i), z_b = -2e-6 cos(0.1 i) m; the velocities are
zero before step ``--moving-from`` and 1e-4 (b + 1) cos(0.1 i), 2e-4 sin(0.1 i) m/s from it on;
the shaft speed is 0 before step ``--speed-from`` and 1000 rad/s from it on.

Before step 0 it waits (bounded) for the recorder's latched "ready" status (unless
--no-recorder), for each publisher to match a subscriber, and for the service; then
publishes "ready" on its own latched ~/status (tribo_common.ros.status, as the
product's nodes do), prints STEP lines every 100 steps, then DONE N.

Usage: python run_peer.py --steps N [--roller-every M] [--service NAME]
       [--moving-from K] [--no-recorder] [--want-rollers] [--ns PREFIX] [--ros-args ...]

``--ns /t1`` prefixes every topic (``/t1/clock``...), so tests sharing a DDS domain
do not see each other's endpoints.
"""
import argparse
import math
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.utilities import remove_ros_args
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from tribo_interfaces.msg import BearingKinematics, ExcitationState, RollerStatesStamped
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.ros.status import READY, STATUS_QOS, StatusPublisher
from tribosim.ros.recorder_node import STATUS_TOPIC as RECORDER_STATUS

DT_NS = 5000  # time step, ns


def kinematics(i: int, moving_from: int, speed_from: int = 0) -> BearingKinematics:
    m = BearingKinematics()
    m.step = i
    m.time = i * DT_NS * 1e-9
    m.header.stamp.sec, m.header.stamp.nanosec = divmod(i * DT_NS, 1_000_000_000)
    m.header.frame_id = "shaft"
    s, c = math.sin(0.1 * i), math.cos(0.1 * i)
    m.y = [1e-6 * s, 2e-6 * s]
    m.z = [-2e-6 * c, -2e-6 * c]
    moving = i >= moving_from
    m.ydot = [1e-4 * c, 2e-4 * c] if moving else [0.0, 0.0]
    m.zdot = [2e-4 * s, 2e-4 * s] if moving else [0.0, 0.0]
    w = 1000.0 if i >= speed_from else 0.0
    m.shaft_speed = [w, w]
    m.shaft_angle = [w * m.time, w * m.time]
    return m


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, required=True)
    p.add_argument("--roller-every", type=int, default=10)
    p.add_argument("--service", default="/compute_bearing_forces")
    p.add_argument("--moving-from", type=int, default=0)
    p.add_argument("--no-recorder", action="store_true")
    p.add_argument("--want-rollers", action="store_true")
    p.add_argument("--speed-from", type=int, default=0)
    p.add_argument("--ns", default="")
    a = p.parse_args(remove_ros_args(sys.argv)[1:])     # --ros-args ... go to rclpy
    ns = a.ns.rstrip("/")

    rclpy.init()
    node = rclpy.create_node("run_peer")
    rel = dict(reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
               history=HistoryPolicy.KEEP_LAST)
    pubs = {
        "/clock": node.create_publisher(Clock, ns + "/clock", QoSProfile(depth=100, **rel)),
        "/excitation_state": node.create_publisher(ExcitationState, ns + "/excitation_state",
                                                   QoSProfile(depth=1000, **rel)),
        "/bearing_kinematics": node.create_publisher(BearingKinematics, ns + "/bearing_kinematics",
                                                     QoSProfile(depth=1000, **rel)),
        "/roller_states": node.create_publisher(RollerStatesStamped, ns + "/roller_states",
                                                QoSProfile(depth=1000, **rel)),
    }
    client = node.create_client(ComputeBearingForces, a.service)
    status = []
    node.create_subscription(String, RECORDER_STATUS, lambda m: status.append(m.data), STATUS_QOS)
    ex = SingleThreadedExecutor()
    ex.add_node(node)

    def spin_until(pred, timeout, what):
        deadline = time.monotonic() + timeout
        while not pred():
            if time.monotonic() > deadline:
                print(f"TIMEOUT {what}", flush=True)
                sys.exit(3)
            ex.spin_once(timeout_sec=0.02)

    if not a.no_recorder:
        spin_until(lambda: READY in status, 30.0, "recorder ready")
        for name, pub in pubs.items():
            spin_until(lambda pub=pub: pub.get_subscription_count() >= 1, 30.0, f"{name} matched")
    if not client.wait_for_service(timeout_sec=30.0):
        print("TIMEOUT service", flush=True)
        sys.exit(3)
    node_status = StatusPublisher(node)     # latched ~/status, what the tests wait on
    node_status.publish(READY)

    for i in range(a.steps):
        t_ns = i * DT_NS
        clk = Clock()
        clk.clock.sec, clk.clock.nanosec = divmod(t_ns, 1_000_000_000)
        pubs["/clock"].publish(clk)
        exc = ExcitationState()
        exc.header.stamp = clk.clock
        exc.header.frame_id = "shaft"
        exc.step, exc.time = i, t_ns * 1e-9
        exc.shaft_speed = 1000.0
        exc.shaft_angle = 1000.0 * exc.time
        exc.mesh_force_tangential = 100.0 * math.sin(0.3 * i)
        exc.force_y = exc.mesh_force_tangential
        kin = kinematics(i, a.moving_from, a.speed_from)
        pubs["/excitation_state"].publish(exc)
        fut = client.call_async(ComputeBearingForces.Request(kinematics=kin, want_rollers=a.want_rollers))
        spin_until(fut.done, 10.0, f"response {i}")
        pubs["/bearing_kinematics"].publish(kin)
        if i % a.roller_every == 0:
            rs = RollerStatesStamped()
            rs.header = kin.header
            rs.step = i
            rs.roller_count = 17    # rows angle, contact force (the others 0) x 2 x 17
            rs.roller_table = ([0.1 * j + i for j in range(17)] * 2
                               + [100.0 * j for j in range(17)] * 2 + [0.0] * (5 * 2 * 17))
            pubs["/roller_states"].publish(rs)
        if i % 100 == 0:
            print(f"STEP {i}", flush=True)
    print(f"DONE {a.steps}", flush=True)
    # stay alive until stopped, so the last messages are not lost with the process
    try:
        while rclpy.ok():
            ex.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
