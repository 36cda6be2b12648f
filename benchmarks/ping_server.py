"""Empty ComputeBearingForces server for the raw round-trip benchmark (bench_ros.py);
spins exactly like the project's nodes (EventsExecutor, spin_once loop)."""
import rclpy
from rclpy.executors import ExternalShutdownException
from tribo_bearing_node.ros_executor import spin_node
from tribo_interfaces.srv import ComputeBearingForces


def main():
    rclpy.init()
    node = rclpy.create_node("ping_server")
    node.create_service(ComputeBearingForces, "bench_ping", lambda req, resp: resp)
    print("READY", flush=True)
    try:
        spin_node(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
