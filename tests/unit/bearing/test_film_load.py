"""Film-load coupling per roller: fixed point, convergence, film feedback, unloaded rules."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tribo_bearing_node.contact import LUNDBERG, POWER_FIT, roller_contact
from tribo_bearing_node.film import dowson_toyoda_central, entrainment_speed
from tribo_bearing_node.film_load import solve_roller

RPM = 2.0 * math.pi / 60.0
SPEEDS = (100.0, 1000.0, 12500.0, 30000.0)          # rpm
APPROACHES = np.linspace(-20e-6, 20e-6, 41)         # m

VARIANTS = {
    "flat power fit": {},
    "flat lundberg": {"load_deflection": "lundberg"},
    "circular": {"crown": "circular", "crown_drop": 5e-6},
    "logarithmic lundberg": {"crown": "logarithmic", "crown_drop": 10e-6,
                             "load_deflection": "lundberg"},
}


def _independent_state(model, approach, rpm, q, delta):
    """h(Q) from the film formula (film.py) and Q(delta) from the general slice sum."""
    p = model.params
    b, c = p.bearing, p.bearing.contact
    u = entrainment_speed(rpm * RPM, b.pitch_diameter, b.roller_diameter)
    h = dowson_toyoda_central(q, u, p.lubricant.dynamic_viscosity,
                              p.lubricant.pressure_viscosity, p.reduced_modulus,
                              p.equivalent_radius, c.active_length)
    law = POWER_FIT if c.load_deflection == "power_fit" else LUNDBERG
    q_of_delta = roller_contact(delta, 0.0, model.kernel_crown, model.kernel_slice_x, law,
                                p.reduced_modulus, c.active_length)[0]
    return h, q_of_delta


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_solution_is_the_fixed_point_of_film_and_contact(make_model, variant):
    model = make_model("lubricated", contact=VARIANTS[variant])
    for rpm in SPEEDS:
        for a in APPROACHES:
            r = solve_roller(model.kernel_params, model.kernel_crown, a, rpm * RPM)
            assert r.converged and r.load > 0.0
            h, q_of_delta = _independent_state(model, a, rpm, r.load, r.deformation)
            # the film of the load (Dowson-Toyoda), the load of the deformation (slices)
            assert r.film_thickness == pytest.approx(h, rel=1e-10)
            assert r.load == pytest.approx(q_of_delta, rel=1e-9)
            # and delta = s + h, to the round-off of s (delta << |s| outside the load zone)
            s = 0.5 * a - model.params.bearing.radial_clearance
            assert r.deformation - s == pytest.approx(r.film_thickness, rel=1e-12,
                                                      abs=1e-15 * abs(s))


def test_flat_power_fit_converges_in_at_most_one_step(make_model):
    # the tabulated start is already within the preset tolerance 1e-8
    model = make_model("lubricated")
    its = [solve_roller(model.kernel_params, model.kernel_crown, a, rpm * RPM).iterations
           for rpm in SPEEDS for a in APPROACHES]
    assert max(its) <= 1


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_every_variant_converges_in_a_few_iterations(make_model, variant):
    model = make_model("lubricated", contact=VARIANTS[variant])
    its = np.array([solve_roller(model.kernel_params, model.kernel_crown, a,
                                 rpm * RPM).iterations for rpm in SPEEDS for a in APPROACHES])
    assert its.max() <= 6 and np.median(its) <= 3


def test_looser_tolerance_takes_fewer_steps_and_stays_close(make_model):
    crown = VARIANTS["circular"]
    tight = make_model("lubricated", contact=crown, film_solver={"tolerance": 1e-12})
    loose = make_model("lubricated", contact=crown, film_solver={"tolerance": 1e-3})
    for a in (-3e-6, 0.0, 4e-6):
        rt = solve_roller(tight.kernel_params, tight.kernel_crown, a, 12500 * RPM)
        rl = solve_roller(loose.kernel_params, loose.kernel_crown, a, 12500 * RPM)
        assert rl.iterations <= rt.iterations
        # the state is evaluated after the last step: far better than the 1e-3 criterion
        assert rl.film_thickness == pytest.approx(rt.film_thickness, rel=1e-5)
        assert rl.load == pytest.approx(rt.load, rel=1e-4)


def test_iteration_cap_reports_non_convergence_with_finite_values(make_model):
    model = make_model("lubricated", contact=VARIANTS["logarithmic lundberg"],
                       film_solver={"max_iterations": 1, "tolerance": 1e-12})
    res = [solve_roller(model.kernel_params, model.kernel_crown, a, 12500 * RPM)
           for a in APPROACHES]
    assert not all(r.converged for r in res)
    for r in res:
        assert r.iterations <= 1
        assert all(math.isfinite(v) for v in (r.load, r.deformation, r.film_thickness,
                                              r.contact_stiffness, r.approach_stiffness))


@pytest.mark.parametrize("variant", ["flat power fit", "circular"])
def test_film_feedback_derivative_matches_finite_differences(make_model, variant):
    model = make_model("lubricated", contact=VARIANTS[variant],
                       film_solver={"tolerance": 1e-12})
    p, c = model.kernel_params, model.kernel_crown
    for a in (-6e-6, -1e-6, 0.0, 3e-6, 10e-6):
        r = solve_roller(p, c, a, 12500 * RPM)
        eps = 1e-10
        qp = solve_roller(p, c, a + eps, 12500 * RPM).load
        qm = solve_roller(p, c, a - eps, 12500 * RPM).load
        assert r.approach_stiffness == pytest.approx((qp - qm) / (2 * eps), rel=1e-6)
        # dQ/da = (K_c/2) / (1 + K_c/K_EHL): the film softens the increment ...
        kc, ke = r.contact_stiffness, r.film_stiffness
        assert r.approach_stiffness == pytest.approx(0.5 * kc / (1 + kc / ke), rel=1e-12)
        assert r.approach_stiffness < 0.5 * kc


def test_film_is_stiffer_than_the_contact_in_the_load_zone(make_model):
    # the source's justification of the rigid-film assumption
    model = make_model("lubricated")
    for rpm in (1000.0, 12500.0, 21000.0):
        r = solve_roller(model.kernel_params, model.kernel_crown, 2e-6, rpm * RPM)
        assert r.film_stiffness > 5.0 * r.contact_stiffness


def test_film_raises_load_against_the_dry_contact(make_model):
    lub, dry = make_model("lubricated"), make_model("dry")
    for a in (0.0, 2e-6, 8e-6):
        rl = solve_roller(lub.kernel_params, lub.kernel_crown, a, 12500 * RPM)
        rd = solve_roller(dry.kernel_params, dry.kernel_crown, a, 12500 * RPM)
        assert rd.deformation == pytest.approx(0.5 * a, abs=1e-20)
        assert rd.film_thickness == 0.0 and rd.iterations == 0
        assert rl.load > rd.load
        assert rl.deformation == pytest.approx(rd.deformation + rl.film_thickness, rel=1e-12)


def test_maintain_contact_keeps_every_roller_loaded(make_model):
    model = make_model("lubricated")          # preset rule: maintain_contact
    for rpm in SPEEDS:
        for a in (-40e-6, -20e-6, -5e-6):
            r = solve_roller(model.kernel_params, model.kernel_crown, a, rpm * RPM)
            assert r.converged and r.load > 0.0 and r.contact_stiffness > 0.0
            # the film bridges the whole gap -s = -a/2 and a little more (delta > 0)
            assert r.film_thickness >= -0.5 * a and r.deformation > 0.0
            if a <= -20e-6:
                assert r.deformation < 0.01 * r.film_thickness


def test_separate_rule_separates_beyond_the_cutoff_film(make_model):
    qcut = 5.0
    sep = make_model("lubricated", film_solver={"unloaded_rule": "separate",
                                                "film_cutoff_load": qcut})
    keep = make_model("lubricated")
    w = 12500 * RPM
    p = sep.params
    b, c = p.bearing, p.bearing.contact
    u = entrainment_speed(w, b.pitch_diameter, b.roller_diameter)
    h_max = dowson_toyoda_central(qcut, u, p.lubricant.dynamic_viscosity,
                                  p.lubricant.pressure_viscosity, p.reduced_modulus,
                                  p.equivalent_radius, c.active_length)
    a_sep = -2.0 * h_max                                  # s = -h_max: the separation edge
    # beyond the edge: no force, no stiffness; the deformation is minus the gap
    r = solve_roller(sep.kernel_params, sep.kernel_crown, a_sep - 1e-9, w)
    assert r.load == 0.0 and r.contact_stiffness == 0.0 and r.approach_stiffness == 0.0
    assert r.deformation == pytest.approx(-0.5e-9, rel=1e-6)
    assert r.film_thickness == pytest.approx(h_max, rel=1e-12)
    # continuity at the separation edge and at the cut-off load
    r_in = solve_roller(sep.kernel_params, sep.kernel_crown, a_sep + 1e-12, w)
    assert 0.0 < r_in.load < 1e-3
    # between the edges: a dry contact behind the rigid film h_max
    a_mid = a_sep + 2e-8                                 # delta = 1e-8 m: Q ~ 2 N
    r_mid = solve_roller(sep.kernel_params, sep.kernel_crown, a_mid, w)
    q_dry = roller_contact(0.5 * a_mid + h_max, 0.0, sep.kernel_crown, sep.kernel_slice_x,
                           POWER_FIT, p.reduced_modulus, c.active_length)[0]
    assert 0.0 < r_mid.load <= qcut
    assert r_mid.load == pytest.approx(q_dry, rel=1e-12)
    assert r_mid.approach_stiffness == pytest.approx(0.5 * r_mid.contact_stiffness, rel=1e-12)
    # the cut-off edge: the load passes Q_cut continuously
    lo, hi = a_sep, 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if solve_roller(sep.kernel_params, sep.kernel_crown, mid, w).load < qcut:
            lo = mid
        else:
            hi = mid
    q_lo = solve_roller(sep.kernel_params, sep.kernel_crown, lo, w).load
    q_hi = solve_roller(sep.kernel_params, sep.kernel_crown, hi, w).load
    assert q_lo == pytest.approx(qcut, rel=1e-6) and q_hi == pytest.approx(qcut, rel=1e-6)
    # above the cut-off load both rules are the same model
    for a in (-1e-6, 0.0, 5e-6):
        rs = solve_roller(sep.kernel_params, sep.kernel_crown, a, w)
        rk = solve_roller(keep.kernel_params, keep.kernel_crown, a, w)
        assert rs.load > qcut
        assert rs.load == pytest.approx(rk.load, rel=1e-12)
    # while maintain_contact holds the roller beyond the edge
    assert solve_roller(keep.kernel_params, keep.kernel_crown, a_sep - 1e-9, w).load > 0.0


def test_zero_speed_has_no_film(make_model):
    model = make_model("lubricated")
    r = solve_roller(model.kernel_params, model.kernel_crown, 3e-6, 0.0)
    d = make_model("dry")
    rd = solve_roller(d.kernel_params, d.kernel_crown, 3e-6, 0.0)
    assert r.film_thickness == 0.0 and r.load == rd.load
