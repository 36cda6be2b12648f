"""Modal analysis against analytic beams (Euler-Bernoulli, Timoshenko frequency
equation, torsion), mesh convergence, gyroscopic rigid rotor, default-mesh
convergence of the project shaft, classification of whirl."""
import math

import numpy as np
import pytest
import scipy.linalg as sla

from shaft_dynamics_node.assembly import ShaftModel, assemble, dof_index
from shaft_dynamics_node.beam_element import DOF_PHI, DOF_Y, DOF_Z, shear_coefficient
from shaft_dynamics_node.disk import RigidDisk
from shaft_dynamics_node.mesh import ShaftMesh
from shaft_dynamics_node.modal import modal_analysis
from tribosim.config import load_yaml

E, NU, RHO = 210e9, 0.3, 7850.0


def constrained_eig(mesh, fixed, disks=None, gyro_speed=0.0, extra_k=None):
    g = assemble(mesh, disks)
    n = g.mass.shape[0]
    free = np.setdiff1d(np.arange(n), fixed)
    sub = np.ix_(free, free)
    K = g.stiffness.copy()
    if extra_k is not None:
        for dof, k in extra_k:
            K[dof, dof] += k
    if gyro_speed == 0.0:
        w2 = sla.eigh(K[sub], g.mass[sub], eigvals_only=True)
        return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi), None
    m = free.size
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -np.linalg.solve(g.mass[sub], K[sub])
    A[m:, m:] = -np.linalg.solve(g.mass[sub], gyro_speed * g.gyroscopic[sub])
    lam, vec = np.linalg.eig(A)
    keep = lam.imag > 1e-6
    order = np.argsort(lam.imag[keep])
    return lam.imag[keep][order] / (2 * np.pi), (vec[:m, keep][:, order], free)


def simply_supported_bending(L, d, n_el):
    """Bending frequencies of a simply supported uniform shaft, x-y plane only."""
    mesh = ShaftMesh.uniform(L, d, n_el, E, NU, RHO)
    nn = mesh.n_nodes
    fixed = [dof_index(0, DOF_Y), dof_index(nn - 1, DOF_Y)]
    # remove the x-z plane and torsion: clamp every z, psi_z and phi DOF
    fixed += [dof_index(i, k) for i in range(nn) for k in (DOF_Z, 3, DOF_PHI)]
    f, _ = constrained_eig(mesh, fixed)
    return f


def euler_bernoulli_ss(L, d, n):
    I, A = math.pi * d ** 4 / 64, math.pi * d ** 2 / 4
    return (n * math.pi / L) ** 2 * math.sqrt(E * I / (RHO * A)) / (2 * math.pi)


def timoshenko_ss(L, d, n):
    """Lower root of the simply supported Timoshenko beam frequency equation
    (w = W sin kx, psi = P cos kx, k = n pi / L):
    (kGA k^2 - rho A w^2)(E I k^2 + kGA - rho I w^2) - (kGA k)^2 = 0."""
    I, A = math.pi * d ** 4 / 64, math.pi * d ** 2 / 4
    G = E / (2 * (1 + NU))
    kGA = shear_coefficient(NU) * G * A
    k = n * math.pi / L
    a = RHO * A * RHO * I
    b = -(RHO * A * (E * I * k * k + kGA) + RHO * I * kGA * k * k)
    c = kGA * k * k * E * I * k * k
    w2 = (-b - math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return math.sqrt(w2) / (2 * math.pi)


def test_slender_simply_supported_matches_euler_bernoulli():
    L, d = 2.0, 0.02                        # L/d = 100
    f = simply_supported_bending(L, d, 20)
    for n in (1, 2, 3):
        assert f[n - 1] == pytest.approx(euler_bernoulli_ss(L, d, n), rel=5e-3)


def test_stubby_simply_supported_matches_timoshenko_equation():
    L, d = 0.25, 0.05                       # L/d = 5: shear and rotary inertia matter
    f = simply_supported_bending(L, d, 20)
    for n in (1, 2, 3):
        ft = timoshenko_ss(L, d, n)
        assert f[n - 1] == pytest.approx(ft, rel=1e-2)
        # and Euler-Bernoulli would be clearly off for this beam
        assert euler_bernoulli_ss(L, d, n) > 1.02 * ft


def test_mesh_convergence():
    """Third mode against the Timoshenko equation: the error falls monotonically,
    at second order (the interdependent-interpolation element has a constant shear
    strain per element, so the shear energy converges as h^2); without shear and
    rotary inertia the cubic Hermite element converges as h^4 to Euler-Bernoulli."""
    L, d = 0.5, 0.05
    ft = timoshenko_ss(L, d, 3)
    errs = [abs(simply_supported_bending(L, d, n)[2] - ft) / ft for n in (4, 8, 16, 32)]
    assert all(e2 < e1 for e1, e2 in zip(errs, errs[1:]))
    assert 3.5 < errs[2] / errs[3] < 4.5
    assert errs[-1] < 1e-3
    fe = euler_bernoulli_ss(L, d, 3)
    eb = []
    for n in (8, 16, 32):
        mesh = ShaftMesh.uniform(L, d, n, E, NU, RHO)
        g = assemble(mesh, shear=False, rotary_inertia=False)
        nn = mesh.n_nodes
        fixed = [dof_index(0, DOF_Y), dof_index(nn - 1, DOF_Y)] + \
            [dof_index(i, k) for i in range(nn) for k in (DOF_Z, 3, DOF_PHI)]
        free = np.setdiff1d(np.arange(g.mass.shape[0]), fixed)
        w2 = sla.eigh(g.stiffness[np.ix_(free, free)], g.mass[np.ix_(free, free)],
                      eigvals_only=True)
        eb.append(abs(math.sqrt(w2[2]) / (2 * math.pi) - fe) / fe)
    assert 14.0 < eb[0] / eb[1] < 18.0 and 14.0 < eb[1] / eb[2] < 18.0


@pytest.mark.parametrize("bc", ["clamped-free", "free-free"])
def test_torsional_frequencies(bc):
    """Uniform shaft in torsion: clamped-free f_n = (2n-1) c / (4L), free-free
    f_n = n c / (2L), c = sqrt(G / rho)."""
    L, d = 0.6, 0.04
    mesh = ShaftMesh.uniform(L, d, 60, E, NU, RHO)
    nn = mesh.n_nodes
    fixed = [dof_index(i, k) for i in range(nn) for k in (DOF_Y, DOF_Z, 2, 3)]
    if bc == "clamped-free":
        fixed.append(dof_index(0, DOF_PHI))
    f, _ = constrained_eig(mesh, fixed)
    c = math.sqrt(E / (2 * (1 + NU)) / RHO)
    if bc == "clamped-free":
        expected = [(2 * n - 1) * c / (4 * L) for n in (1, 2, 3)]
        got = f[:3]
    else:
        assert f[0] < 1e-3 * f[1]          # rigid rotation
        expected = [n * c / (2 * L) for n in (1, 2, 3)]
        got = f[1:4]
    for g, e in zip(got, expected):
        assert g == pytest.approx(e, rel=2e-3)


def test_gyroscopic_rigid_rotor_conical_modes():
    """Stiff shaft with a central disk on soft isotropic end springs k: bounce mode
    sqrt(2k/m) independent of speed; conical modes
    w = +-Ip W/(2 Id) + sqrt((Ip W/(2 Id))^2 + 2 k a^2 / Id); the forward one (orbit
    in the spin sense, +z towards +y) rises with speed."""
    L, d = 0.3, 0.08                 # stiff shaft: bending > 1 kHz, rigid modes < 50 Hz
    mesh = ShaftMesh.uniform(L, d, 10, E, NU, RHO)
    disk = RigidDisk(mass=5.0, polar_inertia=0.02, diametral_inertia=0.012)
    mid = mesh.n_nodes // 2
    k = 2e4
    nn = mesh.n_nodes
    springs = [(dof_index(i, j), k) for i in (0, nn - 1) for j in (DOF_Y, DOF_Z)]
    fixed = [dof_index(0, DOF_PHI)]
    m = mesh.shaft_mass() + disk.mass
    r = d / 2
    Id = mesh.shaft_mass() * (3 * r * r + L * L) / 12 + disk.diametral_inertia
    Ip = mesh.shaft_mass() * r * r / 2 + disk.polar_inertia
    a = L / 2
    W = 1000.0
    f, (vec, free) = constrained_eig(mesh, fixed, {mid: disk}, gyro_speed=W, extra_k=springs)
    bounce = math.sqrt(2 * k / m) / (2 * math.pi)
    g = Ip * W / (2 * Id)
    root = math.sqrt(g * g + 2 * k * a * a / Id)
    fw, bw = (g + root) / (2 * math.pi), (-g + root) / (2 * math.pi)
    low = np.sort(f[:4])
    assert low == pytest.approx(np.sort([bw, bounce, bounce, fw]), rel=1e-3)
    # whirl direction of the highest of the four (the forward conical mode)
    j = int(np.argmin(np.abs(f - fw)))
    full = np.zeros(5 * nn, dtype=complex)
    full[free] = vec[:, j]
    nodes = full.reshape(nn, 5)
    y, z = nodes[:, DOF_Y], nodes[:, DOF_Z]
    assert np.sum(np.imag(np.conj(z) * y)) < 0       # +z -> +y: forward


@pytest.fixture(scope="module")
def raw():
    return load_yaml()


def test_default_mesh_converged(raw):
    """First ten modes (to about 6.3 kHz, above the 17x mesh order at 21,000 rpm) of
    the project shaft on stiff (lubricated-like, 1.8e9 N/m) and soft (2e8 N/m)
    bearings: the default mesh is within 1 % of a 4x finer one."""
    for kval in (1.8e9, 2e8):
        _check_default_mesh(raw, np.array([np.eye(2) * kval] * 2))


def _check_default_mesh(raw, kb):
    base = ShaftModel.from_config(raw)
    fine = ShaftModel.from_config({**raw, "shaft": {**raw["shaft"],
                                                    "elements_per_half_span": 4 * raw["shaft"][
                                                        "elements_per_half_span"],
                                                    "elements_per_half_seat": 4}})
    f0 = modal_analysis(base, kb, n_modes=10).frequencies
    f1 = modal_analysis(fine, kb, n_modes=10).frequencies
    assert np.all(np.abs(f0 / f1 - 1) < 1e-2)


def test_project_shaft_modes_classified(raw):
    kb = np.array([np.diag([2e8, 4e8])] * 2)
    res = modal_analysis(ShaftModel.from_config(raw), kb, n_modes=8)
    assert res.kinds[0] == "bending" and res.whirl[0] == "planar"
    assert "torsion" in res.kinds
    # soft direction (y, 2e8) below the stiff one (z, 4e8) for the first pair
    assert res.y_share[0] > 0.99 and res.y_share[1] < 0.01
    assert res.frequencies[0] < res.frequencies[1]
    txt = res.table()
    assert "torsion" in txt and "bending" in txt
    # free shaft: four rigid-body modes at ~0 Hz
    free = modal_analysis(ShaftModel.from_config(raw), None, n_modes=6)
    assert np.sum(free.frequencies < 0.1) == 4


def test_gyroscopic_splitting_project_shaft(raw):
    model = ShaftModel.from_config({**raw, "shaft": {**raw["shaft"], "gyroscopic": True}})
    kb = np.array([np.eye(2) * 2e8] * 2)
    r0 = modal_analysis(model, kb, speed=0.0, n_modes=8)
    r1 = modal_analysis(model, kb, speed=2000.0, n_modes=8)
    fw = [f for f, w in zip(r1.frequencies, r1.whirl) if w == "forward"]
    bw = [f for f, w in zip(r1.frequencies, r1.whirl) if w == "backward"]
    assert len(fw) >= 2 and len(bw) >= 2
    assert fw[0] > r0.frequencies[0] > bw[0]


def test_damped_modes_have_rayleigh_ratio(raw):
    """Free shaft (no bearings, so the damping is exactly proportional): every
    flexible mode's ratio is zeta(f_n) = a / (2 w) + b w / 2; the configured ratios
    are met at the two configured frequencies."""
    from shaft_dynamics_node.damping import rayleigh_coefficients, rayleigh_ratio

    model = ShaftModel.from_config(raw)
    res = modal_analysis(model, None, damped=True, n_modes=12)
    a, b = model.rayleigh
    flex = res.frequencies > 10.0
    assert np.sum(flex) >= 6
    for f, z in zip(res.frequencies[flex], res.damping_ratios[flex]):
        fn = f / math.sqrt(1 - z * z)
        assert z == pytest.approx(float(rayleigh_ratio(a, b, fn)), rel=1e-6)
    rd = raw["shaft"]["rayleigh_damping"]
    a2, b2 = rayleigh_coefficients(rd["ratios"], rd["frequencies"])
    for zeta, f in zip(rd["ratios"], rd["frequencies"]):
        assert float(rayleigh_ratio(a2, b2, f)) == pytest.approx(zeta, rel=1e-12)
