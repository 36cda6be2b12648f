"""Timoshenko beam finite element of a uniform solid circular shaft section.

Element of length L between nodes 1 and 2 (docs/design/beam_element.md 8.1-8.2). Per node five
DOFs in the order ``[y, z, psi_y, psi_z, phi]``:

* ``y``, ``z`` -- lateral displacements, m;
* ``psi_y`` -- bending slope of the x-y plane, the cross-section rotation that
  equals dy/dx in the Euler-Bernoulli limit (a rotation about +z), rad;
* ``psi_z`` -- the same for the x-z plane, equal to dz/dx in the Euler-Bernoulli
  limit (minus the rotation about +y), rad;
* ``phi`` -- torsion (twist) angle, rad, positive in the sense of the applied torque
  ``torque_x`` (the rotation sense, see :mod:`tribo_common.excitation.excitation_model`);
  torsion is uncoupled from bending in this linear model.

With slopes rather than rotation vectors both bending planes use the identical
4x4 matrices over ``[v1, psi1, v2, psi2]`` (v = y or z). The bending matrices are
the interdependent-interpolation Timoshenko element (Przemieniecki 1968; Friswell,
Penny, Garvey & Lees, *Dynamics of Rotating Machines*, 2010, sec. 5.4) with the
shear parameter Phi = 12 E I / (kappa G A L^2) and Cowper's shear coefficient of a
solid circular section kappa = 6 (1 + nu) / (7 + 6 nu). The mass matrix is
consistent (translational + rotary inertia); the gyroscopic matrix couples the
slope rates of the two planes through the same rotary-inertia shape integrals,
with the polar moment I_p = 2 I.

Spin convention: the shaft turns in the sense that carries +z towards +y (the
bearing model's roller-angle convention, docs/design/system.md 1.3). With a right-handed
(x, y, z) this is a spin vector -Omega e_x; a forward whirl moves from +z towards
+y. The gyroscopic force is ``-Omega * G @ qdot`` on the left-hand side, i.e. the
equation of motion reads ``M qdd + (C + Omega G) qd + K q = f``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: DOFs per node, in order.
NODE_DOFS = ("y", "z", "psi_y", "psi_z", "phi")
DOF_Y, DOF_Z, DOF_PSI_Y, DOF_PSI_Z, DOF_PHI = range(5)
N_NODE_DOF = 5


def shear_coefficient(poisson_ratio: float) -> float:
    """Cowper's shear coefficient of a solid circular section.

    kappa = 6 (1 + nu) / (7 + 6 nu)  (Cowper 1966).

    Parameters
    ----------
    poisson_ratio : float
        nu, 1.

    Returns
    -------
    float
        kappa, 1.

    Examples
    --------
    >>> round(shear_coefficient(0.3), 6)
    0.886364
    >>> shear_coefficient(0.0) == 6.0 / 7.0
    True
    """
    return 6.0 * (1.0 + poisson_ratio) / (7.0 + 6.0 * poisson_ratio)


@dataclass(frozen=True)
class CircularSection:
    """Solid circular section properties.

    Attributes
    ----------
    diameter : float
        m.
    elastic_modulus : float
        E, Pa.
    poisson_ratio : float
        nu, 1.
    density : float
        rho, kg/m3.
    """

    diameter: float
    elastic_modulus: float
    poisson_ratio: float
    density: float

    @property
    def area(self) -> float:
        """A = pi d^2 / 4, m2."""
        return math.pi * self.diameter ** 2 / 4.0

    @property
    def second_moment(self) -> float:
        """I = pi d^4 / 64 (about a diameter), m4."""
        return math.pi * self.diameter ** 4 / 64.0

    @property
    def polar_moment(self) -> float:
        """J = I_p = pi d^4 / 32, m4."""
        return math.pi * self.diameter ** 4 / 32.0

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)), Pa."""
        return self.elastic_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def kappa(self) -> float:
        """Shear coefficient, 1."""
        return shear_coefficient(self.poisson_ratio)


def shear_parameter(section: CircularSection, length: float) -> float:
    """Phi = 12 E I / (kappa G A L^2), 1 (0 = Euler-Bernoulli).

    Examples
    --------
    >>> s = CircularSection(0.05, 210e9, 0.3, 7850.0)
    >>> round(shear_parameter(s, 0.05), 4)   # L = d: shear is significant
    2.2
    """
    return (12.0 * section.elastic_modulus * section.second_moment
            / (section.kappa * section.shear_modulus * section.area * length ** 2))


def bending_stiffness(EI: float, length: float, phi: float) -> np.ndarray:
    """Timoshenko bending stiffness over [v1, psi1, v2, psi2], N/m, N, N m.

    K = EI / ((1 + Phi) L^3) [[12, 6L, -12, 6L], [6L, (4+Phi)L^2, -6L, (2-Phi)L^2], ...].
    """
    L = length
    k = EI / ((1.0 + phi) * L ** 3)
    return k * np.array([
        [12.0, 6.0 * L, -12.0, 6.0 * L],
        [6.0 * L, (4.0 + phi) * L * L, -6.0 * L, (2.0 - phi) * L * L],
        [-12.0, -6.0 * L, 12.0, -6.0 * L],
        [6.0 * L, (2.0 - phi) * L * L, -6.0 * L, (4.0 + phi) * L * L],
    ])


def translational_mass(rhoA: float, length: float, phi: float) -> np.ndarray:
    """Consistent translational mass of the Timoshenko element, kg, kg m, kg m2.

    rho A L / (840 (1+Phi)^2) times the polynomial pattern of Friswell et al. eq. 5.112.
    """
    L = length
    p = phi
    m1 = 312.0 + 588.0 * p + 280.0 * p * p
    m2 = (44.0 + 77.0 * p + 35.0 * p * p) * L
    m3 = 108.0 + 252.0 * p + 140.0 * p * p
    m4 = (26.0 + 63.0 * p + 35.0 * p * p) * L
    m5 = (8.0 + 14.0 * p + 7.0 * p * p) * L * L
    m6 = (6.0 + 14.0 * p + 7.0 * p * p) * L * L
    c = rhoA * L / (840.0 * (1.0 + p) ** 2)
    return c * np.array([
        [m1, m2, m3, -m4],
        [m2, m5, m4, -m6],
        [m3, m4, m1, -m2],
        [-m4, -m6, -m2, m5],
    ])


def rotary_inertia_pattern(length: float, phi: float) -> np.ndarray:
    """Shape integral R = int N_psi^T N_psi dx of the section rotation, m (L-scaled).

    R = 1 / (30 L (1+Phi)^2) [[36, (3-15Phi)L, -36, (3-15Phi)L],
    [., (4+5Phi+10Phi^2)L^2, -(3-15Phi)L, (-1-5Phi+5Phi^2)L^2], ...];
    the rotary inertia is rho I R and the gyroscopic coupling rho I_p R.
    """
    L = length
    p = phi
    r1 = 36.0
    r2 = (3.0 - 15.0 * p) * L
    r3 = (4.0 + 5.0 * p + 10.0 * p * p) * L * L
    r4 = (-1.0 - 5.0 * p + 5.0 * p * p) * L * L
    c = 1.0 / (30.0 * L * (1.0 + p) ** 2)
    return c * np.array([
        [r1, r2, -r1, r2],
        [r2, r3, -r2, r4],
        [-r1, -r2, r1, -r2],
        [r2, r4, -r2, r3],
    ])


@dataclass(frozen=True)
class ElementMatrices:
    """The 10x10 matrices of one element over ``[node1 (5 DOFs), node2 (5 DOFs)]``.

    Attributes
    ----------
    mass : ndarray (10, 10)
        Consistent mass (translation + rotary inertia + torsional inertia).
    stiffness : ndarray (10, 10)
        Bending (both planes) + torsion.
    gyroscopic : ndarray (10, 10)
        Skew-symmetric, per unit spin speed (multiply by Omega, rad/s), kg m2.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray


def _plane_index(plane_dof_v: int, plane_dof_psi: int) -> np.ndarray:
    """Element DOF indices of [v1, psi1, v2, psi2] for one bending plane."""
    return np.array([plane_dof_v, plane_dof_psi,
                     N_NODE_DOF + plane_dof_v, N_NODE_DOF + plane_dof_psi])


IDX_XY = _plane_index(DOF_Y, DOF_PSI_Y)
IDX_XZ = _plane_index(DOF_Z, DOF_PSI_Z)
IDX_PHI = np.array([DOF_PHI, N_NODE_DOF + DOF_PHI])


def timoshenko_element(section: CircularSection, length: float,
                       shear: bool = True, rotary_inertia: bool = True) -> ElementMatrices:
    """Mass, stiffness and gyroscopic matrices of a uniform Timoshenko shaft element.

    Parameters
    ----------
    section : CircularSection
    length : float
        Element length L, m.
    shear : bool
        Shear deformation (False: Phi = 0, Euler-Bernoulli stiffness).
    rotary_inertia : bool
        Include the rotary inertia of the sections in bending.

    Returns
    -------
    ElementMatrices

    Notes
    -----
    Torsion: K = G J / L [[1, -1], [-1, 1]], M = rho J L / 6 [[2, 1], [1, 2]] (linear
    interpolation, consistent). Gyroscopic (per unit spin, spin from +z towards +y):
    ``G[psi_y, psi_z] = -rho I_p R``, ``G[psi_z, psi_y] = +rho I_p R`` expanded over
    the full plane vectors, so G is skew-symmetric.
    """
    if not (length > 0.0 and math.isfinite(length)):
        raise ValueError(f"length = {length!r}: expected a positive element length in m")
    E, rho = section.elastic_modulus, section.density
    A, I, J = section.area, section.second_moment, section.polar_moment
    phi = shear_parameter(section, length) if shear else 0.0

    kb = bending_stiffness(E * I, length, phi)
    mt = translational_mass(rho * A, length, phi)
    R = rotary_inertia_pattern(length, phi)
    mb = mt + (rho * I * R if rotary_inertia else 0.0)

    M = np.zeros((10, 10))
    K = np.zeros((10, 10))
    G = np.zeros((10, 10))
    for idx in (IDX_XY, IDX_XZ):
        K[np.ix_(idx, idx)] = kb
        M[np.ix_(idx, idx)] = mb
    # torsion
    K[np.ix_(IDX_PHI, IDX_PHI)] = section.shear_modulus * J / length * np.array([[1.0, -1.0],
                                                                                  [-1.0, 1.0]])
    M[np.ix_(IDX_PHI, IDX_PHI)] = rho * J * length / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    # gyroscopic: T_gyro = -Omega rho I_p int psi_y' psi_z dx ... (spin from +z to +y):
    # eq. of psi_y gets -rho I_p Omega R psi_z', eq. of psi_z gets +rho I_p Omega R psi_y'.
    gR = rho * section.polar_moment * R
    G[np.ix_(IDX_XY, IDX_XZ)] = -gR
    G[np.ix_(IDX_XZ, IDX_XY)] = gR
    return ElementMatrices(M, K, G)
