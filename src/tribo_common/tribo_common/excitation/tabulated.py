"""Tabulated excitation from an external transmission model (docs/design/excitation.md 11.6).

A CSV file gives the forces and torque at the pinion node against time. Lines
starting with ``#`` are comments; the first other line is the header, one
``name [unit]`` per column; the columns used (in any order) are::

    time [s], force_y [N], force_z [N], torque_x [N m]

SI units only (anything else is an error, not converted); further columns are
ignored, so a file written by :meth:`ExcitationSeries.to_csv
<tribo_common.excitation.series.ExcitationSeries.to_csv>` is a valid table. Values between
rows are interpolated linearly. Time must increase strictly.

Periodic tables repeat with period ``P``: by default the table spans one period
(``P = t_last - t_first``) and its last row must repeat the first (closed
cycle); with an explicit ``P`` longer than the span, the gap from the last row
back to the first row (at ``t_first + P``) is interpolated too. A non-periodic
table is only defined on ``[t_first, t_last]``: a time outside is an error, never
an extrapolation.

Evaluation has a scalar path (:meth:`ExcitationTable.value`, pure Python, for
one time step) and an array path (:meth:`ExcitationTable.evaluate`) built from
the same floating-point operations in the same order, so both give identical
numbers.
"""
from __future__ import annotations

import math
import re
from bisect import bisect_right
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from tribo_common.validation import FieldError

#: Columns read from a table and their (only accepted) units.
COLUMNS: dict[str, str] = {"time": "s", "force_y": "N", "force_z": "N", "torque_x": "N m"}
#: Relative tolerance of the closure check (last row = first row) of a periodic table,
#: relative to the largest magnitude in the column; covers values written with a few
#: digits less than full precision.
CLOSURE_RTOL = 1.0e-6
_HEADER_ITEM = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\[([^\]]*)\]\s*$")


class ExcitationTable:
    """Forces and torque at the pinion node against time, linearly interpolated.

    Parameters
    ----------
    time : array_like
        Times of the rows, strictly increasing, s.
    force_y, force_z : array_like
        Force at the pinion node along y and z, N.
    torque_x : array_like
        Torque at the pinion node about x, N m.
    periodic : bool
        Repeat the table in time (module docstring).
    period : float, optional
        Period of a periodic table, s; default: the table's span.
    source : str, optional
        Where the data came from (file name), for messages.

    Raises
    ------
    ValueError
        A :class:`FieldError` naming the column or parameter at fault.

    Examples
    --------
    >>> table = ExcitationTable([0.0, 1.0, 2.0], [0.0, 10.0, 0.0], [1.0, 1.0, 1.0],
    ...                         [5.0, 7.0, 5.0], periodic=True)
    >>> table.value(0.25)                 # a quarter of the way up the first segment
    (2.5, 1.0, 5.5)
    >>> table.value(2.25) == table.value(0.25)    # one period later
    True
    >>> table.mean_torque                 # time average of the triangle 5 -> 7 -> 5
    6.0
    """

    def __init__(self, time: ArrayLike, force_y: ArrayLike, force_z: ArrayLike,
                 torque_x: ArrayLike, *, periodic: bool = False, period: float | None = None,
                 source: str | None = None) -> None:
        self.source = source
        where = f"table {source!r}: " if source else ""
        columns = {}
        for name, values in (("time", time), ("force_y", force_y), ("force_z", force_z),
                             ("torque_x", torque_x)):
            try:
                arr = np.array(values, dtype=float)
            except (TypeError, ValueError):
                raise FieldError(name, values, f"{where}expected numbers") from None
            if arr.ndim != 1:
                raise FieldError(name, f"array of shape {arr.shape}",
                                 f"{where}expected a 1-D column")
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise FieldError(name, arr[bad[0]],
                                 f"{where}expected finite numbers (row {bad[0]})")
            arr.setflags(write=False)
            columns[name] = arr
        n = columns["time"].size
        if n < 2:
            raise FieldError("time", columns["time"].tolist(), f"{where}expected at least 2 rows")
        for name, arr in columns.items():
            if arr.size != n:
                raise FieldError(name, f"{arr.size} values",
                                 f"{where}expected {n} values, as many as time")
        t = columns["time"]
        steps = np.diff(t)
        if np.any(steps <= 0.0):
            i = int(np.flatnonzero(steps <= 0.0)[0])
            raise FieldError("time", t[i + 1],
                             f"{where}expected strictly increasing times (row {i + 1} does "
                             f"not follow {t[i]!r} s)")
        self.time, self.force_y = t, columns["force_y"]
        self.force_z, self.torque_x = columns["force_z"], columns["torque_x"]
        self.periodic = bool(periodic)
        self.period = self._check_period(period, where)
        self._build_knots()

    def _check_period(self, period: float | None, where: str) -> float | None:
        span = self.end - self.start
        if not self.periodic:
            if period is not None:
                raise FieldError("period", period, f"{where}expected no period for a "
                                 "non-periodic table (set periodic to true)")
            return None
        if period is None:
            period = span
        expected = f"{where}expected a period >= the table's span {span!r} s"
        try:
            value = float(period)
        except (TypeError, ValueError):
            raise FieldError("period", period, expected) from None
        if not (math.isfinite(value) and value >= span * (1.0 - 1.0e-12)):
            raise FieldError("period", period, expected)
        period = value
        if period <= span * (1.0 + 1.0e-12):
            for name in ("force_y", "force_z", "torque_x"):
                y = getattr(self, name)
                scale = float(np.max(np.abs(y)))
                if abs(y[-1] - y[0]) > CLOSURE_RTOL * scale:
                    raise FieldError(name, y[-1],
                                     f"{where}expected the last row to repeat the first "
                                     f"({y[0]!r}) in a periodic table spanning one period; "
                                     f"or give a period longer than the span {span!r} s")
            period = span
        return period

    def _build_knots(self) -> None:
        t = self.time
        ys = np.vstack([self.force_y, self.force_z, self.torque_x])
        if self.periodic and self.period > self.end - self.start:
            t = np.append(t, self.start + self.period)
            ys = np.hstack([ys, ys[:, :1]])
        slopes = np.diff(ys, axis=1) / np.diff(t)
        # A zero-slope sentinel after the last knot: the last knot itself evaluates
        # to its own value exactly.
        slopes = np.hstack([slopes, np.zeros((3, 1))])
        self._tk, self._yk, self._sk = t, ys, slopes
        self._tk_list = t.tolist()
        self._rows = [tuple(float(v) for v in (*ys[:, j], *slopes[:, j])) for j in range(t.size)]
        self._t0, self._t_last = float(t[0]), float(self.time[-1])
        self._period = float(self.period) if self.periodic else math.inf

    @property
    def start(self) -> float:
        """Time of the first row, s."""
        return float(self.time[0])

    @property
    def end(self) -> float:
        """Time of the last row, s."""
        return float(self.time[-1])

    @property
    def mean_torque(self) -> float:
        """Time average of ``torque_x`` over the table (one period if periodic), N m.

        Exact for the piecewise-linear interpolant (trapezoidal rule).
        """
        t, tx = self._tk, self._yk[2]
        return float(np.sum(0.5 * (tx[1:] + tx[:-1]) * np.diff(t)) / (t[-1] - t[0]))

    def _out_of_range(self, time: float) -> FieldError:
        where = f" {self.source!r}" if self.source else ""
        return FieldError("time", time, f"expected a time within the non-periodic table{where}'s "
                          f"range [{self.start!r}, {self.end!r}] s (no extrapolation)")

    def value(self, time: float) -> tuple[float, float, float]:
        """``(force_y, force_z, torque_x)`` at one time (N, N, N m); scalar fast path.

        Raises
        ------
        ValueError
            For a time outside a non-periodic table.
        """
        t0 = self._t0
        if self.periodic:
            r = math.fmod(time - t0, self._period)
            if r < 0.0:
                r += self._period
            tau = t0 + r
        elif t0 <= time <= self._t_last:
            tau = time
        else:
            raise self._out_of_range(time)
        j = bisect_right(self._tk_list, tau) - 1
        if j < 0:
            j = 0
        y0, y1, y2, s0, s1, s2 = self._rows[j]
        dt = tau - self._tk_list[j]
        return y0 + s0 * dt, y1 + s1 * dt, y2 + s2 * dt

    def evaluate(self, time: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(force_y, force_z, torque_x)`` at many times, arrays shaped like ``time``.

        Parameters
        ----------
        time : array_like
            Times, s.

        Returns
        -------
        tuple of numpy.ndarray
            Forces along y and z (N) and torque about x (N m).
        """
        x = np.asarray(time, dtype=float)
        shape, x = x.shape, x.ravel()
        t0 = self._t0
        if self.periodic:
            r = np.fmod(x - t0, self._period)
            r = np.where(r < 0.0, r + self._period, r)
            tau = t0 + r
        else:
            outside = ~((x >= t0) & (x <= self._t_last))
            if np.any(outside):
                raise self._out_of_range(float(x[np.flatnonzero(outside)[0]]))
            tau = x
        j = np.clip(np.searchsorted(self._tk, tau, side="right") - 1, 0, self._tk.size - 1)
        dt = tau - self._tk[j]
        out = self._yk[:, j] + self._sk[:, j] * dt
        return out[0].reshape(shape), out[1].reshape(shape), out[2].reshape(shape)

    @classmethod
    def read_csv(cls, path: str | Path, *, periodic: bool = False,
                 period: float | None = None) -> ExcitationTable:
        """Read a table from a CSV file (format in the module docstring).

        Raises
        ------
        FileNotFoundError
            If the file does not exist.
        ValueError
            For a missing column, a wrong unit, unreadable or bad values.
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"excitation table {str(path)!r} does not exist")
        lines = path.read_text().splitlines()
        content = [(i + 1, line) for i, line in enumerate(lines)
                   if line.strip() and not line.lstrip().startswith("#")]
        if not content:
            raise ValueError(f"excitation table {str(path)!r}: no header line")
        header_line, header = content[0]
        units: dict[str, tuple[int, str]] = {}
        for index, item in enumerate(header.split(",")):
            match = _HEADER_ITEM.match(item)
            if not match:
                raise ValueError(f"excitation table {str(path)!r}, line {header_line}: header "
                                 f"item {item.strip()!r} is not 'name [unit]'; expected e.g. "
                                 f"{_expected_header()}")
            name, unit = match.group(1), " ".join(match.group(2).split())
            if name in units:
                raise ValueError(f"excitation table {str(path)!r}: column {name!r} appears twice")
            units[name] = (index, unit)
        for name, unit in COLUMNS.items():
            if name not in units:
                raise ValueError(f"excitation table {str(path)!r}: column '{name} [{unit}]' is "
                                 f"missing; expected a header with {_expected_header()}")
            if units[name][1] != unit:
                raise ValueError(f"excitation table {str(path)!r}: column {name!r} has unit "
                                 f"{units[name][1]!r}; expected {unit!r} (SI units only)")
        width = len(units)
        data = np.empty((len(content) - 1, len(COLUMNS)))
        for row, (line_no, line) in enumerate(content[1:]):
            items = line.split(",")
            if len(items) != width:
                raise ValueError(f"excitation table {str(path)!r}, line {line_no}: "
                                 f"{len(items)} values; expected {width}")
            for col, name in enumerate(COLUMNS):
                text = items[units[name][0]]
                try:
                    data[row, col] = float(text)
                except ValueError:
                    raise ValueError(f"excitation table {str(path)!r}, line {line_no}: "
                                     f"{name} = {text.strip()!r}: expected a number") from None
        return cls(*data.T, periodic=periodic, period=period, source=str(path))

    def to_csv(self, path: str | Path) -> Path:
        """Write the rows (not the periodic wrap) to a CSV file readable by :meth:`read_csv`.

        Values are written with 17 significant digits, so reading back gives the
        same numbers exactly.
        """
        path = Path(path)
        header = ",".join(f"{name} [{unit}]" for name, unit in COLUMNS.items())
        data = np.column_stack([self.time, self.force_y, self.force_z, self.torque_x])
        comment = "excitation at the pinion node, SI units"
        if self.periodic:
            comment += f"; periodic, period {self.period!r} s"
        rows = (",".join(format(float(v), ".17g") for v in row) for row in data)
        path.write_text("\n".join([f"# {comment}", header, *rows]) + "\n")
        return path


def _expected_header() -> str:
    return ", ".join(f"{name} [{unit}]" for name, unit in COLUMNS.items())
