"""Spur gear pair: involute geometry, contact ratio, mesh frequency, mesh forces.

docs/design/excitation.md 11.3-11.5, system.md 1.4. External spur pair (helix angle 0), standard centre
distance (no profile shift: the preset's tip diameters are ``m (z + 2)``).

Geometry (textbook involute relations, e.g. Niemann/Winter, ISO 21771)::

    r   = z m / 2                  pitch radius
    r_b = r cos(alpha)             base radius
    a   = r_1 + r_2                centre distance
    p_b = pi m cos(alpha)          base pitch
    eps = (sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a sin(alpha)) / p_b

``eps`` is the transverse contact ratio from the tip radii ``r_a``. The
"active root" diameters of the study (65 mm, 202 mm) are kept as data but do
not bound the path of contact here: with them as limits the preset's path of
contact would be 8.7 mm, a contact ratio of 0.74 < 1, impossible for a working
pair, whereas the mating tips engage the pinion at 63.95 mm and the wheel at
198.6 mm (:attr:`GearPair.start_of_active_profile_diameters`). They are only
checked to lie below the pitch circle.

Mesh forces and sign convention (docs/design/excitation.md 11.3), the force the wheel exerts on the
pinion, in the shaft frame (x axis, y horizontal = tangential, z vertical =
radial):

* the shaft turns in the sense in which the roller angles of docs/design/system.md 1.3
  grow, from +z towards +y (``shaft_angle = speed * t``), and the pinion drives;
* the wheel sits below the pinion (its centre on -z), so the pitch point is at
  the bottom of the pinion, where the pinion surface moves towards -y;
* the wheel resists that motion and pushes the pinion away from itself::

      F_y = +F_t = T / r_p                 (tangential, along +y)
      F_z = +F_r = F_t tan(alpha)          (radial, separating, along +z)

  both positive for a positive driving torque ``T``; their moment about the
  shaft axis is ``F_t r_p = T``, opposing the rotation.

Mesh fluctuation: the study replaced its transmission model's forces by
sinusoids of the same magnitude and frequency. Here both components are
modulated by ``1 + b sin(z_1 theta + phi_m)`` at the mesh frequency
``f_m = z_1 w / (2 pi)`` (= ``z_1 n / 60`` with n in rpm); ``b`` is the amplitude
as a fraction of the mean force. The modulation multiplies the instantaneous
force, so the fluctuation scales with the load (as the loaded transmission error
of a linear mesh does) and the motor ripple produces the physical sidebands
``f_m +- f_ripple`` of amplitude ``a b / 2`` of the mean force.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from tribo_common.excitation import _trig
from tribo_common.validation import FieldError, require_positive

#: Relative tolerance for "same module" and absolute (rad) for "same pressure angle".
MATCH_RTOL = 1.0e-9


def pitch_radius(teeth: int, module: float) -> float:
    """Pitch (reference) radius ``r = z m / 2`` of a spur gear, m.

    >>> round(pitch_radius(17, 0.004), 12)
    0.034
    """
    return teeth * module / 2.0


def base_radius(pitch_radius: float, pressure_angle: float) -> float:
    """Base-circle radius ``r_b = r cos(alpha)``, m.

    >>> round(base_radius(0.034, math.radians(20.0)) * 1e3, 4)   # mm
    31.9495
    """
    return pitch_radius * math.cos(pressure_angle)


def transverse_contact_ratio(tip_radius_1: float, base_radius_1: float,
                             tip_radius_2: float, base_radius_2: float,
                             centre_distance: float, pressure_angle: float,
                             module: float) -> float:
    """Transverse contact ratio of an external spur pair (textbook formula).

    ``eps = (sqrt(ra1^2 - rb1^2) + sqrt(ra2^2 - rb2^2) - a sin(alpha)) / (pi m cos(alpha))``

    Parameters
    ----------
    tip_radius_1, base_radius_1, tip_radius_2, base_radius_2 : float
        Tip and base radii of pinion (1) and wheel (2), m.
    centre_distance : float
        Operating centre distance ``a``, m.
    pressure_angle : float
        Operating pressure angle ``alpha``, rad.
    module : float
        Module ``m``, m.

    Returns
    -------
    float
        Mean number of tooth pairs in contact, dimensionless.

    Examples
    --------
    The preset pair (17/51 teeth, m = 4 mm, 20 deg, tips 76 and 212 mm):

    >>> a20 = math.radians(20.0)
    >>> round(transverse_contact_ratio(0.038, 0.034 * math.cos(a20), 0.106,
    ...                                0.102 * math.cos(a20), 0.136, a20, 0.004), 4)
    1.6364
    """
    approach_and_recess = (math.sqrt(tip_radius_1**2 - base_radius_1**2)
                           + math.sqrt(tip_radius_2**2 - base_radius_2**2)
                           - centre_distance * math.sin(pressure_angle))
    return approach_and_recess / (math.pi * module * math.cos(pressure_angle))


def mesh_frequency(teeth: int, speed: float) -> float:
    """Tooth-mesh frequency ``f_m = z w / (2 pi)`` of a gear turning at ``speed`` rad/s, Hz.

    >>> round(mesh_frequency(17, 12500 * 2 * math.pi / 60), 6)   # 17 * 12500 / 60
    3541.666667
    """
    return teeth * speed / (2.0 * math.pi)


@dataclass(frozen=True)
class SpurGear:
    """One spur gear from its geometry.

    Attributes
    ----------
    teeth : int
        Number of teeth ``z``.
    module : float
        Module ``m``, m.
    pressure_angle : float
        Reference pressure angle ``alpha``, rad.
    tip_diameter : float
        Active tip diameter ``d_a``, m.
    root_diameter : float
        Active root diameter (data only, see module docstring), m.
    width : float
        Face width, m.

    Examples
    --------
    >>> pinion = SpurGear(17, 0.004, math.radians(20.0), 0.076, 0.065, 0.035)
    >>> round(pinion.pitch_diameter, 12), round(pinion.base_pitch * 1e3, 4)
    (0.068, 11.8085)
    """

    teeth: int
    module: float
    pressure_angle: float
    tip_diameter: float
    root_diameter: float
    width: float

    def __post_init__(self) -> None:
        if (isinstance(self.teeth, bool) or not isinstance(self.teeth, (int, np.integer))
                or self.teeth < 1):
            raise FieldError("teeth", self.teeth, "expected an integer >= 1")
        require_positive("module", self.module, "m")
        if not (math.isfinite(self.pressure_angle) and 0.0 < self.pressure_angle < math.pi / 2):
            raise FieldError("pressure_angle", self.pressure_angle,
                             "expected an angle in rad, 0 < pressure_angle < pi/2 "
                             "(20 deg = 0.349 rad)")
        require_positive("tip_diameter", self.tip_diameter, "m")
        require_positive("root_diameter", self.root_diameter, "m")
        require_positive("width", self.width, "m")
        d = self.pitch_diameter
        if not self.tip_diameter > d:
            raise FieldError("tip_diameter", self.tip_diameter,
                             f"expected > the pitch diameter z m = {d:.6g} m")
        if not self.root_diameter < d:
            raise FieldError("root_diameter", self.root_diameter,
                             f"expected < the pitch diameter z m = {d:.6g} m")

    @property
    def pitch_radius(self) -> float:
        """Pitch radius ``z m / 2``, m."""
        return pitch_radius(self.teeth, self.module)

    @property
    def pitch_diameter(self) -> float:
        """Pitch diameter ``z m``, m."""
        return self.teeth * self.module

    @property
    def base_radius(self) -> float:
        """Base radius ``r cos(alpha)``, m."""
        return base_radius(self.pitch_radius, self.pressure_angle)

    @property
    def tip_radius(self) -> float:
        """Tip radius, m."""
        return self.tip_diameter / 2.0

    @property
    def base_pitch(self) -> float:
        """Base (normal) pitch ``pi m cos(alpha)``, m."""
        return math.pi * self.module * math.cos(self.pressure_angle)

    @property
    def tip_involute_length(self) -> float:
        """Length of line of action from the base-circle tangent point to the tip circle,
        ``sqrt(r_a^2 - r_b^2)``, m."""
        return math.sqrt(self.tip_radius**2 - self.base_radius**2)


@dataclass(frozen=True)
class GearPair:
    """External spur gear pair: pinion (on the shaft, driving) and wheel.

    Checks that the two gears can mesh: same module and pressure angle, no
    involute interference (neither tip passes the other gear's base-circle
    tangent point) and a transverse contact ratio of at least 1.

    Attributes
    ----------
    pinion : SpurGear
        Gear on the modelled shaft.
    wheel : SpurGear
        Mating gear.

    Examples
    --------
    >>> a20 = math.radians(20.0)
    >>> pair = GearPair(SpurGear(17, 0.004, a20, 0.076, 0.065, 0.035),
    ...                 SpurGear(51, 0.004, a20, 0.212, 0.202, 0.030))
    >>> round(pair.centre_distance, 12), round(pair.contact_ratio, 4)
    (0.136, 1.6364)
    """

    pinion: SpurGear
    wheel: SpurGear

    def __post_init__(self) -> None:
        p, w = self.pinion, self.wheel
        if abs(w.module - p.module) > MATCH_RTOL * p.module:
            raise FieldError("wheel.module", w.module,
                             f"expected the pinion's module {p.module!r} m")
        if abs(w.pressure_angle - p.pressure_angle) > MATCH_RTOL:
            raise FieldError("wheel.pressure_angle", w.pressure_angle,
                             f"expected the pinion's pressure angle {p.pressure_angle!r} rad")
        line = self.line_of_action_length
        for name, gear, mate in (("pinion", p, "wheel"), ("wheel", w, "pinion")):
            if gear.tip_involute_length > line:
                limit = 2.0 * math.hypot(gear.base_radius, line)
                raise FieldError(f"{name}.tip_diameter", gear.tip_diameter,
                                 f"expected <= {limit:.6g} m: a larger tip passes the "
                                 f"{mate}'s base-circle tangent point (involute interference)")
        if self.contact_ratio < 1.0:
            raise FieldError("pinion.tip_diameter", p.tip_diameter,
                             f"expected tip diameters (wheel.tip_diameter = "
                             f"{w.tip_diameter!r} m) giving a transverse contact ratio "
                             f">= 1, got {self.contact_ratio:.4f}")

    @property
    def module(self) -> float:
        """Module, m."""
        return self.pinion.module

    @property
    def pressure_angle(self) -> float:
        """Pressure angle, rad."""
        return self.pinion.pressure_angle

    @property
    def ratio(self) -> float:
        """Gear ratio ``z_2 / z_1``."""
        return self.wheel.teeth / self.pinion.teeth

    @property
    def centre_distance(self) -> float:
        """Standard centre distance ``r_1 + r_2``, m."""
        return self.pinion.pitch_radius + self.wheel.pitch_radius

    @property
    def line_of_action_length(self) -> float:
        """Distance ``a sin(alpha)`` between the base-circle tangent points T1 T2, m."""
        return self.centre_distance * math.sin(self.pressure_angle)

    @property
    def path_of_contact(self) -> float:
        """Length of the path of contact between the two tip circles, m."""
        return (self.pinion.tip_involute_length + self.wheel.tip_involute_length
                - self.line_of_action_length)

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio (textbook formula, see :func:`transverse_contact_ratio`)."""
        return transverse_contact_ratio(self.pinion.tip_radius, self.pinion.base_radius,
                                        self.wheel.tip_radius, self.wheel.base_radius,
                                        self.centre_distance, self.pressure_angle, self.module)

    @property
    def start_of_active_profile_diameters(self) -> tuple[float, float]:
        """Diameters (pinion, wheel) where the mating tip starts contact, m."""
        line = self.line_of_action_length
        d1 = 2.0 * math.hypot(self.pinion.base_radius, line - self.wheel.tip_involute_length)
        d2 = 2.0 * math.hypot(self.wheel.base_radius, line - self.pinion.tip_involute_length)
        return d1, d2

    @property
    def face_width(self) -> float:
        """Common face width, the smaller of the two widths, m."""
        return min(self.pinion.width, self.wheel.width)

    def mesh_frequency(self, speed: float) -> float:
        """Mesh frequency at pinion (shaft) speed ``speed`` rad/s, Hz."""
        return mesh_frequency(self.pinion.teeth, speed)

    def mesh_forces(self, torque: float | ArrayLike, shaft_angle: float | ArrayLike = 0.0,
                    fluctuation: float = 0.0, phase: float = 0.0
                    ) -> tuple[float | np.ndarray, float | np.ndarray]:
        """Tangential and radial mesh forces on the pinion (docs/design/excitation.md 11.3).

        ``F_t = T / r_p (1 + b sin(z_1 theta + phi_m))``, ``F_r = F_t tan(alpha)``,
        signs as in the module docstring (both along +y and +z for T > 0).

        Parameters
        ----------
        torque : float or array_like
            Instantaneous pinion torque ``T``, N m.
        shaft_angle : float or array_like
            Shaft angle ``theta``, rad (broadcast against ``torque``).
        fluctuation : float
            Amplitude ``b`` of the mesh-frequency fluctuation, fraction of the force.
        phase : float
            Phase ``phi_m`` of the fluctuation, rad.

        Returns
        -------
        (F_t, F_r) : tuple of float or numpy.ndarray
            Force along y and along z, N.

        Examples
        --------
        >>> a20 = math.radians(20.0)
        >>> pair = GearPair(SpurGear(17, 0.004, a20, 0.076, 0.065, 0.035),
        ...                 SpurGear(51, 0.004, a20, 0.212, 0.202, 0.030))
        >>> ft, fr = pair.mesh_forces(68.0)               # 68 / 0.034, 2000 tan 20 deg
        >>> round(ft, 6), round(fr, 4)
        (2000.0, 727.9405)
        """
        rp, z = self.pinion.pitch_radius, self.pinion.teeth
        tan_alpha = math.tan(self.pressure_angle)
        if np.ndim(torque) == 0 and np.ndim(shaft_angle) == 0:
            ft = torque / rp * (1.0 + fluctuation * math.sin(z * shaft_angle + phase))
            return ft, ft * tan_alpha
        t, angle = np.broadcast_arrays(np.asarray(torque, dtype=float),
                                       np.asarray(shaft_angle, dtype=float))
        arg = (z * angle + phase).ravel()
        ft = t / rp * (1.0 + fluctuation * _trig.sin(arg)).reshape(t.shape)
        return ft, ft * tan_alpha
