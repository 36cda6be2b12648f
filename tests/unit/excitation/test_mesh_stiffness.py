"""Rectangular-wave mesh stiffness and the fluctuation from the contact ratio."""
from __future__ import annotations

import math

import numpy as np
import pytest

from tribo_common.excitation.mesh_stiffness import RectangularMeshStiffness, fluctuation_from_contact_ratio

def test_pairs_in_contact_alternate_with_the_contact_ratio():
    km = RectangularMeshStiffness(1.6, 3.0e8)
    n = 4000
    phase = 2 * math.pi * (np.arange(n) + 0.5) / n           # cell centres of one cycle
    k = km.stiffness(phase)
    # Double contact for 60 % of the cycle, single for 40 %: mean 1.6 k exactly.
    assert np.count_nonzero(k == 6.0e8) == 2400
    assert np.count_nonzero(k == 3.0e8) == 1600
    assert k.mean() == pytest.approx(km.mean, rel=1e-14)
    assert km.mean == pytest.approx(1.6 * 3.0e8, rel=1e-15)
    # Periodic in the mesh angle.
    np.testing.assert_array_equal(km.stiffness(phase + 2 * math.pi * 3), k)


@pytest.mark.parametrize("eps", [1.2, 1.6364, 1.9, 2.3])
def test_fft_harmonics_match_the_fourier_series(eps):
    km = RectangularMeshStiffness(eps, 1.0)
    n = 20000
    k = km.stiffness(2 * math.pi * (np.arange(n) + 0.5) / n)
    amplitude = np.abs(np.fft.rfft(k)) * 2 / n
    for h in (1, 2, 3):
        # Sampling a pulse of width d on n points: relative error ~ (pi h / n)^2 / 6 and
        # one cell of edge position, 1/n.
        assert amplitude[h] == pytest.approx(km.harmonic_amplitude(h), abs=2e-4)
    assert amplitude[1] / k.mean() == pytest.approx(fluctuation_from_contact_ratio(eps), abs=2e-4)


def test_fluctuation_limits_and_preset_value():
    # Integer contact ratios: the number of pairs never changes, no fluctuation.
    assert fluctuation_from_contact_ratio(1.0) == 0.0
    assert fluctuation_from_contact_ratio(2.0) == pytest.approx(0.0, abs=1e-15)
    # eps = 1.5: 2 sin(pi/2) / (1.5 pi) = 0.42441.
    assert fluctuation_from_contact_ratio(1.5) == pytest.approx(0.42441, abs=1e-5)
    # Preset, eps = 1.63645: 2 sin(0.63645 pi) / (1.63645 pi) = 2 sin(1.99947) / 5.14106
    # = 2 * 0.90952 / 5.14106 = 0.35383.
    assert fluctuation_from_contact_ratio(1.63645) == pytest.approx(0.35383, abs=1e-5)
    assert RectangularMeshStiffness(1.63645, 2.0e8).relative_fluctuation == \
        pytest.approx(fluctuation_from_contact_ratio(1.63645), rel=1e-14)


@pytest.mark.parametrize("eps", [0.9, math.nan])
def test_contact_ratio_below_one_is_an_error(eps):
    with pytest.raises(ValueError, match="^contact_ratio = "):
        fluctuation_from_contact_ratio(eps)
    with pytest.raises(ValueError, match="^contact_ratio = "):
        RectangularMeshStiffness(eps, 1.0e8)


def test_bad_pair_stiffness_and_harmonic():
    with pytest.raises(ValueError, match="^pair_stiffness = "):
        RectangularMeshStiffness(1.6, -1.0)
    with pytest.raises(ValueError, match="^harmonic = "):
        RectangularMeshStiffness(1.6, 1.0).harmonic_amplitude(0)
