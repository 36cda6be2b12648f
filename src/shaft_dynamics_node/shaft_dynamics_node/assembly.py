"""Global matrices of the shaft (+ pinion disk) and the project's shaft model.

Global DOF numbering (before constraints): node-major, five DOFs per node in the
order of :data:`.beam_element.NODE_DOFS` = ``[y, z, psi_y, psi_z, phi]``, i.e.
global index ``5 * node + local``.

:class:`ShaftModel` is the model the integrator, modal analysis and co-simulation
use: the stepped shaft of :class:`.parameters.ShaftParameters` with the pinion disk,
the torsion constrained at the motor end (see below), Rayleigh material damping,
the gravity load and the index maps of the bearing seats and the pinion (indices
into the *free* DOF vector).

Torsion: the speed is imposed by the motor at the x = 0 end (bearing 0 is on the
motor side), so the twist is measured relative to it: phi(x = 0) = 0 is the single
constraint. The pinion twist is then the torsional wind-up of the shaft between the
motor end and the mesh. Laterally the shaft is free: it is held only by the bearings.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .beam_element import DOF_PHI, DOF_Y, DOF_Z, N_NODE_DOF, NODE_DOFS, timoshenko_element
from .damping import rayleigh_coefficients, rayleigh_matrix
from .disk import RigidDisk, pinion_disk
from .mesh import ShaftMesh
from .parameters import ShaftParameters


@dataclass(frozen=True)
class GlobalMatrices:
    """Assembled matrices over all ``5 * n_nodes`` DOFs.

    Attributes
    ----------
    mass, stiffness : ndarray (n, n)
        Symmetric; kg / N/m (with the rotational DOF units kg m, kg m2, N, N m).
    gyroscopic : ndarray (n, n)
        Skew-symmetric, per unit spin speed, kg m2 (times Omega, rad/s).
    """

    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray


def dof_index(node: int, local: int) -> int:
    """Global DOF index of a node's local DOF (0..4 = y, z, psi_y, psi_z, phi).

    Examples
    --------
    >>> dof_index(3, 1)
    16
    """
    return N_NODE_DOF * node + local


def assemble(mesh: ShaftMesh, disks: dict[int, RigidDisk] | None = None, shear: bool = True,
             rotary_inertia: bool = True) -> GlobalMatrices:
    """Assemble the shaft elements and rigid disks.

    Parameters
    ----------
    mesh : ShaftMesh
    disks : dict node -> RigidDisk, optional
    shear, rotary_inertia : bool
        Timoshenko options of the elements (both True: Timoshenko; both False:
        Euler-Bernoulli with translational consistent mass only).

    Returns
    -------
    GlobalMatrices
    """
    n = N_NODE_DOF * mesh.n_nodes
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    G = np.zeros((n, n))
    for e, length in enumerate(mesh.element_length):
        em = timoshenko_element(mesh.section(e), float(length), shear, rotary_inertia)
        sl = slice(N_NODE_DOF * e, N_NODE_DOF * (e + 2))
        M[sl, sl] += em.mass
        K[sl, sl] += em.stiffness
        G[sl, sl] += em.gyroscopic
    for node, disk in (disks or {}).items():
        if not 0 <= node < mesh.n_nodes:
            raise ValueError(f"disk node = {node!r}: expected 0..{mesh.n_nodes - 1}")
        md, gd = disk.matrices()
        sl = slice(N_NODE_DOF * node, N_NODE_DOF * (node + 1))
        M[sl, sl] += md
        G[sl, sl] += gd
    return GlobalMatrices(M, K, G)


def rigid_body_vector(node_x: np.ndarray, kind: str, x_ref: float = 0.0) -> np.ndarray:
    """Nodal vector of a rigid-body motion over all 5-DOF nodes.

    Parameters
    ----------
    node_x : ndarray
        Node positions, m.
    kind : {"y", "z", "tilt_y", "tilt_z", "twist"}
        Unit translation in y / z; unit slope in the x-y / x-z plane about x_ref
        (y = x - x_ref, psi_y = 1); unit twist.
    x_ref : float
        Pivot of the tilts, m.

    Returns
    -------
    ndarray (5 n_nodes,)
    """
    x = np.asarray(node_x, dtype=float)
    r = np.zeros((x.size, N_NODE_DOF))
    if kind == "y":
        r[:, DOF_Y] = 1.0
    elif kind == "z":
        r[:, DOF_Z] = 1.0
    elif kind == "tilt_y":
        r[:, DOF_Y] = x - x_ref
        r[:, 2] = 1.0
    elif kind == "tilt_z":
        r[:, DOF_Z] = x - x_ref
        r[:, 3] = 1.0
    elif kind == "twist":
        r[:, DOF_PHI] = 1.0
    else:
        raise ValueError(f"kind = {kind!r}: expected one of y, z, tilt_y, tilt_z, twist")
    return r.ravel()


@dataclass(frozen=True)
class ShaftModel:
    """The project shaft: stepped Timoshenko FE model with the pinion disk.

    Attributes
    ----------
    params : ShaftParameters
    mesh : ShaftMesh
    disk : RigidDisk
        The pinion.
    mass, stiffness, gyroscopic : ndarray (n, n)
        Over the free DOFs (all DOFs less phi at node 0). ``gyroscopic`` is per unit
        spin (zero matrix when ``params.gyroscopic`` is False).
    free_dofs : ndarray of int (n,)
        Global DOF index of each free DOF.
    seat_dofs : ndarray of int (n_bearings, 2)
        Free-DOF index of [y, z] at each bearing centre.
    pinion_dofs : ndarray of int (3,)
        Free-DOF index of [y, z, phi] at the pinion.
    rayleigh : (float, float)
        Rayleigh coefficients (a in 1/s, b in s).
    gravity_load : ndarray (n,)
        Consistent nodal load of the weight (shaft and pinion), along -z, N.
    """

    params: ShaftParameters
    mesh: ShaftMesh
    disk: RigidDisk
    mass: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    free_dofs: np.ndarray
    seat_dofs: np.ndarray
    pinion_dofs: np.ndarray
    rayleigh: tuple[float, float]
    gravity_load: np.ndarray
    _labels: tuple[str, ...] = field(default=(), repr=False)

    @classmethod
    def from_parameters(cls, params: ShaftParameters) -> "ShaftModel":
        """Mesh, assemble and constrain the shaft of ``params``."""
        mesh = ShaftMesh.stepped(params)
        disk = pinion_disk(params)
        glob = assemble(mesh, {mesh.pinion_node: disk})
        n_full = N_NODE_DOF * mesh.n_nodes
        fixed = [dof_index(0, DOF_PHI)]
        free = np.array([i for i in range(n_full) if i not in fixed], dtype=np.int64)
        position = -np.ones(n_full, dtype=np.int64)
        position[free] = np.arange(free.size)
        sub = np.ix_(free, free)
        M, K = glob.mass[sub].copy(), glob.stiffness[sub].copy()
        G = glob.gyroscopic[sub].copy() if params.gyroscopic else np.zeros_like(M)
        seat = np.array([[position[dof_index(b, DOF_Y)], position[dof_index(b, DOF_Z)]]
                         for b in mesh.bearing_nodes], dtype=np.int64)
        pn = mesh.pinion_node
        pin = np.array([position[dof_index(pn, DOF_Y)], position[dof_index(pn, DOF_Z)],
                        position[dof_index(pn, DOF_PHI)]], dtype=np.int64)
        a, b = rayleigh_coefficients(params.rayleigh_damping.ratios,
                                     params.rayleigh_damping.frequencies)
        rz = rigid_body_vector(mesh.node_x, "z")[free]
        grav = -params.gravity * (M @ rz)
        labels = tuple(f"{NODE_DOFS[i % N_NODE_DOF]}[{i // N_NODE_DOF}]" for i in free)
        for arr in (M, K, G, grav, seat, pin, free):
            arr.setflags(write=False)
        return cls(params, mesh, disk, M, K, G, free, seat, pin, (a, b), grav, labels)

    @classmethod
    def from_config(cls, raw: dict[str, Any]) -> "ShaftModel":
        """Build from a configuration dict (sections ``shaft`` and ``gear.pinion``)."""
        return cls.from_parameters(ShaftParameters.from_config(raw))

    @property
    def n_dof(self) -> int:
        """Number of free DOFs."""
        return int(self.free_dofs.size)

    @property
    def n_bearings(self) -> int:
        return int(self.seat_dofs.shape[0])

    @property
    def dof_labels(self) -> tuple[str, ...]:
        """Label ``"<dof>[<node>]"`` of each free DOF."""
        return self._labels

    def material_damping(self) -> np.ndarray:
        """Rayleigh damping C = a M + b K of shaft and pinion, N s/m."""
        return rayleigh_matrix(self.mass, self.stiffness, *self.rayleigh)

    def damping(self, speed: float) -> np.ndarray:
        """Velocity matrix C + Omega G at spin speed ``speed`` (rad/s), N s/m."""
        return self.material_damping() + speed * self.gyroscopic

    def total_mass(self) -> float:
        """Mass of shaft and pinion from the model's definition, kg."""
        return self.mesh.shaft_mass() + self.disk.mass

    def expand(self, q: np.ndarray) -> np.ndarray:
        """Free-DOF vector(s) (..., n) -> full nodal array (..., n_nodes, 5)."""
        q = np.asarray(q)
        full = np.zeros(q.shape[:-1] + (N_NODE_DOF * self.mesh.n_nodes,), dtype=q.dtype)
        full[..., self.free_dofs] = q
        return full.reshape(q.shape[:-1] + (self.mesh.n_nodes, N_NODE_DOF))

    def nodal_mass_diagonal(self) -> np.ndarray:
        """Diagonal of the mass matrix as a nodal array (n_nodes, 5) (weights for mode
        classification), kg / kg m2."""
        return self.expand(np.diag(self.mass))

    def bearing_stiffness_matrix(self, tangents: np.ndarray) -> np.ndarray:
        """Global (n, n) matrix of bearing 2x2 blocks placed at the seat DOFs.

        Parameters
        ----------
        tangents : ndarray (n_bearings, 2, 2)
            K_b (N/m) or C_b (N s/m) per bearing.
        """
        t = np.asarray(tangents, dtype=float)
        if t.shape != (self.n_bearings, 2, 2):
            raise ValueError(f"tangents shape = {t.shape}: expected ({self.n_bearings}, 2, 2)")
        out = np.zeros((self.n_dof, self.n_dof))
        for i in range(self.n_bearings):
            out[np.ix_(self.seat_dofs[i], self.seat_dofs[i])] += t[i]
        return out

    def pinion_load(self, force_y: float, force_z: float, torque_x: float) -> np.ndarray:
        """Load vector of forces (N) and torque (N m) at the pinion node, N."""
        f = np.zeros(self.n_dof)
        f[self.pinion_dofs] = (force_y, force_z, torque_x)
        return f
