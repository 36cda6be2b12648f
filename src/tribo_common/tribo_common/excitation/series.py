"""The excitation over many time steps: arrays of every ExcitationSample field.

:class:`ExcitationSeries` is what ``Excitation.evaluate`` returns: one array per
field of :class:`~tribo_common.excitation_exchange.ExcitationSample`, with CSV output
(readable back, and usable as a tabulated excitation), an amplitude spectrum
and a plot.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tribo_common.units import RPM

from tribo_common.excitation_exchange import ExcitationSample

#: Every field with its unit, in ExcitationSample order.
UNITS: dict[str, str] = {
    "step": "-",
    "time": "s",
    "shaft_speed": "rad/s",
    "shaft_angle": "rad",
    "motor_torque_mean": "N m",
    "motor_torque": "N m",
    "mesh_force_tangential": "N",
    "mesh_force_radial": "N",
    "force_y": "N",
    "force_z": "N",
    "torque_x": "N m",
}
assert tuple(UNITS) == tuple(f.name for f in dataclasses.fields(ExcitationSample))


@dataclass(frozen=True, eq=False)
class ExcitationSeries:
    """Excitation at the pinion node at many instants (fields as in ExcitationSample).

    Attributes
    ----------
    step : numpy.ndarray
        Step indices (int64).
    time : numpy.ndarray
        Times, s.
    shaft_speed, shaft_angle : numpy.ndarray
        rad/s, rad.
    motor_torque_mean, motor_torque : numpy.ndarray
        Mean and instantaneous motor torque, N m.
    mesh_force_tangential, mesh_force_radial : numpy.ndarray
        Mesh force along y and z, N.
    force_y, force_z : numpy.ndarray
        Force at the pinion node, N.
    torque_x : numpy.ndarray
        Torque at the pinion node about x, N m.
    """

    step: np.ndarray
    time: np.ndarray
    shaft_speed: np.ndarray
    shaft_angle: np.ndarray
    motor_torque_mean: np.ndarray
    motor_torque: np.ndarray
    mesh_force_tangential: np.ndarray
    mesh_force_radial: np.ndarray
    force_y: np.ndarray
    force_z: np.ndarray
    torque_x: np.ndarray

    def __post_init__(self) -> None:
        n = None
        for name in UNITS:
            arr = np.asarray(getattr(self, name), dtype=np.int64 if name == "step" else float)
            if arr.ndim != 1 or (n is not None and arr.size != n):
                size = "" if n is None else f" of {n} values, like step"
                raise ValueError(f"{name} = array of shape {arr.shape}: expected a 1-D "
                                 f"array{size}")
            n = arr.size
            object.__setattr__(self, name, arr)

    def __len__(self) -> int:
        return int(self.time.size)

    def sample(self, index: int) -> ExcitationSample:
        """The ``index``-th instant as an :class:`ExcitationSample`."""
        values = [getattr(self, name)[index] for name in UNITS]
        return ExcitationSample(int(values[0]), *(float(v) for v in values[1:]))

    def to_csv(self, path: str | Path) -> Path:
        """Write every field to a CSV file, header ``name [unit]``, 17 significant digits.

        The file reads back exactly with :meth:`read_csv` and is a valid table for
        :class:`~tribo_common.excitation.tabulated.ExcitationTable`.
        """
        path = Path(path)
        header = ",".join(f"{name} [{unit}]" for name, unit in UNITS.items())
        columns = [getattr(self, name) for name in UNITS]
        lines = ["# excitation at the pinion node, SI units", header]
        for row in zip(*(c.tolist() for c in columns), strict=True):
            lines.append(",".join([str(row[0]), *(format(v, ".17g") for v in row[1:])]))
        path.write_text("\n".join(lines) + "\n")
        return path

    @classmethod
    def read_csv(cls, path: str | Path) -> ExcitationSeries:
        """Read a file written by :meth:`to_csv`.

        Raises
        ------
        ValueError
            If the header is not the one :meth:`to_csv` writes.
        """
        path = Path(path)
        lines = [line for line in path.read_text().splitlines()
                 if line.strip() and not line.lstrip().startswith("#")]
        expected = ",".join(f"{name} [{unit}]" for name, unit in UNITS.items())
        if not lines or lines[0].strip() != expected:
            raise ValueError(f"excitation series {str(path)!r}: header "
                             f"{lines[0] if lines else ''!r}; expected {expected!r}")
        data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]],
                        dtype=float).reshape(-1, len(UNITS))
        return cls(*(data[:, i] for i in range(len(UNITS))))

    def spectrum(self, field: str = "force_y") -> tuple[np.ndarray, np.ndarray]:
        """Single-sided amplitude spectrum of one field (rectangular window).

        A sinusoid of amplitude ``A`` whose frequency falls on a bin shows as
        ``A`` (DC as the mean): take a record of whole periods.

        Parameters
        ----------
        field : str
            Field name (one of the float fields).

        Returns
        -------
        frequency : numpy.ndarray
            Hz.
        amplitude : numpy.ndarray
            In the field's unit.

        Raises
        ------
        ValueError
            For an unknown field, fewer than 2 samples or non-uniform time steps.
        """
        if field not in UNITS or field == "step":
            raise ValueError(f"field = {field!r}: expected one of {list(UNITS)[1:]}")
        n = len(self)
        if n < 2:
            raise ValueError(f"time: {n} sample(s); expected at least 2 for a spectrum")
        dt = np.diff(self.time)
        if not np.allclose(dt, dt[0], rtol=1e-9, atol=0.0):
            raise ValueError("time: expected uniform time steps for a spectrum")
        amplitude = np.abs(np.fft.rfft(getattr(self, field))) / n
        amplitude[1:] *= 2.0
        if n % 2 == 0:
            amplitude[-1] /= 2.0
        return np.fft.rfftfreq(n, d=float(dt[0])), amplitude

    def plot(self, path: str | Path) -> Path:
        """Plot torque and forces against time (ms) and the force spectra (kHz).

        Parameters
        ----------
        path : str or Path
            Output image file.

        Returns
        -------
        Path
            The written file.
        """
        import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        t_ms = self.time * 1.0e3
        uniform = len(self) >= 8 and np.allclose(np.diff(self.time), self.time[1] - self.time[0],
                                                 rtol=1e-9, atol=0.0)
        fig, axes = plt.subplots(3 if uniform else 2, 1, figsize=(8.0, 9.0 if uniform else 6.0))
        ax = axes[0]
        ax.plot(t_ms, self.torque_x, label="torque_x (instantaneous)")
        ax.plot(t_ms, self.motor_torque_mean, linestyle="--", label="mean motor torque")
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("torque [N m]")
        ax.legend(loc="best", fontsize="small")
        ax = axes[1]
        ax.plot(t_ms, self.force_y, label="force_y (tangential)")
        ax.plot(t_ms, self.force_z, label="force_z (radial)")
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("force at the pinion [N]")
        ax.legend(loc="best", fontsize="small")
        if uniform:
            ax = axes[2]
            f_top = 0.0
            for name in ("force_y", "force_z"):
                f, a = self.spectrum(name)
                ax.plot(f[1:] / 1.0e3, a[1:], label=name)
                lines = np.flatnonzero(a[1:] > 1.0e-3 * max(float(a[1:].max()), 1e-300))
                f_top = max(f_top, float(f[1:][lines[-1]]) if lines.size else 0.0)
            if f_top > 0.0:  # show up to 1.5 x the highest line above 0.1 % of the largest
                ax.set_xlim(0.0, min(1.5 * f_top, float(f[-1])) / 1.0e3)
            ax.set_xlabel("frequency [kHz]")
            ax.set_ylabel("amplitude [N]")
            ax.set_title("amplitude spectrum (DC removed)", fontsize="small")
            ax.legend(loc="best", fontsize="small")
        speed_rpm = float(self.shaft_speed[0]) / RPM if len(self) else 0.0
        fig.suptitle(f"Excitation at the pinion node, {speed_rpm:.0f} rpm")
        fig.tight_layout()
        path = Path(path)
        fig.savefig(path, dpi=120)
        plt.close(fig)
        return path
