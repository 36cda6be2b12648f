"""Validity bounds of the bearing model: speed, load and displacement.

Inputs outside these bounds are not bearing states the model describes, and the
solvers would still "converge" on them (a 3,365 um film at 1e9 rpm, a 334 mm
displacement under 1e9 N). The CLI (``tribosim bearing``) and the bearing service
reject them as bad input with a message naming the field, the value and the bound.

Bounds (from the model's assumptions):

* speed: ``n d_m <= MAX_SPEED_DM`` (2.0e6 mm rpm). The film law is the isothermal,
  fully flooded Dowson-Toyoda line-contact formula and the contact model ignores the
  rollers' centrifugal load; both stop describing an oil-lubricated cylindrical
  roller bearing well beyond the speed factors such bearings run at (about 1e6 mm rpm
  grease, up to 2e6 mm rpm with oil jet). For the preset (d_m = 60 mm) this is
  33,333 rpm, 1.6 times the motor's maximum speed.
* load: ``|F| <= C_0``, the ISO 76 basic static load rating of a radial roller
  bearing, ``C_0 = 44 (1 - D cos(alpha)/d_m) Z l_we D cos(alpha)`` (N, mm; alpha = 0),
  the load at which the most loaded contact reaches 4,000 MPa and permanent
  deformation begins: beyond it the elastic (Hertz / power-fit) contact law does not
  hold. For the preset, C_0 = 77.5 kN.
* displacement: ``|y|, |z| <= max_abs_displacement`` of the service (default 1e-4 m,
  fifty times the largest elastic approach of the preset, about 2 um).
* velocity: ``|ydot|, |zdot| <= max_abs_velocity`` of the service (default
  ``2 pi f_N max_abs_displacement`` = 62.8 m/s with f_N = 100 kHz): a race that swings
  over the whole accepted displacement at the Nyquist frequency of the preset's 5 us
  step, the fastest motion a step-based peer can represent. A run of the preset at the
  motor's top speed (21,000 rpm) moves the seats at most 1e-3 m/s; a velocity beyond
  the bound is a broken peer (or a unit error), as a displacement beyond its bound is.
  Without it, ``ydot = 1e6 m/s`` was answered ``F_y = -9.5e9 N`` with ``STATUS_OK``.
* the answer: the radial force of a bearing must stay within ``C_0`` (above):
  a state inside the displacement and velocity bounds may still ask for more (131,953 N
  at ``y = 1e-4 m``), and that force is outside the contact law's range as a load given
  to ``tribosim bearing`` is. The service answers it with ``STATUS_BAD_INPUT`` naming
  the bearing, the force and ``C_0``.

Every value in a message is printed as a plain float (``inf``, ``1e-05``), never as a
NumPy repr.
"""
from __future__ import annotations

import math

import numpy as np

from .kinematics_input import state_arrays

#: Largest speed factor n d_m the model is used for, mm rpm.
MAX_SPEED_DM = 2.0e6
#: Default largest |y|, |z| of a bearing state accepted by the service, m.
MAX_ABS_DISPLACEMENT = 1.0e-4
#: Highest frequency of a race motion the default velocity bound allows for, Hz: the
#: Nyquist frequency 1 / (2 h) of the preset's time step h = 5 us.
MOTION_FREQUENCY_LIMIT = 1.0e5
#: Default largest |ydot|, |zdot| accepted by the service, m/s:
#: 2 pi MOTION_FREQUENCY_LIMIT MAX_ABS_DISPLACEMENT (62.8 m/s).
MAX_ABS_VELOCITY = 2.0 * math.pi * MOTION_FREQUENCY_LIMIT * MAX_ABS_DISPLACEMENT
_RPM = 2.0 * math.pi / 60.0   # rad/s per rpm


def max_speed(pitch_diameter: float) -> float:
    """Largest shaft speed, rad/s, for a pitch diameter d_m (m): n d_m = MAX_SPEED_DM.

    >>> round(max_speed(0.060) / _RPM)
    33333
    """
    return MAX_SPEED_DM / (pitch_diameter * 1e3) * _RPM


def static_load_rating(roller_diameter: float, pitch_diameter: float, roller_count: int,
                       effective_length: float) -> float:
    """ISO 76 basic static load rating C_0 of a radial roller bearing (alpha = 0), N.

    Inputs in m; ``C_0 = 44 (1 - D/d_m) Z l_we D`` with D, l_we in mm.

    >>> round(static_load_rating(0.0088, 0.060, 17, 0.0138))
    77514
    """
    d_mm, l_mm = roller_diameter * 1e3, effective_length * 1e3
    return 44.0 * (1.0 - roller_diameter / pitch_diameter) * roller_count * l_mm * d_mm


def bounds_of(params) -> tuple[float, float]:
    """(max speed rad/s, max load N) of a :class:`BearingParameters`."""
    b = params.bearing
    return (max_speed(b.pitch_diameter),
            static_load_rating(b.roller_diameter, b.pitch_diameter, b.roller_count,
                               b.contact.active_length))


def check_speed(name: str, speed: float, limit: float) -> None:
    """ValueError unless |speed| <= limit (rad/s); NaN and the sign are left to the model's checks."""
    values = np.atleast_1d(np.asarray(speed, dtype=float))
    over = np.abs(values) > limit
    if over.any():
        i = int(np.argmax(over))
        where = f"[{i}]" if values.size > 1 or np.ndim(speed) else ""
        raise ValueError(f"{name}{where} = {float(values[i])!r} rad/s ({values[i] / _RPM:.0f} rpm): "
                         f"expected at most {limit:.6g} rad/s ({limit / _RPM:.0f} rpm), the "
                         f"model's speed limit n d_m <= {MAX_SPEED_DM:.3g} mm rpm")


def check_load(name: str, fy: float, fz: float, limit: float) -> None:
    """ValueError unless the radial load |(fy, fz)| (N) is at most ``limit`` (C_0)."""
    fy, fz = float(fy), float(fz)
    magnitude = math.hypot(fy, fz)
    if math.isnan(magnitude):
        return                      # NaN is left to the solver's own check (names the field)
    if not magnitude <= limit:
        raise ValueError(f"{name} = ({fy!r}, {fz!r}) N, |F| = {magnitude:.6g} N: expected at "
                         f"most the static load rating C_0 = {limit:.6g} N (ISO 76; beyond "
                         f"it the elastic contact law does not hold)")


def check_forces(force: np.ndarray, limit: float) -> None:
    """ValueError unless every bearing's radial force ``force[b] = (F_y, F_z)`` (N) of an
    answer is within ``limit`` (C_0), naming the bearing.

    >>> check_forces(np.array([[-100.0, 20.0], [5.0, 0.0]]), 77514.0)
    >>> check_forces(np.array([[-1.2e5, 0.0]]), 77514.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: forces[0] = (-120000.0, 0.0) N, |F| = 120000 N: expected at most the static load ...
    """
    f = np.asarray(force, dtype=np.float64).reshape(-1, 2).tolist()
    if all(math.hypot(fy, fz) <= limit for fy, fz in f):   # plain floats: 1 us, not 4
        return
    for b, (fy, fz) in enumerate(f):
        check_load(f"forces[{b}]", fy, fz, limit)


#: Rows of the bounded fields in a request's 6 x n state (kinematics_input order).
_BOUNDED = (("y", 0, "m", "max_abs_displacement"), ("z", 1, "m", "max_abs_displacement"),
            ("ydot", 2, "m/s", "max_abs_velocity"), ("zdot", 3, "m/s", "max_abs_velocity"))


class StateLimits:
    """The bounds a request's kinematics must keep (the service's parameters).

    Parameters
    ----------
    displacement : float
        Largest |y|, |z|, m (``max_abs_displacement``).
    velocity : float
        Largest |ydot|, |zdot|, m/s (``max_abs_velocity``).
    speed : float
        Largest shaft speed, rad/s (:func:`max_speed`).

    Examples
    --------
    >>> from tribo_common.bearing_exchange import BearingKinematicsSample
    >>> lim = StateLimits(1e-4, 62.8, 3490.0)
    >>> z = np.zeros(2)
    >>> lim.check(BearingKinematicsSample(0, 0.0, np.array([1e-6, 0.0]), z, z, z, z + 1000.0, z))
    >>> lim.check(BearingKinematicsSample(0, 0.0, z, z, np.array([0.0, 1e6]), z, z, z))
    Traceback (most recent call last):
    ...
    ValueError: kinematics.ydot[1] = 1000000.0 m/s: expected |ydot| <= 62.8 m/s (max_abs_velocity)
    >>> lim.check(BearingKinematicsSample(0, 0.0, np.array([np.inf, 0.0]), z, z, z, z, z))
    Traceback (most recent call last):
    ...
    ValueError: kinematics.y[0] = inf: expected a finite number
    """

    def __init__(self, displacement: float, velocity: float, speed: float) -> None:
        self.displacement = float(displacement)
        self.velocity = float(velocity)
        self.speed = float(speed)

    def _within(self, kin) -> bool:
        """True when every value is finite and within its bound (the common case: plain
        float comparisons over the few bearings, 2 us against 14 us for the same test
        with NumPy arrays); False sends :meth:`check` to its naming path."""
        d, v, w, inf = self.displacement, self.velocity, self.speed, math.inf
        try:
            if not len(kin.y):
                return False
            for y, z, yd, zd, s, a in zip(kin.y.tolist(), kin.z.tolist(), kin.ydot.tolist(),
                                          kin.zdot.tolist(), kin.shaft_speed.tolist(),
                                          kin.shaft_angle.tolist(), strict=True):
                if not (-d <= y <= d and -d <= z <= d and -v <= yd <= v and -v <= zd <= v
                        and 0.0 <= s <= w and -inf < a < inf):
                    return False
        except (AttributeError, TypeError, ValueError):
            return False
        return True

    def check(self, kin) -> None:
        """ValueError naming the field, the value and the bound of the first value that
        is not finite, out of its bound, or of a wrong shape (the model's own checks,
        :func:`.kinematics_input.state_arrays`, come first: an infinite displacement is
        "not a finite number", not "out of range")."""
        if self._within(kin):
            return

        arrays = state_arrays(kin)           # raises for NaN, inf, shapes, negative speed
        for name, row, unit, parameter in _BOUNDED:
            limit = self.displacement if row < 2 else self.velocity
            values = arrays[row]
            over = np.abs(values) > limit
            if over.any():
                i = int(np.argmax(over))
                raise ValueError(f"kinematics.{name}[{i}] = {float(values[i])!r} {unit}: "
                                 f"expected |{name}| <= {limit:.6g} {unit} ({parameter})")
        check_speed("kinematics.shaft_speed", arrays[4], self.speed)
