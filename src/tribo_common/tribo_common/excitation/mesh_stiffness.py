"""Time-varying mesh stiffness of a spur pair (optional, simple, rectangular wave).

The number of tooth pairs in contact alternates, once per mesh cycle (one base
pitch of travel along the line of action), between ``n = floor(eps)`` and
``n + 1`` pairs, the latter for the fraction ``d = eps - n`` of the cycle, with
``eps`` the transverse contact ratio (e.g. single and double contact for
``1 < eps < 2``). With one pair's stiffness ``k`` taken constant along the path
of contact, the mesh stiffness is the rectangular wave::

    k_m(u) = k (n + 1)  for 0 <= u < d,    k n  for d <= u < 1,
    u = (z_1 theta / (2 pi)) mod 1          (position in the mesh cycle)

with mean ``eps k`` and harmonic ``h`` of amplitude ``2 k |sin(h pi d)| / (h pi)``.

Mesh-force fluctuation from the contact ratio: if the mesh deflection stays at
its mean (gear bodies inertia-dominated, i.e. above the mesh resonance) the
mesh force follows the stiffness, so its relative fluctuation at mesh
frequency is the first harmonic over the mean::

    b = 2 sin(pi d) / (pi eps)          (0.354 for the preset, eps = 1.636)

This is an upper estimate: in the quasi-static limit the force does not
fluctuate at all, and a real pair's stiffness falls off towards tip and root,
which smooths the wave. It is used when ``gear.mesh_fluctuation`` is set to
``contact_ratio``. A typical single-pair stiffness for solid steel spur gears is
ISO 6336-1's ``c' ~ 14 N/(mm um)`` per unit face width (``k ~ 1.4e10 N/m^2 * b``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from tribo_common.validation import FieldError, require_positive


def _check_contact_ratio(contact_ratio: float) -> None:
    if not (math.isfinite(contact_ratio) and contact_ratio >= 1.0):
        raise FieldError("contact_ratio", contact_ratio, "expected a finite number >= 1")


def fluctuation_from_contact_ratio(contact_ratio: float) -> float:
    """Relative first-harmonic amplitude ``2 sin(pi d) / (pi eps)`` of the mesh stiffness.

    Parameters
    ----------
    contact_ratio : float
        Transverse contact ratio ``eps >= 1``.

    Returns
    -------
    float
        Mesh-frequency fluctuation, fraction of the mean (module docstring).

    Examples
    --------
    >>> round(fluctuation_from_contact_ratio(1.5), 6)     # 2 / (1.5 pi)
    0.424413
    >>> fluctuation_from_contact_ratio(2.0) < 1e-16       # always two pairs: constant
    True
    """
    _check_contact_ratio(contact_ratio)
    d = contact_ratio - math.floor(contact_ratio)
    return 2.0 * math.sin(math.pi * d) / (math.pi * contact_ratio)


@dataclass(frozen=True)
class RectangularMeshStiffness:
    """Rectangular-wave mesh stiffness (module docstring).

    Attributes
    ----------
    contact_ratio : float
        Transverse contact ratio ``eps >= 1``.
    pair_stiffness : float
        Stiffness of one tooth pair along the line of action, N/m.

    Examples
    --------
    >>> km = RectangularMeshStiffness(1.6, 4.0e8)
    >>> km.mean, km.minimum, km.maximum
    (640000000.0, 400000000.0, 800000000.0)
    """

    contact_ratio: float
    pair_stiffness: float

    def __post_init__(self) -> None:
        _check_contact_ratio(self.contact_ratio)
        require_positive("pair_stiffness", self.pair_stiffness, "N/m")

    @property
    def pairs(self) -> int:
        """Fewest tooth pairs in contact, ``floor(eps)``."""
        return math.floor(self.contact_ratio)

    @property
    def extra_pair_fraction(self) -> float:
        """Fraction ``d = eps - floor(eps)`` of a mesh cycle with one more pair in contact."""
        return self.contact_ratio - self.pairs

    @property
    def mean(self) -> float:
        """Mean mesh stiffness ``eps k``, N/m."""
        return self.contact_ratio * self.pair_stiffness

    @property
    def minimum(self) -> float:
        """Stiffness with the fewest pairs in contact, N/m."""
        return self.pairs * self.pair_stiffness

    @property
    def maximum(self) -> float:
        """Stiffness with one more pair in contact, N/m (= minimum when ``d = 0``)."""
        return (self.pairs + (self.extra_pair_fraction > 0.0)) * self.pair_stiffness

    def stiffness(self, mesh_angle: float | ArrayLike) -> float | np.ndarray:
        """Mesh stiffness at a mesh angle ``z_1 theta`` (2 pi per mesh cycle), N/m.

        Parameters
        ----------
        mesh_angle : float or array_like
            ``z_1`` times the shaft angle, rad; the cycle starts with the
            ``n + 1``-pair zone.

        Returns
        -------
        float or numpy.ndarray
            Stiffness, N/m.
        """
        u = np.mod(np.asarray(mesh_angle, dtype=float) / (2.0 * math.pi), 1.0)
        k = self.pair_stiffness * (self.pairs + (u < self.extra_pair_fraction))
        return float(k) if np.ndim(k) == 0 else k

    def harmonic_amplitude(self, harmonic: int) -> float:
        """Amplitude ``2 k |sin(h pi d)| / (h pi)`` of harmonic ``h >= 1`` of the wave, N/m."""
        if (isinstance(harmonic, bool) or not isinstance(harmonic, (int, np.integer))
                or harmonic < 1):
            raise FieldError("harmonic", harmonic, "expected an integer >= 1")
        h = int(harmonic)
        return (2.0 * self.pair_stiffness * abs(math.sin(h * math.pi * self.extra_pair_fraction))
                / (h * math.pi))

    @property
    def relative_fluctuation(self) -> float:
        """First harmonic over the mean, see :func:`fluctuation_from_contact_ratio`."""
        return self.harmonic_amplitude(1) / self.mean
