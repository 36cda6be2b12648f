"""The excitation at the pinion node: ``excitation(t)`` (docs/design/excitation.md).

One interface for two sources:

* analytic: the PMSM's mean torque from its torque-speed curve at the imposed
  speed, with ripple (:mod:`tribo_common.excitation.motor`), and the spur mesh forces
  from the instantaneous torque with a mesh-frequency fluctuation
  (:mod:`tribo_common.excitation.gear`);
* tabulated: forces and torque from an external transmission model, read from
  a CSV file (:mod:`tribo_common.excitation.tabulated`).

Conventions, for both sources:

* the shaft speed ``w`` (rad/s) is imposed and constant for a run; the shaft
  angle is ``theta = w t`` (not wrapped), growing in the sense of the roller
  angles of docs/design/system.md 1.3 (from +z towards +y);
* ``force_y = mesh_force_tangential`` and ``force_z = mesh_force_radial``: the
  force the wheel exerts on the pinion (sign convention in
  :mod:`tribo_common.excitation.gear`; both positive for a driving torque);
* ``torque_x = motor_torque``: the instantaneous motor (driving) torque,
  positive in the sense of rotation. The mesh force acts at the pinion node,
  on the axis; its moment about the axis, ``F_t r_p``, which balances the
  torque on average, is not added to ``torque_x``;
* tabulated: ``motor_torque = torque_x`` of the table, ``motor_torque_mean`` its
  time average over the table.

:meth:`Excitation.sample` (one step, scalar ``math`` operations, constants
precomputed) and :meth:`Excitation.evaluate` (arrays) use the same operations in
the same order and give identical numbers.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from tribo_common.excitation import _trig
from tribo_common.validation import FieldError
from tribo_common.excitation_exchange import ExcitationSample
from tribo_common.excitation.parameters import ExcitationParameters
from tribo_common.excitation.series import ExcitationSeries
from tribo_common.excitation.tabulated import ExcitationTable


class _AnalyticSource:
    """Motor torque with ripple and mesh forces with fluctuation, constants precomputed."""

    def __init__(self, parameters: ExcitationParameters, speed: float) -> None:
        curve = parameters.motor.torque_curve()
        ripple = parameters.motor.ripple.torque_ripple()
        pair = parameters.gear.pair()
        self.mean_torque = float(curve.mean_torque(speed))
        self._a = float(ripple.amplitude)
        self._k_ripple = float(ripple.order)
        self._phi_ripple = float(ripple.phase)
        self._rp = float(pair.pinion.pitch_radius)
        self._b = float(parameters.gear.fluctuation_amplitude)
        self._k_mesh = float(pair.pinion.teeth)
        self._phi_mesh = float(parameters.gear.mesh_phase)
        self._tan_alpha = math.tan(pair.pressure_angle)

    def value(self, time: float, angle: float) -> tuple[float, float, float]:
        """``(motor_torque, F_t, F_r)`` at one instant (N m, N, N)."""
        torque = self.mean_torque * (1.0 + self._a * math.sin(self._k_ripple * angle
                                                              + self._phi_ripple))
        ft = torque / self._rp * (1.0 + self._b * math.sin(self._k_mesh * angle + self._phi_mesh))
        return torque, ft, ft * self._tan_alpha

    def values(self, time: np.ndarray, angle: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Array version of :meth:`value` (same operations, same order)."""
        torque = self.mean_torque * (1.0 + self._a * _trig.sin(self._k_ripple * angle
                                                               + self._phi_ripple))
        ft = torque / self._rp * (1.0 + self._b * _trig.sin(self._k_mesh * angle + self._phi_mesh))
        return torque, ft, ft * self._tan_alpha


class _TabulatedSource:
    """Forces and torque from an :class:`ExcitationTable`."""

    def __init__(self, table: ExcitationTable) -> None:
        self.table = table
        self.mean_torque = table.mean_torque
        self._value = table.value

    def value(self, time: float, angle: float) -> tuple[float, float, float]:
        """``(torque_x, force_y, force_z)`` of the table at ``time``."""
        fy, fz, tx = self._value(time)
        return tx, fy, fz

    def values(self, time: np.ndarray, angle: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Array version of :meth:`value`."""
        fy, fz, tx = self.table.evaluate(time)
        return tx, fy, fz


class Excitation:
    """Forces and torque at the pinion node, shaft speed and angle, against time.

    Parameters
    ----------
    parameters : ExcitationParameters
        Motor, gear pair and shaft speed.
    speed : float, optional
        Shaft speed, rad/s, overriding ``parameters.speed`` (e.g. in a sweep);
        checked against the motor's maximum speed.

    Raises
    ------
    ValueError
        If the speed is negative or above the motor's maximum speed (message
        naming ``speed``, in rad/s and rpm).
    """

    def __init__(self, parameters: ExcitationParameters, speed: float | None = None) -> None:
        if speed is not None:
            parameters = parameters.with_speed(speed)
        self.parameters: ExcitationParameters | None = parameters
        self.table: ExcitationTable | None = None
        self._setup(_AnalyticSource(parameters, parameters.speed), parameters.speed)

    @classmethod
    def tabulated(cls, table: ExcitationTable, speed: float,
                  parameters: ExcitationParameters | None = None) -> Excitation:
        """An excitation whose forces and torque come from a table.

        Parameters
        ----------
        table : ExcitationTable
            Forces and torque at the pinion node against time.
        speed : float
            Imposed shaft speed (for ``shaft_speed`` and ``shaft_angle``), rad/s.
        parameters : ExcitationParameters, optional
            Motor and gear data kept for reference; when given the speed is
            checked against the motor's maximum speed.
        """
        self = cls.__new__(cls)
        if parameters is not None:
            parameters = parameters.with_speed(speed)
            speed = parameters.speed
        else:
            try:
                speed = float(speed)
            except (TypeError, ValueError):
                raise FieldError("speed", speed, "expected a shaft speed in rad/s") from None
            if not (math.isfinite(speed) and speed >= 0.0):
                raise FieldError("speed", speed, "expected a finite shaft speed >= 0 rad/s")
        self.parameters = parameters
        self.table = table
        self._setup(_TabulatedSource(table), speed)
        return self

    @classmethod
    def from_config(cls, raw: Mapping[str, Any], *, speed: float | None = None,
                    base_dir: str | Path | None = None) -> Excitation:
        """Build from a configuration dict (sections ``motor``, ``gear``, ``simulation``).

        With ``gear.table`` set, the forces and torque come from that CSV file
        (a relative path is taken relative to ``base_dir``, default the current
        directory); otherwise from the analytic model.

        Parameters
        ----------
        raw : mapping
            Configuration sections (``tribosim.config.load_yaml``).
        speed : float, optional
            Shaft speed, rad/s, instead of ``simulation.speed`` (then not read).
        base_dir : str or Path, optional
            Directory of the configuration file.

        Raises
        ------
        ValueError
            Naming each bad field (``section.field = value: expected ...``).
        """
        return cls.from_parameters(ExcitationParameters.from_config(raw, speed=speed),
                                   base_dir=base_dir)

    @classmethod
    def from_parameters(cls, parameters: ExcitationParameters, *, speed: float | None = None,
                        base_dir: str | Path | None = None) -> Excitation:
        """Build from validated parameters: analytic, or tabulated with ``gear.table`` set.

        Parameters
        ----------
        parameters : ExcitationParameters
            Motor, gear pair and shaft speed.
        speed : float, optional
            Shaft speed, rad/s, instead of ``parameters.speed`` (checked against the
            motor's maximum speed).
        base_dir : str or Path, optional
            Directory a relative ``gear.table.file`` is taken from (default the
            current directory).

        Raises
        ------
        ValueError
            If the table file is missing or unreadable (naming ``gear.table.file``),
            or the speed is out of range.
        """
        if speed is not None:
            parameters = parameters.with_speed(speed)
        spec = parameters.gear.table
        if spec is None:
            return cls(parameters)
        path = Path(spec.file)
        if not path.is_absolute():
            path = Path(base_dir if base_dir is not None else ".") / path
        if not path.is_file():
            raise ValueError(f"gear.table.file = {spec.file!r}: expected an existing CSV file "
                             f"(looked for {str(path.resolve())!r})")
        try:
            table = ExcitationTable.read_csv(path, periodic=spec.periodic, period=spec.period)
        except ValueError as exc:
            raise ValueError(f"gear.table.file = {spec.file!r}: {exc}") from None
        return cls.tabulated(table, parameters.speed, parameters)

    def _setup(self, source: _AnalyticSource | _TabulatedSource, speed: float) -> None:
        self._source = source
        self._value = source.value
        self._speed = float(speed)
        self._mean_torque = float(source.mean_torque)

    @property
    def kind(self) -> str:
        """``"analytic"`` or ``"tabulated"``."""
        return "tabulated" if self.table is not None else "analytic"

    @property
    def speed(self) -> float:
        """Imposed shaft speed, rad/s."""
        return self._speed

    @property
    def mean_torque(self) -> float:
        """Mean motor torque (curve value, or the table's time average), N m."""
        return self._mean_torque

    @property
    def mesh_frequency(self) -> float | None:
        """Mesh frequency ``z_1 w / (2 pi)``, Hz (None without gear parameters)."""
        if self.parameters is None:
            return None
        return self.parameters.gear.pair().mesh_frequency(self._speed)

    @property
    def ripple_frequency(self) -> float | None:
        """Torque-ripple frequency ``k p w / (2 pi)``, Hz (None without motor parameters)."""
        if self.parameters is None:
            return None
        return self.parameters.motor.ripple.torque_ripple().frequency(self._speed)

    def sample(self, step: int, time: float) -> ExcitationSample:
        """The excitation at one step (the per-step exchange of the co-simulation).

        Parameters
        ----------
        step : int
            Step index, 0-based.
        time : float
            Simulation time, s.

        Returns
        -------
        ExcitationSample
            Identical numbers to ``evaluate([time]).sample(0)``.
        """
        speed = self._speed
        angle = speed * time
        torque, ft, fr = self._value(time, angle)
        return ExcitationSample(step, time, speed, angle, self._mean_torque, torque,
                                ft, fr, ft, fr, torque)

    def evaluate(self, time: ArrayLike, step: ArrayLike | None = None) -> ExcitationSeries:
        """The excitation at many times (vectorised).

        Parameters
        ----------
        time : array_like
            Times, s (scalar or 1-D, finite).
        step : array_like of int, optional
            Step indices; default ``0, 1, ..., n - 1``.

        Returns
        -------
        ExcitationSeries
            Arrays of every ExcitationSample field.

        Raises
        ------
        ValueError
            For non-finite or multi-dimensional times, or a step array of another length.
        """
        t = np.array(time, dtype=float, ndmin=1)
        if t.ndim != 1:
            raise FieldError("time", f"array of shape {t.shape}",
                             "expected a scalar or 1-D array, s")
        if not np.all(np.isfinite(t)):
            raise FieldError("time", float(t[~np.isfinite(t)][0]), "expected finite times, s")
        steps = np.arange(t.size) if step is None else np.array(step, ndmin=1)
        if steps.shape != t.shape or not np.issubdtype(steps.dtype, np.integer):
            raise FieldError("step", f"array of shape {steps.shape} ({steps.dtype})",
                             f"expected {t.size} integer step indices, like time")
        angle = self._speed * t
        torque, ft, fr = self._source.values(t, angle)
        ones = np.ones_like(t)
        return ExcitationSeries(step=steps, time=t, shaft_speed=self._speed * ones,
                                shaft_angle=angle, motor_torque_mean=self._mean_torque * ones,
                                motor_torque=torque, mesh_force_tangential=ft,
                                mesh_force_radial=fr, force_y=ft.copy(), force_z=fr.copy(),
                                torque_x=torque.copy())

    __call__ = evaluate
