"""Film-model comparison of a sweep: isothermal vs thermal vs starved, lubricated.

``tribosim sweep --compare-film-models`` (used by ``make sweep``) runs, for every film
model of :data:`FILM_MODELS`, the lubricated co-simulation at :data:`COMPARE_RPM`
with the same steady-state settings as the main sweep, the quasi-static bearing at
the representative radial load :data:`STATIC_LOAD` (lubricated and dry, for the
lubricated-vs-dry stiffening) and the Campbell prediction of the mesh-order crossing
(bearings linearised at the static point with that film model). Written to
``film_models.csv``, ``film_models.png`` and a section of ``report.md``.

The thermal and starvation inputs are the config's lubricant fields (documented
assumptions, docs/design/film_corrections.md); the starved case uses
:data:`STARVED_OIL_LAYER` unless the config already selects starvation.
SI units inside; the table prints um, N/um, N and rpm.
"""
from __future__ import annotations

import copy
import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.quasi_static import solve_quasi_static

from ..config import RPM, as_config
from .point import SweepPoint
from .resonance import campbell_crossings
from .runner import run_points

#: Film models compared: label -> lubricant fields over the config's.
FILM_MODELS: dict[str, dict[str, Any]] = {
    "isothermal": {"thermal": "isothermal", "starvation": "flooded"},
    "murch_wilson": {"thermal": "murch_wilson", "starvation": "flooded"},
    "gupta": {"thermal": "gupta", "starvation": "flooded"},
    "starved": {"thermal": "isothermal", "starvation": "chevalier"},
}
#: Inlet oil layer of the starved case, m (about half the isothermal 21,000 rpm film).
STARVED_OIL_LAYER = 2.0e-6
#: Speeds of the comparison, rpm.
COMPARE_RPM = (1000.0, 12500.0, 21000.0)
#: Representative radial load of the quasi-static columns (on the inner race, +y), N.
STATIC_LOAD = (1500.0, 0.0)


def film_model_config(raw: dict[str, Any], name: str) -> dict[str, Any]:
    """The configuration with the lubricant fields of film model ``name``."""
    if name not in FILM_MODELS:
        raise ValueError(f"film model = {name!r}: expected one of {list(FILM_MODELS)}")
    r = copy.deepcopy(raw)
    lub = dict(FILM_MODELS[name])
    if lub["starvation"] == "chevalier" and r["lubricant"].get("starvation") != "chevalier":
        lub["inlet_oil_layer"] = STARVED_OIL_LAYER
    r["lubricant"].update(lub)
    return r


@dataclass
class FilmModelComparison:
    """Rows (one per film model and speed, SI) and the Campbell mesh-order crossings.

    ``rows`` keys: model, rpm, film_min (m), contact_stiffness_max (N/m),
    bearing_stiffness_yy_max (N/m), contact_force_max (N) of the co-simulation;
    static_film_min (m), static_stiffness (N/m along the load), static_stiffness_dry
    (N/m) of the quasi-static bearing at STATIC_LOAD. ``resonance`` maps a film model
    (and ``dry``) to the mesh-order bending crossing of the Campbell prediction nearest
    to 13,000 rpm (the study's resonance band; rad/s, NaN if none). ``wall_time`` is
    the summed wall time of the film model's co-simulation points, s
    (PointResult.wall_time).
    """

    rows: list[dict[str, Any]]
    resonance: dict[str, float]
    wall_time: dict[str, float] = field(default_factory=dict)

    def value(self, model: str, rpm: float, key: str) -> float:
        for r in self.rows:
            if r["model"] == model and abs(r["rpm"] - rpm) < 1e-6:
                return float(r[key])
        raise KeyError(f"no row for model {model!r} at {rpm} rpm")

    def to_csv(self, path: str | Path) -> Path:
        """All rows in SI units; returns the path."""
        path = Path(path)
        keys = list(self.rows[0])
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(keys + ["resonance_rpm"])
            for r in self.rows:
                w.writerow([r[k] for k in keys] + [self.resonance.get(r["model"], math.nan)
                                                   / RPM])
        return path

    def plot(self, path: str | Path | None = None):
        """Film, bearing stiffness and contact force over speed per film model (PNG)."""
        import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt  # as in FilmModelComparison.plot

        fig, axes = plt.subplots(1, 3, figsize=(13, 4))
        panels = (("film_min", 1e6, "min film h_c [um]"),
                  ("bearing_stiffness_yy_max", 1e-6, "bearing stiffness K_yy max [N/um]"),
                  ("contact_force_max", 1.0, "contact force Q max [N]"))
        for ax, (key, scale, label) in zip(axes, panels):
            for m in FILM_MODELS:
                rs = [r for r in self.rows if r["model"] == m]
                ax.plot([r["rpm"] for r in rs], [r[key] * scale for r in rs], marker="o",
                        label=m)
            ax.set_xlabel("speed [rpm]")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[0].legend()
        fig.suptitle("lubricated bearing: isothermal vs thermal vs starved film")
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=120, bbox_inches="tight")
        return fig

    def markdown(self, figure: str | None = None) -> list[str]:
        """The report section (lines of Markdown)."""
        lines = ["## Film models: isothermal vs thermal vs starved (lubricated)", "",
                 "Co-simulation envelopes (same steady-state settings as the sweep) and the "
                 f"quasi-static bearing at a radial load of {STATIC_LOAD[0]:g} N. Thermal: "
                 "inlet shear heating, Murch-Wilson or Gupta et al.; starved: Chevalier et al. "
                 "inlet oil layer. Thermal properties and the oil layer are documented "
                 "assumptions (docs/design/film_corrections.md), not the study's data. "
                 "Stiffening = static K_lub / K_dry - 1.", "",
                 "| film model | rpm | h min [um] | K_c max [N/um] | K_yy max [N/um] | "
                 "Q max [N] | static h min [um] | static K [N/um] | stiffening vs dry | "
                 "Campbell mesh crossing [rpm] |",
                 "|---|---|---|---|---|---|---|---|---|---|"]
        for r in self.rows:
            res = self.resonance.get(r["model"], math.nan)
            lines.append(
                f"| {r['model']} | {r['rpm']:.0f} | {r['film_min'] * 1e6:.3g} | "
                f"{r['contact_stiffness_max'] * 1e-6:.4g} | "
                f"{r['bearing_stiffness_yy_max'] * 1e-6:.4g} | {r['contact_force_max']:.4g} | "
                f"{r['static_film_min'] * 1e6:.3g} | {r['static_stiffness'] * 1e-6:.4g} | "
                f"{100 * (r['static_stiffness'] / r['static_stiffness_dry'] - 1):+.1f} % | "
                f"{res / RPM:.0f} |")
        dry = self.resonance.get("dry", math.nan)
        lines += ["", f"Dry model, same Campbell prediction: {dry / RPM:.0f} rpm."]
        top = max(COMPARE_RPM)
        try:
            h0 = self.value("isothermal", top, "static_film_min")
            parts = [f"{m} {100 * (1 - self.value(m, top, 'static_film_min') / h0):.0f} %"
                     for m in FILM_MODELS if m != "isothermal"]
            lines += ["", f"Film reduction at {top:.0f} rpm against the isothermal film "
                          f"(static, min over rollers): " + ", ".join(parts) + "."]
        except KeyError:
            pass
        if self.wall_time:
            base = self.wall_time.get("isothermal")
            lines += ["", "Co-simulation wall time per film model (sum over its points): " + ", ".join(
                f"{m} {t:.1f} s" + (f" ({t / base:.2f}x)" if base else "")
                for m, t in self.wall_time.items()) + "."]
        if figure:
            lines += ["", f"![film models]({figure})"]
        return lines


def _static(raw: dict[str, Any], model: str, rpm: float):

    bm = BearingModel(as_config(raw).bearing, model)
    return solve_quasi_static(bm, STATIC_LOAD[0], STATIC_LOAD[1], rpm * RPM)


def _first_mesh_crossing(raw: dict[str, Any], model: str, speeds: Sequence[float],
                         teeth: float) -> float:
    """Speed of the mesh-order (``teeth`` x) bending crossing nearest to the middle of
    ``speeds`` (rad/s; NaN if none): the study's resonance band."""
    lo, hi = min(speeds), max(speeds)
    cs = [c for c in campbell_crossings(raw, model, (lo, hi), (teeth,))
          if c.kind == "bending" and abs(c.order - teeth) < 1e-9]
    if not cs:
        return math.nan
    mid = 0.5 * (lo + hi)
    return min(cs, key=lambda c: abs(c.speed - mid)).speed


def compare_film_models(raw: dict[str, Any], settings, workers: int = 0,
                        progress: bool = False, speeds_rpm: Sequence[float] = COMPARE_RPM,
                        campbell_range_rpm: tuple[float, float] = (9000.0, 17000.0),
                        **run_kw) -> FilmModelComparison:
    """Run the comparison (module docstring); ``run_kw`` go to ``runner.run_points``."""
    teeth = float(raw.get("gear", {}).get("pinion", {}).get("teeth", 17))
    crange = tuple(w * RPM for w in campbell_range_rpm)
    rows: list[dict[str, Any]] = []
    resonance: dict[str, float] = {}
    wall: dict[str, float] = {}
    for name in FILM_MODELS:
        r = film_model_config(raw, name)
        pts = [SweepPoint("lubricated", w * RPM) for w in speeds_rpm]
        results = run_points(r, pts, settings, workers=min(workers, len(pts)),
                             progress=progress, **run_kw)
        # the points' own wall times: the pool start and numba's first compilation
        # (paid by whichever film model runs first) are left out
        wall[name] = float(sum(p.wall_time for p in results))
        for p, rpm in zip(results, speeds_rpm):
            lub = _static(r, "lubricated", rpm)
            dry = _static(r, "dry", rpm)
            e = p.envelopes
            rows.append({"model": name, "rpm": rpm,
                         "film_min": e["film_thickness_min"],
                         "contact_stiffness_max": e["contact_stiffness_max"],
                         "bearing_stiffness_yy_max": e["bearing_stiffness_yy_max"],
                         "contact_force_max": e["contact_force_max"],
                         "static_film_min": lub.min_film_thickness,
                         "static_stiffness": lub.load_direction_stiffness,
                         "static_stiffness_dry": dry.load_direction_stiffness})
        resonance[name] = _first_mesh_crossing(r, "lubricated", crange, teeth)
    resonance["dry"] = _first_mesh_crossing(raw, "dry", crange, teeth)
    return FilmModelComparison(rows, resonance, wall)


def write_film_models(cmp: FilmModelComparison, out: Path, report: Path | None) -> list[Path]:
    """``film_models.csv``, ``film_models.png`` and the section appended to ``report``."""
    out = Path(out)
    files = [cmp.to_csv(out / "film_models.csv")]
    fig = cmp.plot(out / "film_models.png")
    import matplotlib.pyplot as plt  # as in FilmModelComparison.plot
    plt.close(fig)
    files.append(out / "film_models.png")
    if report is not None and Path(report).exists():
        with Path(report).open("a") as fh:
            fh.write("\n" + "\n".join(cmp.markdown("film_models.png")) + "\n")
    return files
