"""``tribosim sweep``: the study's speed sweep, dry vs lubricated, with its figures and
the validation report.

Example::

    tribosim sweep --out out/sweep                       # the study's sweep, preset
    tribosim sweep --speeds 1000,12000,21000 --refine none --max-time 0.5 --out out/s

Speeds in rpm at this edge (``START:STOP:STEP`` and/or comma lists; the default is
the study's grid: every 1000 rpm from 1000 to 21,000, refined to 250 rpm between
12,000 and 14,000). Each point runs until steady state (``--tolerance``,
``--min-window``, ``--max-time``; :mod:`tribosim.sweep.steady_state`); then the
envelopes at the inner race of the input bearing are written to ``DIR``:
``envelopes.csv``, ``envelopes.json``, ``differences.csv``, ``traces.npz``,
``headline.json`` (the study's headline figures, :mod:`tribosim.sweep.headline`), the
PNG figures and ``report.md`` (the headline table, then our figures beside the study's).

Parameter studies: ``--vary PATH=START:STOP:N`` (any numeric configuration field by
its dotted path; several give a grid) runs the sweep per value and writes the
headline figures per value (``study.csv``, ``study.json``, ``study_<figure>.png``;
:mod:`tribosim.sweep.study`)::

    tribosim sweep --vary bearing.radial_clearance=-2e-6:0:9 --speeds 1000,21000 \
        --refine none --out out/clearance
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from tribo_common.units import RPM

from .options import (add_config, add_no_progress, add_pool, add_time_step, option_errors,
                      progress_enabled)

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).

# the study's grid (tribosim.sweep.grid.STUDY_SPEEDS / STUDY_REFINE; not imported here
# so that ``tribosim --help`` does not load numpy and the configuration models)
STUDY_SPEEDS = "1000:21000:1000"
STUDY_REFINE = "12000:14000:250"


def configure(parser: argparse.ArgumentParser) -> None:
    add_config(parser)
    parser.add_argument("--models", default="dry,lubricated", metavar="LIST",
                        help="bearing models, comma separated (default dry,lubricated)")
    parser.add_argument("--speeds", default=STUDY_SPEEDS, metavar="RPM",
                        help=f"speed grid, rpm: START:STOP:STEP and/or a comma list "
                             f"(default {STUDY_SPEEDS})")
    parser.add_argument("--refine", default=STUDY_REFINE, metavar="RPM",
                        help=f"refinement band, rpm, same syntax, 'none' for none "
                             f"(default {STUDY_REFINE})")
    add_pool(parser, "points")
    parser.add_argument("--transport", choices=("embedded", "ros"), default="embedded",
                        help="in-process fused loop (default) or one ROS 2 run per point")
    parser.add_argument("--out", default="out/sweep", metavar="DIR",
                        help="output folder (default out/sweep)")
    parser.add_argument("--tolerance", type=float, default=None, metavar="TOL",
                        help="steady state: largest relative envelope change between "
                             "windows (default 0.01)")
    parser.add_argument("--consecutive", type=int, default=None, metavar="N",
                        help="steady state: comparisons in a row below the tolerance "
                             "(default 2)")
    parser.add_argument("--min-window", type=float, default=None, metavar="S",
                        help="shortest analysis window, s; whole cage revolutions "
                             "(default 0.1)")
    parser.add_argument("--max-time", type=float, default=None, metavar="S",
                        help="simulated-time cap per point, s (default 1.0; the ROS "
                             "transport always runs it). A point runs at least "
                             "consecutive + 1 windows: a cap below that at some speed is "
                             "refused, naming the least cap that holds")
    add_time_step(parser)
    parser.add_argument("--resolve-resonance", action="store_true",
                        help="add 250 rpm points between the coarse neighbours of each "
                             "model's acceleration peak when it lies outside the refined "
                             "band (both models), so the peak can be refined")
    parser.add_argument("--no-campbell", action="store_true",
                        help="skip the Campbell prediction of the mesh-order crossings")
    parser.add_argument("--vary", action="append", default=[], metavar="PATH=START:STOP:N",
                        help="parameter study: run the sweep for N values of the numeric "
                             "configuration field PATH (dotted, e.g. "
                             "bearing.radial_clearance=-2e-6:0:9, or PATH=V1,V2,...) and "
                             "write the headline figures per value; repeat for a grid")
    add_no_progress(parser)
    parser.add_argument("--compare-film-models", action="store_true",
                        help="also compare isothermal, thermal (Murch-Wilson, Gupta) and "
                             "starved films, lubricated, at 1000/12500/21000 rpm: "
                             "film_models.csv/.png and a report.md section "
                             "(tribosim.sweep.film_models)")


def _models(text: str) -> tuple[str, ...]:
    models = tuple(m.strip() for m in text.split(",") if m.strip())
    bad = [m for m in models if m not in ("dry", "lubricated")]
    if not models or bad or len(set(models)) != len(models):
        raise ValueError(f"--models = {text!r}: expected a comma list of 'dry' and/or "
                         f"'lubricated'")
    return models


def _check_options(args: argparse.Namespace) -> None:
    """Validate the numeric options before any point runs (names option and value)."""
    for name in ("tolerance", "min_window", "max_time", "time_step"):
        v = getattr(args, name, None)
        if v is not None and not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"--{name.replace('_', '-')} = {v!r}: expected a finite value > 0")
    if args.consecutive is not None and args.consecutive < 1:
        raise ValueError(f"--consecutive = {args.consecutive!r}: expected >= 1")


def _settings(args: argparse.Namespace):
    """The points' settings from the options; a bad value is named as its option, in its
    unit (:func:`.options.option_errors`)."""
    from tribosim.sweep.point import PointSettings
    from tribosim.sweep.steady_state import SteadyStateCriterion

    given = {f"{section}.{field}": (option, getattr(args, field), unit, 1.0)
             for section, field, option, unit in (
                 ("steady_state", "tolerance", "--tolerance", ""),
                 ("steady_state", "consecutive", "--consecutive", ""),
                 ("steady_state", "min_window", "--min-window", "s"),
                 ("steady_state", "max_time", "--max-time", "s"),
                 ("sweep", "time_step", "--time-step", "s"))
             if getattr(args, field) is not None}
    try:
        crit = SteadyStateCriterion.create(tolerance=args.tolerance, consecutive=args.consecutive,
                                           min_window=args.min_window, max_time=args.max_time)
        return PointSettings.create(criterion=crit, time_step=args.time_step)
    except ValueError as exc:
        raise ValueError(option_errors(str(exc), given)) from None


def check_speeds(cfg, speeds) -> None:
    """Every speed of the grid is one the configuration admits (the motor's range):
    checked before any point runs, named as ``--speeds`` in rpm."""
    for w in speeds:
        try:
            cfg.with_overrides(speed=float(w))
        except ValueError as exc:
            raise ValueError(option_errors(str(exc), {"simulation.speed": (
                "--speeds", f"{w / RPM:g}", "rpm", RPM)})) from None


def run(args: argparse.Namespace) -> int:
    from tribosim.config import load_config
    from tribosim.sweep.grid import sweep_speeds
    from tribosim.sweep.point import SweepPoint, check_time_cap
    from tribosim.sweep.backends import check_scheduler
    from tribosim.sweep.runner import default_workers, run_sweep

    _check_options(args)
    cfg = load_config(args.config)
    check_scheduler(args.scheduler)
    models = _models(args.models)
    speeds = sweep_speeds(args.speeds, args.refine)
    settings = _settings(args)
    crit = settings.criterion
    check_speeds(cfg, speeds)
    check_time_cap(cfg, speeds, settings)
    workers = default_workers() if args.workers is None else args.workers
    if workers < 0:
        raise ValueError(f"--workers = {workers!r}: expected >= 0")
    if args.vary:
        return _run_study(cfg, models, speeds, settings, workers, args)
    workers = min(workers, len(models) * speeds.size)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    points = [SweepPoint(m, float(w)) for m in models for w in speeds]
    base_dir = cfg.path.parent if cfg.path else None
    where = (f"{workers} worker(s)" if args.scheduler == "process" else
             f"Dask LocalCluster of {workers} worker(s)" if args.scheduler == "local" else
             f"the Dask cluster at {args.scheduler}")
    print(f"sweep: {len(points)} points ({', '.join(models)} x {speeds.size} speeds, "
          f"{speeds[0] / RPM:.0f} to {speeds[-1] / RPM:.0f} rpm), {args.transport} "
          f"transport, {where}; steady state: change < "
          f"{100 * crit.tolerance:g} % for {crit.consecutive} windows of >= "
          f"{crit.min_window:g} s, cap {crit.max_time:g} s")
    jobs = {} if args.no_campbell else _campbell_jobs(cfg.raw, models, speeds)
    t0 = time.perf_counter()
    info: dict = {}
    results, job_results = run_sweep(cfg.raw, points, settings, workers=workers,
                                     transport=args.transport, progress=progress_enabled(args),
                                     base_dir=base_dir, config_path=cfg.path,
                                     run_root=out / "ros_runs", jobs=jobs,
                                     scheduler=args.scheduler, info=info)
    if args.resolve_resonance:
        results += _resolve(cfg, results, models, settings, workers, args, base_dir, out, info)
    wall = time.perf_counter() - t0
    res = _assemble(cfg, results, settings, args, info.get("workers", workers), wall)
    res.metadata.update(scheduler=args.scheduler, retried_points=info.get("retried_points", 0))
    for name, value in job_results.items():
        model = name.split(":", 1)[1]
        res.campbell[model] = value["crossings"]
        res.campbell_modes[model] = {k: v for k, v in value.items() if k != "crossings"}
    files = write_outputs(res, out)
    if args.compare_film_models:
        files += _film_models(cfg, settings, workers, args, base_dir, out)
    _print_summary(res, wall, files)
    return 0


def _assemble(cfg, results, settings, args, workers, wall):
    from tribosim.sweep.study import assemble

    return assemble(cfg.raw, results, settings,
                    config=str(cfg.path) if cfg.path else None, transport=args.transport,
                    workers=workers, wall_time_s=wall)


def _run_study(cfg, models, speeds, settings, workers, args) -> int:
    """``--vary``: the sweep per value of the varied fields (module notes)."""
    from tribosim.sweep.point import SweepPoint, check_time_cap
    from tribosim.sweep.runner import PointPool
    from tribosim.sweep.study import VarySpec, run_study, study_grid, with_fields

    if args.transport != "embedded":
        raise ValueError(f"--transport = {args.transport!r} with --vary: expected embedded "
                         f"(parameter studies run in process)")
    if args.resolve_resonance:
        raise ValueError("--resolve-resonance with --vary: expected the speeds of the study "
                         "given with --speeds/--refine (the same for every value)")
    specs = [VarySpec.parse(v) for v in args.vary]
    points = [SweepPoint(m, float(w)) for m in models for w in speeds]
    grid = study_grid(specs)
    for vals in grid:           # a varied geometry changes the cage period, so the windows
        check_time_cap(with_fields(cfg.raw, dict(zip([s.path for s in specs], vals))),
                       speeds, settings)
    n = len(grid)
    workers = min(workers, n * len(points))
    print(f"study: {n} values of {', '.join(s.path for s in specs)} x {len(points)} points "
          f"({', '.join(models)} x {speeds.size} speeds, {speeds[0] / RPM:.0f} to "
          f"{speeds[-1] / RPM:.0f} rpm), {workers} worker(s)")
    t0 = time.perf_counter()
    with PointPool(workers, "embedded", cfg.raw, scheduler=args.scheduler) as pool:
        study = run_study(cfg.raw, specs, points, settings, pool,
                          progress=progress_enabled(args),
                          base_dir=cfg.path.parent if cfg.path else None,
                          config=str(cfg.path) if cfg.path else None, workers=workers)
    wall = time.perf_counter() - t0
    files = study.write(Path(args.out))
    print(f"{n} values x {len(points)} points in {wall:.1f} s wall")
    for vals, fig in zip(study.values, study.figures):
        head = ", ".join(f"{p}={v:g}" for p, v in zip(study.paths, vals))
        shown = {k: v for k, v in fig.items() if v is not None and not isinstance(v, list)}
        print(f"  {head}: " + ", ".join(f"{k} {v:.4g}" for k, v in shown.items()))
    print(f"written to {Path(args.out)}/: study.csv, study.json, {len(files) - 2} more files")
    return 0


def _resolve(cfg, results, models, settings, workers, args, base_dir, out, info) -> list:
    """Extra points around the unrefined acceleration peaks (``--resolve-resonance``)."""
    import numpy as np

    from tribosim.sweep.point import SweepPoint
    from tribosim.sweep.resonance import refinement_speeds
    from tribosim.sweep.result import SweepResult
    from tribosim.sweep.runner import run_points

    first = SweepResult(list(results), settings)
    extra: set[float] = set()
    for m, r in first.resonances().items():
        extra.update(float(w) for w in refinement_speeds(first.speeds(m), r))
    if not extra:
        return []
    speeds = np.array(sorted(extra))
    print(f"resolving the resonance peaks: {speeds.size} more speeds "
          f"({', '.join(f'{w / RPM:.0f}' for w in speeds)} rpm)")
    pts = [SweepPoint(m, float(w)) for m in models for w in speeds]
    more: dict = {}
    res = run_points(cfg.raw, pts, settings, workers=min(workers, len(pts)),
                     transport=args.transport, progress=progress_enabled(args),
                     base_dir=base_dir, config_path=cfg.path, run_root=out / "ros_runs",
                     scheduler=args.scheduler, info=more)
    info["retried_points"] = info.get("retried_points", 0) + more.get("retried_points", 0)
    return res


def _film_models(cfg, settings, workers, args, base_dir, out: Path) -> list[Path]:
    """``--compare-film-models``: the comparison, appended to report.md."""
    from tribosim.sweep.film_models import compare_film_models, write_film_models

    print("film models: isothermal, murch_wilson, gupta, starved (lubricated)")
    cmp = compare_film_models(cfg.raw, settings, workers=workers,
                              progress=progress_enabled(args), transport=args.transport,
                              base_dir=base_dir, config_path=cfg.path,
                              run_root=out / "ros_runs")
    return write_film_models(cmp, out, out / "report.md")


def _campbell_jobs(raw, models, speeds) -> dict:
    """The Campbell prediction of each model as side jobs of the sweep's workers."""
    from tribosim.sweep.resonance import campbell_prediction, excitation_orders

    lo, hi = float(speeds.min()), float(speeds.max())
    if hi <= lo:
        return {}
    orders = excitation_orders(raw)
    return {f"campbell:{m}": (campbell_prediction, (raw, m, (lo, hi), orders)) for m in models}


def write_outputs(res, out: Path) -> list[Path]:
    """Every file of a sweep into ``out``."""
    from tribosim.sweep.figures import write_figures
    from tribosim.sweep.headline import write_headline
    from tribosim.sweep.report import STUDY, write_report

    files = [res.to_csv(out / "envelopes.csv"), res.to_json(out / "envelopes.json"),
             res.differences_to_csv(out / "differences.csv"),
             res.traces_to_npz(out / "traces.npz"), write_headline(res, out / "headline.json")]
    from tribosim.sweep.engineering_figures import write_engineering_figures

    figs = write_figures(res, out, STUDY) + write_engineering_figures(res, out)
    files += figs
    files.append(write_report(res, out / "report.md", [f.name for f in figs]))
    return files


def _print_summary(res, wall: float, files) -> None:
    pts = res.points
    steps = sum(p.steps for p in pts)
    steady = sum(p.steady for p in pts)
    print(f"{len(pts)} points in {wall:.1f} s wall ({steps:,} steps, "
          f"{steps / max(wall, 1e-9):,.0f} steps/s; {steps / max(len(pts), 1):,.0f} "
          f"steps per point); steady state reached at {steady}/{len(pts)} points")
    if res.metadata.get("retried_points"):
        print(f"  retried {res.metadata['retried_points']} point(s): their worker died "
              f"mid-point and the Dask scheduler ran them again")
    from tribosim.sweep.resonance import resonance_caveat

    for m, r in res.resonances().items():
        caveat = resonance_caveat(r)
        print(f"  {m}: resonance at {r.rpm:.0f} rpm (mesh {r.mesh_frequency:.0f} Hz; "
              f"grid peak {r.grid_speed / RPM:.0f} rpm, a_y p2p {r.amplitude:.1f} m/s2)"
              + (f"; caveat: {caveat}" if caveat else ""))
    shift = res.resonance_shift()
    if shift is not None and math.isfinite(shift):
        print(f"  shift lubricated - dry: {shift / RPM:+.0f} rpm")
    from tribosim.sweep.headline import format_value, headline_figures

    print("headline figures (headline.json):")
    for k, v in headline_figures(res).items():
        print(f"  {k} = {format_value(k, v)}")
    print(f"written to {files[0].parent}/: " + ", ".join(f.name for f in files))
