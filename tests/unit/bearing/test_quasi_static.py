"""Quasi-static equilibrium under a radial load: balance, Stribeck, stiffness, speed trends."""
from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from tribo_bearing_node.quasi_static import solve_quasi_static

RPM = 2.0 * math.pi / 60.0


@pytest.mark.parametrize("kind", ["dry", "lubricated"])
def test_equilibrium_balances_the_load(make_model, kind):
    model = make_model(kind)
    for load in ((0.0, 1500.0), (800.0, -300.0), (-2500.0, 4000.0)):
        res = solve_quasi_static(model, *load, 12500 * RPM, shaft_angle=0.4)
        assert res.converged and res.iterations <= 20
        assert np.allclose(res.race_force, -np.array(load), rtol=0, atol=1e-8 * 4000)
        # the shaft moves along the load (isotropic enough for many rollers)
        e = np.array(load) / np.hypot(*load)
        d = res.displacement / np.linalg.norm(res.displacement)
        assert float(e @ d) > 0.99


def test_dry_zero_clearance_matches_stribeck_and_the_study(make_model):
    res = solve_quasi_static(make_model("dry"), 0.0, 1500.0, 12500 * RPM)
    z = res.rollers
    # Stribeck for a line-contact bearing with zero clearance: Q_max = 4.08 F_r / Z
    assert z.contact_force.max() == pytest.approx(4.08 * 1500.0 / 17, rel=0.02)
    # the study: about 0.9 um dry deformation at about 1.5 kN race force
    assert z.deformation.max() == pytest.approx(0.9e-6, rel=0.1)
    # the rollers on the unloaded half carry nothing
    assert np.all(z.contact_force[np.cos(z.angle) < 0.0] == 0.0)


def test_lubricated_film_matches_the_study_at_top_speed(make_model):
    # the study: the film reaches 4.15 um at 21,000 rpm (race force about 1.5 kN)
    res = solve_quasi_static(make_model("lubricated"), 0.0, 1500.0, 21000 * RPM)
    assert res.min_film_thickness == pytest.approx(4.15e-6, rel=0.02)
    assert res.loaded_rollers == 17


def test_stiffness_is_the_slope_of_the_load_displacement_curve(make_model):
    for kind in ("dry", "lubricated"):
        model = make_model(kind)
        w, load = 12500 * RPM, 2000.0
        res = solve_quasi_static(model, 0.0, load, w, tol=1e-13)
        dl = 1.0
        zp = solve_quasi_static(model, 0.0, load + dl, w, tol=1e-13).displacement[1]
        zm = solve_quasi_static(model, 0.0, load - dl, w, tol=1e-13).displacement[1]
        assert res.stiffness[1, 1] == pytest.approx(2 * dl / (zp - zm), rel=1e-5)
        assert res.load_direction_stiffness == pytest.approx(res.stiffness[1, 1], rel=1e-12)


def test_lubricated_stiffness_rises_with_speed_dry_does_not(make_model):
    lub, dry = make_model("lubricated"), make_model("dry")
    k_lub, k_dry = [], []
    for rpm in (1000, 5000, 12500, 21000):
        k_lub.append(solve_quasi_static(lub, 0.0, 1500.0, rpm * RPM).stiffness[1, 1])
        k_dry.append(solve_quasi_static(dry, 0.0, 1500.0, rpm * RPM).stiffness[1, 1])
    assert np.all(np.diff(k_lub) > 0.0)
    assert np.allclose(k_dry, k_dry[0], rtol=1e-9)
    assert k_lub[0] > k_dry[0]               # the film acts as a preload


def test_interference_reading_stiffens_the_dry_bearing(make_model):
    zero = solve_quasi_static(make_model("dry"), 0.0, 1500.0, 12500 * RPM)
    pre = solve_quasi_static(make_model("dry", bearing={"radial_clearance": -2e-6}),
                             0.0, 1500.0, 12500 * RPM)
    assert pre.stiffness[1, 1] > zero.stiffness[1, 1]
    assert pre.loaded_rollers == 17 and zero.loaded_rollers < 17
    assert pre.displacement[1] < zero.displacement[1]


def test_clearance_and_zero_load(make_model):
    model = make_model("dry", bearing={"radial_clearance": 5e-6})
    res = solve_quasi_static(model, 0.0, 0.0, 12500 * RPM)
    assert res.converged and np.all(res.displacement == 0.0)
    assert math.isnan(res.load_direction_stiffness)
    res = solve_quasi_static(model, 0.0, 1000.0, 12500 * RPM)
    assert res.converged
    # the clearance is taken up first: z > 2 C (a = 2 (delta + C) at the top roller)
    assert res.displacement[1] > 2 * 5e-6


def test_report_table_and_csv(make_model, tmp_path):
    res = solve_quasi_static(make_model("lubricated"), 0.0, 1500.0, 12500 * RPM)
    text = str(res)
    assert "K_zz" in text and "N/um" in text and "displacement" in text
    lines = res.table().splitlines()
    assert len(lines) == 1 + 17 and "Q [N]" in lines[0] and "h [um]" in lines[0]
    row = lines[1].split()
    assert float(row[2]) == pytest.approx(res.rollers.contact_force[0], rel=1e-5)
    assert float(row[3]) == pytest.approx(res.rollers.film_thickness[0] * 1e6, rel=1e-5)
    path = res.to_csv(tmp_path / "rollers.csv")
    with path.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0][2] == "contact_force_N" and len(rows) == 18
    assert float(rows[5][2]) == res.rollers.contact_force[4]
    fig = res.plot(tmp_path / "q.png")
    assert (tmp_path / "q.png").stat().st_size > 0 and fig.axes


def test_bad_arguments_are_named(make_model):
    model = make_model("dry")
    with pytest.raises(ValueError, match="load_y = nan"):
        solve_quasi_static(model, float("nan"), 0.0, 100.0)
    with pytest.raises(ValueError, match="speed = -1.0"):
        solve_quasi_static(model, 0.0, 10.0, -1.0)
    with pytest.raises(ValueError, match="tol = 0.0"):
        solve_quasi_static(model, 0.0, 10.0, 100.0, tol=0.0)
