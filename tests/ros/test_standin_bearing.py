"""A ROS run served by a stand-in bearing of another law starts where that law says.

``tribosim run --transport ros --nodes master,excitation,recorder`` with the bearing
service replaced by the linear spring-damper stand-in (tests/ros/peers/
fake_bearing_peer.py: F = -k (y, z) - c (ydot, zdot) per bearing), as a rig or another
implementation would serve it. The master builds no bearing model of its own: its
static start is solved through the service, so

- the start state is the spring's equilibrium, (K + k P P^T) q0 = f (weight and mean
  excitation; one linear solve here, independent of the master's Newton iteration);
- the whole run equals the in-process run with the same law (``doubles.
  LinearBearingProvider``) bit for bit;
- ``bag verify`` passes against the stand-in on its own bag and fails against the
  project's bearing node (whose law differs).

The stand-in states no roller set (``roller_set`` parameter): the run goes on without
the contact rule, which would need it.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from tribo_common.ros.status import status_topic

pytestmark = [pytest.mark.ros, pytest.mark.slow]

BIN = Path(sys.executable).parent
TRIBOSIM = str(BIN / "tribosim")
PEERS = Path(__file__).parent / "peers"
NS = "/tribosim_standin"
K_SPRING = 2.5e8       # stand-in stiffness, N/m (of the order of the preset's bearing tangents)
C_SPRING = 500.0       # stand-in damping, N s/m
N_STEPS = 40


def _config(tmp_path):
    from tribosim.config import Config, load_config

    cfg = load_config()
    sim = {**cfg.raw["simulation"], "exchange_every": 1,
           "duration": N_STEPS * cfg.raw["simulation"]["time_step"]}
    return Config({**cfg.raw, "simulation": sim}, cfg.path)


@pytest.fixture(scope="module")
def standin_run(tmp_path_factory, module_start_process):
    """The run against the stand-in (left serving for the verify), its bag and result."""
    tmp = tmp_path_factory.mktemp("standin")
    cfg = _config(tmp)
    cfg_file = tmp / "config.yaml"
    cfg_file.write_text(yaml.safe_dump(cfg.raw, sort_keys=False))
    standin = module_start_process(
        [sys.executable, str(PEERS / "fake_bearing_peer.py"), "compute_bearing_forces",
         str(K_SPRING), str(C_SPRING), "--clock", "--ros-args", "-r", f"__ns:={NS}",
         "-r", "__node:=bearing_service"],
        status_topic=status_topic(NS, "bearing_service"))
    standin.wait_ready(timeout=60)
    run = subprocess.run(
        [TRIBOSIM, "run", "--transport", "ros", "--nodes", "master,excitation,recorder",
         "--namespace", NS, "--config", str(cfg_file), "--name", "standin",
         "--out", str(tmp / "out"), "--bag", str(tmp / "bags" / "standin"),
         "--startup-timeout", "120"],
        capture_output=True, text=True, timeout=300, cwd=tmp)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return cfg, tmp / "out" / "standin" / "result.npz", tmp / "bags" / "standin"


def test_the_start_state_is_the_stand_in_laws_equilibrium(standin_run):
    from tribosim.cosim import CoSimulation
    from tribosim.cosim_result import CoSimResult

    cfg, result, _ = standin_run
    ros = CoSimResult.from_npz(result)
    driver = CoSimulation(cfg).driver
    system = driver.system
    stiffness = np.array(system.stiffness, dtype=float)
    for b in range(system.n_bearings):
        for d in system.seat_dofs[b]:
            stiffness[d, d] += K_SPRING
    q0 = np.linalg.solve(stiffness, driver.static_load(driver.mean_excitation()))
    seats = q0[np.asarray(system.seat_dofs)]            # (n_b, [y, z]), m
    np.testing.assert_allclose(ros.seat_y[0], seats[:, 0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(ros.seat_z[0], seats[:, 1], rtol=1e-9, atol=1e-15)
    # the start forces are the stand-in's (-k y at rest), not the project's film law
    np.testing.assert_allclose(ros.race_force[0, :, 0], -K_SPRING * ros.seat_y[0], rtol=1e-12)
    np.testing.assert_array_equal(ros.stiffness[0, :, 0, 0], K_SPRING)
    assert int(ros.metadata["static_evaluations"]) >= 2      # solved through the service


def test_the_run_equals_the_in_process_run_with_the_same_law(standin_run):
    import doubles

    from tribosim.cosim import CoSimulation
    from tribosim.cosim_result import CoSimResult

    cfg, result, _ = standin_run
    sim = CoSimulation(cfg)
    driver = sim.driver
    spring = doubles.LinearBearingProvider(K_SPRING * np.eye(2), C_SPRING * np.eye(2),
                                           n_bearings=driver.n_bearings)
    history = driver.run(spring, driver.configured_excitation(), static_bearings=spring)
    local = CoSimResult.from_history(history, {})
    ros = CoSimResult.from_npz(result)
    # every state, force and tangent column; not the film diagnostics, which each law
    # reports its own way (the stand-in makes up 3 iterations and a 1 um film) and
    # which nothing in the dynamics reads
    diagnostics = ("_film_iterations", "_film_converged", "_min_film", "_max_contact_force")
    compared = [n for n in local.columns() if not n.split(" [")[0].endswith(diagnostics)]
    assert len(compared) > 40
    for name in compared:
        np.testing.assert_array_equal(ros.columns()[name], local.columns()[name], err_msg=name)


def test_bag_verify_passes_against_the_stand_in_and_fails_against_the_project_node(
        standin_run, module_start_process, tmp_path):
    from tribo_common.ros.params import params_document
    from tribosim.config import load_yaml

    _, _, bag = standin_run
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump(params_document(load_yaml()), sort_keys=False))
    node = "bearing_project"
    project = module_start_process(
        [str(BIN / "bearing_service"), "--ros-args", "--params-file", str(params),
         "-p", "service_name:=/standin_project/compute_bearing_forces",
         "-r", f"__node:={node}"], status_topic=status_topic("", node))
    project.wait_ready(timeout=120)
    procs = [subprocess.Popen([TRIBOSIM, "bag", "verify", str(bag), "--service", service],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for service in (f"{NS}/compute_bearing_forces",
                             "/standin_project/compute_bearing_forces")]
    (same_out, same_err), (diff_out, diff_err) = (p.communicate(timeout=180) for p in procs)
    assert procs[0].returncode == 0, same_out + same_err       # PASS: the stand-in's own bag
    assert procs[1].returncode == 1, diff_out + diff_err       # FAIL: another law
    assert "FAIL" in diff_out


def test_the_contact_rule_needs_the_served_bearings_roller_set(standin_run, ros_node):
    """The stand-in states no roller set: a run with the contact rule stops, naming the
    parameter and the node (``ShaftDynamicsMaster.take_roller_set``); without the rule
    it runs (the run above)."""
    from types import SimpleNamespace

    from shaft_dynamics_node.ros.providers import PeerError
    from shaft_dynamics_node.ros.shaft_dynamics import ShaftDynamicsMaster

    master = SimpleNamespace(service_name=f"{NS}/compute_bearing_forces", timeout=10.0,
                             _server_names=lambda _service, _count: [f"{NS}/bearing_service"],
                             create_client=ros_node.create_client,
                             destroy_client=ros_node.destroy_client)
    taken = []
    driver = SimpleNamespace(run_params=SimpleNamespace(exchange_contact_rule=True),
                             use_roller_set=taken.append)
    with pytest.raises(PeerError, match=f"simulation.exchange_contact_rule = true needs the "
                                        f"served bearing's roller set: {NS}/bearing_service "
                                        f"states no roller_set parameter"):
        ShaftDynamicsMaster.take_roller_set(master, ros_node.executor_for_test, driver)
    assert taken == []
