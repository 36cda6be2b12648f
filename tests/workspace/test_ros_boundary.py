"""The physics/ROS boundary: physics modules import nothing from ROS.

Every module of the packages under ``src/`` is walked as a syntax tree (module-level
*and* function-level imports); only modules inside a ``ros/`` subpackage, the bag
package of tribosim (ROS CDR serialization is its subject) and launch files may import
ROS. A physics module that imports ROS, even lazily inside a function, fails here.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"

#: Top-level names of ROS (client library, message packages, tooling).
ROS_MODULES = frozenset({
    "rclpy", "rcl_interfaces", "rclpy_message", "tribo_interfaces", "builtin_interfaces",
    "rosgraph_msgs", "std_msgs", "diagnostic_msgs", "lifecycle_msgs", "geometry_msgs",
    "sensor_msgs", "service_msgs", "type_description_interfaces", "unique_identifier_msgs",
    "action_msgs", "statistics_msgs", "launch", "launch_ros", "ament_index_python",
    "rosidl_runtime_py", "rosidl_parser", "rosidl_adapter", "rpyutils", "rosbag2_py",
    "mcap_ros2",
})

#: Folders (relative to src/) whose modules are the ROS side by design.
ROS_SIDE = ("*/*/ros/**/*.py", "*/*/*/ros/**/*.py", "*/launch/*.py",
            "tribosim/tribosim/bag/**/*.py")


def ros_imports(path: Path) -> list[str]:
    """``module (line n)`` for every import of a ROS module anywhere in ``path``.

    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "m.py"
    >>> _ = p.write_text("import numpy\\ndef f():\\n    from rclpy.node import Node\\n")
    >>> ros_imports(p)
    ['rclpy.node (line 3)']
    """
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        else:
            continue
        found += [f"{n} (line {node.lineno})" for n in names if n.split(".")[0] in ROS_MODULES]
    return found


def _ros_side() -> set[Path]:
    return {p for pattern in ROS_SIDE for p in SRC.glob(pattern)}


def physics_modules() -> list[Path]:
    """Every Python module of the packages outside their ROS side."""
    ros = _ros_side()
    return sorted(p for p in SRC.glob("*/*/**/*.py")
                  if p not in ros and "__pycache__" not in p.parts and p.name != "setup.py")


def test_the_walk_sees_every_package():
    packages = {p.relative_to(SRC).parts[0] for p in physics_modules()}
    assert packages == {"tribo_common", "tribo_bearing_node", "shaft_dynamics_node",
                        "excitation_node", "tribosim"}
    # ... and the ROS side it leaves out really is ROS (the walk does detect imports)
    assert any(ros_imports(p) for p in _ros_side())


@pytest.mark.parametrize("path", physics_modules(), ids=lambda p: str(p.relative_to(SRC)))
def test_physics_module_imports_no_ros(path):
    assert ros_imports(path) == [], (f"{path.relative_to(ROOT)} is a physics module but imports "
                                     f"ROS: move the ROS code to the package's ros/ subpackage")


def cross_package_imports(package: str) -> set[tuple[str, str]]:
    """(module path relative to src/, imported module) for every import (module- or
    function-level) in ``package`` of another package of the project."""
    others = {"tribo_bearing_node", "shaft_dynamics_node", "excitation_node", "tribosim"}
    others.discard(package)
    found = set()
    for path in sorted((SRC / package / package).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            found |= {(str(path.relative_to(SRC)), n) for n in names
                      if n.split(".")[0] in others}
    return found


@pytest.mark.parametrize("package", ["tribo_bearing_node", "shaft_dynamics_node",
                                     "excitation_node", "tribo_common"])
def test_node_packages_import_no_other_node_package(package):
    """A node package (and tribo_common) imports tribo_common and ROS only: the
    in-process composition of the models is tribosim's (tribosim.composition)."""
    assert cross_package_imports(package) == set()


def test_the_cross_package_check_sees_imports():
    """The walk does detect imports of another package: tribosim composes the node
    packages (module-level and function-level imports alike)."""
    found = cross_package_imports("tribosim")
    assert ("tribosim/tribosim/cosim.py", "tribo_bearing_node.bearing") in found
    assert ("tribosim/tribosim/sweep/point.py", "shaft_dynamics_node.cosim_driver") in found
