"""Analytic tangents K_b, C_b and the film stiffness with the film corrections on, against
central finite differences (issue 16; same method as test_bearing.py)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tribo_bearing_node.film_load import solve_roller

RPM = 2.0 * math.pi / 60.0

CORRECTIONS = {
    "murch_wilson": {"thermal": "murch_wilson"},
    "gupta": {"thermal": "gupta"},
    "chevalier": {"starvation": "chevalier", "inlet_oil_layer": 1.5e-6},
    "gupta + chevalier": {"thermal": "gupta", "starvation": "chevalier",
                          "inlet_oil_layer": 1.0e-6, "starvation_exponent": 1.6},
}
VARIANTS = {
    "flat power fit": {},
    "log crown lundberg": {"contact": {"crown": "logarithmic", "crown_drop": 10e-6,
                                       "load_deflection": "lundberg"}},
}
STATES = [  # y, z (m), ydot, zdot (m/s), shaft angle (rad)
    (1e-6, 3e-6, 0.01, -0.02, 0.3),
    (-4e-6, -1e-6, -0.003, 0.002, 1.7),
    (2.3e-7, -3.1e-7, 0.0, 0.0, 5.0),
]


def _fd(model, state, speed, hq=1e-11, hv=1e-6):
    y, z, yd, zd, angle = state

    def f(*s):
        return model.evaluate(*s, speed, angle)[:2]
    k = np.empty((2, 2))
    c = np.empty((2, 2))
    for i, (dy, dz) in enumerate(((hq, 0.0), (0.0, hq))):
        k[:, i] = -(f(y + dy, z + dz, yd, zd) - f(y - dy, z - dz, yd, zd)) / (2 * hq)
    for i, (dy, dz) in enumerate(((hv, 0.0), (0.0, hv))):
        c[:, i] = -(f(y, z, yd + dy, zd + dz) - f(y, z, yd - dy, zd - dz)) / (2 * hv)
    return k, c


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("corr", list(CORRECTIONS))
def test_tangents_with_corrections_equal_central_differences(make_model, corr, variant):
    sections = dict(VARIANTS[variant])
    model = make_model("lubricated", lubricant=CORRECTIONS[corr], **sections)
    for rpm in (1000.0, 21000.0):
        for state in STATES:
            out = model.evaluate(*state[:4], rpm * RPM, state[4])
            assert out[11] == 1.0
            k = out[2:6].reshape(2, 2)
            c = out[6:10].reshape(2, 2)
            k_fd, c_fd = _fd(model, state, rpm * RPM)
            # same tolerance as the isothermal tangent test (test_bearing.py)
            assert np.abs(k - k_fd).max() <= 1e-5 * max(np.abs(k).max(), 1.0), (k, k_fd)
            assert np.abs(c - c_fd).max() <= 1e-5 * max(np.abs(c).max(), 1e-3), (c, c_fd)


@pytest.mark.parametrize("corr", list(CORRECTIONS))
def test_film_stiffness_and_approach_stiffness(make_model, corr):
    """K_EHL = -dQ/dh of the corrected law and k_a = dQ/da, by central differences."""
    model = make_model("lubricated", lubricant=CORRECTIONS[corr])
    p, crown = model.kernel_params, model.kernel_crown
    w = 21000 * RPM
    for a in (2e-6, 6e-6):
        sol = solve_roller(p, crown, a, w)
        da = 1e-12
        sp, sm = solve_roller(p, crown, a + da, w), solve_roller(p, crown, a - da, w)
        assert sol.approach_stiffness == pytest.approx((sp.load - sm.load) / (2 * da),
                                                       rel=1e-6)
        # along the solution path dh/dQ of the law = (h+ - h-)/(Q+ - Q-)
        dh_dq = (sp.film_thickness - sm.film_thickness) / (sp.load - sm.load)
        assert sol.film_stiffness == pytest.approx(-1.0 / dh_dq, rel=1e-5)


@pytest.mark.parametrize("cg, gamma", [(0.004, 0.0), (0.0, 2.0), (0.004, 1.6), (0.03, 2.0)])
def test_kernel_law_from_ln_q_equals_the_reference_law(cg, gamma):
    """The kernel's corrected law (from ln Q, fewest exp/log) equals the reference
    corrected_film_log (thermal.py, starvation.py terms) to round-off, incl. the floor."""
    from tribo_bearing_node.corrected_film_law import corrected_film_log, corrected_film_log_lnq
    ln_a, ln_h_oil = math.log(2.0e-6), math.log(1.0e-6)
    k_oil = (2.0e-6 / 1.0e-6) ** 2 if gamma == 2.0 else 0.0    # film_context's (A/h_oil)^2
    for lnq in np.linspace(-20.0, 9.0, 59):
        got = corrected_film_log_lnq(lnq, ln_a, cg, ln_h_oil, gamma, k_oil)
        ref = corrected_film_log(lnq, math.exp(lnq), ln_a, cg, ln_h_oil, gamma)
        assert got[0] == pytest.approx(ref[0], rel=1e-13, abs=1e-13)
        assert got[1] == pytest.approx(ref[1], rel=1e-12, abs=1e-300)
        assert got[2] == pytest.approx(ref[2], rel=1e-11, abs=1e-300)
