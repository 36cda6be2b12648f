"""A stand-in bearing service for the recorder and bag tests.

Serves ComputeBearingForces with a linear spring-damper law per bearing,
F_y = -k y - c ydot, F_z = -k z - c zdot, K_b = k I, C_b = c I, with service
introspection in CONTENTS mode (so every request and response appears on
``SERVICE/_service_event``), and publishes "ready" on its latched ~/status
(tribo_common.ros.status, as the product's nodes do) once the service exists.

With ``--clock`` it also subscribes to /clock, as a bearing node that runs on the
simulation clock does (the master of a run waits for that subscriber): then it can
serve a whole ``tribosim run`` in place of the project's bearing node. It declares no
``roller_set`` parameter (it has no rollers' geometry: its roller table is made up).

Usage: python fake_bearing_peer.py SERVICE STIFFNESS DAMPING [--no-introspection]
       [--clock] [--ros-args ...]     (k in N/m, c in N s/m)
"""
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.service_introspection import ServiceIntrospectionState
from rosgraph_msgs.msg import Clock
from tribo_interfaces.srv import ComputeBearingForces

from tribo_common.ros.status import READY, StatusPublisher


def respond(request, response, k, c):
    kin = request.kinematics
    f = response.forces
    f.header = kin.header
    f.step = kin.step
    n = len(kin.y)
    f.force_y = [-k * y - c * v for y, v in zip(kin.y, kin.ydot)]
    f.force_z = [-k * z - c * v for z, v in zip(kin.z, kin.zdot)]
    f.stiffness = [k, 0.0, 0.0, k] * n
    f.damping = [c, 0.0, 0.0, c] * n
    f.film_iterations = [3] * n
    f.film_converged = [True] * n
    f.min_film_thickness = [1.0e-6] * n
    f.max_contact_force = [abs(v) for v in f.force_y]
    if request.want_rollers:
        # the table's rows (BearingForces.ROLLER_*) x n bearings x 17 rollers: the angle
        # and contact force rows filled, the others 0
        rows = [[0.1 * j for j in range(17)] * n, [float(j) for j in range(17)] * n]
        f.roller_count = 17
        f.roller_table = [v for row in rows for v in row] + [0.0] * (5 * n * 17)
    f.status = f.STATUS_OK
    return response


def main():
    service, k, c = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rclpy.init()
    node = rclpy.create_node("fake_bearing")
    srv = node.create_service(ComputeBearingForces, service,
                              lambda req, resp: respond(req, resp, k, c))
    if "--no-introspection" not in sys.argv:
        srv.configure_introspection(node.get_clock(),
                                    QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE),
                                    ServiceIntrospectionState.CONTENTS)
    if "--clock" in sys.argv:
        node.create_subscription(Clock, "/clock", lambda _msg: None,
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    node_status = StatusPublisher(node)     # latched ~/status, what the tests wait on
    node_status.publish(READY)
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
