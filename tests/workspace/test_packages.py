"""The workspace layout a colcon user relies on, and the linters (as tests)."""
from __future__ import annotations

import ast
import importlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = {
    "tribo_common": [],
    "tribo_bearing_node": ["bearing_service"],
    "shaft_dynamics_node": ["shaft_dynamics"],
    "excitation_node": ["excitation"],
    "tribosim": ["tribosim", "recorder"],
}
BIN = Path(sys.executable).parent


@pytest.mark.parametrize("name", sorted(PACKAGES))
def test_ament_python_package(name):
    pkg = ROOT / "src" / name
    root = ET.parse(pkg / "package.xml").getroot()
    assert root.get("format") == "3"
    assert root.findtext("name") == name
    assert root.find("export/build_type").text == "ament_python"
    assert (pkg / "resource" / name).is_file()
    assert (pkg / name / "__init__.py").is_file()
    cfg = (pkg / "setup.cfg").read_text()
    assert f"script_dir=$base/lib/{name}" in cfg and f"install_scripts=$base/lib/{name}" in cfg
    # console_scripts declared in setup.py point at importable main() functions
    tree = ast.parse((pkg / "setup.py").read_text())
    scripts = [n.value for n in ast.walk(tree)
               if isinstance(n, ast.Constant) and isinstance(n.value, str) and " = " in n.value
               and ":" in n.value]
    assert sorted(s.split(" = ")[0] for s in scripts) == sorted(PACKAGES[name])
    for s in scripts:
        module, func = s.split(" = ")[1].split(":")
        assert callable(getattr(importlib.import_module(module), func))


def test_interface_package_is_rosidl():
    root = ET.parse(ROOT / "msg_defs" / "package.xml").getroot()
    assert root.get("format") == "3" and root.findtext("name") == "tribo_interfaces"
    assert root.findtext("member_of_group") == "rosidl_interface_packages"
    cmake = (ROOT / "msg_defs" / "CMakeLists.txt").read_text()
    for f in sorted((ROOT / "msg_defs").glob("*/*.msg")) + sorted((ROOT / "msg_defs").glob("srv/*")):
        assert f'"{f.parent.name}/{f.name}"' in cmake, f"{f.name} not generated"


@pytest.mark.parametrize("script", sorted({s for v in PACKAGES.values() for s in v}))
def test_console_scripts_on_venv_path(script):
    assert (BIN / script).is_file(), f"{script} not installed in {BIN}"


def test_tribosim_help_from_the_venv():
    out = subprocess.run([str(BIN / "tribosim"), "--help"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert "usage: tribosim" in out.stdout


def test_ruff_clean():
    ruff = shutil.which("ruff", path=str(BIN)) or shutil.which("ruff")
    assert ruff, "ruff not installed"
    paths = [p for p in ("src", "tests", "benchmarks", "scripts") if (ROOT / p).is_dir()]
    out = subprocess.run([ruff, "check", *paths], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-4000:]


def test_preset_numbers_are_yaml_numbers():
    """YAML 1.1 reads ``210.0e9`` (no exponent sign) as a *string*; the ROS parameter
    path would then carry a string parameter. Every number in the preset must load
    as a number."""
    import yaml

    def strings(node, path=""):
        if isinstance(node, dict):
            for k, v in node.items():
                yield from strings(v, f"{path}.{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                yield from strings(v, f"{path}[{i}]")
        elif isinstance(node, str):
            yield path, node

    raw = yaml.safe_load((ROOT / "config" / "paper.yaml").read_text())
    for path, value in strings(raw):
        try:
            float(value)
        except ValueError:
            continue
        raise AssertionError(f"config/paper.yaml{path} = {value!r} loads as a string")


#: ROS packages a Python module may import, by their import name (= package name).
ROS_PACKAGES = {"rclpy", "rcl_interfaces", "std_msgs", "rosgraph_msgs", "diagnostic_msgs",
                "lifecycle_msgs", "tribo_interfaces", "service_msgs", "builtin_interfaces",
                "rosbag2_py", "launch", "launch_ros", "ament_index_python"}
NODE_PACKAGES = ("tribo_bearing_node", "shaft_dynamics_node", "excitation_node")


def _imported_packages(package: str) -> set[str]:
    found = set()
    for path in (ROOT / "src" / package / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add(node.module.split(".")[0])
    return found


@pytest.mark.parametrize("name", NODE_PACKAGES + ("tribo_common",))
def test_package_xml_declares_what_the_package_imports(name):
    """A node package's ``exec_depend`` lists every ROS package it imports and no other
    node package (it depends on tribo_common and tribo_interfaces: the ROS-boundary
    test checks the imports themselves)."""
    root = ET.parse(ROOT / "src" / name / "package.xml").getroot()
    declared = {e.text for e in root.findall("exec_depend")}
    imported = _imported_packages(name)
    assert imported & ROS_PACKAGES <= declared, sorted((imported & ROS_PACKAGES) - declared)
    assert not declared & (set(NODE_PACKAGES) - {name}), sorted(declared & set(NODE_PACKAGES))
