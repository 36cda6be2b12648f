"""Plain NumPy implementation of the bearing model (baseline of bench_bearing.py).

The same equations as ``tribo_bearing_node.bearing.evaluate_bearing`` (DESIGN.md
2.1-2.7), written independently from the validated parameters and vectorised
over rollers and slices: every roller's film-load Newton iteration runs at once
on (Z,) arrays, the slice sums on (Z, n_slices) arrays, all slices evaluated (no
uniform/symmetric shortcut), no start table (a cruder start, more iterations).
Only the power-fit law is implemented (the benchmark's configurations).
"""
from __future__ import annotations

import math

import numpy as np

PF = 1.11
MW = 0.10


class NumpyBearing:
    """One bearing model in NumPy; ``evaluate`` returns the kernel's 14 outputs."""

    def __init__(self, params, model: str, crown: np.ndarray):
        b, c, s, lub, fs = (params.bearing, params.bearing.contact, params.solids,
                            params.lubricant, params.film_solver)
        if c.load_deflection != "power_fit":
            raise ValueError("the NumPy baseline implements the power fit only")
        self.lubricated = model == "lubricated"
        self.z = b.roller_count
        e_red = s.elastic_modulus / (1.0 - s.poisson_ratio ** 2)
        big_r = 0.5 * (b.pitch_diameter - b.roller_diameter)
        r = 0.5 * b.roller_diameter
        self.rx = big_r * r / (big_r + r)
        self.e_red = e_red
        self.la = c.active_length
        self.ls = c.active_length / c.slices
        self.crown = np.asarray(crown, dtype=float)[None, :]          # (1, n)
        self.c_min = float(self.crown.min())
        self.coef = math.pi * e_red * self.la * (7.358 * self.la) ** -PF
        self.entrain = big_r * (big_r + 2 * r) / (2 * (big_r + r))
        self.eta, self.alpha = lub.dynamic_viscosity, lub.pressure_viscosity
        self.cage = 0.5 * (1.0 - b.roller_diameter / b.pitch_diameter)
        self.theta0 = b.cage_angle_offset
        self.clear = b.radial_clearance
        self.fdamp = b.damping_factor
        self.tol, self.max_iter = fs.tolerance, fs.max_iterations
        self.separate = fs.unloaded_rule == "separate"
        self.qcut = fs.film_cutoff_load
        self.pitch = 2 * np.pi * np.arange(self.z) / self.z

    def _load(self, delta):
        """Q, K, dK of every roller at deformations delta (Z,): slice sums."""
        ds = delta[:, None] - self.crown
        pos = ds > 0.0
        dsp = np.where(pos, ds, 1.0)
        w = np.where(pos, self.coef * dsp ** PF, 0.0)
        w1 = np.where(pos, PF * w / dsp, 0.0)
        w2 = np.where(pos, (PF - 1.0) * w1 / dsp, 0.0)
        return w.sum(1) * self.ls, w1.sum(1) * self.ls, w2.sum(1) * self.ls

    def _film_coefficient(self, speed):
        u = self.entrain * abs(speed)
        if not self.lubricated or u <= 0.0:
            return 0.0
        g = self.alpha * self.e_red
        uu = self.eta * u / (self.e_red * self.rx)
        return self.rx * 3.06 * g ** 0.56 * uu ** 0.69 * (self.e_red * self.rx * self.la) ** MW

    def _solve(self, s, a_coef):
        """Film-load fixed point of every roller: Newton in v = ln(delta - b)."""
        n = s.shape[0]
        its = np.zeros(n, dtype=int)
        conv = np.ones(n, dtype=bool)
        if a_coef <= 0.0:
            q, k, dk = self._load(s)
            return q, s, np.zeros(n), k, dk, np.zeros(n), np.zeros(n), its, conv
        b = np.maximum(s, self.c_min)
        ln_a = math.log(a_coef)
        # start: delta - b = the film of the flat roller at its dry load, or a scale
        kflat = self.coef * self.la
        d0 = (a_coef * kflat ** -MW) ** (1.0 / (1.0 + MW * PF))
        v = np.where(s >= self.c_min, math.log(d0) - MW * PF * np.log1p(np.maximum(s, 0) / d0),
                     math.log(d0) - np.log1p(-np.minimum(s, 0) / d0) / (MW * PF))
        held = np.zeros(n, dtype=bool)
        sep = np.zeros(n, dtype=bool)
        if self.separate:
            h_max = a_coef * self.qcut ** -MW
            d1 = s + h_max
            sep = d1 <= self.c_min
            q1, _, _ = self._load(np.where(sep, self.c_min + 1.0, d1))
            held = ~sep & (q1 <= self.qcut)
            v = np.minimum(v, np.log(np.where(sep | held, 1.0, d1 - b)) - 1e-3)
        active = ~(sep | held)
        conv = ~active
        for _ in range(self.max_iter):
            e = np.exp(v)
            q, k, dk = self._load(b + e)
            g = (b - s) + e
            r = np.log(g) + MW * np.log(q) - ln_a
            dr = e / g + MW * k * e / q
            step = np.clip(-r / dr, -20.0, 20.0)
            step = np.where(active & ~conv, step, 0.0)
            v = v + step
            its += (active & ~conv)
            conv = conv | (np.abs(step) <= self.tol)
            if conv.all():
                break
        e = np.exp(v)
        delta = b + e
        q, k, dk = self._load(delta)
        h = (b - s) + e
        h1 = -MW * h / q
        h2 = MW * (MW + 1.0) * h / q ** 2
        if self.separate:
            h_max = a_coef * self.qcut ** -MW
            d1 = s + h_max
            qh, kh, dkh = self._load(d1)
            delta = np.where(sep | held, d1, delta)
            h = np.where(sep | held, h_max, h)
            q = np.where(held, qh, np.where(sep, 0.0, q))
            k = np.where(held, kh, np.where(sep, 0.0, k))
            dk = np.where(held, dkh, np.where(sep, 0.0, dk))
            h1 = np.where(sep | held, 0.0, h1)
            h2 = np.where(sep | held, 0.0, h2)
        return q, delta, h, k, dk, h1, h2, its, conv

    def evaluate(self, y, z, ydot, zdot, speed, angle):
        th = self.theta0 + angle * self.cage + self.pitch
        ct, st = np.cos(th), np.sin(th)
        a = z * ct + y * st
        adot = zdot * ct + ydot * st
        a_coef = self._film_coefficient(speed)
        q, delta, h, k, dk, h1, h2, its, conv = self._solve(0.5 * a - self.clear, a_coef)
        den = 1.0 - k * h1
        ka = 0.5 * k / den
        dd = 0.5 / den
        q2 = (dk * dd ** 2 + k * h2 * ka ** 2) / den
        fd = self.fdamp * ka * adot
        force = q + fd
        on = force > 0.0
        force = np.where(on, force, 0.0)
        dpa = np.where(on, ka + self.fdamp * q2 * adot, 0.0)
        dpad = np.where(on, self.fdamp * ka, 0.0)
        out = np.empty(14)
        out[0] = -np.sum(force * st)
        out[1] = -np.sum(force * ct)
        out[2] = np.sum(dpa * st * st)
        out[3] = out[4] = np.sum(dpa * st * ct)
        out[5] = np.sum(dpa * ct * ct)
        out[6] = np.sum(dpad * st * st)
        out[7] = out[8] = np.sum(dpad * st * ct)
        out[9] = np.sum(dpad * ct * ct)
        out[10] = its.max()
        out[11] = float(conv.all())
        out[12] = h.min()
        out[13] = q.max()
        return out
