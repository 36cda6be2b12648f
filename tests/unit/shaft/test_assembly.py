"""Assembled shaft: symmetry, definiteness, rigid-body modes, mass, geometry, statics
against an independent unit-load integration of the stepped beam."""
import math

import numpy as np
import pytest
import scipy.integrate as si
import scipy.linalg as sla

from shaft_dynamics_node.assembly import ShaftModel, assemble, rigid_body_vector
from shaft_dynamics_node.beam_element import shear_coefficient
from shaft_dynamics_node.disk import annulus_disk
from shaft_dynamics_node.mesh import ShaftMesh
from shaft_dynamics_node.parameters import ShaftParameters
from tribosim.config import load_yaml


@pytest.fixture(scope="module")
def raw():
    return load_yaml()


@pytest.fixture(scope="module")
def model(raw):
    return ShaftModel.from_config(raw)


def test_symmetric_definite(model):
    M, K, G = model.mass, model.stiffness, model.gyroscopic
    assert np.allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(M).max())
    assert np.allclose(K, K.T, rtol=0, atol=1e-14 * np.abs(K).max())
    assert np.allclose(G, -G.T)
    assert np.linalg.eigvalsh(M).min() > 0
    ev = np.linalg.eigvalsh(K)
    assert ev.min() > -1e-9 * ev.max()


def test_rigid_body_modes(raw, model):
    """Free-free shaft with torsion free: 5 rigid modes (2 translations, 2 tilts, twist);
    the project model grounds the twist at the motor end: 4 remain (no bearings)."""
    p = ShaftParameters.from_config(raw)
    mesh = ShaftMesh.stepped(p)
    glob = assemble(mesh)
    w2 = sla.eigh(glob.stiffness, glob.mass, eigvals_only=True)
    f = np.sqrt(np.abs(w2)) / (2 * np.pi)
    assert np.sum(f < 0.1) == 5 and f[5] > 100.0   # roundoff puts rigid modes at ~1e-3 Hz
    w2 = sla.eigh(model.stiffness, model.mass, eigvals_only=True)
    f = np.sqrt(np.abs(w2)) / (2 * np.pi)
    assert np.sum(f < 0.1) == 4 and f[4] > 100.0
    for kind in ("y", "z", "tilt_y", "tilt_z", "twist"):
        r = rigid_body_vector(mesh.node_x, kind, x_ref=0.2)
        assert np.abs(glob.stiffness @ r).max() < 1e-6 * np.abs(glob.stiffness).max()


def test_total_mass_and_weight(raw, model):
    s = raw["shaft"]
    pin = raw["gear"]["pinion"]
    rho = s["density"]
    ls, span = s["seat_length"], s["bearing_span"]
    # by hand: two seats, the main body between them, the pinion annulus (pitch to shaft)
    shaft = rho * math.pi / 4 * (2 * ls * s["seat_diameter"] ** 2
                                 + (span - ls) * s["main_diameter"] ** 2)
    dp = pin["teeth"] * pin["module"]
    disk = rho * math.pi / 4 * (dp ** 2 - s["main_diameter"] ** 2) * pin["width"]
    for kind in ("y", "z"):
        r = rigid_body_vector(model.mesh.node_x, kind)[model.free_dofs]
        assert r @ model.mass @ r == pytest.approx(shaft + disk, rel=1e-12)
    assert model.total_mass() == pytest.approx(shaft + disk, rel=1e-12)
    assert -model.gravity_load.sum() == pytest.approx(9.81 * (shaft + disk), rel=1e-12)


def test_geometry(raw, model):
    s = raw["shaft"]
    x = model.mesh.node_x
    b0, b1 = model.mesh.bearing_nodes
    assert x[b0] == pytest.approx(s["seat_length"] / 2)
    assert x[b1] - x[b0] == pytest.approx(s["bearing_span"])
    assert x[model.mesh.pinion_node] == pytest.approx(0.5 * (x[b0] + x[b1]))
    assert x[-1] == pytest.approx(s["bearing_span"] + s["seat_length"])
    assert model.n_dof == 5 * model.mesh.n_nodes - 1
    labels = model.dof_labels
    assert labels[model.seat_dofs[0, 0]] == f"y[{b0}]"
    assert labels[model.seat_dofs[1, 1]] == f"z[{b1}]"
    assert labels[model.pinion_dofs[2]] == f"phi[{model.mesh.pinion_node}]"


def test_disk_inertia_formulas():
    d = annulus_disk(0.068, 0.05, 0.035, 7850.0)
    m = 7850.0 * math.pi / 4 * (0.068 ** 2 - 0.05 ** 2) * 0.035
    assert d.mass == pytest.approx(m)
    assert d.polar_inertia == pytest.approx(m / 2 * (0.034 ** 2 + 0.025 ** 2))
    assert d.diametral_inertia == pytest.approx(m / 12 * (3 * (0.034 ** 2 + 0.025 ** 2)
                                                          + 0.035 ** 2))


def test_stepped_static_deflection_against_unit_load_integration(raw, model):
    """Rigid supports at the bearing centres, unit load at mid-span: the FE deflection
    under the load equals the unit-load (virtual work) integral over the stepped
    beam, int M m / (E I) dx + int V v / (kappa G A) dx (exact for these elements)."""
    s = raw["shaft"]
    E, nu = float(s["elastic_modulus"]), float(s["poisson_ratio"])
    G = E / (2 * (1 + nu))
    kap = shear_coefficient(nu)
    span, ls = s["bearing_span"], s["seat_length"]
    x0 = ls / 2

    def d_at(x):  # x from the left bearing centre
        return s["seat_diameter"] if (x < ls / 2 or x > span - ls / 2) else s["main_diameter"]

    def bend(x):
        m = 0.5 * min(x, span - x)
        return m * m / (E * math.pi * d_at(x) ** 4 / 64)

    def shear(x):
        return 0.25 / (kap * G * math.pi * d_at(x) ** 2 / 4)

    pts = [ls / 2, span / 2, span - ls / 2]
    expected = (si.quad(bend, 0, span, points=pts, epsabs=0, epsrel=1e-13, limit=200)[0]
                + si.quad(shear, 0, span, points=pts, epsabs=0, epsrel=1e-13, limit=200)[0])
    K = model.stiffness.copy()
    f = np.zeros(model.n_dof)
    f[model.pinion_dofs[0]] = 1.0
    fixed = list(model.seat_dofs.ravel())
    # also block the overhang ends' ... nothing else: supports are the seats (y, z)
    free = np.setdiff1d(np.arange(model.n_dof), fixed)
    q = np.zeros(model.n_dof)
    q[free] = np.linalg.solve(K[np.ix_(free, free)], f[free])
    assert model.mesh.node_x[model.mesh.pinion_node] - x0 == pytest.approx(span / 2)
    assert q[model.pinion_dofs[0]] == pytest.approx(expected, rel=1e-9)


def test_config_errors_name_the_field(raw):
    bad = {**raw, "shaft": {**raw["shaft"], "main_diameter": -0.05}}
    with pytest.raises(ValueError, match=r"shaft\.main_diameter = -0\.05"):
        ShaftParameters.from_config(bad)
    bad = {**raw, "shaft": {**raw["shaft"], "elements_per_half_span": 0}}
    with pytest.raises(ValueError, match=r"shaft\.elements_per_half_span = 0"):
        ShaftParameters.from_config(bad)
    bad = {**raw, "shaft": {**raw["shaft"], "typo_field": 1}}
    with pytest.raises(ValueError, match=r"shaft\.typo_field"):
        ShaftParameters.from_config(bad)
    bad = {**raw, "gear": {**raw["gear"], "pinion": {**raw["gear"]["pinion"], "width": 0.0}}}
    with pytest.raises(ValueError, match=r"gear\.pinion\.width = 0\.0"):
        ShaftParameters.from_config(bad)
