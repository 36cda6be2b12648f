"""The corrected film-load solve (corrected_film_load._solve_corrected: Halley steps, the last one
applied to second order without a further evaluation; the kernel's shared-exp law)
converges to the root of the film-load residual found by brute force (scipy brentq),
with the published factors evaluated directly (film_breakdown: thermal.gupta_factor,
starvation.chevalier_factor) and the sliced contact summed directly
(contact.roller_contact), docs/design/film_corrections.md."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from tribo_bearing_node.contact import roller_contact
from tribo_bearing_node.corrected_film_law import rational_film_law, rational_residual
from tribo_bearing_node.film_iteration import GUESS_M, householder_step
from tribo_bearing_node.film_load import film_breakdown, film_context, solve_roller
from tribo_bearing_node.kernel_layout import (P_ACTIVE_LENGTH, P_CLEARANCE, P_CROWN_MIN,
                                              P_LAW, P_MAX_ITER, P_PI_E, P_TOL)

RPM = 2.0 * math.pi / 60.0

STARVED = dict(starvation="chevalier", inlet_oil_layer=1.0e-6)
CORRECTIONS = {  # gamma 2 (default): the kernel's shared-exp law; 1.6, 15: the general one
    "gupta": dict(thermal="gupta"),
    "chevalier gamma 2": STARVED,
    "gupta + chevalier gamma 2": dict(STARVED, thermal="gupta"),
    "gupta + chevalier gamma 1.6": dict(STARVED, thermal="gupta", starvation_exponent=1.6),
    # the top of the reported range (wide contacts): a sharp transition to the layer
    "gupta + chevalier gamma 15": dict(STARVED, thermal="gupta", starvation_exponent=15.0),
}
# the closed-form uniform-crown path and the general slice sum
VARIANTS = {"flat power fit": {},
            "log crown lundberg": {"contact": dict(crown="logarithmic", crown_drop=10e-6,
                                                   load_deflection="lundberg")}}


def _brute_force(model, s, speed):
    """(Q, h) of h = h_corr(Q(s + h)) by brentq on the film h (m)."""
    p, crown, x = model.kernel_params, model.kernel_crown, model.kernel_slice_x
    e_red = p[P_PI_E] / math.pi

    def load(delta):
        return roller_contact(delta, 0.0, crown, x, int(p[P_LAW]), e_red,
                              p[P_ACTIVE_LENGTH])[0]

    def residual(h):
        q = load(s + h)
        return h - film_breakdown(p, speed, [q]).h_corrected[0]

    lo = max(0.0, p[P_CROWN_MIN] - s)          # Q > 0 above
    lo = lo + max(1e-18, 1e-9 * lo)
    hi = lo + 1e-5
    assert residual(lo) < 0.0 < residual(hi)
    h = brentq(residual, lo, hi, xtol=1e-30, rtol=4.0 * np.finfo(float).eps, maxiter=500)
    return load(s + h), h


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("corr", list(CORRECTIONS))
def test_corrected_solve_equals_brute_force_root(make_model, corr, variant):
    model = make_model("lubricated", lubricant=CORRECTIONS[corr], **VARIANTS[variant])
    p, crown = model.kernel_params, model.kernel_crown
    for rpm in (1000.0, 12500.0, 21000.0):
        for s in (-0.3e-6, 0.0, 0.5e-6, 2.0e-6, 6.0e-6):
            sol = solve_roller(p, crown, 2.0 * (s + p[P_CLEARANCE]), rpm * RPM)
            assert sol.converged
            q, h = _brute_force(model, s, rpm * RPM)
            assert sol.film_thickness == pytest.approx(h, rel=1e-10), (rpm, s)
            assert sol.load == pytest.approx(q, rel=1e-10), (rpm, s)


# ---- the rational law in z = Q^0.1 (film_load.solve_rational_law: uniform-crown
# power-fit rollers in the load zone, starvation exponent 2 or flooded)
RATIONAL = {"gupta": dict(thermal="gupta"),
            "chevalier": STARVED,
            "gupta + chevalier": dict(STARVED, thermal="gupta"),
            "murch_wilson + chevalier thin layer": dict(thermal="murch_wilson",
                                                        starvation="chevalier",
                                                        inlet_oil_layer=0.05e-6)}


def _law(model, speed, z):
    ctx = film_context(model.kernel_params, speed)
    return rational_film_law(z, ctx[0], ctx[6], ctx[9])


@pytest.mark.parametrize("corr", list(RATIONAL))
def test_rational_law_equals_the_published_factors(make_model, corr):
    """h = A g/sqrt(z^2 + k_oil g^2) is phi_T phi_S h_iso of the published factors
    (film_breakdown: thermal.gupta_factor, starvation.chevalier_factor), including
    loads beyond the Gupta numerator's floor."""
    model = make_model("lubricated", lubricant=RATIONAL[corr])
    for rpm in (1000.0, 12500.0, 21000.0):
        for q in (1e-3, 1.0, 300.0, 3000.0, 3e5):
            h = _law(model, rpm * RPM, q ** 0.1)[0]
            ref = film_breakdown(model.kernel_params, rpm * RPM, [q]).h_corrected[0]
            assert h == pytest.approx(ref, rel=1e-13), (rpm, q)


@pytest.mark.parametrize("corr", list(RATIONAL))
def test_rational_law_derivatives_equal_finite_differences(make_model, corr):
    """a, b, c = d^k ln h/du^k (u = ln z) against central differences of ln h, a and b,
    Richardson-extrapolated (steps 5e-4 and 2.5e-4 in u: truncation O(du^4), below
    3e-10 relative even near the Gupta floor at 3 kN where the derivatives grow like
    (5 w/g)^k; round-off of the ln h differences |ln h| eps/du ~ 1e-11 absolute, which
    matters where the film is held by a thin layer and a ~ 1e-4: atol 1e-10)."""
    model = make_model("lubricated", lubricant=RATIONAL[corr])
    speed = 21000.0 * RPM

    def central(u, du):
        hp, ap, bp, _ = _law(model, speed, math.exp(u + du))
        hm, am, bm, _ = _law(model, speed, math.exp(u - du))
        return np.array([math.log(hp) - math.log(hm), ap - am, bp - bm]) / (2.0 * du)

    for q in (1.0, 300.0, 3000.0):
        u = 0.1 * math.log(q)
        exact = np.array(_law(model, speed, math.exp(u))[1:])
        fd = (4.0 * central(u, 2.5e-4) - central(u, 5e-4)) / 3.0
        np.testing.assert_allclose(exact, fd, rtol=1e-9, atol=1e-10,
                                   err_msg=f"Q = {q} N")


@pytest.mark.parametrize("corr", list(RATIONAL))
def test_rational_solve_equals_brute_force_root_to_round_off(make_model, corr):
    """Across speeds, approaches and supplies far beyond the benchmark's: the root to
    1e-13 (the brute force is exact to ~1e-15), in at most three Householder steps."""
    model = make_model("lubricated", lubricant=RATIONAL[corr])
    p, crown = model.kernel_params, model.kernel_crown
    for rpm in (100.0, 1000.0, 12500.0, 21000.0, 30000.0):
        for s in (0.0, 1e-9, 0.3e-6, 2.0e-6, 20.0e-6):
            sol = solve_roller(p, crown, 2.0 * (s + p[P_CLEARANCE]), rpm * RPM)
            assert sol.converged and 1 <= sol.iterations <= 3, (rpm, s, sol.iterations)
            q, h = _brute_force(model, s, rpm * RPM)
            assert sol.film_thickness == pytest.approx(h, rel=1e-13), (rpm, s)
            assert sol.load == pytest.approx(q, rel=1e-13), (rpm, s)


def test_rational_solve_under_a_cap_is_finite_and_says_so(make_model):
    model = make_model("lubricated", lubricant=RATIONAL["gupta + chevalier"])
    p = model.kernel_params.copy()
    p[P_MAX_ITER] = 1
    p[P_TOL] = 1e-30
    sol = solve_roller(p, model.kernel_crown, 2.0 * (0.5e-6 + p[P_CLEARANCE]),
                       12500.0 * RPM)
    assert not sol.converged and sol.iterations == 1
    assert all(math.isfinite(v) for v in (sol.load, sol.film_thickness,
                                          sol.contact_stiffness, sol.approach_stiffness))


@pytest.mark.parametrize("sc", [0.0, 0.3e-6, 2e-6])
@pytest.mark.parametrize("corr", list(RATIONAL))
def test_rational_residual_derivatives_equal_finite_differences(make_model, corr, sc):
    """The first three derivatives of the solve's residual R(u) against
    Richardson-extrapolated central differences of R and of its first two derivatives
    along u (z = e^u, ln d = ln d_0 + (u - u_0)/m, the contact law's line), at the edge
    of the load zone (sc = 0) and in it."""
    model = make_model("lubricated", lubricant=RATIONAL[corr])
    ctx = film_context(model.kernel_params, 21000.0 * RPM)
    u0 = 0.1 * math.log(500.0)
    lnd0 = math.log(sc + 0.5e-6)

    def res(u):
        return np.array(rational_residual(math.exp(u), lnd0 + (u - u0) / GUESS_M, sc,
                                          ctx[0], ctx[6], ctx[9])[:4])

    def central(du):
        return (res(u0 + du)[:3] - res(u0 - du)[:3]) / (2.0 * du)

    exact = res(u0)[1:]
    fd = (4.0 * central(2.5e-4) - central(5e-4)) / 3.0
    np.testing.assert_allclose(exact, fd, rtol=1e-9, atol=1e-10)


def test_householder_step_converges_at_fourth_order():
    """On r(u) = u^3 - 2 (first three derivatives 3 u^2, 6 u, 6) the error after one
    step from 2^(1/3) + eps scales as eps^4 (Halley's would as eps^3): halving eps
    divides it by 16 (15.7 and 15.8 for eps = 0.04, 0.02, 0.01)."""
    root = 2.0 ** (1.0 / 3.0)

    def error(eps):
        u = root + eps
        return abs(u + householder_step(u ** 3 - 2.0, 3.0 * u * u, 6.0 * u, 6.0) - root)

    e1, e2, e3 = error(0.04), error(0.02), error(0.01)
    assert e3 < 1e-8
    assert e1 / e2 == pytest.approx(16.0, rel=0.05)
    assert e2 / e3 == pytest.approx(16.0, rel=0.05)
