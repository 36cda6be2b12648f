"""Calibration: fit configuration fields so that headline figures match targets.

``tribosim calibrate --targets FILE --vary PATH=LOW:HIGH [...]`` (docs/design/
calibration.md). ``FILE`` (YAML) lists target headline figures (:mod:`.headline`)::

    source: where the figures come from (a paper, a rig)     # optional
    targets:
      contact_force_max_ratio_21000rpm: {value: 1.52, weight: 1.0, unit: "1",
                                         source: "Fig. 9"}
      bearing_stiffness_max_increase_21000rpm_pct: 38.0     # weight 1

``unit``, when given, must be the figure's headline unit; ``source`` and ``note``
are free text. ``only`` (``--only``) fits a subset of the file's targets.
Only the points those figures need are run (:func:`.headline.required_points`).
The residual of target i is

    r_i = w_i (f_i(p) - t_i) / s_i,   s_i = |t_i| (1 where t_i = 0),

relative and weighted. The parameters are mapped to u = (p - LOW) / (HIGH - LOW)
in [0, 1]. One parameter: bounded scalar search of sum r_i^2
(``scipy.optimize.minimize_scalar``, method ``bounded``: Brent's method on the
interval, tolerance ``xtol`` in u). Several: ``scipy.optimize.least_squares``
(trust-region reflective, bounds [0, 1]) from the interval's low or high end (1 %
inside it) or its middle (``start``), its Jacobian by forward differences in u with all perturbed
configurations run as one batch. Then the sensitivities d f_i / d p_j by central
differences at the fit (one batch) and the fitted configuration file.

Every evaluation (one configuration, its points) is submitted through one
:class:`.runner.PointPool`, each point an independent task; evaluations are cached
by parameter value, and the count of distinct evaluations is reported.
"""
from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import yaml
from scipy.optimize import least_squares, minimize_scalar

from ..config import RPM
from .headline import HEADLINE_UNITS, check_keys, headline_figures, required_points
from .point import PointSettings, SweepPoint
from .study import assemble, get_field, with_fields


#: least_squares starts this far (fraction of each interval) inside the chosen end.
START_INSET = 0.01


@dataclass(frozen=True)
class Target:
    """A target headline figure: its key, value (the figure's unit), weight (1) and
    where the value comes from (free text, may be empty)."""

    key: str
    value: float
    weight: float = 1.0
    source: str = ""


@dataclass(frozen=True)
class Parameter:
    """A fitted field: dotted path and its interval [low, high] (the field's unit)."""

    path: str
    low: float
    high: float

    @classmethod
    def parse(cls, text: str, name: str = "--vary") -> "Parameter":
        """``PATH=LOW:HIGH``.

        Examples
        --------
        >>> Parameter.parse("bearing.radial_clearance=-2e-6:0")
        Parameter(path='bearing.radial_clearance', low=-2e-06, high=0.0)
        """
        path, sep, spec = str(text).partition("=")
        parts = spec.split(":")
        try:
            if not sep or not path.strip() or len(parts) != 2:
                raise ValueError
            low, high = float(parts[0]), float(parts[1])
        except ValueError:
            raise ValueError(f"{name} = {text!r}: expected PATH=LOW:HIGH, e.g. "
                             f"bearing.radial_clearance=-2e-6:0") from None
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise ValueError(f"{name} = {text!r}: expected finite LOW < HIGH")
        return cls(path.strip(), low, high)

    def value(self, u: float) -> float:
        return self.low + float(u) * (self.high - self.low)


#: Fields of one target, and of the file, besides ``targets``.
_TARGET_FIELDS = ("value", "weight", "unit", "source", "note")
_FILE_FIELDS = ("targets", "source", "note")


def load_targets(path: str | Path, only: Sequence[str] | None = None) -> list[Target]:
    """The targets of a YAML file (module notes); errors name the field and value.

    Parameters
    ----------
    path : str or Path
    only : sequence of str, optional
        Keep only these targets (each must be in the file), in the file's order.
    """
    path = Path(path)
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or not isinstance(data.get("targets"), dict) \
            or not data["targets"]:
        raise ValueError(f"{path}: expected a mapping 'targets:' of headline figure -> "
                         f"value or {{value: ..., weight: ...}}")
    extra = set(data) - set(_FILE_FIELDS)
    if extra:
        raise ValueError(f"{path}: {sorted(extra)[0]}: unknown field; expected "
                         f"{', '.join(_FILE_FIELDS)}")
    check_keys(data["targets"], f"{path}: targets")
    out = []
    for key, spec in data["targets"].items():
        spec = spec if isinstance(spec, dict) else {"value": spec}
        extra = set(spec) - set(_TARGET_FIELDS)
        if extra:
            raise ValueError(f"{path}: targets.{key}.{sorted(extra)[0]}: unknown field; "
                             f"expected {', '.join(_TARGET_FIELDS)}")
        for name, default in (("value", None), ("weight", 1.0)):
            v = spec.get(name, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{path}: targets.{key}.{name} = {v!r}: expected a finite "
                                 f"number" + (f" ({HEADLINE_UNITS[key]})" if name == "value"
                                              else ""))
        if spec.get("weight", 1.0) <= 0.0:
            raise ValueError(f"{path}: targets.{key}.weight = {spec['weight']!r}: expected > 0")
        if "unit" in spec and str(spec["unit"]) != HEADLINE_UNITS[key]:
            raise ValueError(f"{path}: targets.{key}.unit = {spec['unit']!r}: expected "
                             f"{HEADLINE_UNITS[key]!r}, the unit of the headline figure")
        out.append(Target(key, float(spec["value"]), float(spec.get("weight", 1.0)),
                          str(spec.get("source", ""))))
    if only is not None:
        keys = [t.key for t in out]
        missing = [k for k in only if k not in keys]
        if missing or not only:
            raise ValueError(f"--only = {','.join(only)!r}: "
                             + (f"{missing[0]!r} is not a target of {path}; " if missing
                                else "") + f"expected some of {', '.join(keys)}")
        out = [t for t in out if t.key in only]
    return out


@dataclass
class CalibrationResult:
    """The fit (SI; figures in their headline units).

    Attributes
    ----------
    parameters : list of Parameter
    fitted : dict of str -> float
        path -> fitted value.
    targets : list of Target
    figures : dict of str -> float
        The targeted figures at the fit.
    sensitivity : dict of str -> dict of str -> float
        d figure / d parameter at the fit (central differences), figure unit per
        parameter unit.
    evaluations : int
        Distinct configurations run by the fit (each: all its points).
    sensitivity_evaluations : int
        Further configurations run for the sensitivities (2 per parameter).
    points_per_evaluation : int
    wall_time : float
        s.
    method : str
    cost : float
        sum r_i^2 at the fit, 1.
    """

    parameters: list[Parameter]
    fitted: dict[str, float]
    targets: list[Target]
    figures: dict[str, float]
    sensitivity: dict[str, dict[str, float]]
    evaluations: int
    points_per_evaluation: int
    wall_time: float
    method: str
    cost: float
    sensitivity_evaluations: int = 0

    def residuals(self) -> dict[str, float]:
        """Figure minus target per target (the figure's unit)."""
        return {t.key: self.figures[t.key] - t.value for t in self.targets}

    def to_dict(self) -> dict[str, Any]:
        return {"method": self.method, "evaluations": self.evaluations,
                "sensitivity_evaluations": self.sensitivity_evaluations,
                "points_per_evaluation": self.points_per_evaluation,
                "wall_time_s": self.wall_time, "cost": self.cost,
                "parameters": [{"path": p.path, "low": p.low, "high": p.high,
                                "fitted": self.fitted[p.path]} for p in self.parameters],
                "targets": [{"key": t.key, "unit": HEADLINE_UNITS[t.key], "target": t.value,
                             "weight": t.weight, "fitted": self.figures[t.key],
                             "residual": self.figures[t.key] - t.value}
                            for t in self.targets],
                "sensitivity": self.sensitivity}

    def summary(self) -> str:
        """The printed report: fitted values, residual per target, sensitivities."""
        lines = [f"calibration ({self.method}): {self.evaluations} evaluations of "
                 f"{self.points_per_evaluation} points (+ {self.sensitivity_evaluations} for "
                 f"the sensitivities), {self.wall_time:.1f} s, "
                 f"cost sum r^2 = {self.cost:.3g}"]
        for p in self.parameters:
            lines.append(f"  fitted {p.path} = {self.fitted[p.path]:.6g} "
                         f"(interval {p.low:g} .. {p.high:g})")
        for t in self.targets:
            f = self.figures[t.key]
            rel = (f - t.value) / (abs(t.value) or 1.0)
            lines.append(f"  {t.key}: target {t.value:.6g}, fitted {f:.6g} "
                         f"{HEADLINE_UNITS[t.key]}, residual {f - t.value:+.3g} "
                         f"({100 * rel:+.2f} %), weight {t.weight:g}")
            for p in self.parameters:
                lines.append(f"    d {t.key} / d {p.path} = "
                             f"{self.sensitivity[t.key][p.path]:.4g}")
        return "\n".join(lines)

    def write_config(self, raw: dict[str, Any], path: str | Path,
                     source: str | None = None) -> Path:
        """The configuration ``raw`` with the fitted values, as YAML with a header."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fitted = with_fields(raw, self.fitted)
        head = [f"# Written by tribosim calibrate from {source or 'the configuration'}.",
                "# CALIBRATED fields (fitted, not data):"]
        head += [f"#   {p} = {v!r}" for p, v in self.fitted.items()]
        head += ["# against the targets:"]
        head += [f"#   {t.key} = {t.value!r} {HEADLINE_UNITS[t.key]} (weight {t.weight:g}; "
                 f"fitted {self.figures[t.key]:.6g})"
                 + (f"; source: {t.source}" if t.source else "") for t in self.targets]
        head += ["# Every other figure stays a prediction.", ""]
        path.write_text("\n".join(head) + yaml.safe_dump(fitted, sort_keys=False))
        return path


class Evaluator:
    """Headline figures of configurations with given parameter values, cached.

    Parameters
    ----------
    raw : dict
        Base configuration.
    parameters : sequence of Parameter
    targets : sequence of Target
    points : sequence of SweepPoint
        What every evaluation runs.
    settings : PointSettings
    pool : PointPool (open)
    """

    def __init__(self, raw, parameters, targets, points, settings, pool, progress=True,
                 base_dir=None):
        self.raw, self.parameters, self.targets = raw, list(parameters), list(targets)
        self.points, self.settings, self.pool = list(points), settings, pool
        self.progress, self.base_dir = progress, base_dir
        self.cache: dict[tuple[float, ...], dict[str, Any]] = {}

    def _values(self, u: Sequence[float]) -> tuple[float, ...]:
        return tuple(p.value(x) for p, x in zip(self.parameters, u))

    def figures(self, us: Sequence[Sequence[float]]) -> list[dict[str, Any]]:
        """Headline figures at the parameter points ``us`` (u coordinates), one batch."""
        keys = [self._values(u) for u in us]
        new = list(dict.fromkeys(k for k in keys if k not in self.cache))
        if new:
            raws = [with_fields(self.raw, {p.path: v for p, v in zip(self.parameters, k)})
                    for k in new]
            res = self.pool.run_configs(raws, [self.points] * len(raws), self.settings,
                                        progress=self.progress, base_dir=self.base_dir,
                                        desc=f"calibrate (evaluation {len(self.cache) + 1}"
                                             f"{'..' + str(len(self.cache) + len(new)) if len(new) > 1 else ''})")
            for k, r, pts in zip(new, raws, res):
                self.cache[k] = headline_figures(assemble(r, pts, self.settings))
        return [self.cache[k] for k in keys]

    def figure_vector(self, fig: dict[str, Any]) -> np.ndarray:
        vals = []
        for t in self.targets:
            v = fig[t.key]
            if v is None:
                raise ValueError(f"target {t.key}: the figure is undefined at this parameter "
                                 f"value (e.g. no resonance detected); expected a figure "
                                 f"defined over the whole interval")
            vals.append(float(v))
        return np.array(vals)

    def residuals(self, fig: dict[str, Any]) -> np.ndarray:
        """r_i (module notes), 1."""
        f = self.figure_vector(fig)
        t = np.array([x.value for x in self.targets])
        w = np.array([x.weight for x in self.targets])
        return w * (f - t) / np.where(t == 0.0, 1.0, np.abs(t))


def _sensitivity(ev: Evaluator, u: np.ndarray, step: float) -> dict[str, dict[str, float]]:
    """d figure / d parameter at ``u`` by central differences (step in u, one batch)."""
    us = []
    for j in range(u.size):
        for sgn in (1.0, -1.0):
            uj = u.copy()
            uj[j] = min(1.0, max(0.0, uj[j] + sgn * step))
            us.append(uj)
    figs = ev.figures(us)
    out: dict[str, dict[str, float]] = {t.key: {} for t in ev.targets}
    for j, p in enumerate(ev.parameters):
        fp, fm = ev.figure_vector(figs[2 * j]), ev.figure_vector(figs[2 * j + 1])
        dp = p.value(us[2 * j][j]) - p.value(us[2 * j + 1][j])
        for i, t in enumerate(ev.targets):
            out[t.key][p.path] = float((fp[i] - fm[i]) / dp) if dp != 0.0 else math.nan
    return out


def calibrate(raw: dict[str, Any], targets: Sequence[Target], parameters: Sequence[Parameter],
              grid_rpm: Sequence[float], settings: PointSettings, pool, progress: bool = True,
              base_dir=None, start: str = "low", xtol: float = 1e-3,
              diff_step: float = 0.01) -> CalibrationResult:
    """Fit ``parameters`` to ``targets`` (module notes).

    Parameters
    ----------
    grid_rpm : sequence of float
        Speed grid of the figures that need one (resonances), rpm.
    start : {"low", "high", "middle"}
        least_squares start (several parameters).
    xtol : float
        Tolerance on u (fraction of each interval), 1.
    diff_step : float
        Finite-difference step in u (Jacobian, sensitivities), 1.
    """
    targets, parameters = list(targets), list(parameters)
    if not targets:
        raise ValueError("targets: expected at least one target figure")
    if not parameters:
        raise ValueError("--vary: expected at least one PATH=LOW:HIGH")
    if len({p.path for p in parameters}) != len(parameters):
        raise ValueError(f"--vary = {[p.path for p in parameters]}: expected each field once")
    check_keys([t.key for t in targets])
    for p in parameters:
        get_field(raw, p.path)
    if start not in ("low", "high", "middle"):
        raise ValueError(f"start = {start!r}: expected low, high or middle")
    points = [SweepPoint(m, r * RPM)
              for m, r in required_points([t.key for t in targets], grid_rpm)]
    ev = Evaluator(raw, parameters, targets, points, settings, pool, progress, base_dir)
    t0 = _time.perf_counter()
    if len(parameters) == 1:
        sol = minimize_scalar(lambda x: float(np.sum(ev.residuals(ev.figures([[x]])[0]) ** 2)),
                              bounds=(0.0, 1.0), method="bounded",
                              options={"xatol": xtol})
        u = np.array([float(sol.x)])
        method = "minimize_scalar (bounded)"
    else:
        def jac(x: np.ndarray) -> np.ndarray:
            base = ev.residuals(ev.figures([x])[0])
            cols, us = [], []
            for j in range(x.size):
                uj = x.copy()
                h = diff_step if uj[j] + diff_step <= 1.0 else -diff_step
                uj[j] += h
                us.append((uj, h))
            figs = ev.figures([uj for uj, _ in us])
            for (_uj, h), f in zip(us, figs):
                cols.append((ev.residuals(f) - base) / h)
            return np.column_stack(cols)

        # the ends nudged 1 % into the interval: trust-region reflective scales its steps
        # by the distance to the bounds and would not leave a start exactly on one
        x0 = {"low": START_INSET, "high": 1.0 - START_INSET, "middle": 0.5}[start]
        sol = least_squares(lambda x: ev.residuals(ev.figures([x])[0]),
                            np.full(len(parameters), x0), jac=jac, bounds=(0.0, 1.0),
                            method="trf", xtol=xtol, ftol=1e-10, gtol=1e-10)
        u = np.clip(sol.x, 0.0, 1.0)
        method = "least_squares (trf)"
    fig = ev.figures([u])[0]
    cost = float(np.sum(ev.residuals(fig) ** 2))
    n_fit = len(ev.cache)
    sens = _sensitivity(ev, u, diff_step)
    fitted = {p.path: p.value(x) for p, x in zip(parameters, u)}
    return CalibrationResult(parameters, fitted, targets,
                             {t.key: float(fig[t.key]) for t in targets}, sens,
                             n_fit, len(points), _time.perf_counter() - t0, method, cost,
                             sensitivity_evaluations=len(ev.cache) - n_fit)
