"""The PMSM drive torque: torque-speed curve and torque ripple (docs/design/excitation.md 11.1-11.2).

Mean torque (the torque-speed curve of the motor at full load)::

    T(w) = T_peak          for 0 <= w <= w_b,    w_b = P / T_peak   (base speed)
    T(w) = P / w           for w_b < w <= w_max  (constant power)

and speeds above ``w_max`` are an error. Instantaneous torque with ripple::

    T(t) = T(w) * (1 + A sin(k p theta(t) + phi)),    theta = w t

with ``p`` pole pairs, ``k`` the harmonic order per electrical revolution, ``A``
the amplitude as a fraction of the mean torque and ``phi`` its phase. The ripple
frequency is ``k p w / (2 pi)`` Hz (``k p`` per shaft revolution).

Defaults of the ripple and why (the study gives no ripple data):

* ``harmonic_order = 6``: in a three-phase PMSM the 5th and 7th space
  harmonics of the back-EMF and current interact with the fundamental to give
  the dominant torque ripple at 6 times the electrical frequency; it is the
  classic ripple order of sinusoidally fed PMSMs (cogging, at the least common
  multiple of slots and poles, is not modelled).
* ``pole_pairs = 4``: an 8-pole rotor, the most common choice of traction
  interior PMSMs of this power class; it keeps the electrical fundamental at
  1.4 kHz at 21,000 rpm, within the reach of automotive inverters.
* ``amplitude = 0.05``: well-designed (skewed, distributed-winding) traction
  PMSMs keep the 6th-harmonic ripple at a few per cent of the mean torque;
  5 % (10 % peak to peak) is a representative, slightly conservative value.
* ``phase = 0``: the ripple's reference is arbitrary for a single harmonic.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from tribo_common.excitation import _trig
from tribo_common.validation import FieldError, require_positive, speed_text
from tribo_common.units import RPM

#: Relative tolerance on the maximum speed, so that a speed computed as
#: ``21000 * 2 pi / 60`` in another way than the configuration's value (one ulp
#: apart) is still accepted.
MAX_SPEED_RTOL = 1.0e-12


@dataclass(frozen=True)
class TorqueSpeedCurve:
    """Full-load torque-speed curve of the motor (docs/design/excitation.md 11.1).

    Attributes
    ----------
    peak_torque : float
        Peak torque, held from standstill up to the base speed, N m.
    rated_power : float
        Power held from the base speed up to the maximum speed, W.
    max_speed : float
        Maximum shaft speed, rad/s.

    Examples
    --------
    >>> curve = TorqueSpeedCurve(68.0, 54000.0, 21000 * RPM)
    >>> round(curve.base_speed / RPM, 1)            # P / T_peak, rpm
    7583.3
    >>> curve.mean_torque(5000 * RPM)                # below base speed: peak torque
    68.0
    >>> round(curve.mean_torque(21000 * RPM), 4)     # 54 kW / 2199.115 rad/s, N m
    24.5553
    """

    peak_torque: float
    rated_power: float
    max_speed: float

    def __post_init__(self) -> None:
        require_positive("peak_torque", self.peak_torque, "N m")
        require_positive("rated_power", self.rated_power, "W")
        require_positive("max_speed", self.max_speed, "rad/s")
        reachable = self.peak_torque * self.max_speed
        if self.rated_power > reachable * (1.0 + MAX_SPEED_RTOL):
            raise FieldError(
                "rated_power", self.rated_power,
                f"expected <= peak_torque * max_speed = {reachable:.6g} W (otherwise the "
                f"base speed P / T_peak = {speed_text(self.base_speed)} lies above the "
                f"maximum speed and the rated power is never reached)")

    @property
    def base_speed(self) -> float:
        """Base speed ``P / T_peak``, rad/s."""
        return self.rated_power / self.peak_torque

    def check_speed(self, speed: float) -> float:
        """Return ``speed`` as a float if the motor can run at it, else raise.

        Parameters
        ----------
        speed : float
            Shaft speed, rad/s.

        Raises
        ------
        ValueError
            A :class:`FieldError` naming ``speed``, with the value in rad/s and
            rpm, if it is not finite, negative or above ``max_speed``.
        """
        try:
            w = float(speed)
        except (TypeError, ValueError):
            raise FieldError("speed", speed, "expected a shaft speed in rad/s") from None
        if not math.isfinite(w) or w < 0.0:
            raise FieldError("speed", speed, "expected a finite shaft speed >= 0 rad/s")
        if w > self.max_speed * (1.0 + MAX_SPEED_RTOL):
            raise FieldError("speed", speed,
                             f"expected 0 <= speed <= max_speed = {speed_text(self.max_speed)}",
                             value_text=speed_text(w))
        return w

    def mean_torque(self, speed: float | ArrayLike) -> float | np.ndarray:
        """Mean (full-load) motor torque at a shaft speed, docs/design/excitation.md 11.1.

        Parameters
        ----------
        speed : float or array_like
            Shaft speed(s), rad/s, each in ``[0, max_speed]``.

        Returns
        -------
        float or numpy.ndarray
            Torque, N m (a float for a scalar speed).

        Raises
        ------
        ValueError
            If a speed is negative, not finite or above ``max_speed``.
        """
        if np.ndim(speed) == 0:
            w = self.check_speed(speed)
            return self.peak_torque if w <= self.base_speed else self.rated_power / w
        w = np.asarray(speed, dtype=float)
        for value in (np.min(w), np.max(w)) if w.size else ():
            self.check_speed(value)
        above = w > self.base_speed
        return np.where(above, self.rated_power / np.where(above, w, 1.0), self.peak_torque)

    def power(self, speed: float | ArrayLike) -> float | np.ndarray:
        """Mechanical power ``T(w) w`` on the curve, W."""
        return self.mean_torque(speed) * (float(speed) if np.ndim(speed) == 0
                                          else np.asarray(speed, dtype=float))

    def plot(self, path: str | Path, points: int = 401) -> Path:
        """Plot torque and power against speed (rpm) to an image file.

        Parameters
        ----------
        path : str or Path
            Output file (format from the suffix, e.g. ``.png``).
        points : int
            Number of speeds from 0 to ``max_speed``.

        Returns
        -------
        Path
            The written file.
        """
        import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        w = np.linspace(0.0, self.max_speed, points)
        fig, ax = plt.subplots(figsize=(7.0, 4.0))
        ax.plot(w / RPM, self.mean_torque(w), color="C0")
        ax.set_xlabel("shaft speed [rpm]")
        ax.set_ylabel("mean motor torque [N m]", color="C0")
        ax.axvline(self.base_speed / RPM, color="grey", linestyle=":", linewidth=1.0)
        ax2 = ax.twinx()
        ax2.plot(w / RPM, self.power(w) / 1.0e3, color="C1")
        ax2.set_ylabel("power [kW]", color="C1")
        ax.set_title("PMSM torque-speed curve (base speed dotted)")
        fig.tight_layout()
        path = Path(path)
        fig.savefig(path, dpi=120)
        plt.close(fig)
        return path


@dataclass(frozen=True)
class TorqueRipple:
    """Sinusoidal torque ripple of the PMSM (docs/design/excitation.md 11.2); defaults in the module docstring.

    Attributes
    ----------
    pole_pairs : int
        Number of rotor pole pairs ``p``.
    harmonic_order : int
        Ripple order per electrical revolution ``k``.
    amplitude : float
        Ripple amplitude as a fraction of the mean torque, ``0 <= A < 1``.
    phase : float
        Phase ``phi`` at shaft angle 0, rad.

    Examples
    --------
    >>> ripple = TorqueRipple(pole_pairs=4, harmonic_order=6, amplitude=0.05)
    >>> ripple.order                       # ripple periods per shaft revolution
    24
    >>> round(ripple.frequency(12500 * RPM), 6)   # 24 * 12500 / 60, Hz
    5000.0
    """

    pole_pairs: int = 4
    harmonic_order: int = 6
    amplitude: float = 0.05
    phase: float = 0.0

    def __post_init__(self) -> None:
        for name in ("pole_pairs", "harmonic_order"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise FieldError(name, value, "expected an integer >= 1")
        if not (math.isfinite(self.amplitude) and 0.0 <= self.amplitude < 1.0):
            raise FieldError("amplitude", self.amplitude,
                             "expected a fraction of the mean torque, 0 <= amplitude < 1")
        if not math.isfinite(self.phase):
            raise FieldError("phase", self.phase, "expected a finite angle, rad")

    @property
    def order(self) -> int:
        """Ripple periods per shaft revolution, ``k p``."""
        return int(self.harmonic_order) * int(self.pole_pairs)

    def frequency(self, speed: float) -> float:
        """Ripple frequency ``k p w / (2 pi)`` at shaft speed ``speed`` (rad/s), Hz."""
        return self.order * speed / (2.0 * math.pi)

    def factor(self, shaft_angle: float | ArrayLike) -> float | np.ndarray:
        """Instantaneous-to-mean torque ratio ``1 + A sin(k p theta + phi)``.

        Parameters
        ----------
        shaft_angle : float or array_like
            Shaft (mechanical) angle ``theta``, rad.

        Returns
        -------
        float or numpy.ndarray
            Dimensionless factor.

        Examples
        --------
        >>> TorqueRipple(4, 6, 0.05).factor(math.pi / 48)   # sin(24 pi / 48) = 1
        1.05
        """
        if np.ndim(shaft_angle) == 0:
            return 1.0 + self.amplitude * math.sin(self.order * shaft_angle + self.phase)
        angle = np.asarray(shaft_angle, dtype=float)
        phase = (self.order * angle + self.phase).ravel()
        return (1.0 + self.amplitude * _trig.sin(phase)).reshape(angle.shape)
