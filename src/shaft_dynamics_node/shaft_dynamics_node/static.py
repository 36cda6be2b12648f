"""Static equilibrium of the shaft on its nonlinear bearings.

Solves R(q) = f + P F_b(P^T q, 0) - K q = 0 (the bearing force at zero seat
velocity, at a fixed shaft angle and the running speed) by Newton's method with the
bearing tangents: J = K + P K_b P^T. The structure is statically free laterally
(the bearings alone hold it), so where a bearing has (almost) no tangent stiffness
-- a dry bearing at zero deflection, a clearance -- the Jacobian is regularised by
a floor stiffness on that bearing's seat; this only changes the iteration path: R
is evaluated exactly and the test is on R. A backtracking line search on max |R|
keeps the iteration safe through contact changes.

Used for the initial state of the co-simulation and for the operating point of the
modal analysis / Campbell diagram (the bearing tangents at static equilibrium). Its
load is the weight and the mean excitation over one shaft revolution
(:func:`mean_excitation`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from tribo_common.bearing_exchange import (BearingForceProvider, BearingForcesSample,
                                           BearingKinematicsSample)

from .structural_system import StructuralSystem

#: Regularising stiffness for a bearing whose tangent is below it, N/m.
FLOOR_STIFFNESS = 1.0e7

#: Samples per shaft revolution for the mean excitation.
MEAN_SAMPLES = 720


def mean_excitation(excitation, speed: float, samples: int = MEAN_SAMPLES) -> np.ndarray:
    """Mean [force_y, force_z, torque_x] over one shaft revolution (N, N, N m).

    Uniform samples over a period average every harmonic of order < ``samples``
    exactly (the mesh and ripple orders are integers per revolution). Uses
    ``excitation.evaluate(t)`` when available, else ``sample(0, t)`` per time.
    """
    period = 2.0 * math.pi / speed
    t = np.arange(samples) * (period / samples)
    if hasattr(excitation, "evaluate"):
        s = excitation.evaluate(t)
        return np.array([np.mean(s.force_y), np.mean(s.force_z), np.mean(s.torque_x)])
    vals = np.array([[e.force_y, e.force_z, e.torque_x]
                     for e in (excitation.sample(0, float(ti)) for ti in t)])
    return vals.mean(axis=0)


@dataclass(frozen=True)
class StaticSolution:
    """Static equilibrium.

    Attributes
    ----------
    q : ndarray (n,)
        Displacements, m / rad.
    forces : BearingForcesSample
        Bearing answer at the solution (force, tangents, film, contact).
    iterations : int
        Newton iterations.
    residual : float
        max |R| at the solution, N.
    evaluations : int
        Bearing evaluations of the solve (the provider's ``compute`` calls; in a ROS run,
        requests to the bearing service).
    """

    q: np.ndarray
    forces: BearingForcesSample
    iterations: int
    residual: float
    evaluations: int = 0

    def seat_displacement(self, seat_dofs: np.ndarray) -> np.ndarray:
        """[n_b, (y, z)] displacement at the seats, m."""
        return self.q[np.asarray(seat_dofs)]


def static_equilibrium(system: StructuralSystem, load: np.ndarray,
                       bearings: BearingForceProvider, speed: float, angle: float = 0.0,
                       q_guess: np.ndarray | None = None, tolerance: float = 1e-10,
                       max_iterations: int = 100, make_kinematics=None) -> StaticSolution:
    """Newton solve of the static equilibrium (see the module notes).

    Parameters
    ----------
    system : StructuralSystem
        Uses ``stiffness`` and ``seat_dofs``.
    load : ndarray (n,)
        Static load f (weight + mean excitation), N.
    bearings : BearingForceProvider
    speed : float
        Shaft speed for the bearing model, rad/s.
    angle : float
        Shaft angle, rad (sets the roller positions).
    q_guess : ndarray, optional
        Start (default: the linear solution with 1e8 N/m bearings).
    tolerance : float
        Converged when max |R| <= tolerance * max(max |f|, 1 N).
    max_iterations : int
    make_kinematics : callable (q_seat_flat, v_seat_flat) -> BearingKinematicsSample, optional
        Default builds a step-0 sample at ``speed`` and ``angle``.

    Returns
    -------
    StaticSolution

    Raises
    ------
    RuntimeError
        If Newton does not converge.
    """
    K = np.asarray(system.stiffness, dtype=float)
    seat = np.asarray(system.seat_dofs)
    flat = seat.ravel()
    nb = seat.shape[0]
    n = K.shape[0]
    f = np.asarray(load, dtype=float)
    if f.shape != (n,):
        raise ValueError(f"load shape = {f.shape}: expected ({n},)")

    def kin(qs):
        if make_kinematics is not None:
            return make_kinematics(qs, np.zeros_like(qs))
        return BearingKinematicsSample(step=0, time=0.0, y=qs[0::2].copy(), z=qs[1::2].copy(),
                                       ydot=np.zeros(nb), zdot=np.zeros(nb),
                                       shaft_speed=np.full(nb, float(speed)),
                                       shaft_angle=np.full(nb, float(angle)))

    calls = [0]

    def residual(qv):
        calls[0] += 1
        ans = bearings.compute(kin(qv[flat]))
        r = f - K @ qv
        r[flat] += np.asarray(ans.force, dtype=float).ravel()
        return r, ans

    if q_guess is None:
        J0 = K.copy()
        for i in range(nb):
            J0[seat[i], seat[i]] += 1.0e8
        q = sla.solve(J0, f)
    else:
        q = np.array(q_guess, dtype=float)
    scale = max(np.abs(f).max(), 1.0)
    r, ans = residual(q)
    norm = np.abs(r).max()
    for it in range(1, max_iterations + 1):
        if norm <= tolerance * scale:
            return StaticSolution(q, ans, it - 1, float(norm), calls[0])
        J = K.copy()
        Kb = np.asarray(ans.stiffness, dtype=float)
        for i in range(nb):
            blk = Kb[i].copy()
            tr = 0.5 * (blk[0, 0] + blk[1, 1])
            if not tr >= FLOOR_STIFFNESS:
                blk = blk + (FLOOR_STIFFNESS - max(tr, 0.0)) * np.eye(2)
            J[np.ix_(seat[i], seat[i])] += blk
        dq = sla.solve(J, r)
        step = 1.0
        for _ in range(30):
            q_new = q + step * dq
            r_new, ans_new = residual(q_new)
            n_new = np.abs(r_new).max()
            if n_new < norm or n_new <= tolerance * scale:
                break
            step *= 0.5
        q, r, ans, norm = q_new, r_new, ans_new, n_new
    if norm <= tolerance * scale:
        return StaticSolution(q, ans, max_iterations, float(norm), calls[0])
    raise RuntimeError(f"static equilibrium: no convergence in {max_iterations} iterations "
                       f"(max residual {norm:.3g} N, tolerance {tolerance * scale:.3g} N)")
