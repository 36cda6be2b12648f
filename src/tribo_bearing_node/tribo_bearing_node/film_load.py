"""Film-load coupling of one roller (docs/design/contact.md 4.1, docs/design/film_load.md).

The roller load Q and the film thickness h depend on each other:

    delta = s + h(Q),      s = a/2 - C        (dry approach of the contact)
    Q = F(delta)                              (sliced contact, contact.py)
    h(Q) = A Q^-0.1                           (Dowson-Toyoda, film.py)

Since F increases with delta and h decreases with Q, the fixed point is unique
for every s (for s -> -inf it has Q -> 0, the study's "contact maintained
throughout").

Solution method
---------------
Newton (with Halley's correction where the second derivative is available and
the correction is moderate) on the logarithmic residual

    r = ln(delta - s) - ln h(F(delta)) = ln(delta - s) + 0.1 ln F(delta) - ln A

in the variable v = ln(delta - b), b = max(s, c_min) (c_min = smallest crown
drop, so F > 0 on the whole domain). For s >= c_min, v = ln h and a step
Delta v is the relative change of the film between iterations (the source's
criterion); for s < c_min, v = ln(delta - c_min) resolves the vanishing
deformation of a roller outside the load zone without cancellation (slice
deformations are formed as (b - c_s) + e^v). r is strictly increasing in v with
a slope of order one, so Newton is safe; it is nevertheless bracketed
(bisection if a step leaves the bracket, steps limited to 20 in v).

Start: for a flat roller with the power fit the problem reduces to the
universal equation x - x^-m = sigma (m = 0.1 * 1.11, x = delta/delta_0,
sigma = s/delta_0, delta_0^1.111 = A k^-0.1 with Q = k delta^1.11). Its
solution ln x(sigma) is tabulated at import (quintic Hermite, spacing 1/32 on
-8 <= sigma < 32, error < 3e-10; asymptotic forms outside) and gives the start
for every profile and law (a crown enters through its mean drop). For the flat
power-fit roller the start is already within the preset tolerance, so one step
(two evaluations) suffices; crowned rollers or exact Lundberg take two to five.
For a uniform crown with the power fit the residual is evaluated in closed form
(no slice sum).

Convergence: the iteration stops after the step with |Delta v| <= tol (which
bounds the relative change of h_c between iterations, the source's test, and of
the deformation), or when the start satisfies r = 0 to round-off (0 steps
reported). The state returned is evaluated *after* the last step, so with the
quadratic (cubic) convergence it is accurate far beyond tol. If the cap is hit
the last iterate is returned with ``converged = False`` (always finite).

Unloaded-roller rules (``film_solver.unloaded_rule``)
----------------------------------------------------
* RULE_MAINTAIN_CONTACT: the fixed point above at every s (the study). A roller
  opposite the load keeps a load of order (A/|s|)^10: tiny, never zero.
  Guard: if that load would be below ~1e-250 N (film coefficient vanishing, e.g.
  near-zero speed, with a gap) the roller is reported separated (Q = 0).
* RULE_SEPARATE: below Q_cut = ``film_cutoff_load`` the film is held at
  h_max = A Q_cut^-0.1 instead of growing without bound as Q -> 0 (no
  extrapolation of the EHL formula outside the loaded regime; the inlet cannot
  fill a thicker gap). Hence: s + h_max <= c_min -> separated (Q = 0, delta =
  s + h_max, the negative gap); F(s + h_max) <= Q_cut -> a dry contact behind a
  rigid layer h_max; otherwise the fixed point, which then has Q > Q_cut. Force
  and film are continuous at both edges (kinks only).

Dry model / zero speed (A = 0): delta = s, Q = F(s), h = 0.

Film corrections (docs/design/film_corrections.md)
--------------------------------------------------
``lubricant.thermal = murch_wilson`` only rescales A (load independent): the
iteration above is unchanged. ``gupta`` (Hertz-pressure term) and
``lubricant.starvation = chevalier`` make h(Q) = A Q^-0.1 phi(Q) load dependent.
For a uniform-crown power-fit roller in the load zone (the preset's rollers) with the
default starvation exponent 2 (or flooded), the corrected law is rational in
z = Q^0.1, h = A g/sqrt(z^2 + k_oil g^2) (:func:`rational_film_law`), and the
solve iterates in u = ln z (:func:`_solve_rational_law`): one exp, one log and one
square root per evaluation, Householder's third-order steps from the flooded start
(quartic convergence), so two evaluations per roller where the Halley iteration in
ln h below needs two to three, each dearer (docs/design/film_corrections.md 18.6).
Elsewhere (crowned or Lundberg rollers, rollers outside the load zone, other
starvation exponents) the same bracketed Newton-Halley iteration runs on the
corrected law
(:func:`corrected_film_log_lnq`: ln h, n = d ln h/d ln Q, dn/d ln Q from ln Q; with the
default starvation exponent 2 both corrections share one exp and one log;
:func:`corrected_film_log` is the reference form), in its own loop
(:func:`_solve_corrected`): it starts at the flooded start (its first Halley step carries
the correction, with the film-load feedback; for a uniform-crown power-fit roller whose
flooded film is below the oil layer that step takes the contact state from the universal
solution, :func:`_flooded_start_step`, so only the law is evaluated there), every
evaluation yields the next step, and
a step with |step|^3 <= tol^2 is applied to second order (state, n and dn) instead of by
one more evaluation (Halley's cubic convergence leaves an error O(step^3) <= O(tol^2));
the tangents use n and dn of that last state, h' = n h/Q and
h'' = (dn/d ln Q + n^2 - n) h/Q^2. Typically two evaluations of the law per roller, the
first without a contact evaluation at low speed (three at high speed with Gupta's term
or for a roller near the edge of the load zone), against one or two isothermal. With
starvation h < h_oil at every load, so a roller with s + h_oil <= c_min carries no
load. The isothermal, flooded path is kept separate in the code so that its
arithmetic, and the preset's results, are unchanged bit for bit.

Code: :func:`film_load_solutions` solves every roller of a bearing in one call, one
loop per case (dry, power law, corrected law) with the case's iteration inlined there
once; :func:`solve_film_load` is its one-roller form (docs/design/compilation.md 19.2).

Units: SI (m, N, N/m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from pathlib import Path

import numpy as np
from numba import njit
from tribo_common.numba_cache import invalidate_if_changed

from .contact import PF_EXPONENT, POWER_FIT, PROFILE_UNIFORM, roller_load
from .film import DT_EXP_U, DT_EXP_W
from .kernel_layout import (P_ACTIVE_LENGTH, P_CLEARANCE, P_CROWN_MEAN, P_CROWN_MIN,
                            P_CUTOFF_LOAD, P_ENTRAIN_RATIO, P_FILM_CONST, P_GUPTA_PH, P_LAW,
                            P_LN_2L, P_LN_FIT_L, P_LN_KFLAT, P_MAX_ITER, P_MODEL, P_OIL_LAYER,
                            P_PF_COEF, P_PI_E, P_PROFILE, P_RULE, P_STARV_EXP, P_STARVATION,
                            P_THERMAL, P_THERMAL_LOAD, P_TOL, MODEL_LUBRICATED,
                            RULE_SEPARATE)
from .starvation import STARVATION_CHEVALIER, starved_log_terms
from .thermal import (GUPTA_NUMERATOR_FLOOR, THERMAL_GUPTA, THERMAL_MURCH_WILSON,
                      gupta_denominator,
                      gupta_load_log_terms, gupta_pressure_coefficient, murch_wilson_factor)

#: m = 0.1 * 1.11: exponent of the universal start equation x - x^-m = sigma.
GUESS_M = -DT_EXP_W * PF_EXPONENT
_SIG_LO = -8.0
_SIG_HI = 32.0
_SIG_STEP = 1.0 / 32.0
#: Newton steps are limited to this change of v = ln(delta - b).
MAX_STEP = 20.0
#: 1/m = 1/(0.1 * 1.11): d ln d/d ln Q^0.1 on the power fit, Q^0.1 = k^0.1 d^m.
INV_GUESS_M = 1.0 / GUESS_M
#: Largest step of u = ln Q^0.1 in :func:`_solve_rational_law` (a factor e^20 in Q).
MAX_STEP_U = 2.0
#: Below this roller load a film-held roller is reported separated (underflow guard), N.
TINY_LOAD = 1.0e-250


def _universal_table() -> np.ndarray:
    """ln x(sigma) and its first two derivatives on the grid (rows: nodes).

    Solved by bisection in ln x, polished by Newton; with D = x + m x^-m the
    derivatives are f' = 1/D and f'' = -(1 - m^2 x^(-m-1)) x / D^3.
    """
    m = GUESS_M
    sig = _SIG_LO + _SIG_STEP * np.arange(int(round((_SIG_HI - _SIG_LO) / _SIG_STEP)) + 1)
    lo = np.full_like(sig, -200.0)
    hi = np.log(np.abs(sig) + 2.0)
    for _ in range(120):
        mid = 0.5 * (lo + hi)
        x = np.exp(mid)
        g = x - x ** -m - sig
        lo = np.where(g < 0.0, mid, lo)
        hi = np.where(g >= 0.0, mid, hi)
    f = 0.5 * (lo + hi)
    for _ in range(3):
        x = np.exp(f)
        f = f - (x - x ** -m - sig) / (x + m * x ** -m)
    x = np.exp(f)
    d = x + m * x ** -m
    f1 = 1.0 / d
    f2 = -(1.0 - m * m * x ** (-m - 1.0)) * x / d ** 3
    return np.ascontiguousarray(np.stack([f, f1, f2], axis=1))


_TABLE = _universal_table()


@njit(cache=True, error_model="numpy")
def universal_log_x(sigma: float) -> float:
    """ln x of the solution of x - x^-m = sigma, m = 0.111 (start of the iteration).

    Quintic Hermite interpolation of the tabulated solution (spacing 1/32,
    error below 3e-10 in ln x) on -8 <= sigma < 32, asymptotic fixed-point
    forms outside (error below 1e-9).

    Examples
    --------
    >>> import math
    >>> x = math.exp(universal_log_x(1.0))
    >>> round(x - x ** -0.111, 9)
    1.0
    """
    m = GUESS_M
    if sigma < _SIG_LO:
        # x^-m = x - sigma with x < 1e-8: two fixed-point steps of ln x = -ln(x - sigma)/m
        lx = -math.log(-sigma) / m
        return -math.log(-sigma + math.exp(lx)) / m
    if sigma >= _SIG_HI:
        x = sigma + math.pow(sigma + math.pow(1.0 + sigma, -m), -m)
        x = sigma + math.pow(x, -m)
        x = sigma + math.pow(x, -m)
        return math.log(x)
    u = (sigma - _SIG_LO) * (1.0 / _SIG_STEP)
    i = int(u)
    if i > _TABLE.shape[0] - 2:
        i = _TABLE.shape[0] - 2
    t = u - i
    t2 = t * t
    t3 = t2 * t
    t4 = t3 * t
    t5 = t4 * t
    h = _SIG_STEP
    return ((1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5) * _TABLE[i, 0]
            + (t - 6.0 * t3 + 8.0 * t4 - 3.0 * t5) * h * _TABLE[i, 1]
            + 0.5 * (t2 - 3.0 * t3 + 3.0 * t4 - t5) * h * h * _TABLE[i, 2]
            + 0.5 * (t3 - 2.0 * t4 + t5) * h * h * _TABLE[i + 1, 2]
            + (-4.0 * t3 + 7.0 * t4 - 3.0 * t5) * h * _TABLE[i + 1, 1]
            + (10.0 * t3 - 15.0 * t4 + 6.0 * t5) * _TABLE[i + 1, 0])


@njit(cache=True, error_model="numpy")
def _corrected_law_z(lnq: float, z: float, ln_a: float, cg: float,
                     k_oil: float) -> tuple[float, float, float]:
    """:func:`corrected_film_log_lnq` for the starvation exponent 2, given z = Q^0.1."""
    ln_h = ln_a + DT_EXP_W * lnq
    n = DT_EXP_W
    dn = 0.0
    g = 1.0
    z2 = z * z
    if cg > 0.0:
        w = cg * (z2 * z2 * z)
        g = 1.0 - w
        if g < GUPTA_NUMERATOR_FLOOR:
            g = GUPTA_NUMERATOR_FLOOR
        else:
            inv_g = 1.0 / g
            wg = w * inv_g
            n -= 0.5 * wg
            dn -= 0.25 * wg * inv_g
    # t = (h_ff/h_oil)^2 = k_oil g^2/z^2, so 1/(1 + t) = z^2/(z^2 + k_oil g^2) and
    # ln(g/sqrt(1 + t)) = ln(g^2/(1 + t))/2: one division, no square root
    g2 = g * g
    kg2 = k_oil * g2
    inv_den = 1.0 / (z2 + kg2)
    inv1pt = z2 * inv_den                    # 1/(1 + t)
    t_inv1pt = kg2 * inv_den                 # t/(1 + t)
    ln_h += 0.5 * math.log(g2 * inv1pt)
    n_ff = n
    n = n_ff * inv1pt
    dn = dn * inv1pt - 2.0 * t_inv1pt * inv1pt * n_ff * n_ff
    return ln_h, n, dn


@njit(cache=True, error_model="numpy")
def corrected_film_log_lnq(lnq: float, ln_a: float, cg: float, ln_h_oil: float,
                           gamma: float, k_oil: float) -> tuple[float, float, float]:
    """:func:`corrected_film_log` from ln Q alone (the kernel's form, fewest exp/log).

    With the default starvation exponent gamma = 2 both corrections share one exp:
    z = Q^0.1 = e^(0.1 ln Q) gives the Gupta numerator's w = cg sqrt(Q) = cg z^5 and
    the starvation ratio t = (h_ff/h_oil)^2 = k_oil g^2/z^2 (k_oil = (A/h_oil)^2), and
    ln h = ln A - 0.1 ln Q + ln(g^2/(1 + t))/2 takes one log and, with 1/(1 + t) =
    z^2/(z^2 + k_oil g^2), one division and no square root. Otherwise: Gupta
    numerator w = cg e^(ln Q/2), ln g = ln(1 - w) (one exp, one log; below
    ``GUPTA_NUMERATOR_FLOOR`` held); starvation: starvation.starved_log_terms (one
    exp, one log1p). Same values as corrected_film_log to round-off (ln g and
    ln(1 + t) are formed as logs of 1 - w and 1 + t: an absolute error of order
    1e-16 in ln h, the round-off of ln h itself; docs/design/film_corrections.md).
    """
    if gamma == 2.0:
        return _corrected_law_z(lnq, math.exp(-DT_EXP_W * lnq), ln_a, cg, k_oil)
    ln_h = ln_a + DT_EXP_W * lnq
    n = DT_EXP_W
    dn = 0.0
    if cg > 0.0:
        w = cg * math.exp(0.5 * lnq)
        g = 1.0 - w
        if g < GUPTA_NUMERATOR_FLOOR:
            ln_h += math.log(GUPTA_NUMERATOR_FLOOR)
        else:
            ln_h += math.log(g)
            wg = w / g
            n -= 0.5 * wg
            dn -= 0.25 * wg / g
    if gamma > 0.0:
        ln_h, n, dn = starved_log_terms(ln_h, n, dn, ln_h_oil, gamma)
    return ln_h, n, dn


@njit(cache=True, error_model="numpy")
def film_coefficient_at(p: np.ndarray, speed: float) -> float:
    """Film coefficient A of h = A Q^-0.1 at shaft speed ``speed`` (rad/s), m N^0.1.

    Zero for the dry model and at zero speed (no film).
    """
    if p[P_MODEL] != MODEL_LUBRICATED:
        return 0.0
    u = p[P_ENTRAIN_RATIO] * abs(speed)
    if u <= 0.0:
        return 0.0
    return p[P_FILM_CONST] * math.pow(u, DT_EXP_U)


@njit(cache=True, error_model="numpy")
def film_context(p: np.ndarray, speed: float):
    """Per-call constants of the film-load solve at one speed (computed once per bearing).

    Returns
    -------
    film_coef : float
        A of h = A Q^-0.1 (the load-independent thermal factors included), m N^0.1
        (0: no film).
    ln_a : float
        ln A.
    ln_scale : float
        ln delta_0 of the start model, delta_0^(1+m) = A k^-0.1 (module doc).
    inv_scale : float
        1/delta_0, 1/m.
    h_max : float
        Film held below the cut-off load by RULE_SEPARATE, h(Q_cut), m (corrected law:
        computed for RULE_SEPARATE only, else 0).
    corrected : float
        1.0 when the film law has a load-dependent correction (Gupta et al.
        numerator or starvation), 0.0 for the pure power law.
    cg : float
        13.2 L^0.42 / sqrt(2 pi E' R_x l_a) of the Gupta numerator 1 - cg sqrt(Q),
        N^-0.5 (0 without).
    ln_h_oil : float
        ln of the inlet oil layer, ln m (starvation), else 0.
    gamma : float
        Starvation exponent, 1 (0: flooded).
    k_oil : float
        (A/h_oil)^2, m^0 N^0.2 (the starvation ratio's load-independent part for
        gamma = 2, :func:`corrected_film_log_lnq`), else 0.
    z_scale : float
        k^0.1 delta_0^m, N^0.1: Q^0.1 = z_scale x^m on the flooded start of a
        uniform-crown power-fit roller (:func:`_flooded_start_step`,
        :func:`_solve_rational_law`); corrected law with gamma = 2 or flooded only,
        else 0.
    """
    a = film_coefficient_at(p, speed)
    if a <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    cg = 0.0
    thermal = p[P_THERMAL]
    if thermal != 0.0:
        u = p[P_ENTRAIN_RATIO] * abs(speed)
        loading = p[P_THERMAL_LOAD] * u * u
        if thermal == THERMAL_MURCH_WILSON:
            a *= murch_wilson_factor(loading)
        elif thermal == THERMAL_GUPTA:
            a /= gupta_denominator(loading, 0.0)          # pure rolling, SRR = 0
            cg = gupta_pressure_coefficient(loading) * p[P_GUPTA_PH]
    ln_h_oil = 0.0
    gamma = 0.0
    if p[P_STARVATION] == STARVATION_CHEVALIER:
        ln_h_oil = math.log(p[P_OIL_LAYER])
        gamma = p[P_STARV_EXP]
    corrected = 1.0 if (cg > 0.0 or gamma > 0.0) else 0.0
    ln_a = math.log(a)
    k_oil = 0.0
    if gamma == 2.0:
        ratio = a / p[P_OIL_LAYER]
        k_oil = ratio * ratio
    ln_scale = (ln_a + DT_EXP_W * p[P_LN_KFLAT]) / (1.0 + GUESS_M)
    z_scale = 0.0
    if corrected == 0.0:
        h_max = a * math.pow(p[P_CUTOFF_LOAD], DT_EXP_W)
    else:
        h_max = 0.0                      # used by RULE_SEPARATE only
        if p[P_RULE] == RULE_SEPARATE:
            lnh, n, dn = corrected_film_log_lnq(math.log(p[P_CUTOFF_LOAD]), ln_a, cg,
                                                ln_h_oil, gamma, k_oil)
            h_max = math.exp(lnh)
        if gamma == 2.0 or gamma == 0.0:
            z_scale = math.exp(-DT_EXP_W * p[P_LN_KFLAT] + GUESS_M * ln_scale)
    return (a, ln_a, ln_scale, math.exp(-ln_scale), h_max, corrected, cg, ln_h_oil, gamma,
            k_oil, z_scale)


@njit(cache=True, error_model="numpy")
def corrected_film_log(lnq: float, q: float, ln_a: float, cg: float, ln_h_oil: float,
                       gamma: float) -> tuple[float, float, float]:
    """Corrected film law in logarithms: ln h(Q), n = d ln h/d ln Q, dn/d ln Q.

    h = A Q^-0.1 g(Q) phi_S: the Dowson-Toyoda power law (A with the
    load-independent thermal factor), the Gupta et al. numerator
    g = 1 - cg sqrt(Q) (thermal.py) when cg > 0, then the starvation factor of
    starvation.py when gamma > 0. n < 0 everywhere (the film decreases with load).
    """
    ln_h = ln_a + DT_EXP_W * lnq
    n = DT_EXP_W
    dn = 0.0
    if cg > 0.0:
        lg, ng, dng = gupta_load_log_terms(q, cg)
        ln_h += lg
        n += ng
        dn += dng
    if gamma > 0.0:
        ln_h, n, dn = starved_log_terms(ln_h, n, dn, ln_h_oil, gamma)
    return ln_h, n, dn


@njit(cache=True, error_model="numpy", inline="always")
def _eval(v, b, s, fast, c0, ln_kflat, crown, profile, law, coef, pi_e, la, ln2l,
          lnfit, ln_a):
    """Residual r(v), dr/dv, d2r/dv2 and the contact state at v = ln(delta - b).

    ``fast``: uniform crown c0 with the power fit, Q = k (delta - c0)^1.11 in closed
    form, so ln Q needs no slice sum and Q itself is formed once at the end
    (returned q, k, dk are then 0; d = delta - c0 and ln Q are returned instead).
    """
    e = math.exp(v)
    g = (b - s) + e                   # the film the geometry leaves, > 0
    lg = v if b == s else math.log(g)
    if fast:
        d = (b - c0) + e
        lnq = ln_kflat + PF_EXPONENT * math.log(d)
        r = lg - DT_EXP_W * lnq - ln_a
        dr = e * (d - DT_EXP_W * PF_EXPONENT * g) / (g * d)
        return r, dr, 0.0, e, d, lnq, 0.0, 0.0, 0.0, g
    q, k, dk = roller_load(b, e, crown, profile, law, coef, pi_e, la, ln2l, lnfit)
    if q <= 0.0:
        return -1.0e300, 1.0, 0.0, e, 0.0, 0.0, q, k, dk, g
    kq = k / q
    r = lg - DT_EXP_W * math.log(q) - ln_a
    dr = e / g - DT_EXP_W * kq * e
    # d/dv of e/g is e (b - s)/g^2; of (k/q) e it is e ((dk e + k)/q - (k/q)^2 e)
    d2r = e * (b - s) / (g * g) - DT_EXP_W * e * ((dk * e + k) / q - kq * kq * e)
    return r, dr, d2r, e, 0.0, 0.0, q, k, dk, g


@njit(cache=True, error_model="numpy", inline="always")
def _eval_corrected(v, b, s, fast, c0, ln_kflat, crown, profile, law, coef, pi_e, la,
                    ln2l, lnfit, ln_a, cg, ln_h_oil, gamma, k_oil):
    """:func:`_eval` for the corrected film law (:func:`corrected_film_log_lnq`).

    r = ln(delta - s) - ln h(Q); dr/dv = e/g - n (K_c/Q) e; d2r/dv2 adds the
    derivative of n along Q (dn/d ln Q (K_c e/Q)^2). Also returns n and dn/d ln Q at
    the state (the tangents need them, so no further evaluation of the law).
    """
    e = math.exp(v)
    g = (b - s) + e
    lg = v if b == s else math.log(g)
    if fast:
        d = (b - c0) + e
        # b = c0 (a roller outside the load zone, b = c_min): d = e, ln d = v
        lnq = ln_kflat + PF_EXPONENT * (v if b == c0 else math.log(d))
        lnh, n, dn = corrected_film_log_lnq(lnq, ln_a, cg, ln_h_oil, gamma, k_oil)
        r = lg - lnh
        ed = e / d
        # Halley needs d2r: d(e/g)/dv = e(b-s)/g^2, d(e/d)/dv = e(b-c0)/d^2 = ed (1 - ed),
        # dn/dv = dn/d ln Q * 1.11 e/d; for b = s, g = e (e/g = 1, no curvature)
        eg = 1.0
        curv = 0.0
        if b != s:
            inv_g = 1.0 / g
            eg = e * inv_g
            curv = eg * (b - s) * inv_g
        dr = eg - n * PF_EXPONENT * ed
        d2r = curv - PF_EXPONENT * ed * (dn * PF_EXPONENT * ed + n * (1.0 - ed))
        return r, dr, d2r, e, d, lnq, 0.0, 0.0, 0.0, g, n, dn
    q, k, dk = roller_load(b, e, crown, profile, law, coef, pi_e, la, ln2l, lnfit)
    if q <= 0.0:
        # ln Q "-inf" (finite, so that the secant of dn in _solve_corrected stays 0)
        return -1.0e300, 1.0, 0.0, e, 0.0, -1.0e300, q, k, dk, g, DT_EXP_W, 0.0
    kq = k / q
    lnq = math.log(q)
    lnh, n, dn = corrected_film_log_lnq(lnq, ln_a, cg, ln_h_oil, gamma, k_oil)
    r = lg - lnh
    dr = e / g - n * kq * e
    kqe = kq * e
    d2r = (e * (b - s) / (g * g) - n * e * ((dk * e + k) / q - kq * kq * e)
           - dn * kqe * kqe)
    return r, dr, d2r, e, 0.0, lnq, q, k, dk, g, n, dn


@njit(cache=True, error_model="numpy")
def _limited(step, limit):
    """``step`` limited to +-``limit`` (the iteration's largest move: MAX_STEP in ln h or
    ln d, MAX_STEP_U in ln Q^0.1)."""
    if step > limit:
        return limit
    if step < -limit:
        return -limit
    return step


@njit(cache=True, error_model="numpy")
def _halley_step(r, dr, d2r):
    """Newton step -r/r' with Halley's correction where it is moderate, limited to MAX_STEP."""
    step = -r / dr
    corr = 1.0 + 0.5 * step * d2r / dr
    if corr > 0.5 and corr < 2.0:
        step /= corr
    return _limited(step, MAX_STEP)


@njit(cache=True, error_model="numpy")
def _halley_step_one_division(r, dr, d2r):
    """:func:`_halley_step` with a single division: with D = 2 r'^2 - r r'', Halley's
    step -r/(r' (1 - r r''/(2 r'^2))) is -2 r r'/D, used where 1/2 < D/(2 r'^2) < 2."""
    dr2 = dr * dr
    den = 2.0 * dr2 - r * d2r
    if den > dr2 and den < 4.0 * dr2:
        step = -2.0 * r * dr / den
    else:
        step = -r / dr
    return _limited(step, MAX_STEP)


@njit(cache=True, error_model="numpy")
def _flooded_start_step(v, lx, sigma, in_zone, ln_scale, ln_kflat, z_scale, ln_a, cg,
                        ln_h_oil, gamma, k_oil):
    """First Halley step of the corrected iteration from the flooded start, for a
    uniform-crown power-fit roller, with the contact state taken from the universal
    solution instead of evaluated (docs/design/film_corrections.md 18.5).

    At the start v the roller is at the isothermal, flooded fixed point x - x^-m = sigma
    (x = d/delta_0, d = delta - c0, ``lx`` = ln x from :func:`universal_log_x`), so
    ln h = ln delta_0 - m ln x, ln d = ln delta_0 + ln x and ln Q = ln k + 1.11 ln d
    are known without a contact evaluation, and h/d = x^-m/x = (x - sigma)/x. Only the
    corrected law is evaluated there (its n and dn give the Halley step the film-load
    feedback). ``in_zone``: s >= c_min (v = ln h; else v = ln d, the roller outside the
    load zone). ``z_scale``: Q^0.1/x^m (:func:`film_context`), so that the law's
    z = Q^0.1 = z_scale/x^-m needs no exp for the starvation exponent 2. Returns
    v + step; the caller's loop evaluates there.
    """
    x = math.exp(lx)
    if sigma < _SIG_HI:
        xm = x - sigma                   # x^-m (the universal equation), no cancellation
    else:
        xm = math.exp(-GUESS_M * lx)     # sigma >> 1: x - sigma would cancel
    rho = xm / x                         # h/d at the start
    lnq = ln_kflat + PF_EXPONENT * (ln_scale + lx)
    if gamma == 2.0:
        lnh, n, dn = _corrected_law_z(lnq, z_scale / xm, ln_a, cg, k_oil)
    else:
        lnh, n, dn = corrected_film_log_lnq(lnq, ln_a, cg, ln_h_oil, gamma, k_oil)
    r = (ln_scale - GUESS_M * lx) - lnh
    if in_zone:
        # v = ln h: e/g = 1 (no curvature), e/d = h/d
        ed = rho
        dr = 1.0 - n * PF_EXPONENT * ed
        d2r = -PF_EXPONENT * ed * (dn * PF_EXPONENT * ed + n * (1.0 - ed))
    else:
        # v = ln d: e/d = 1, e/g = d/h, d(e/g)/dv = e/g (1 - e/g)
        eg = 1.0 / rho
        dr = eg - n * PF_EXPONENT
        d2r = eg * (1.0 - eg) - PF_EXPONENT * PF_EXPONENT * dn
    return v + _halley_step_one_division(r, dr, d2r)


@njit(cache=True, error_model="numpy", inline="always")
def _solve_corrected(v, v_lo, v_hi, b, s, fast, c0, ln_kflat, crown, profile, law, coef,
                     pi_e, la, ln2l, lnfit, ln_a, cg, ln_h_oil, gamma, k_oil, tol,
                     max_iter):
    """Bracketed Newton-Halley iteration of the corrected law from v (module doc).

    Every evaluation gives the next step. Halley's iteration converges cubically, so
    once a step satisfies |step|^3 <= tol^2 the root lies within O(step^3) <= O(tol^2)
    of v + step: the step is then applied to second order in the state (e, the load,
    n; dn by the secant of the last two evaluations) instead of by one more
    evaluation, which leaves an error O(step^3) <= O(tol^2), the accuracy the first
    order application of a step below tol had (docs/design/film_corrections.md).
    Returns the state (e, g, d, ln Q, Q, K_c, dK_c, n, dn), steps and convergence.
    """
    it = 0
    conv = False
    tol2 = tol * tol
    lnq_prev = 0.0
    dn_prev = 0.0
    # one evaluation per pass (one inlined copy of _eval_corrected); the secant of dn
    # starts from the first evaluation
    while True:
        r, dr, d2r, e, d, lnq, q, k, dk, g, n, dn = _eval_corrected(
            v, b, s, fast, c0, ln_kflat, crown, profile, law, coef, pi_e, la, ln2l, lnfit,
            ln_a, cg, ln_h_oil, gamma, k_oil)
        if it == 0:
            lnq_prev = lnq
            dn_prev = dn
        if it >= max_iter:
            break
        if r < 0.0:
            v_lo = max(v_lo, v)
        elif r > 0.0:
            v_hi = min(v_hi, v)
        else:
            conv = True
            break
        step = _halley_step_one_division(r, dr, d2r)
        a_step = abs(step)
        if a_step * a_step * a_step <= tol2 or a_step <= 4.0e-16 * abs(v):
            # dn/d ln Q changes by its derivative: the secant of the last two states
            den = lnq - lnq_prev
            ddn = (dn - dn_prev) / den if den != 0.0 else 0.0
            de = e * step * (1.0 + 0.5 * step)       # e^step - 1 to second order
            e += de
            g += de
            if fast:
                u = de / d
                dlnq = PF_EXPONENT * u * (1.0 - 0.5 * u)
                lnq += dlnq
                d += de
            else:
                u = k * de / q
                du = 0.5 * dk * de * de / q
                dlnq = u + du - 0.5 * u * u
                q += k * de + 0.5 * dk * de * de
                k += dk * de
            n += dlnq * (dn + 0.5 * ddn * dlnq)
            dn += ddn * dlnq
            it += 1
            conv = True
            break
        v_new = v + step
        if (v_new <= v_lo or v_new >= v_hi) and v_lo > -math.inf and v_hi < math.inf:
            v_new = 0.5 * (v_lo + v_hi)
        v = v_new
        it += 1
        lnq_prev = lnq
        dn_prev = dn
    return e, g, d, lnq, q, k, dk, n, dn, it, conv


@njit(cache=True, error_model="numpy")
def rational_film_law(z: float, film_coef: float, cg: float,
                      k_oil: float) -> tuple[float, float, float, float]:
    """Corrected film law in z = Q^0.1 (starvation exponent 2, or flooded) and the first
    three derivatives of ln h with respect to u = ln z
    (docs/design/film_corrections.md 18.6).

    With z = Q^0.1 the law of :func:`corrected_film_log_lnq` is rational up to one
    square root:

        h = A g / sqrt(E),   g = 1 - cg z^5,   E = z^2 + k_oil g^2

    (A: film coefficient with the load-independent thermal factor; g: the Gupta
    numerator, held at ``GUPTA_NUMERATOR_FLOOR`` below it, 1 without; k_oil =
    (A/h_oil)^2, 0 flooded). With w = cg z^5 (dw/du = 5 w) and primes for d/du:
    (ln g)' = -5 w/g, (ln g)'' = -25 w/g^2, (ln g)''' = -125 w (1 + w)/g^3;
    E'/E = (2 z^2 - 10 k_oil g w)/E, E''/E = (4 z^2 - 50 k_oil w (g - w))/E,
    E'''/E = (8 z^2 - 250 k_oil w (g - 3 w))/E; ln h = ln A + ln g - (ln E)/2.

    Parameters
    ----------
    z : float
        Q^0.1, N^0.1.
    film_coef, cg, k_oil : float
        A (m N^0.1), the Gupta coefficient (N^-0.5) and (A/h_oil)^2 (N^0.2) of
        :func:`film_context`.

    Returns
    -------
    h : float
        Film thickness, m.
    a, b, c : float
        d ln h/du, d2 ln h/du2, d3 ln h/du3, 1 (u = ln z; n = d ln h/d ln Q = a/10,
        dn/d ln Q = b/100).

    Examples
    --------
    Isothermal and flooded, h = A/z:

    >>> rational_film_law(2.0, 3.0, 0.0, 0.0)
    (1.5, -1.0, 0.0, 0.0)
    """
    z2 = z * z
    g = 1.0
    w = 0.0
    lg1 = 0.0
    lg2 = 0.0
    lg3 = 0.0
    if cg > 0.0:
        w = cg * (z2 * z2 * z)
        g = 1.0 - w
        if g < GUPTA_NUMERATOR_FLOOR:
            g = GUPTA_NUMERATOR_FLOOR          # held: no load dependence left in g
            w = 0.0
        else:
            inv_g = 1.0 / g
            wg = w * inv_g
            lg1 = -5.0 * wg
            lg2 = -25.0 * wg * inv_g
            lg3 = -125.0 * wg * (1.0 + w) * inv_g * inv_g
    kw = k_oil * w
    e0 = z2 + k_oil * g * g
    inv_e = 1.0 / e0
    e1 = (2.0 * z2 - 10.0 * kw * g) * inv_e
    e2 = (4.0 * z2 - 50.0 * kw * (g - w)) * inv_e
    e3 = (8.0 * z2 - 250.0 * kw * (g - 3.0 * w)) * inv_e
    h = film_coef * g / math.sqrt(e0)
    a = lg1 - 0.5 * e1
    b = lg2 - 0.5 * (e2 - e1 * e1)
    c = lg3 - 0.5 * (e3 - 3.0 * e2 * e1 + 2.0 * e1 * e1 * e1)
    return h, a, b, c


@njit(cache=True, error_model="numpy")
def rational_residual(z: float, lnd: float, sc: float, film_coef: float, cg: float,
                      k_oil: float):
    """Residual of the film-load coupling in u = ln z, z = Q^0.1, and its first three
    derivatives, for a uniform-crown power-fit roller in the load zone
    (:func:`_solve_rational_law`, docs/design/film_corrections.md 18.6).

    R(u) = ln d - ln(sc + h(z)) with ``lnd`` = ln d = (u - 0.1 ln k)/m the contact
    law's d = delta - c0 at the load Q = z^10 and h(z) of :func:`rational_film_law`
    (a, b, c its derivatives); with rho = h/(sc + h):
    R' = 1/m - rho a, R'' = -rho (a^2 (1 - rho) + b),
    R''' = -rho (a (1 - rho)(a^2 (1 - 2 rho) + b) + 2 a b (1 - rho) + c).

    Returns
    -------
    r, r1, r2, r3 : float
        R and its derivatives in u, 1.
    h : float
        Film of the law at z, m.
    a, b : float
        d ln h/du and d2 ln h/du2 of the law at z.
    """
    h, a, b, c = rational_film_law(z, film_coef, cg, k_oil)
    dd = sc + h
    rho = h / dd
    om = 1.0 - rho
    r = lnd - math.log(dd)
    r1 = INV_GUESS_M - rho * a
    r2 = -rho * (a * a * om + b)
    r3 = -rho * (a * om * (a * a * (1.0 - 2.0 * rho) + b) + 2.0 * a * b * om + c)
    return r, r1, r2, r3, h, a, b


@njit(cache=True, error_model="numpy")
def _householder_step(r: float, r1: float, r2: float, r3: float) -> float:
    """Householder's third-order step for r(u) = 0 (quartic convergence),
    -r (6 r'^2 - 3 r r'') / (6 r'^3 - 6 r r' r'' + r^2 r'''); Newton's -r/r' where that
    is not finite or larger than ``MAX_STEP_U``, limited to +-MAX_STEP_U."""
    step = -r * (6.0 * r1 * r1 - 3.0 * r * r2) / (
        6.0 * r1 * r1 * r1 - 6.0 * r * r1 * r2 + r * r * r3)
    if abs(step) <= MAX_STEP_U:            # False for NaN
        return step
    return _limited(-r / r1, MAX_STEP_U)


@njit(cache=True, error_model="numpy")
def _solve_rational_law(s, sc, lx, ln_scale, z_scale, film_coef, cg, k_oil, tol,
                        max_iter):
    """Film-load solve of a uniform-crown power-fit roller in the load zone with the
    rational corrected law (:func:`rational_film_law`: starvation exponent 2 or
    flooded), iterated in u = ln z, z = Q^0.1 (docs/design/film_corrections.md 18.6).

    Residual (:func:`rational_residual`), with d = delta - c0 (``sc`` = s - c0 >= 0)
    and the contact law Q = k d^1.11, i.e. ln d = (u - 0.1 ln k)/m:
    R(u) = ln d(u) - ln(sc + h(z)). R' >= 1/m > 0 (a < 0: the film decreases with
    load), so the root is unique; the iteration is bracketed (bisection in u when a step
    leaves the bracket). Each evaluation costs one exp (z), one log and one square root.
    Start: the flooded start (the universal solution, ln d = ln delta_0 + ln x,
    z = z_scale x^m: one exp, consistent with ln d to round-off). Steps:
    :func:`_householder_step` (quartic convergence: the start, off by the correction
    itself, is within about 1e-5 in u after one step, so two evaluations suffice).
    Stop: the first step with (L du)^2 <= tol, L = max(10, |a|) (du in ln Q or in
    ln h, whichever is larger): the root then lies O(du^4) <= O(tol^2) from u + du,
    and the step is applied with e^du to third order (error du^4/24) and the law
    evaluated at the new z (no exp/log), so h and Q = z^10 satisfy the film law
    exactly and the contact law to O(tol^2). Returns the outputs of
    :func:`solve_film_load` (iterations = Householder steps).
    """
    z0 = z_scale * math.exp(GUESS_M * lx)
    lnd0 = ln_scale + lx
    z = z0
    lnd = lnd0
    t = 0.0                                 # u - u_start
    t_lo = -math.inf
    t_hi = math.inf
    it = 0
    conv = False
    h = 0.0
    a = 0.0
    b = 0.0
    while it < max_iter:
        r, r1, r2, r3, h, a, b = rational_residual(z, lnd, sc, film_coef, cg, k_oil)
        if r < 0.0:
            t_lo = t
        elif r > 0.0:
            t_hi = t
        else:
            conv = True
            break
        du = _householder_step(r, r1, r2, r3)
        it += 1
        lstep = max(10.0, abs(a)) * abs(du)
        if lstep * lstep <= tol:
            conv = True
            z *= 1.0 + du * (1.0 + du * (0.5 + du * (1.0 / 6.0)))
            break
        t += du
        if (t <= t_lo or t >= t_hi) and t_lo > -math.inf and t_hi < math.inf:
            t = 0.5 * (t_lo + t_hi)
        # the state follows from t: z = Q^0.1 and the contact law's ln d
        z = z0 * math.exp(t)
        lnd = lnd0 + INV_GUESS_M * t
    if it > 0:
        # the state at the last z: after the accepted step, or where the cap left it
        h, a, b, c = rational_film_law(z, film_coef, cg, k_oil)
    d = sc + h
    z2 = z * z
    z4 = z2 * z2
    q = z4 * z4 * z2
    if q < TINY_LOAD:
        return 0.0, s + h, h, 0.0, 0.0, 0.0, 0.0, it, conv
    inv_d = 1.0 / d
    k = PF_EXPONENT * q * inv_d
    dk = (PF_EXPONENT - 1.0) * k * inv_d
    n = 0.1 * a
    dn = 0.01 * b
    h_q = h / q
    # h' = n h/Q, h'' = (dn/d ln Q + n^2 - n) h/Q^2 of the corrected law
    return q, s + h, h, k, dk, n * h_q, (dn + n * n - n) * h_q / q, it, conv


@njit(cache=True, error_model="numpy", inline="always")
def _law_constants(p: np.ndarray):
    """The contact law's constants of the kernel parameters, in :func:`.contact.roller_load`'s
    order: (profile, law, power-fit coefficient, pi E', l_a, ln 2 l_a, ln of the fit length)."""
    return (int(p[P_PROFILE]), int(p[P_LAW]), p[P_PF_COEF], p[P_PI_E], p[P_ACTIVE_LENGTH],
            p[P_LN_2L], p[P_LN_FIT_L])


@njit(cache=True, error_model="numpy")
def _separate_rule(s: float, b: float, h_max: float, p: np.ndarray, crown: np.ndarray):
    """The two edges of RULE_SEPARATE (module doc): with the film held at ``h_max`` (m)
    below the cut-off load Q_cut, a roller with s + h_max <= c_min is separated
    (edge 1) and one whose dry contact behind that layer carries at most Q_cut is that
    contact (edge 2); otherwise (edge 0) the fixed point has h < h_max, i.e.
    v < ln(s + h_max - b).

    Returns (edge, Q N, delta m, K_c N/m, dK_c N/m^2, upper bound of v); the state
    applies for edges 1 and 2, the bound for edge 0.
    """
    c_min = p[P_CROWN_MIN]
    d1 = s + h_max
    if d1 <= c_min:
        return 1, 0.0, d1, 0.0, 0.0, 0.0
    profile, law, coef, pi_e, la, ln2l, lnfit = _law_constants(p)
    q1, k1, dk1 = roller_load(s, h_max, crown, profile, law, coef, pi_e, la, ln2l, lnfit)
    if q1 <= p[P_CUTOFF_LOAD]:
        return 2, q1, d1, k1, dk1, 0.0
    return 0, 0.0, 0.0, 0.0, 0.0, math.log(d1 - b)


@njit(cache=True, error_model="numpy", inline="always")
def _isothermal_film_load(s: float, ctx, p: np.ndarray, crown: np.ndarray):
    """:func:`solve_film_load` for the power law h = A Q^-0.1 with A > 0 (no
    load-dependent correction): the bracketed Newton-Halley iteration in
    v = ln(delta - b) (module doc). Same returns as :func:`solve_film_load`."""
    ln_a, ln_scale, inv_scale, h_max = ctx[1], ctx[2], ctx[3], ctx[4]
    profile, law, coef, pi_e, la, ln2l, lnfit = _law_constants(p)
    c_min = p[P_CROWN_MIN]
    v_lo = -math.inf
    v_hi = math.inf
    b = max(s, c_min)
    if p[P_RULE] == RULE_SEPARATE:
        edge, q1, d1, k1, dk1, v_hi = _separate_rule(s, b, h_max, p, crown)
        if edge != 0:
            return q1, d1, h_max, k1, dk1, 0.0, 0.0, 0, True

    # start: the universal flat power-fit solution, crown by its mean drop
    c_mean = p[P_CROWN_MEAN]
    lx = universal_log_x((s - c_mean) * inv_scale)
    tol = p[P_TOL]
    max_iter = int(p[P_MAX_ITER])
    fast = profile == PROFILE_UNIFORM and law == POWER_FIT
    if s >= c_min:
        v = ln_scale - GUESS_M * lx          # ln h = ln(delta0 x^-m), no cancellation
    else:
        ln_gap = ln_scale + lx
        if ln_gap < -575.0:
            # underflow guard (maintain_contact only): the load would be < ~1e-250 N
            return 0.0, c_min, c_min - s, 0.0, 0.0, 0.0, 0.0, 0, True
        if c_mean > c_min:
            v = math.log(c_mean - c_min + math.exp(ln_gap))
        else:
            v = ln_gap
    if v >= v_hi:
        v = v_hi - 1.0e-3
    c0 = crown[0]
    ln_kflat = p[P_LN_KFLAT]
    it = 0
    conv = False
    step = 0.0
    # one evaluation per pass (one inlined copy of _eval): evaluate at v, stop after a
    # step within tol or at the cap, else take the next step
    while True:
        r, dr, d2r, e, d, lnq, q, k, dk, g = _eval(v, b, s, fast, c0, ln_kflat, crown,
                                                   profile, law, coef, pi_e, la, ln2l,
                                                   lnfit, ln_a)
        if it > 0 and (abs(step) <= tol or abs(step) <= 4.0e-16 * abs(v)):
            conv = True
            break
        if it >= max_iter:
            break
        if r < 0.0:
            v_lo = max(v_lo, v)
        elif r > 0.0:
            v_hi = min(v_hi, v)
        else:
            conv = True
            break
        # Halley's correction where it is safe (cubic convergence; Newton otherwise)
        step = _halley_step(r, dr, d2r)
        v_new = v + step
        if v_new == v:
            # the step is below the round-off of v: nothing left to improve
            conv = True
            break
        # r < 0 gives v_lo = v < v_new, r > 0 gives v_new < v = v_hi, so when the
        # step leaves the bracket both ends are finite and bisection is defined
        if (v_new <= v_lo or v_new >= v_hi) and v_lo > -math.inf and v_hi < math.inf:
            v_new = 0.5 * (v_lo + v_hi)
        step = v_new - v
        v = v_new
        it += 1
    delta = b + e
    if fast:
        q = math.exp(lnq)
        inv_d = 1.0 / d
        k = PF_EXPONENT * q * inv_d
        dk = (PF_EXPONENT - 1.0) * k * inv_d
    if q < TINY_LOAD:
        return 0.0, delta, g, 0.0, 0.0, 0.0, 0.0, it, conv
    h = g
    h_q = h / q
    h1 = DT_EXP_W * h_q
    h2 = DT_EXP_W * (DT_EXP_W - 1.0) * h_q / q
    return q, delta, h, k, dk, h1, h2, it, conv


@njit(cache=True, error_model="numpy", inline="always")
def corrected_film_load(s: float, ctx, p: np.ndarray, crown: np.ndarray):
    """:func:`solve_film_load` for a load-dependent film law (Gupta et al.'s numerator,
    Chevalier et al.'s starvation; ``ctx`` has ``corrected`` = 1): the rational law in
    ln Q^0.1 (:func:`_solve_rational_law`) for a uniform-crown power-fit roller in the
    load zone, else the bracketed Newton-Halley iteration of :func:`_solve_corrected`
    (module doc). Same returns as :func:`solve_film_load`.

    Inlined once, into :func:`film_load_solutions` (docs/design/compilation.md 19.2).
    """
    (film_coef, ln_a, ln_scale, inv_scale, h_max, corrected, cg, ln_h_oil, gamma, k_oil,
     z_scale) = ctx
    profile, law, coef, pi_e, la, ln2l, lnfit = _law_constants(p)
    c_min = p[P_CROWN_MIN]
    v_lo = -math.inf
    v_hi = math.inf
    b = max(s, c_min)
    if p[P_RULE] == RULE_SEPARATE:
        edge, q1, d1, k1, dk1, v_hi = _separate_rule(s, b, h_max, p, crown)
        if edge != 0:
            return q1, d1, h_max, k1, dk1, 0.0, 0.0, 0, True
    if gamma > 0.0:
        # starved: h < h_oil at every load, so no contact once s + h_oil <= c_min
        # (the film cannot bridge a gap wider than the supplied layer)
        h_oil = p[P_OIL_LAYER]
        d1 = s + h_oil
        if d1 <= c_min:
            return 0.0, d1, h_oil, 0.0, 0.0, 0.0, 0.0, 0, True
        # in the load zone (b = s) the bound delta - b < h_oil is v < ln h_oil: no log
        v_hi = min(v_hi, ln_h_oil if b == s else math.log(d1 - b))

    # start: the universal flat power-fit solution, crown by its mean drop
    c_mean = p[P_CROWN_MEAN]
    lx = universal_log_x((s - c_mean) * inv_scale)
    tol = p[P_TOL]
    max_iter = int(p[P_MAX_ITER])
    fast = profile == PROFILE_UNIFORM and law == POWER_FIT
    if fast and s >= c_min and max_iter > 0 and (gamma == 2.0 or gamma == 0.0):
        # the rational law in z = Q^0.1, Householder steps in ln z (module doc)
        return _solve_rational_law(s, s - crown[0], lx, ln_scale, z_scale, film_coef, cg,
                                   k_oil, tol, max_iter)
    if s >= c_min:
        v = ln_scale - GUESS_M * lx          # ln h = ln(delta0 x^-m), no cancellation
    else:
        ln_gap = ln_scale + lx
        if ln_gap < -575.0 and gamma == 0.0:
            # underflow guard (maintain_contact only): the load would be < ~1e-250 N
            return 0.0, c_min, c_min - s, 0.0, 0.0, 0.0, 0.0, 0, True
        if c_mean > c_min:
            v = math.log(c_mean - c_min + math.exp(ln_gap))
        else:
            v = ln_gap
    it0 = 0
    if fast and max_iter > 0 and v < v_hi:
        # the first step from the flooded start needs no contact evaluation (a start
        # beyond v_hi, a flooded film thicker than the oil layer, is held below v_hi
        # instead: a starved film is close to the layer)
        v = _flooded_start_step(v, lx, (s - c_mean) * inv_scale, s >= c_min, ln_scale,
                                p[P_LN_KFLAT], z_scale, ln_a, cg, ln_h_oil, gamma, k_oil)
        it0 = 1
    if v >= v_hi:
        v = v_hi - 1.0e-3
    c0 = crown[0]
    ln_kflat = p[P_LN_KFLAT]
    e, g, d, lnq, q, k, dk, n, dn, it, conv = _solve_corrected(
        v, v_lo, v_hi, b, s, fast, c0, ln_kflat, crown, profile, law, coef, pi_e, la,
        ln2l, lnfit, ln_a, cg, ln_h_oil, gamma, k_oil, tol, max_iter - it0)
    it += it0
    delta = b + e
    if fast:
        q = math.exp(lnq)
        inv_d = 1.0 / d
        k = PF_EXPONENT * q * inv_d
        dk = (PF_EXPONENT - 1.0) * k * inv_d
    if q < TINY_LOAD:
        return 0.0, delta, g, 0.0, 0.0, 0.0, 0.0, it, conv
    h_q = g / q
    # h' = n h/Q, h'' = (dn/d ln Q + n^2 - n) h/Q^2 of the corrected law
    return q, delta, g, k, dk, n * h_q, (dn + n * n - n) * h_q / q, it, conv


#: Entries of one roller's film-load solution (a row of :func:`film_load_solutions`):
#: Q, delta, h, K_c, dK_c, h', h'', iterations, converged (1.0/0.0).
N_SOLUTION = 9


@njit(cache=True, error_model="numpy", inline="always")
def _store(sol: np.ndarray, j: int, q: float, delta: float, h: float, k: float, dk: float,
           h1: float, h2: float, it: int, conv: bool) -> None:
    """Row ``j`` of a solution table (``N_SOLUTION`` entries)."""
    sol[j, 0] = q
    sol[j, 1] = delta
    sol[j, 2] = h
    sol[j, 3] = k
    sol[j, 4] = dk
    sol[j, 5] = h1
    sol[j, 6] = h2
    sol[j, 7] = it
    sol[j, 8] = 1.0 if conv else 0.0


@njit(cache=True, error_model="numpy")
def film_load_solutions(s: np.ndarray, ctx, p: np.ndarray, crown: np.ndarray,
                        sol: np.ndarray) -> None:
    """Film-load solutions of the rollers at the dry approaches ``s`` (m; one per roller)
    into ``sol`` (len(s) x ``N_SOLUTION``: Q N, delta m, h m, K_c N/m, dK_c N/m^2,
    h' m/N, h'' m/N^2, iterations, converged 1.0/0.0; :func:`solve_film_load`'s returns).

    One loop per case, chosen once per call: dry (A = 0: Q = F(s)), the power law
    (:func:`_isothermal_film_load`, inlined: the preset's hot path) and the corrected
    law (:func:`corrected_film_load`, called per roller). Each case is compiled once,
    here, for every kernel (docs/design/compilation.md); the rollers are independent,
    so in a loop of their own the processor overlaps consecutive rollers' iterations.
    """
    n = s.shape[0]
    if ctx[0] <= 0.0:
        profile, law, coef, pi_e, la, ln2l, lnfit = _law_constants(p)
        for j in range(n):
            q, k, dk = roller_load(s[j], 0.0, crown, profile, law, coef, pi_e, la, ln2l,
                                   lnfit)
            _store(sol, j, q, s[j], 0.0, k, dk, 0.0, 0.0, 0, True)
    elif ctx[5] != 0.0:
        for j in range(n):
            q, delta, h, k, dk, h1, h2, it, conv = corrected_film_load(s[j], ctx, p, crown)
            _store(sol, j, q, delta, h, k, dk, h1, h2, it, conv)
    else:
        for j in range(n):
            q, delta, h, k, dk, h1, h2, it, conv = _isothermal_film_load(s[j], ctx, p, crown)
            _store(sol, j, q, delta, h, k, dk, h1, h2, it, conv)


@njit(cache=True, error_model="numpy")
def solve_film_load(s: float, ctx, p: np.ndarray, crown: np.ndarray):
    """Solve the film-load coupling of one roller (see module docstring).

    The scalar form of :func:`film_load_solutions` (one roller), for Python and for
    reference kernels; the bearing kernels solve all rollers of a bearing in one call.

    Parameters
    ----------
    s : float
        Dry approach of the contact a/2 - C, m.
    ctx : tuple
        :func:`film_context` at the shaft speed (film coefficient and corrections).
    p : ndarray
        Kernel parameter vector (kernel_layout).
    crown : ndarray
        Crown drop per slice, m.

    Returns
    -------
    q : float
        Contact load Q, N.
    delta : float
        Contact deformation delta = s + h, m (negative: gap of a separated roller).
    h : float
        Film thickness, m.
    k : float
        K_c = dQ/d(delta), N/m.
    dk : float
        d2Q/d(delta)2, N/m^2.
    h1 : float
        dh/dQ of the film law in force, m/N (0 without film or when held).
    h2 : float
        d2h/dQ2, m/N^2.
    iterations : int
        Newton (Halley) steps taken.
    converged : bool
    """
    sol = np.empty((1, N_SOLUTION))
    film_load_solutions(np.full(1, s), ctx, p, crown, sol)
    return (sol[0, 0], sol[0, 1], sol[0, 2], sol[0, 3], sol[0, 4], sol[0, 5], sol[0, 6],
            int(sol[0, 7]), sol[0, 8] == 1.0)


# ---------------------------------------------------------------- Python level
@dataclass(frozen=True)
class RollerSolution:
    """Converged state of one roller contact (SI units).

    Attributes
    ----------
    load : float
        Q, N.
    deformation : float
        delta, m.
    film_thickness : float
        h_c, m.
    contact_stiffness : float
        K_c = dQ/d(delta), N/m.
    film_stiffness : float
        K_EHL = -dQ/dh_c of the film law at Q (= 10 Q/h_DT(Q) isothermal and
        flooded; -1/h'(Q) with a load-dependent correction), N/m; 0 without film
        or for Q = 0.
    approach_stiffness : float
        dQ/da including the film feedback, (K_c/2)/(1 - K_c dh/dQ), N/m.
    iterations : int
    converged : bool
    """

    load: float
    deformation: float
    film_thickness: float
    contact_stiffness: float
    film_stiffness: float
    approach_stiffness: float
    iterations: int
    converged: bool


def solve_roller(kernel_params: np.ndarray, kernel_crown: np.ndarray, approach: float,
                 speed: float) -> RollerSolution:
    """Film-load solution of one roller at race approach ``approach`` (m) and shaft
    speed ``speed`` (rad/s), for the model described by the kernel vectors
    (``BearingModel.kernel_params``, ``kernel_crown``)."""
    ctx = film_context(kernel_params, float(speed))
    s = 0.5 * approach - kernel_params[P_CLEARANCE]
    q, d, h, k, dk, h1, h2, it, conv = solve_film_load(float(s), ctx, kernel_params, kernel_crown)
    k_ehl = _film_stiffness_py(float(q), float(h), ctx)
    ka = 0.5 * k / (1.0 - k * h1)
    return RollerSolution(float(q), float(d), float(h), float(k), float(k_ehl),
                          float(ka), int(it), bool(conv))


@njit(cache=True, error_model="numpy", inline="always")
def film_stiffness(q: float, h: float, ctx) -> float:
    """K_EHL = -dQ/dh_c of the film law at load Q (film h there), N/m; 0 without film or load.

    Power law: 10 Q/(A Q^-0.1) (the study's K_EHL; A includes a Murch-Wilson
    factor); load-dependent corrections: -Q/(n h) with n = d ln h/d ln Q of
    :func:`corrected_film_log` (the corrections' load dependence included).
    """
    film_coef = ctx[0]
    if q <= 0.0 or film_coef <= 0.0:
        return 0.0
    if ctx[5] != 0.0:
        lnh, n, dn = corrected_film_log_lnq(math.log(q), ctx[1], ctx[6], ctx[7], ctx[8],
                                            ctx[9])
        return -q / (n * h)
    return -q / (DT_EXP_W * film_coef * math.pow(q, DT_EXP_W))


@njit(cache=True, error_model="numpy")
def _film_stiffness_py(q, h, ctx):
    """Python entry to the inlined :func:`film_stiffness`."""
    return film_stiffness(q, h, ctx)


@dataclass(frozen=True)
class FilmBreakdown:
    """The central film of each roller split into its factors, h = phi_T phi_S h_iso (SI).

    Attributes
    ----------
    h_isothermal : ndarray
        Isothermal, fully flooded Dowson-Toyoda film at the roller's load, m.
    phi_thermal : ndarray
        Thermal reduction factor phi_T at that load, 1 (1 isothermal).
    phi_starvation : ndarray
        Starvation factor phi_S, 1 (1 flooded).
    h_corrected : ndarray
        phi_T phi_S h_iso, m (the film the kernel solves for; 0 where Q = 0).
    thermal_loading : float
        Thermal loading factor L = beta eta_0 u^2 / k_f at the speed, 1.
    """

    h_isothermal: np.ndarray
    phi_thermal: np.ndarray
    phi_starvation: np.ndarray
    h_corrected: np.ndarray
    thermal_loading: float


def film_breakdown(kernel_params: np.ndarray, speed: float, loads) -> FilmBreakdown:
    """Isothermal film, correction factors and corrected film at roller loads ``loads`` (N)
    and shaft speed ``speed`` (rad/s), from the published factors (thermal.py,
    starvation.py) evaluated directly, not through the iteration's logarithms."""
    from .starvation import chevalier_factor
    from .thermal import gupta_factor, thermal_loading

    p = kernel_params
    q = np.asarray(loads, dtype=float)
    u = p[P_ENTRAIN_RATIO] * abs(float(speed))
    loading = p[P_THERMAL_LOAD] * u * u
    a_iso = film_coefficient_at(p, float(speed))
    pos = q > 0.0
    h_iso = np.where(pos, a_iso * np.where(pos, q, 1.0) ** DT_EXP_W, 0.0)
    if p[P_THERMAL] == THERMAL_MURCH_WILSON:
        phi_t = np.full(q.shape, murch_wilson_factor(loading))
    elif p[P_THERMAL] == THERMAL_GUPTA:
        phi_t = np.array([gupta_factor(loading, p[P_GUPTA_PH] * np.sqrt(max(x, 0.0)), 0.0)
                          for x in q])
    else:
        phi_t = np.ones(q.shape)
    h_ff = phi_t * h_iso
    if p[P_STARVATION] == STARVATION_CHEVALIER:
        phi_s = np.array([chevalier_factor(h, p[P_OIL_LAYER], p[P_STARV_EXP]) if h > 0.0
                          else 1.0 for h in h_ff])
    else:
        phi_s = np.ones(q.shape)
    return FilmBreakdown(h_iso, phi_t, phi_s, phi_s * h_ff,
                         float(thermal_loading(1.0, 1.0, u, 1.0) * p[P_THERMAL_LOAD]))


# these kernels inline jitted functions of the package's other modules (film, contact,
# damping, thermal, starvation, ...): numba keys their cache on this file only, so
# rebuild it when any physics source of the package changes (tribo_common.numba_cache,
# rule 2) -- else a cached kernel silently runs the old callees
_SOURCES = sorted(Path(__file__).parent.glob("*.py"))
for _kernel in (universal_log_x, film_coefficient_at, film_context, film_load_solutions,
                solve_film_load, _film_stiffness_py):
    invalidate_if_changed(_kernel, _SOURCES)
