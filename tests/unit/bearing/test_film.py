"""Dowson-Toyoda film, entrainment speed, E' and R_x against values evaluated by hand."""
from __future__ import annotations

import math

import pytest

from tribo_bearing_node.film import (cage_speed, dowson_toyoda_central, entrainment_speed,
                                     equivalent_radius, film_coefficient, film_law,
                                     inner_raceway_radius, reduced_modulus)

RPM = 2.0 * math.pi / 60.0
DM, D, LA = 0.060, 0.0088, 0.0138          # paper bearing, m
ETA, ALPHA = 0.08, 2.1e-8                  # Pa s, 1/Pa


def _e_red():
    return reduced_modulus(210e9, 0.3, 210e9, 0.3)


def test_reduced_modulus_is_e_over_one_minus_nu_squared():
    assert reduced_modulus(210e9, 0.3, 210e9, 0.3) == pytest.approx(210e9 / 0.91, rel=1e-14)
    # different solids: 2 / ((1 - 0.09)/210e9 + (1 - 0.0625)/70e9), by hand
    assert reduced_modulus(210e9, 0.3, 70e9, 0.25) == pytest.approx(
        2.0 / (0.91 / 210e9 + 0.9375 / 70e9), rel=1e-14)
    assert round(_e_red() / 1e9, 1) == 230.8


def test_radii_of_the_inner_contact():
    assert inner_raceway_radius(DM, D) == pytest.approx(0.0256, rel=1e-14)
    # R r / (R + r) = 25.6 * 4.4 / 30 mm
    assert equivalent_radius(DM, D) == pytest.approx(25.6e-3 * 4.4e-3 / 30.0e-3, rel=1e-14)
    assert round(equivalent_radius(DM, D) * 1e3, 3) == 3.755


def test_entrainment_speed_is_race_speed_relative_to_cage():
    w = 21000 * RPM
    # (w - w_c) R with w_c = (w/2)(1 - D/d_m): pure rolling, outer race fixed
    wc = 0.5 * w * (1.0 - D / DM)
    assert cage_speed(w, DM, D) == pytest.approx(wc, rel=1e-14)
    assert entrainment_speed(w, DM, D) == pytest.approx((w - wc) * 0.0256, rel=1e-13)
    assert round(entrainment_speed(w, DM, D), 1) == 32.3


def _hand_film(rpm, load):
    """h_c = R_x 3.06 G^0.56 U^0.69 W^-0.1 written out step by step (DESIGN.md 2.2)."""
    e = 210e9 / (1 - 0.3 ** 2)
    rx = 0.0256 * 0.0044 / (0.0256 + 0.0044)
    w = rpm * 2 * math.pi / 60
    u = w * 0.0256 * (0.0256 + 2 * 0.0044) / (2 * (0.0256 + 0.0044))
    g = ALPHA * e
    uu = ETA * u / (e * rx)
    ww = load / (e * rx * LA)
    return rx * 3.06 * g ** 0.56 * uu ** 0.69 * ww ** -0.10


@pytest.mark.parametrize("rpm, load, expected_um", [
    # values of the hand formula above, printed once: 4.15908 um, 0.545468 um
    (21000.0, 2000.0, 4.15908),
    (1000.0, 1000.0, 0.545468),
])
def test_film_thickness_at_documented_points(rpm, load, expected_um):
    u = entrainment_speed(rpm * RPM, DM, D)
    h = dowson_toyoda_central(load, u, ETA, ALPHA, _e_red(), equivalent_radius(DM, D), LA)
    assert h == pytest.approx(_hand_film(rpm, load), rel=1e-12)
    assert h * 1e6 == pytest.approx(expected_um, rel=1e-5)


def test_study_figures_are_in_range():
    # the study: 4.15 um at 21,000 rpm (roller load ~2 kN) and lambda = 5.88 for the
    # thinnest film at 1000 rpm with 91.3 nm roughness (roller load ~1 kN)
    assert _hand_film(21000, 2000) * 1e6 == pytest.approx(4.15, rel=0.01)
    assert _hand_film(1000, 1100) / 91.3e-9 == pytest.approx(5.88, rel=0.02)


def test_film_scales_with_speed_and_load():
    e, rx = _e_red(), equivalent_radius(DM, D)
    u1 = entrainment_speed(5000 * RPM, DM, D)
    h = dowson_toyoda_central(1500.0, u1, ETA, ALPHA, e, rx, LA)
    h_speed = dowson_toyoda_central(1500.0, 3.0 * u1, ETA, ALPHA, e, rx, LA)
    h_load = dowson_toyoda_central(4500.0, u1, ETA, ALPHA, e, rx, LA)
    assert h_speed / h == pytest.approx(3.0 ** 0.69, rel=1e-12)
    assert h_load / h == pytest.approx(3.0 ** -0.10, rel=1e-12)


def test_film_coefficient_reproduces_the_formula():
    e, rx = _e_red(), equivalent_radius(DM, D)
    u = entrainment_speed(12500 * RPM, DM, D)
    a = film_coefficient(u, ETA, ALPHA, e, rx, LA)
    for q in (1.0, 250.0, 3000.0):
        h, _, _ = film_law(q, a)
        assert h == pytest.approx(dowson_toyoda_central(q, u, ETA, ALPHA, e, rx, LA), rel=1e-13)
    assert film_coefficient(0.0, ETA, ALPHA, e, rx, LA) == 0.0


def test_film_law_derivatives_match_finite_differences():
    a = 1.3e-5
    for q in (0.5, 80.0, 2500.0):
        h, d1, d2 = film_law(q, a)
        eps = q * 1e-5
        hp, d1p, _ = film_law(q + eps, a)
        hm, d1m, _ = film_law(q - eps, a)
        assert d1 == pytest.approx((hp - hm) / (2 * eps), rel=1e-8)
        assert d2 == pytest.approx((d1p - d1m) / (2 * eps), rel=1e-8)
        assert d1 < 0.0 < d2
