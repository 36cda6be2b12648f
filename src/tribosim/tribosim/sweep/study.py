"""Parameter studies: the sweep's headline figures as functions of configuration fields.

``tribosim sweep --vary PATH=START:STOP:N`` (several: a grid) sets the numeric
configuration field at the dotted ``PATH`` (``bearing.radial_clearance``,
``shaft.rayleigh_damping.ratios.0`` -- an integer indexes a list) to each of N
values from START to STOP, runs the same speed sweep per value and writes the
headline figures (:mod:`.headline`) per value: ``study.csv``, ``study.json``, one
PNG per figure against the (first) varied field, and per value ``value_<i>/``
with its ``envelopes.csv`` and ``headline.json``.

Every (value, point) pair is one independent task of one
:class:`.runner.PointPool` (the backend of every sweep), submitted all at once.
"""
from __future__ import annotations

import copy
import csv
import datetime as _dt
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from tribo_bearing_node.rating_life import default_dynamic_load_rating, default_fatigue_load_limit

from ..config import as_config
from .figures import pyplot, save_figure
from .headline import HEADLINE_FIELDS, SCALAR_KEYS, headline_figures, write_headline
from .point import PointResult, PointSettings, SweepPoint
from .resonance import excitation_orders
from .result import SweepResult, jsonable


# ------------------------------------------------------------------------------ fields
def _split(path: str, name: str) -> list[str]:
    parts = [p.strip() for p in str(path).split(".")]
    if not path or any(not p for p in parts):
        raise ValueError(f"{name} = {path!r}: expected a dotted path to a configuration "
                         f"field, e.g. bearing.radial_clearance")
    return parts


def get_field(raw: dict[str, Any], path: str, name: str = "--vary") -> float | int:
    """The numeric value at the dotted ``path`` of a configuration.

    Raises
    ------
    ValueError
        Naming the option ``name``, the path and what was expected (an existing
        field, a number -- not a bool, string, list or section).

    Examples
    --------
    >>> get_field({"bearing": {"radial_clearance": -5e-7}}, "bearing.radial_clearance")
    -5e-07
    >>> get_field({"a": {"b": [1.0, 2.0]}}, "a.b.1")
    2.0
    """
    node: Any = raw
    done: list[str] = []
    for part in _split(path, name):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            where = ".".join(done) or "the configuration"
            keys = (sorted(node) if isinstance(node, dict) else
                    f"indices 0..{len(node) - 1}" if isinstance(node, list) else "none")
            raise ValueError(f"{name} = {path!r}: no field {part!r} in {where} "
                             f"(expected one of {keys})")
        done.append(part)
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise ValueError(f"{name} = {path!r}: the field holds {node!r} "
                         f"({type(node).__name__}); expected a numeric field")
    return node


def with_fields(raw: dict[str, Any], values: dict[str, float],
                name: str = "--vary") -> dict[str, Any]:
    """A deep copy of ``raw`` with the fields ``path -> value`` set.

    An integer field takes integral values only (as ``int``).

    Examples
    --------
    >>> r = {"bearing": {"radial_clearance": 0.0, "contact": {"slices": 20}}}
    >>> with_fields(r, {"bearing.contact.slices": 10.0})["bearing"]["contact"]["slices"]
    10
    >>> r["bearing"]["contact"]["slices"]
    20
    """
    out = copy.deepcopy(raw)
    for path, value in values.items():
        old = get_field(out, path, name)
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"{name} = {path}={value!r}: expected a finite number")
        if isinstance(old, int):
            if v != round(v):
                raise ValueError(f"{name} = {path}={value!r}: {path} is an integer field; "
                                 f"expected integral values")
            v = int(round(v))
        *head, last = _split(path, name)
        node: Any = out
        for part in head:
            node = node[int(part)] if isinstance(node, list) else node[part]
        if isinstance(node, list):
            node[int(last)] = v
        else:
            node[last] = v
    return out


@dataclass(frozen=True)
class VarySpec:
    """One varied field: its dotted path and its values (the field's unit, SI)."""

    path: str
    values: tuple[float, ...]

    @classmethod
    def parse(cls, text: str, name: str = "--vary") -> "VarySpec":
        """``PATH=START:STOP:N`` (N >= 1 values, ends included) or ``PATH=V1,V2,...``.

        Examples
        --------
        >>> VarySpec.parse("bearing.radial_clearance=-2e-6:0:3").values
        (-2e-06, -1e-06, 0.0)
        >>> VarySpec.parse("simulation.duration=0:1:5").values
        (0.0, 0.25, 0.5, 0.75, 1.0)
        >>> VarySpec.parse("bearing.damping_factor=1e-5,2e-5").values
        (1e-05, 2e-05)
        """
        path, sep, spec = str(text).partition("=")
        expected = ("expected PATH=START:STOP:N (N values from START to STOP) or "
                    "PATH=V1,V2,..., e.g. bearing.radial_clearance=-2e-6:0:9")
        if not sep or not path.strip() or not spec.strip():
            raise ValueError(f"{name} = {text!r}: {expected}")
        try:
            if ":" in spec:
                start, stop, n = spec.split(":")
                count = int(n)
                if count < 1 or str(count) != n.strip():
                    raise ValueError
                vals = np.linspace(float(start), float(stop), count)
            else:
                vals = np.array([float(v) for v in spec.split(",")])
        except ValueError:
            raise ValueError(f"{name} = {text!r}: {expected}") from None
        if not np.all(np.isfinite(vals)):
            raise ValueError(f"{name} = {text!r}: expected finite values")
        return cls(path.strip(), tuple(float(v) for v in vals))


# ------------------------------------------------------------------------------ results
def run_metadata(raw: dict[str, Any], settings: PointSettings, **extra: Any) -> dict[str, Any]:
    """The run description a :class:`SweepResult` carries (SI; see ``SweepResult``)."""
    cfg = as_config(raw)
    bp, sim = cfg.bearing, cfg.simulation
    meta = {"date": _dt.datetime.now().isoformat(timespec="seconds"),
            "time_step_s": settings.time_step or sim.time_step,
            "radial_clearance_m": bp.bearing.radial_clearance,
            "composite_roughness_m": bp.bearing.composite_roughness,
            "unloaded_rule": bp.film_solver.unloaded_rule,
            "thermal": bp.lubricant.thermal,
            "starvation": bp.lubricant.starvation,
            "damping_factor_s": bp.bearing.damping_factor,
            "inner_raceway_radius_m": 0.5 * (bp.bearing.pitch_diameter
                                             - bp.bearing.roller_diameter),
            "roller_radius_m": 0.5 * bp.bearing.roller_diameter,
            "pinion_section_diameter_m": cfg.shaft.pinion_section_diameter,
            "bearing": settings.bearing,
            "bearing_geometry": {"roller_count": bp.bearing.roller_count,
                                 "roller_diameter": bp.bearing.roller_diameter,
                                 "pitch_diameter": bp.bearing.pitch_diameter},
            **_life_metadata(bp)}
    orders = excitation_orders(raw)
    if len(orders) > 1:
        meta["ripple_order"] = orders[1]
    meta.update(extra)
    return meta


def _life_metadata(bp) -> dict[str, Any]:
    """The rating-life inputs of a run (N, 1, m^2/s): C_r, C_u as used, e_C, a_1's S, nu."""
    life = bp.bearing.life
    return {"dynamic_load_rating_n": life.dynamic_load_rating or default_dynamic_load_rating(bp),
            "fatigue_load_limit_n": life.fatigue_load_limit or default_fatigue_load_limit(bp),
            "contamination_factor": life.contamination_factor,
            "reliability_pct": life.reliability,
            "kinematic_viscosity_m2_s": bp.kinematic_viscosity}


def assemble(raw: dict[str, Any], results: Sequence[PointResult], settings: PointSettings,
             **meta: Any) -> SweepResult:
    """A :class:`SweepResult` of ``results`` run with ``raw`` (metadata from ``raw``)."""
    teeth = int(raw.get("gear", {}).get("pinion", {}).get("teeth", 17))
    md = run_metadata(raw, settings, total_steps=int(sum(p.steps for p in results)), **meta)
    return SweepResult(list(results), settings, teeth, md)


@dataclass
class StudyResult:
    """Headline figures per value of the varied fields.

    Attributes
    ----------
    paths : list of str
        Varied fields (dotted paths).
    values : list of tuple of float
        One tuple per run (grid order: the last path varies fastest), field units.
    sweeps : list of SweepResult
        The sweep of each run (traces kept).
    """

    paths: list[str]
    values: list[tuple[float, ...]]
    sweeps: list[SweepResult] = field(repr=False)

    @property
    def figures(self) -> list[dict[str, Any]]:
        """Headline figures of each run."""
        return [headline_figures(s) for s in self.sweeps]

    def column(self, key: str) -> np.ndarray:
        """A scalar figure over the runs (nan where undefined)."""
        return np.array([np.nan if f[key] is None else float(f[key]) for f in self.figures])

    def to_csv(self, path: str | Path) -> Path:
        """``study.csv``: the varied values and the figures, header ``name [unit]``."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(self.paths) + [f"{k} [{u}]" for k, u, _ in HEADLINE_FIELDS])
            for vals, fig in zip(self.values, self.figures):
                row = [repr(float(v)) for v in vals]
                for k, _, _ in HEADLINE_FIELDS:
                    v = fig[k]
                    row.append("nan" if v is None else
                               ";".join(f"{x:g}" for x in v) if isinstance(v, list)
                               else repr(float(v)))
                w.writerow(row)
        return path

    def to_json(self, path: str | Path) -> Path:
        """``study.json``: paths, units and per run the values and figures."""
        path = Path(path)
        doc = {"paths": self.paths,
               "units": {k: u for k, u, _ in HEADLINE_FIELDS},
               "runs": [{"values": dict(zip(self.paths, vals)), "figures": fig}
                        for vals, fig in zip(self.values, self.figures)]}
        path.write_text(json.dumps(jsonable(doc), indent=1, allow_nan=False))
        return path

    def plot(self, out: str | Path) -> list[Path]:
        """One PNG per scalar figure against the first varied field (a line per
        combination of the others); figures undefined at every value are skipped."""
        plt = pyplot()
        out = Path(out)
        files = []
        x = np.array([v[0] for v in self.values])
        others = [v[1:] for v in self.values]
        groups = list(dict.fromkeys(others))
        for key, unit, desc in HEADLINE_FIELDS:
            if key not in SCALAR_KEYS:
                continue
            y = self.column(key)
            if not np.any(np.isfinite(y)):
                continue
            fig, ax = plt.subplots(figsize=(6.0, 4.0))
            for g in groups:
                sel = np.array([o == g for o in others])
                label = (", ".join(f"{p}={v:g}" for p, v in zip(self.paths[1:], g))
                         if g else None)
                ax.plot(x[sel], y[sel], marker="o", label=label)
            ax.set_xlabel(self.paths[0])
            ax.set_ylabel(f"{key} [{unit}]")
            ax.set_title(desc, fontsize=9)
            ax.grid(True, alpha=0.3)
            if len(groups) > 1:
                ax.legend(fontsize=7)
            files.append(save_figure(fig, out / f"study_{key}.png"))
        return files

    def write(self, out: str | Path) -> list[Path]:
        """Every file of the study into ``out`` (module notes)."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        files = [self.to_csv(out / "study.csv"), self.to_json(out / "study.json")]
        for i, s in enumerate(self.sweeps):
            files.append(s.to_csv(out / f"value_{i}" / "envelopes.csv"))
            files.append(write_headline(s, out / f"value_{i}" / "headline.json"))
        return files + self.plot(out)


def study_grid(specs: Sequence[VarySpec]) -> list[tuple[float, ...]]:
    """Every combination of the specs' values (the last varies fastest)."""
    return list(itertools.product(*(s.values for s in specs)))


def run_study(raw: dict[str, Any], specs: Sequence[VarySpec], points: Sequence[SweepPoint],
              settings: PointSettings, pool, progress: bool = True,
              base_dir: str | Path | None = None, **meta: Any) -> StudyResult:
    """Run ``points`` for every combination of the varied values on ``pool``.

    Parameters
    ----------
    raw : dict
        Base configuration.
    specs : sequence of VarySpec
    points : sequence of SweepPoint
        The same points for every value.
    settings : PointSettings
    pool : tribosim.sweep.runner.PointPool
        Open pool; every (value, point) is one task.
    """
    if not specs:
        raise ValueError("--vary: expected at least one PATH=START:STOP:N")
    paths = [s.path for s in specs]
    if len(set(paths)) != len(paths):
        raise ValueError(f"--vary = {paths}: expected each field once")
    for s in specs:
        get_field(raw, s.path)                     # field exists and is numeric
    grid = study_grid(specs)
    raws = [with_fields(raw, dict(zip(paths, vals))) for vals in grid]
    results = pool.run_configs(raws, [list(points)] * len(raws), settings, progress=progress,
                               base_dir=base_dir, desc=f"study ({len(grid)} values)")
    sweeps = [assemble(r, res, settings, **meta, varied=dict(zip(paths, vals)))
              for r, res, vals in zip(raws, results, grid)]
    return StudyResult(paths, grid, sweeps)
