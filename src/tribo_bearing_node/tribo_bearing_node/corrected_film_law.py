"""The corrected film law h(Q) = A Q^-0.1 g(Q) phi_S(Q) in the forms the film-load
iteration evaluates (docs/design/film_corrections.md 18.3-18.6): in logarithms of Q
(ln h, n = d ln h/d ln Q, dn/d ln Q), and rational in z = Q^0.1 for the starvation
exponent 2 (or flooded), with the coupling residual in ln z.

All functions are scalar ``numba.njit(cache=True)`` kernels. Units: SI (m, N).
"""
from __future__ import annotations

import math
from pathlib import Path

from numba import njit
from tribo_common.numba_cache import invalidate_if_changed

from .film import DT_EXP_W
from .film_iteration import INV_GUESS_M
from .starvation import starved_log_terms
from .thermal import GUPTA_NUMERATOR_FLOOR, gupta_load_log_terms


@njit(cache=True, error_model="numpy")
def corrected_law_z(lnq: float, z: float, ln_a: float, cg: float,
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
        return corrected_law_z(lnq, math.exp(-DT_EXP_W * lnq), ln_a, cg, k_oil)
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
    (:func:`solve_rational_law`, docs/design/film_corrections.md 18.6).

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

# these kernels call jitted functions of the package's other modules: numba keys their
# cache on this file only (tribo_common.numba_cache, rule 2)
_SOURCES = sorted(Path(__file__).parent.glob("*.py"))
for _kernel in (corrected_law_z, corrected_film_log_lnq, corrected_film_log):
    invalidate_if_changed(_kernel, _SOURCES)
