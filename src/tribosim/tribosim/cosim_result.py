"""Result of a co-simulation run: time histories with CSV/NPZ output, plot, summary.

All arrays are SI (m, m/s, m/s2, N, N/m, N s/m, rad). Bearing 0 is on the motor
side; the results "at the inner race centre" of the study are the bearing-seat
node's displacement (``seat_y[:, 0]``).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .config import RPM
from .plot_points import min_max_points as pts


#: (attribute, CSV unit) of the tracked roller's fields.
ROLLER_FIELDS = (("angle", "rad"), ("contact_force", "N"), ("film_thickness", "m"),
                 ("deformation", "m"), ("contact_stiffness", "N/m"), ("film_stiffness", "N/m"),
                 ("lambda_ratio", "1"))


@dataclass(frozen=True, eq=False)
class RollerHistory:
    """States of the tracked roller (every ``roller_decimation``-th step).

    Attributes
    ----------
    step : ndarray int (n_r,)
    time : ndarray (n_r,)
        s.
    angle : ndarray
        Roller azimuth from +z towards +y, rad.
    contact_force, film_thickness, deformation : ndarray
        Q (N), h_c (m), delta (m).
    contact_stiffness, film_stiffness : ndarray
        K_c, K_EHL (N/m).
    lambda_ratio : ndarray
        h_c / composite roughness, 1.
    bearing, roller : int
        Which roller.
    """

    step: np.ndarray
    time: np.ndarray
    angle: np.ndarray
    contact_force: np.ndarray
    film_thickness: np.ndarray
    deformation: np.ndarray
    contact_stiffness: np.ndarray
    film_stiffness: np.ndarray
    lambda_ratio: np.ndarray
    bearing: int = 0
    roller: int = 0


@dataclass(frozen=True, eq=False)
class CoSimResult:
    """Time histories of a co-simulation run.

    Attributes
    ----------
    time : ndarray (n,)
        s (row 0 = initial state).
    step : ndarray int (n,)
    seat_y, seat_z : ndarray (n, n_b)
        Inner-race (seat node) displacement, m.
    seat_ydot, seat_zdot : ndarray (n, n_b)
        m/s.
    seat_yddot, seat_zddot : ndarray (n, n_b)
        m/s2.
    race_force : ndarray (n, n_b, 2)
        Race force on the shaft [F_y, F_z], N.
    stiffness, damping : ndarray (n, n_b, 2, 2)
        Bearing tangent matrices K_b (N/m) and C_b (N s/m).
    film_iterations : ndarray int (n, n_b)
    film_converged : ndarray bool (n, n_b)
    min_film_thickness : ndarray (n, n_b)
        m (0 for the dry model).
    max_contact_force : ndarray (n, n_b)
        N.
    pinion_y, pinion_z : ndarray (n,)
        m.
    pinion_twist : ndarray (n,)
        Twist of the pinion relative to the motor end, rad.
    force_y, force_z, torque_x : ndarray (n,)
        Excitation at the pinion, N, N, N m.
    evaluations : ndarray int (n,)
        Bearing evaluations of the step.
    rollers : RollerHistory
    metadata : dict
        model, speed (rad/s), time_step (s), scheme, mode, wall_time (s), ...
    """

    time: np.ndarray
    step: np.ndarray
    seat_y: np.ndarray
    seat_z: np.ndarray
    seat_ydot: np.ndarray
    seat_zdot: np.ndarray
    seat_yddot: np.ndarray
    seat_zddot: np.ndarray
    race_force: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    film_iterations: np.ndarray
    film_converged: np.ndarray
    min_film_thickness: np.ndarray
    max_contact_force: np.ndarray
    pinion_y: np.ndarray
    pinion_z: np.ndarray
    pinion_twist: np.ndarray
    force_y: np.ndarray
    force_z: np.ndarray
    torque_x: np.ndarray
    evaluations: np.ndarray
    rollers: RollerHistory
    metadata: dict[str, Any] = field(default_factory=dict)

    # -- construction -----------------------------------------------------------------
    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], metadata: dict[str, Any]) -> "CoSimResult":
        """From the history arrays (``shaft_dynamics_node.history.HistoryBuffers`` fields)."""
        seat = np.asarray(arrays["seat"])
        n, nb = seat.shape[:2]
        film = np.asarray(arrays["film"])
        rstep = np.asarray(arrays["roller_step"], dtype=np.int64)
        roll = np.asarray(arrays["roller"]).reshape(-1, 7)
        h = float(metadata.get("time_step", np.nan))
        rollers = RollerHistory(rstep, rstep * h, *[roll[:, k].copy() for k in range(7)],
                                bearing=int(metadata.get("tracked_bearing", 0)),
                                roller=int(metadata.get("tracked_roller", 0)))
        pin = np.asarray(arrays["pinion"])
        exc = np.asarray(arrays["excitation"])
        return cls(time=np.asarray(arrays["time"]), step=np.asarray(arrays["step"]),
                   seat_y=seat[:, :, 0].copy(), seat_z=seat[:, :, 1].copy(),
                   seat_ydot=seat[:, :, 2].copy(), seat_zdot=seat[:, :, 3].copy(),
                   seat_yddot=seat[:, :, 4].copy(), seat_zddot=seat[:, :, 5].copy(),
                   race_force=np.asarray(arrays["force"]).copy(),
                   stiffness=np.asarray(arrays["stiffness"]).reshape(n, nb, 2, 2).copy(),
                   damping=np.asarray(arrays["damping"]).reshape(n, nb, 2, 2).copy(),
                   film_iterations=film[:, :, 0].astype(np.int64),
                   film_converged=film[:, :, 1] == 1.0,
                   min_film_thickness=film[:, :, 2].copy(),
                   max_contact_force=film[:, :, 3].copy(),
                   pinion_y=pin[:, 0].copy(), pinion_z=pin[:, 1].copy(),
                   pinion_twist=pin[:, 2].copy(), force_y=exc[:, 0].copy(),
                   force_z=exc[:, 1].copy(), torque_x=exc[:, 2].copy(),
                   evaluations=np.asarray(arrays["evaluations"], dtype=np.int64),
                   rollers=rollers, metadata=dict(metadata))

    @classmethod
    def from_history(cls, history, metadata: dict[str, Any]) -> "CoSimResult":
        """From a trimmed ``HistoryBuffers``."""
        names = ("step", "time", "seat", "force", "stiffness", "damping", "film", "pinion",
                 "excitation", "evaluations", "roller_step", "roller")
        return cls.from_arrays({k: getattr(history, k) for k in names}, metadata)

    @classmethod
    def from_npz(cls, path: str | Path) -> "CoSimResult":
        """Read a file written by :meth:`to_npz` or ``CoSimDriver.save``."""
        # the shaft package (numba kernels) only when a history file is read or written
        from shaft_dynamics_node.history_file import read_history

        return cls.from_arrays(*read_history(path))

    # -- basic properties -------------------------------------------------------------
    @property
    def n_bearings(self) -> int:
        return int(self.seat_y.shape[1])

    @property
    def speed(self) -> float:
        """Shaft speed, rad/s."""
        return float(self.metadata.get("speed", np.nan))

    def steady(self, fraction: float = 0.5) -> slice:
        """Rows of the last ``fraction`` of the run (the steady-state window)."""
        if not 0.0 < fraction <= 1.0:
            raise ValueError(f"fraction = {fraction!r}: expected 0 < fraction <= 1")
        n = self.time.size
        return slice(min(n - 1, int(math.floor(n * (1.0 - fraction)))), n)

    def envelope(self, signal: np.ndarray, fraction: float = 0.5) -> tuple[float, float]:
        """(min, max) of a signal over the steady-state window."""
        s = np.asarray(signal)[self.steady(fraction)]
        return float(np.min(s)), float(np.max(s))

    # -- output -----------------------------------------------------------------------
    def columns(self) -> dict[str, np.ndarray]:
        """Flat time-history columns ``name [unit]`` -> array (n,)."""
        cols: dict[str, np.ndarray] = {"step [-]": self.step, "time [s]": self.time}
        for b in range(self.n_bearings):
            for name, arr, unit in (("y", self.seat_y, "m"), ("z", self.seat_z, "m"),
                                    ("ydot", self.seat_ydot, "m/s"),
                                    ("zdot", self.seat_zdot, "m/s"),
                                    ("yddot", self.seat_yddot, "m/s2"),
                                    ("zddot", self.seat_zddot, "m/s2")):
                cols[f"b{b}_{name} [{unit}]"] = arr[:, b]
            cols[f"b{b}_Fy [N]"] = self.race_force[:, b, 0]
            cols[f"b{b}_Fz [N]"] = self.race_force[:, b, 1]
            for i, a in enumerate("yz"):
                for j, c in enumerate("yz"):
                    cols[f"b{b}_K{a}{c} [N/m]"] = self.stiffness[:, b, i, j]
            for i, a in enumerate("yz"):
                for j, c in enumerate("yz"):
                    cols[f"b{b}_C{a}{c} [N s/m]"] = self.damping[:, b, i, j]
            cols[f"b{b}_film_iterations [-]"] = self.film_iterations[:, b]
            cols[f"b{b}_film_converged [-]"] = self.film_converged[:, b].astype(int)
            cols[f"b{b}_min_film [m]"] = self.min_film_thickness[:, b]
            cols[f"b{b}_max_contact_force [N]"] = self.max_contact_force[:, b]
        cols["pinion_y [m]"] = self.pinion_y
        cols["pinion_z [m]"] = self.pinion_z
        cols["pinion_twist [rad]"] = self.pinion_twist
        cols["force_y [N]"] = self.force_y
        cols["force_z [N]"] = self.force_z
        cols["torque_x [N m]"] = self.torque_x
        cols["evaluations [-]"] = self.evaluations
        return cols

    def to_csv(self, path: str | Path) -> Path:
        """Write the time histories to ``path`` and the tracked roller's states to
        ``<stem>_rollers.csv`` next to it. Header row: ``name [unit]``."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        cols = self.columns()
        _write_csv(path, cols)
        r = self.rollers
        rcols = {"step [-]": r.step, "time [s]": r.time}
        for name, unit in ROLLER_FIELDS:
            rcols[f"{name} [{unit}]"] = getattr(r, name)
        _write_csv(path.with_name(path.stem + "_rollers.csv"), rcols)
        return path

    def to_npz(self, path: str | Path) -> Path:
        """Write everything (readable with :meth:`from_npz`)."""
        from shaft_dynamics_node.history_file import save_history  # as read_history

        n, nb = self.seat_y.shape
        seat = np.stack([self.seat_y, self.seat_z, self.seat_ydot, self.seat_zdot,
                         self.seat_yddot, self.seat_zddot], axis=2)
        film = np.stack([self.film_iterations.astype(float), self.film_converged.astype(float),
                         self.min_film_thickness, self.max_contact_force], axis=2)
        r = self.rollers
        roll = np.column_stack([getattr(r, name) for name, _ in ROLLER_FIELDS]) \
            if r.step.size else np.zeros((0, 7))
        return save_history(path, dict(
            step=self.step, time=self.time, seat=seat, force=self.race_force,
            stiffness=self.stiffness.reshape(n, nb, 4), damping=self.damping.reshape(n, nb, 4),
            film=film, pinion=np.column_stack([self.pinion_y, self.pinion_z, self.pinion_twist]),
            excitation=np.column_stack([self.force_y, self.force_z, self.torque_x]),
            evaluations=self.evaluations, roller_step=r.step, roller=roll), self.metadata)

    def summary(self, fraction: float = 0.5) -> dict[str, Any]:
        """Steady-state envelopes (last ``fraction`` of the run), SI units.

        Keys: model, speed_rad_s, speed_rpm, steps, wall_time_s, steps_per_s, and per
        bearing ``b<i>``: y/z displacement (min, max), race force F_y/F_z (mean, min,
        max), K_yy/K_zz (min, max), min film thickness (min, max), max contact force
        (min, max); pinion y/z (min, max); tracked roller contact force and film
        (min, max) and minimum lambda.
        """
        w = self.steady(fraction)
        md = self.metadata
        out: dict[str, Any] = {
            "model": md.get("model"), "speed_rad_s": self.speed,
            "speed_rpm": self.speed / RPM, "steps": int(md.get("n_steps", self.step[-1])),
            "time_step_s": md.get("time_step"), "duration_s": float(self.time[-1]),
            "steady_window_s": [float(self.time[w][0]), float(self.time[-1])],
            "wall_time_s": md.get("wall_time"),
        }
        wt = md.get("wall_time")
        out["steps_per_s"] = (float(out["steps"]) / wt) if wt else None
        for b in range(self.n_bearings):
            f = self.race_force[w, b]
            out[f"b{b}"] = {
                "y_m": _mm(self.seat_y[w, b]), "z_m": _mm(self.seat_z[w, b]),
                "Fy_N": [float(f[:, 0].mean()), float(f[:, 0].min()), float(f[:, 0].max())],
                "Fz_N": [float(f[:, 1].mean()), float(f[:, 1].min()), float(f[:, 1].max())],
                "Kyy_N_m": _mm(self.stiffness[w, b, 0, 0]),
                "Kzz_N_m": _mm(self.stiffness[w, b, 1, 1]),
                "min_film_m": _mm(self.min_film_thickness[w, b]),
                "max_contact_force_N": _mm(self.max_contact_force[w, b]),
                "film_not_converged_steps": int(np.sum(~self.film_converged[w, b])),
            }
        out["pinion"] = {"y_m": _mm(self.pinion_y[w]), "z_m": _mm(self.pinion_z[w]),
                         "twist_rad": _mm(self.pinion_twist[w])}
        r = self.rollers
        if r.step.size:
            rw = r.time >= self.time[w][0]
            if np.any(rw):
                out["roller"] = {
                    "bearing": r.bearing, "roller": r.roller,
                    "contact_force_N": _mm(r.contact_force[rw]),
                    "film_thickness_m": _mm(r.film_thickness[rw]),
                    "contact_stiffness_N_m": _mm(r.contact_stiffness[rw]),
                    "lambda_min": float(np.min(r.lambda_ratio[rw])),
                }
        return out

    def summary_text(self, fraction: float = 0.5) -> str:
        """The summary for a terminal (rpm, um, kN, N/um where readable; labelled)."""
        s = self.summary(fraction)
        lines = [f"model {s['model']}, {s['speed_rpm']:.0f} rpm, {s['steps']} steps of "
                 f"{1e6 * float(s['time_step_s']):.2f} us"
                 + (f", {s['wall_time_s']:.2f} s wall ({s['steps_per_s']:.0f} steps/s)"
                    if s["wall_time_s"] else ""),
                 f"steady-state window {s['steady_window_s'][0]:.4f} .. "
                 f"{s['steady_window_s'][1]:.4f} s"]
        for b in range(self.n_bearings):
            d = s[f"b{b}"]
            lines.append(
                f"bearing {b}: y {_um(d['y_m'])} um, z {_um(d['z_m'])} um; "
                f"Fy mean {d['Fy_N'][0]:.1f} N [{d['Fy_N'][1]:.1f}, {d['Fy_N'][2]:.1f}], "
                f"Fz mean {d['Fz_N'][0]:.1f} N [{d['Fz_N'][1]:.1f}, {d['Fz_N'][2]:.1f}]")
            lines.append(
                f"           Kyy [{d['Kyy_N_m'][0]:.4g}, {d['Kyy_N_m'][1]:.4g}] N/m, "
                f"Kzz [{d['Kzz_N_m'][0]:.4g}, {d['Kzz_N_m'][1]:.4g}] N/m; "
                f"min film {_um(d['min_film_m'])} um; max contact force "
                f"[{d['max_contact_force_N'][0]:.1f}, {d['max_contact_force_N'][1]:.1f}] N")
        p = s["pinion"]
        lines.append(f"pinion: y {_um(p['y_m'])} um, z {_um(p['z_m'])} um, twist "
                     f"[{p['twist_rad'][0]:.4g}, {p['twist_rad'][1]:.4g}] rad")
        if "roller" in s:
            r = s["roller"]
            lines.append(f"roller {r['roller']} of bearing {r['bearing']}: Q "
                         f"[{r['contact_force_N'][0]:.1f}, {r['contact_force_N'][1]:.1f}] N, "
                         f"film {_um(r['film_thickness_m'])} um, lambda min {r['lambda_min']:.2f}")
        return "\n".join(lines)

    def plot(self, path: str | Path, fraction: float | None = None) -> Path:
        """Multi-panel PNG of the run (um, N, N/um, ms on the axes; matplotlib Agg).

        Parameters
        ----------
        path : str or Path
        fraction : float, optional
            Plot only the last ``fraction`` of the run.
        """
        import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        w = self.steady(fraction) if fraction else slice(None)
        t = 1e3 * self.time[w]
        fig, ax = plt.subplots(4, 2, figsize=(12, 11), sharex=True)
        colors = ("C0", "C3", "C2", "C1")
        for b in range(self.n_bearings):
            c = colors[b % len(colors)]
            ax[0, 0].plot(*pts(t, 1e6 * self.seat_y[w, b]), c, lw=0.8, label=f"bearing {b} y")
            ax[0, 0].plot(*pts(t, 1e6 * self.seat_z[w, b]), c, ls="--", lw=0.8, label=f"bearing {b} z")
            ax[0, 1].plot(*pts(t, self.race_force[w, b, 0]), c, lw=0.8, label=f"bearing {b} F_y")
            ax[0, 1].plot(*pts(t, self.race_force[w, b, 1]), c, ls="--", lw=0.8,
                          label=f"bearing {b} F_z")
            ax[1, 0].plot(*pts(t, 1e-6 * self.stiffness[w, b, 0, 0]), c, lw=0.8,
                          label=f"bearing {b} K_yy")
            ax[1, 0].plot(*pts(t, 1e-6 * self.stiffness[w, b, 1, 1]), c, ls="--", lw=0.8,
                          label=f"bearing {b} K_zz")
            ax[1, 1].plot(*pts(t, 1e6 * self.min_film_thickness[w, b]), c, lw=0.8,
                          label=f"bearing {b}")
            ax[2, 0].plot(*pts(t, self.max_contact_force[w, b]), c, lw=0.8, label=f"bearing {b}")
            ax[2, 1].plot(*pts(t, self.seat_yddot[w, b]), c, lw=0.6, label=f"bearing {b} y''")
        ax[0, 0].set_ylabel("seat displacement [um]")
        ax[0, 1].set_ylabel("race force [N]")
        ax[1, 0].set_ylabel("tangent stiffness [N/um]")
        ax[1, 1].set_ylabel("min film thickness [um]")
        ax[2, 0].set_ylabel("max contact force [N]")
        ax[2, 1].set_ylabel("seat acceleration [m/s2]")
        r = self.rollers
        if r.step.size:
            sel = (r.time >= self.time[w][0]) if fraction else slice(None)
            tr = 1e3 * r.time[sel]
            ax[3, 0].plot(*pts(tr, r.contact_force[sel]), "k.-", ms=2, lw=0.6, label="Q")
            ax[3, 0].set_ylabel(f"roller {r.roller} (b{r.bearing}) force [N]")
            a2 = ax[3, 0].twinx()
            a2.plot(*pts(tr, 1e6 * r.film_thickness[sel]), "C1.-", ms=2, lw=0.6, label="h_c")
            a2.set_ylabel("film [um]", color="C1")
        ax[3, 1].plot(*pts(t, 1e6 * self.pinion_y[w]), "C0", lw=0.8, label="pinion y")
        ax[3, 1].plot(*pts(t, 1e6 * self.pinion_z[w]), "C3", ls="--", lw=0.8, label="pinion z")
        ax[3, 1].set_ylabel("pinion displacement [um]")
        for a in ax.ravel():
            a.grid(True, lw=0.3)
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=7, loc="upper right")
        ax[3, 0].set_xlabel("time [ms]")
        ax[3, 1].set_xlabel("time [ms]")
        md = self.metadata
        fig.suptitle(f"{md.get('model', '')} model, {self.speed / RPM:.0f} rpm, "
                     f"h = {1e6 * float(md.get('time_step', np.nan)):.2f} us")
        # fixed margins for this 4 x 2 grid at 12 x 11 in: tight_layout would measure
        # every tick label (a large part of the figure's time) to find about the same ones
        fig.subplots_adjust(left=0.07, right=0.95, bottom=0.05, top=0.95, wspace=0.28,
                            hspace=0.12)
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return path

    def write_summary_json(self, path: str | Path, fraction: float = 0.5) -> Path:
        path = Path(path)
        path.write_text(json.dumps(self.summary(fraction), indent=2, default=float))
        return path


def _mm(x: np.ndarray) -> list[float]:
    return [float(np.min(x)), float(np.max(x))]


def _um(pair: list[float]) -> str:
    return f"[{1e6 * pair[0]:.3f}, {1e6 * pair[1]:.3f}]"


def _write_csv(path: Path, cols: dict[str, np.ndarray]) -> None:
    """CSV with a ``name [unit]`` header, 12 significant digits."""
    names = list(cols)
    data = np.column_stack([np.asarray(cols[k], dtype=float) for k in names])
    # np.savetxt's text (fmt "%.12g", "," and "\n"), formatting Python floats row by
    # row: faster than savetxt, which formats numpy scalars
    row = ",".join(["%.12g"] * data.shape[1]) + "\n" if data.ndim == 2 and data.shape[1] else None
    with open(path, "w") as fh:
        fh.write(",".join(names) + "\n")
        if row is not None:
            fh.writelines(row % tuple(r) for r in data.tolist())
