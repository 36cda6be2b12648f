"""Spur gear pair geometry, mesh frequency and mesh forces (tribo_common.excitation.gear)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tribo_common.excitation.gear import GearPair, SpurGear, mesh_frequency

RPM = 2.0 * math.pi / 60.0
A20 = math.radians(20.0)


def preset_pair(**pinion_changes) -> GearPair:
    pinion = dict(teeth=17, module=0.004, pressure_angle=A20, tip_diameter=0.076,
                  root_diameter=0.065, width=0.035)
    pinion.update(pinion_changes)
    return GearPair(SpurGear(**pinion), SpurGear(51, 0.004, A20, 0.212, 0.202, 0.030))


def test_pitch_and_base_radii_and_centre_distance():
    pair = preset_pair()
    # r = z m / 2: 17 * 4 / 2 = 34 mm, 51 * 4 / 2 = 102 mm; a = 136 mm.
    assert pair.pinion.pitch_radius == pytest.approx(0.034, rel=1e-15)
    assert pair.wheel.pitch_radius == pytest.approx(0.102, rel=1e-15)
    assert pair.centre_distance == pytest.approx(0.136, rel=1e-15)
    # r_b = r cos 20 deg: 34 * 0.9396926 = 31.94955 mm, 102 * 0.9396926 = 95.84865 mm.
    assert pair.pinion.base_radius == pytest.approx(31.94955e-3, rel=1e-6)
    assert pair.wheel.base_radius == pytest.approx(95.84865e-3, rel=1e-6)
    assert pair.ratio == 3.0


def test_contact_ratio_of_the_preset_pair_against_the_textbook_formula_by_hand():
    # eps = (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin(alpha)) / (pi m cos(alpha)),
    # in mm:
    #   sqrt(38^2 - 31.94955^2)  = sqrt(1444 - 1020.7737)  = 20.5725
    #   sqrt(106^2 - 95.84865^2) = sqrt(11236 - 9186.9637) = 45.2663
    #   a sin(alpha) = 136 * 0.3420201 = 46.5147
    #   pi m cos(alpha) = pi * 4 * 0.9396926 = 11.8085
    #   eps = (20.5725 + 45.2663 - 46.5147) / 11.8085 = 19.3241 / 11.8085 = 1.6364
    by_hand = (20.5725 + 45.2663 - 46.5147) / 11.8085
    assert by_hand == pytest.approx(1.6364, abs=1e-4)
    pair = preset_pair()
    assert pair.contact_ratio == pytest.approx(by_hand, abs=2e-5)
    # Same formula with full-precision inputs.
    rb1, rb2 = 34.0 * math.cos(A20), 102.0 * math.cos(A20)
    exact = ((math.sqrt(38.0**2 - rb1**2) + math.sqrt(106.0**2 - rb2**2) - 136.0 * math.sin(A20))
             / (math.pi * 4.0 * math.cos(A20)))
    assert pair.contact_ratio == pytest.approx(exact, rel=1e-13)
    # Path of contact over base pitch.
    assert pair.path_of_contact / pair.pinion.base_pitch == pytest.approx(exact, rel=1e-13)


def test_start_of_active_profile_lies_on_the_path_of_contact():
    pair = preset_pair()
    d1, d2 = pair.start_of_active_profile_diameters
    # Between base and pitch circles (63.90 < d < 68 mm; 191.70 < d < 204 mm).
    assert 2 * pair.pinion.base_radius < d1 < pair.pinion.pitch_diameter
    assert 2 * pair.wheel.base_radius < d2 < pair.wheel.pitch_diameter
    # From the start of active profile to the tip, measured along the line of action
    # (distance from the base-circle tangent point sqrt(r^2 - rb^2)), is the path of contact.
    for gear, d in ((pair.pinion, d1), (pair.wheel, d2)):
        along = math.sqrt(gear.tip_radius**2 - gear.base_radius**2) \
            - math.sqrt((d / 2) ** 2 - gear.base_radius**2)
        assert along == pytest.approx(pair.path_of_contact, rel=1e-10)
    assert d1 == pytest.approx(63.948e-3, abs=2e-6)
    assert d2 == pytest.approx(198.60e-3, abs=2e-5)


def test_mesh_frequency_at_12500_rpm():
    # f_m = z n / 60 = 17 * 12500 / 60 = 3541.667 Hz.
    assert mesh_frequency(17, 12500 * RPM) == pytest.approx(3541.6667, abs=1e-4)
    assert preset_pair().mesh_frequency(12500 * RPM) == pytest.approx(17 * 12500 / 60, rel=1e-14)


def test_mean_forces_are_torque_over_pitch_radius_and_tan_alpha():
    pair = preset_pair()
    torque = 41.25296  # N m, 54 kW at 12,500 rpm
    ft, fr = pair.mesh_forces(torque)
    # 41.25296 / 0.034 = 1213.322 N; 1213.322 * tan 20 deg = 1213.322 * 0.3639702 = 441.613 N.
    assert ft == pytest.approx(1213.322, abs=1e-3)
    assert fr == pytest.approx(441.613, abs=1e-3)
    # Fluctuation averages out over one mesh cycle (z theta over 2 pi), amplitude b.
    theta = np.arange(1700) * (2 * math.pi / 17) / 1700
    ft_t, fr_t = pair.mesh_forces(np.full(theta.size, torque), theta, fluctuation=0.1)
    assert ft_t.mean() == pytest.approx(torque / 0.034, rel=1e-13)
    np.testing.assert_allclose(fr_t, ft_t * math.tan(A20), rtol=1e-15)
    peak = pair.mesh_forces(torque, (math.pi / 2) / 17, fluctuation=0.1)[0]
    assert peak == pytest.approx(1.1 * torque / 0.034, rel=1e-14)
    assert ft_t.max() <= peak * (1 + 1e-15)
    # Scalar path equals the array path.
    assert pair.mesh_forces(torque, float(theta[5]), 0.1) == (ft_t[5], fr_t[5])


@pytest.mark.parametrize("changes, field", [
    ({"tip_diameter": 0.066}, "tip_diameter"),          # below the 68 mm pitch circle
    ({"root_diameter": 0.070}, "root_diameter"),        # above the pitch circle
    ({"teeth": 0}, "teeth"),
    ({"teeth": 17.0}, "teeth"),
    ({"module": -0.004}, "module"),
    ({"pressure_angle": 20.0}, "pressure_angle"),       # degrees given instead of rad
    ({"width": 0.0}, "width"),
])
def test_bad_gear_geometry_names_the_field(changes, field):
    values = dict(teeth=17, module=0.004, pressure_angle=A20, tip_diameter=0.076,
                  root_diameter=0.065, width=0.035, **{})
    values.update(changes)
    with pytest.raises(ValueError, match=f"^{field} = "):
        SpurGear(**values)


def test_mismatched_module_or_pressure_angle_is_an_error():
    pinion = SpurGear(17, 0.004, A20, 0.076, 0.065, 0.035)
    with pytest.raises(ValueError, match="^wheel.module = "):
        GearPair(pinion, SpurGear(51, 0.0041, A20, 0.212, 0.202, 0.030))
    with pytest.raises(ValueError, match="^wheel.pressure_angle = "):
        GearPair(pinion, SpurGear(51, 0.004, math.radians(25), 0.212, 0.202, 0.030))


def test_involute_interference_of_a_small_pinion_with_a_standard_wheel():
    # Textbook: a standard 20 deg pinion of 12 teeth against a 60-tooth standard wheel
    # interferes (the wheel tip passes the pinion's base-circle tangent point):
    # sqrt(124^2 - 112.763^2) = 51.58 mm > a sin(alpha) = 144 * 0.34202 = 49.25 mm.
    with pytest.raises(ValueError, match="^wheel.tip_diameter = .*interference"):
        GearPair(SpurGear(12, 0.004, A20, 0.056, 0.040, 0.03),
                 SpurGear(60, 0.004, A20, 0.248, 0.230, 0.03))
    # 17 teeth against the same wheel do not: 144 -> 154 mm centre distance,
    # sqrt(124^2 - 112.763^2) = 51.58 < 154 * 0.34202 = 52.67 mm.
    GearPair(SpurGear(17, 0.004, A20, 0.076, 0.060, 0.03),
             SpurGear(60, 0.004, A20, 0.248, 0.230, 0.03))
    # the largest tip the message names: its involute from the base circle as long as
    # the line of action, d = 2 sqrt(r_b^2 + (a sin alpha)^2) = 2 sqrt(112.763^2 +
    # 49.250^2) mm = 246.10 mm for the 60-tooth wheel against 12 teeth (by hand)
    with pytest.raises(ValueError) as err:
        GearPair(SpurGear(12, 0.004, A20, 0.056, 0.040, 0.03),
                 SpurGear(60, 0.004, A20, 0.248, 0.230, 0.03))
    limit = 2 * math.hypot(0.5 * 60 * 0.004 * math.cos(A20), 0.144 * math.sin(A20))
    assert f"expected <= {limit:.6g} m" in str(err.value) and abs(limit - 0.24610) < 1e-5


def test_contact_ratio_below_one_is_an_error():
    # Stubby tips (69 and 205 mm): eps = (sqrt(34.5^2 - 31.94955^2) + sqrt(102.5^2 -
    # 95.84865^2) - 46.5147) / 11.8085 = (13.0186 + 36.3245 - 46.5147) / 11.8085 = 0.24.
    with pytest.raises(ValueError, match="^pinion.tip_diameter = .*contact ratio"):
        GearPair(SpurGear(17, 0.004, A20, 0.069, 0.065, 0.035),
                 SpurGear(51, 0.004, A20, 0.205, 0.202, 0.030))
