"""Timoshenko element: symmetry, rigid-body modes, exact inertia of rigid motions,
exact static cantilever deflection, gyroscopic coupling of a rigid tilt."""
import math

import numpy as np
import pytest

from shaft_dynamics_node.beam_element import (
    IDX_PHI,
    IDX_XY,
    IDX_XZ,
    CircularSection,
    shear_coefficient,
    shear_parameter,
    timoshenko_element,
)

STEEL = dict(elastic_modulus=210e9, poisson_ratio=0.3, density=7850.0)


def rigid_vectors(L):
    """Element rigid-body motions about the element centre (node 1 at x=0)."""
    x1, x2 = -L / 2, L / 2
    out = {}
    for name, (v, psi) in {"y": (0, 2), "z": (1, 3)}.items():
        t = np.zeros(10)
        t[[v, 5 + v]] = 1.0
        out[f"trans_{name}"] = t
        r = np.zeros(10)
        r[v], r[5 + v] = x1, x2
        r[psi], r[5 + psi] = 1.0, 1.0
        out[f"tilt_{name}"] = r
    tw = np.zeros(10)
    tw[[4, 9]] = 1.0
    out["twist"] = tw
    return out


@pytest.mark.parametrize("length", [0.005, 0.05, 0.5])
def test_matrices_symmetric_and_semidefinite(length):
    sec = CircularSection(0.05, **STEEL)
    em = timoshenko_element(sec, length)
    for m in (em.mass, em.stiffness):
        assert np.allclose(m, m.T, rtol=0, atol=1e-12 * np.abs(m).max())
    assert np.allclose(em.gyroscopic, -em.gyroscopic.T)
    assert np.all(np.linalg.eigvalsh(em.mass) > 0)
    ev = np.linalg.eigvalsh(em.stiffness)
    tol = 1e-9 * ev.max()
    assert np.sum(np.abs(ev) < tol) == 5          # 2 per bending plane + torsion
    assert np.all(ev > -tol)


@pytest.mark.parametrize("length", [0.01, 0.3])
def test_rigid_motions_strain_free_and_exact_inertia(length):
    sec = CircularSection(0.04, **STEEL)
    em = timoshenko_element(sec, length)
    rho, A, I, J = sec.density, sec.area, sec.second_moment, sec.polar_moment
    rv = rigid_vectors(length)
    for _name, r in rv.items():
        assert np.allclose(em.stiffness @ r, 0.0, atol=1e-6 * np.abs(em.stiffness).max())
    # kinetic energy of rigid motions: translation rho A L, tilt about the centre
    # rho (A L^3/12 + I L) (translation + section rotation), twist rho J L
    for p in ("y", "z"):
        assert rv[f"trans_{p}"] @ em.mass @ rv[f"trans_{p}"] == pytest.approx(rho * A * length,
                                                                             rel=1e-12)
        assert rv[f"tilt_{p}"] @ em.mass @ rv[f"tilt_{p}"] == pytest.approx(
            rho * (A * length ** 3 / 12 + I * length), rel=1e-12)
    assert rv["twist"] @ em.mass @ rv["twist"] == pytest.approx(rho * J * length, rel=1e-12)


@pytest.mark.parametrize("length", [0.02, 0.1, 1.0])
def test_cantilever_tip_deflection_exact(length):
    """One element is exact for a tip load: delta = P L^3/(3 E I) + P L/(kappa G A)."""
    sec = CircularSection(0.05, **STEEL)
    em = timoshenko_element(sec, length)
    k = em.stiffness[np.ix_(IDX_XY, IDX_XY)][2:, 2:]      # node 1 clamped
    P = 1000.0
    u = np.linalg.solve(k, [P, 0.0])
    E, G, I, A, kap = sec.elastic_modulus, sec.shear_modulus, sec.second_moment, sec.area, \
        sec.kappa
    expected = P * length ** 3 / (3 * E * I) + P * length / (kap * G * A)
    assert u[0] == pytest.approx(expected, rel=1e-12)
    # the same in the x-z plane, and torsion: phi = T L / (G J)
    kz = em.stiffness[np.ix_(IDX_XZ, IDX_XZ)][2:, 2:]
    assert np.linalg.solve(kz, [P, 0.0])[0] == pytest.approx(expected, rel=1e-12)
    kt = em.stiffness[np.ix_(IDX_PHI, IDX_PHI)][1, 1]
    assert 10.0 / kt == pytest.approx(10.0 * length / (G * sec.polar_moment), rel=1e-12)


def test_euler_bernoulli_limit():
    """Without shear the stiffness is the Hermite beam 12EI/L^3 ... matrix."""
    sec = CircularSection(0.05, **STEEL)
    L = 0.2
    em = timoshenko_element(sec, L, shear=False)
    EI = sec.elastic_modulus * sec.second_moment
    k = em.stiffness[np.ix_(IDX_XY, IDX_XY)]
    assert k[0, 0] == pytest.approx(12 * EI / L ** 3)
    assert k[1, 1] == pytest.approx(4 * EI / L)
    assert k[1, 3] == pytest.approx(2 * EI / L)


def test_gyroscopic_rigid_tilt_coupling():
    """A rigid tilt rate in one plane loads the other plane's rigid tilt by
    rho I_p L Omega (the gyroscopic moment of a spinning rigid cylinder)."""
    sec = CircularSection(0.05, **STEEL)
    L = 0.1
    em = timoshenko_element(sec, L)
    rv = rigid_vectors(L)
    g = rv["tilt_y"] @ em.gyroscopic @ rv["tilt_z"]
    assert abs(g) == pytest.approx(sec.density * sec.polar_moment * L, rel=1e-12)
    assert rv["trans_y"] @ em.gyroscopic @ rv["trans_z"] == pytest.approx(0.0, abs=1e-15)


def test_shear_parameter_and_coefficient():
    assert shear_coefficient(0.3) == pytest.approx(6 * 1.3 / 8.8)
    sec = CircularSection(0.05, **STEEL)
    # Phi = 12 E I / (kappa G A L^2) = 12 (d^2/16) (2 (1 + nu)) / (kappa L^2)
    L = 0.05
    expected = 12 * (0.05 ** 2 / 16) * 2 * 1.3 / (shear_coefficient(0.3) * L ** 2)
    assert shear_parameter(sec, L) == pytest.approx(expected, rel=1e-12)


def test_bad_length():
    with pytest.raises(ValueError, match="length"):
        timoshenko_element(CircularSection(0.05, **STEEL), -1.0)
    with pytest.raises(ValueError, match="length"):
        timoshenko_element(CircularSection(0.05, **STEEL), math.nan)
