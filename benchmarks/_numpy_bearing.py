"""Plain NumPy implementation of the bearing model (baseline of bench_bearing.py).

The same equations as ``tribo_bearing_node.bearing.evaluate_bearing`` (docs/design/
kinematics.md to tangents.md), written independently from the validated parameters and vectorised
over rollers and slices: every roller's film-load Newton iteration runs at once
on (Z,) arrays. Only the power-fit law and the maintain-contact rule of the
preset are implemented in the fair variant (the benchmark's configurations).

Two algorithms, chosen by ``start``:

* ``"crude"`` (the historical baseline): the slice sums on (Z, n_slices) arrays for
  every profile (no uniform-crown closed form), Newton from a scale estimate of the
  film: more iterations per roller than the kernel (about 4 against 1), so a ratio
  against it mixes algorithm and implementation;
* ``"kernel"`` (the fair baseline): the kernel's algorithm in NumPy -- the same start
  (the universal flat power-fit solution x - x^-m = sigma, the kernel's quintic
  Hermite table evaluated here in NumPy, the crown by its mean drop), the same
  closed form Q = k (delta - c0)^1.11 of a uniform crown (no slice sum), Halley's
  correction on the sliced path, the same stopping rule; it takes the kernel's
  iteration counts, so the ratio against it measures the implementation only.
"""
from __future__ import annotations

import math

import numpy as np
from tribo_bearing_node import film_iteration as _fl

PF = 1.11
MW = 0.10
#: m = 0.1 * 1.11 of the universal start equation x - x^-m = sigma.
GM = MW * PF


def universal_log_x(sigma: np.ndarray) -> np.ndarray:
    """ln x of x - x^-m = sigma for an array of sigma: the kernel's start
    (``film_iteration.universal_log_x``: its table, quintic Hermite, asymptotic forms)."""
    tab, lo, hi, hstep = _fl.UNIVERSAL_TABLE, _fl.SIG_LO, _fl.SIG_HI, _fl.SIG_STEP
    sig = np.asarray(sigma, dtype=float)
    u = (np.clip(sig, lo, hi) - lo) / hstep
    i = np.minimum(u.astype(int), tab.shape[0] - 2)
    t = u - i
    t2, t3 = t * t, t * t * t
    t4, t5 = t3 * t, t3 * t2
    out = ((1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5) * tab[i, 0]
           + (t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5) * hstep * tab[i, 1]
           + 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5) * hstep ** 2 * tab[i, 2]
           + 0.5 * (t3 - 2.0 * t4 + t5) * hstep ** 2 * tab[i + 1, 2]
           + (-4.0 * t3 + 7.0 * t4 - 3.0 * t5) * hstep * tab[i + 1, 1]
           + (10.0 * t3 - 15.0 * t4 + 6.0 * t5) * tab[i + 1, 0])
    below, above = sig < lo, sig >= hi
    if below.any():
        sb = sig[below]
        lx = -np.log(-sb) / GM
        out[below] = -np.log(-sb + np.exp(lx)) / GM
    if above.any():
        sa = sig[above]
        x = sa + (sa + (1.0 + sa) ** -GM) ** -GM
        x = sa + x ** -GM
        x = sa + x ** -GM
        out[above] = np.log(x)
    return out


class NumpyBearing:
    """One bearing model in NumPy; ``evaluate`` returns the kernel's 14 outputs."""

    def __init__(self, params, model: str, crown: np.ndarray, start: str = "crude"):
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
        if start not in ("crude", "kernel"):
            raise ValueError(f"start = {start!r}: expected 'crude' or 'kernel'")
        if start == "kernel" and self.separate:
            raise ValueError("the fair ('kernel') baseline implements maintain_contact only")
        self.start = start
        self.c_mean = float(self.crown.mean())
        self.c0 = float(self.crown[0, 0])
        self.uniform = bool(np.all(self.crown == self.c0))
        self.ln_kflat = math.log(self.coef * self.la)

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
        if self.start == "kernel" and a_coef > 0.0:
            return self._solve_kernel(s, a_coef)
        return self._solve_crude(s, a_coef)

    def _solve_kernel(self, s, a_coef):
        """The kernel's film-load algorithm (film_load.solve_film_load) on (Z,) arrays:
        universal start, Newton (Halley on the sliced path) in v = ln(delta - b)."""
        n = s.shape[0]
        ln_a = math.log(a_coef)
        ln_scale = (ln_a - MW * self.ln_kflat) / (1.0 + GM)
        b = np.maximum(s, self.c_min)
        lx = universal_log_x((s - self.c_mean) * math.exp(-ln_scale))
        ln_gap = ln_scale + lx
        if self.c_mean > self.c_min:
            v_gap = np.log(self.c_mean - self.c_min + np.exp(ln_gap))
        else:
            v_gap = ln_gap
        v = np.where(s >= self.c_min, ln_scale - GM * lx, v_gap)
        on_b = b == s
        its = np.zeros(n, dtype=int)
        conv = np.zeros(n, dtype=bool)
        fast = self.uniform

        def residual(v):
            e = np.exp(v)
            g = (b - s) + e
            lg = np.where(on_b, v, np.log(g))
            if fast:
                d = (b - self.c0) + e
                lnq = self.ln_kflat + PF * np.log(d)
                r = lg + MW * lnq - ln_a
                dr = e * (d + GM * g) / (g * d)
                return r, dr, np.zeros(n), e, d, lnq, None
            q, k, dk = self._load(b + e)
            kq = k / q
            r = lg + MW * np.log(q) - ln_a
            dr = e / g + MW * kq * e
            d2r = e * (b - s) / (g * g) + MW * e * ((dk * e + k) / q - kq * kq * e)
            return r, dr, d2r, e, None, None, (q, k, dk)

        r, dr, d2r, e, d, lnq, qkd = residual(v)
        conv |= r == 0.0
        for _ in range(self.max_iter):
            if conv.all():
                break
            step = -r / dr
            corr = 1.0 + 0.5 * step * d2r / dr
            step = np.where((corr > 0.5) & (corr < 2.0), step / corr, step)
            step = np.clip(step, -20.0, 20.0)
            step = np.where(conv, 0.0, step)
            v_new = v + step
            conv |= (v_new == v) & (step != 0.0)
            its += ~conv
            step = np.where(conv, 0.0, step)
            v = v + step
            r, dr, d2r, e, d, lnq, qkd = residual(v)
            conv |= (np.abs(step) <= self.tol) | (np.abs(step) <= 4.0e-16 * np.abs(v))
        delta = b + e
        if fast:
            q = np.exp(lnq)
            k = PF * q / d
            dk = (PF - 1.0) * k / d
        else:
            q, k, dk = qkd
        h = (b - s) + e
        h1 = -MW * h / q
        h2 = MW * (MW + 1.0) * h / q ** 2
        return q, delta, h, k, dk, h1, h2, its, conv

    def _solve_crude(self, s, a_coef):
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
