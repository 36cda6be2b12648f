"""The rig bench's plain-Python side (tribosim.rig.session): its settings refuse bad
values naming the option, the latency bridge is (E1), the figures count what happened,
and a bag's recorded exchanges become the trajectory it plays."""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tribosim.rig.session import (MAX_DEPTH, Extrapolator, RigPoint, SessionRecord,
                                  Trajectory, check_depth, check_period, check_rate,
                                  deviation, orbit, summarise, trajectory_from_bag)

TRIBOSIM = str(Path(sys.executable).parent / "tribosim")
NESTED_BAG = Path(__file__).resolve().parents[1] / "data" / "bags" / "nested_rollers"


@pytest.mark.parametrize("bad", [0.0, -1e-3, float("nan"), float("inf"), 1e-6, 11.0, "x"])
def test_a_period_not_finite_and_positive_is_refused(bad):
    with pytest.raises(ValueError, match=r"^--period = .*: expected a finite period"):
        check_period(bad)


def test_period_and_rate_bounds():
    assert check_period(1e-5) == 1e-5 and check_period(10.0) == 10.0
    assert check_rate(5000) == pytest.approx(2e-4)
    for bad in (0.0, -1.0, float("inf"), 2e5):
        with pytest.raises(ValueError, match=r"^--rate = "):
            check_rate(bad)


@pytest.mark.parametrize("bad", [-1, MAX_DEPTH + 1, 1.5, True, "2"])
def test_a_depth_outside_0_to_the_maximum_is_refused(bad):
    with pytest.raises(ValueError, match=r"^--depth = .*: expected an integer 0 \(lockstep\) .. 8"):
        check_depth(bad)
    assert check_depth(0) == 0 and check_depth(MAX_DEPTH) == MAX_DEPTH


@pytest.mark.parametrize("args, fragment", [
    (["--depth", "-1"], "--depth = -1: expected an integer 0 (lockstep) .. 8"),
    (["--depth", "9"], "--depth = 9: expected an integer"),
    (["--period", "nan"], "--period = nan: expected a finite period"),
    (["--period", "0"], "--period = 0.0: expected a finite period"),
    (["--rate", "inf"], "--rate = inf: expected a finite rate"),
    (["--rate", "1000", "--period", "0.001"], "--rate and --period: give one of them"),
    (["--rate", "1000,2000", "--depth", "0,1,2"], "--depth = '0,1,2': expected one depth, or one per rate"),
    (["--duration", "0.001"], "--duration = 0.001: expected a finite time of at least ten periods"),
])
def test_the_command_refuses_bad_options_naming_them(tmp_path, monkeypatch, capsys, args,
                                                    fragment):
    from tribosim.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["rig", "--orbit", *args]) == 2
    err = capsys.readouterr().err
    assert f"tribosim rig: error: {fragment}" in err, err
    assert not (tmp_path / "out").exists()


def test_the_console_command_exits_2_with_one_line(tmp_path):
    r = subprocess.run([TRIBOSIM, "rig", "--depth", "-1"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert r.stderr.strip().splitlines() == [
        "tribosim rig: error: --depth = -1: expected an integer 0 (lockstep) .. 8 "
        "(requests outstanding)"], r.stderr


def test_the_bridge_is_the_tangent_extrapolation():
    """F = F0 - K0 (q - q0) - C0 (v - v0) + G0 (angle - angle0) per bearing, against the
    formula in NumPy; without G0 the angle term is absent."""
    rng = np.random.default_rng(3)
    nb = 2
    F0 = rng.normal(size=(nb, 2)) * 100.0
    K0 = rng.normal(size=(nb, 2, 2)) * 1e9
    C0 = rng.normal(size=(nb, 2, 2)) * 1e4
    s0 = rng.normal(size=(6, nb)) * 1e-6
    s1 = s0 + rng.normal(size=(6, nb)) * 1e-7
    G0 = rng.normal(size=(nb, 2)) * 50.0
    ex = Extrapolator(nb)
    ex.take(F0, K0, C0, s0)
    linear = ex.force(s1)
    for b in range(nb):
        dq = s1[0:2, b] - s0[0:2, b]
        dv = s1[2:4, b] - s0[2:4, b]
        np.testing.assert_allclose(linear[b], F0[b] - K0[b] @ dq - C0[b] @ dv, rtol=1e-12)
    ex.take(F0, K0, C0, s0, G0)
    np.testing.assert_allclose(ex.force(s1), linear + G0 * (s1[5] - s0[5])[:, None],
                               rtol=1e-12)
    np.testing.assert_array_equal(ex.force(s0), F0)       # at its own state: the answer


def _record(point: RigPoint, nb: int = 1) -> SessionRecord:
    rec = SessionRecord.empty(point, nb)
    n = point.requests
    rec.sent[:] = np.arange(n) * point.period
    rec.traj_index[:] = np.arange(n) % 4
    return rec


def test_the_figures_count_late_held_back_and_unanswered():
    point = RigPoint(1e-3, 2, 0.02)                       # 20 slots, deadline 2 ms
    rec = _record(point)
    rtt = np.full(20, 1.5e-3)
    rtt[[3, 7]] = 2.5e-3                                  # two late answers
    rec.answered[:] = rec.sent + rtt
    rec.sent[10] = np.nan                                 # one held back
    rec.answered[10] = np.nan
    rec.answered[12] = np.nan                             # one never answered
    rec.status[:] = 0
    traj = Trajectory(np.zeros((4, 6, 1)), None, "test")
    s = summarise(rec, traj)
    assert (s["slots"], s["sent"], s["held_back"], s["answered"], s["unanswered"]) == \
        (20, 19, 1, 18, 1)
    assert s["late"] == 2 and s["late_fraction"] == pytest.approx(2 / 19)
    assert s["round_trip_s"]["max"] == pytest.approx(2.5e-3)
    assert s["round_trip_s"]["p50"] == pytest.approx(1.5e-3)
    assert s["point"]["deadline_s"] == pytest.approx(2e-3)


def test_the_deviation_is_relative_to_the_largest_reference_force():
    ref = np.zeros((4, 1, 2))
    ref[:, 0, 0] = [100.0, -200.0, 50.0, 0.0]
    applied = ref.copy()
    applied[1, 0, 1] = 3.0                                # 3 N off where |F| = 200 N
    d = deviation(applied, ref, np.ones(4, bool))
    assert d["max_abs"] == pytest.approx(3.0) and d["max_rel"] == pytest.approx(3.0 / 200.0)
    assert d["rms_abs"] == pytest.approx(math.sqrt(9.0 / 4.0))
    assert deviation(applied, ref, np.array([1, 0, 1, 1], bool))["max_abs"] == 0.0


def test_a_looped_bag_is_not_compared_across_its_jump_back():
    point = RigPoint(1e-3, 1, 0.01)                       # 10 slots over a 4-row trajectory
    rec = _record(point)
    rec.answered[:] = rec.sent + 5e-4
    rec.status[:] = 0
    forces = np.arange(4, dtype=float).reshape(4, 1, 1).repeat(2, axis=2) + 1.0
    traj = Trajectory(np.zeros((4, 6, 1)), forces, "test")
    rec.used_step[:] = np.arange(10) - 1                  # the previous slot's answer
    rec.applied[:] = forces[rec.traj_index]               # exact where it is compared
    rec.applied[[4, 8]] = 1e6                             # across the wrap: row 3 -> row 0
    s = summarise(rec, traj)
    assert s["deviation_vs_bag"]["max_abs"] == 0.0
    assert s["deviation_vs_bag"]["slots"] == 7            # slots 1-3, 5-7, 9


def test_a_bags_exchanges_become_the_trajectory():
    from tribosim.bag import Bag, service_exchanges
    from tribosim.bag.verify import find_event_topic

    traj = trajectory_from_bag(NESTED_BAG)
    bag = Bag(NESTED_BAG)
    ex = service_exchanges(bag, find_event_topic(bag))
    assert len(traj) == len([e for e in ex if e.response is not None])
    k, f = ex[2].request.kinematics, ex[2].response.forces
    np.testing.assert_array_equal(traj.state[2, 0], k.y)
    np.testing.assert_array_equal(traj.state[2, 3], k.zdot)
    np.testing.assert_array_equal(traj.state[2, 5], k.shaft_angle)
    np.testing.assert_array_equal(traj.forces[2, :, 1], f.force_z)
    assert traj.config_text and "bearing" in traj.config_text


def test_the_orbit_is_a_synchronous_whirl():
    w, h = 1309.0, 5e-5
    t = orbit(w, h, 100, n_bearings=2)
    k = 37
    phase = w * k * h
    assert t.state[k, 0, 1] == pytest.approx(0.3e-6 + 0.1e-6 * math.cos(phase))
    # the velocity is the derivative of the displacement (central difference)
    dz = (t.state[k + 1, 1, 0] - t.state[k - 1, 1, 0]) / (2 * h)
    assert t.state[k, 3, 0] == pytest.approx(dz, rel=1e-3)
    assert t.forces is None
