"""``tribosim calibrate``: fit configuration fields to target headline figures.

Example (the shipped synthetic targets, made by this project at C = -0.8 um)::

    tribosim calibrate --targets config/targets_synthetic_c08.yaml \\
        --vary bearing.radial_clearance=-2e-6:0 --out out/calibrate

``--targets FILE`` (YAML, ``targets: {figure: {value: V, weight: W}}``) names
headline figures (``headline.json`` keys, :mod:`tribosim.sweep.headline`), e.g.
measured on a rig or published (``config/targets_questa2023.yaml``: the study's);
``--only KEYS`` fits a subset of them; ``--vary PATH=LOW:HIGH`` (repeatable) the
numeric configuration fields to fit and their intervals. Only the points the figures need are run
(21,000 rpm dry and lubricated for the ratios; the ``--speeds`` grid for the
resonance figures). One field: bounded scalar search; several: least squares
(:mod:`tribosim.sweep.calibrate`). Printed: the fitted values, the residual per
target and the sensitivities d figure / d parameter; written: ``DIR/calibrated.yaml``
(the configuration with the fitted values) and ``DIR/calibration.json``.

``--fixed-time S`` (default 0.1 s here) runs every point for S of simulated time with
no steady-state test, so that the figures are smooth functions of the fields (a
steady-state test stops after a whole number of windows that can change with the
field and makes the objective step); 0 uses the sweep's criterion.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from .options import add_config, add_no_progress, add_pool, add_time_step, progress_enabled
from .sweep import STUDY_SPEEDS

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).


def configure(parser: argparse.ArgumentParser) -> None:
    add_config(parser, "configuration to start from")
    parser.add_argument("--targets", required=True, metavar="FILE",
                        help="YAML file of target headline figures with values and weights")
    parser.add_argument("--only", default=None, metavar="KEYS",
                        help="fit only these targets of the file (comma list of headline "
                             "figures, e.g. resonance_rpm_dry,resonance_rpm_lubricated)")
    parser.add_argument("--vary", action="append", required=True, metavar="PATH=LOW:HIGH",
                        help="numeric configuration field to fit and its interval, e.g. "
                             "bearing.radial_clearance=-2e-6:0 (repeat for several)")
    parser.add_argument("--speeds", default=STUDY_SPEEDS, metavar="RPM",
                        help=f"speed grid of the figures that need one (resonances), rpm "
                             f"(default {STUDY_SPEEDS})")
    add_pool(parser, "evaluations")
    parser.add_argument("--out", default="out/calibrate", metavar="DIR",
                        help="output folder (default out/calibrate)")
    parser.add_argument("--start", choices=("low", "high", "middle"), default="low",
                        help="least-squares start in the intervals (several fields)")
    parser.add_argument("--xtol", type=float, default=1e-3, metavar="U",
                        help="tolerance on the fitted values as a fraction of each "
                             "interval (default 1e-3)")
    parser.add_argument("--fixed-time", type=float, default=0.1, metavar="S",
                        help="simulated time per point, s, no steady-state test (default "
                             "0.1; 0: the sweep's steady-state criterion)")
    parser.add_argument("--min-window", type=float, default=None, metavar="S",
                        help="shortest analysis window, s (default 0.1 with --fixed-time 0, "
                             "else min(0.1, the fixed time / 2))")
    add_time_step(parser)
    add_no_progress(parser)


def settings_for(fixed_time: float, min_window: float | None = None,
                 time_step: float | None = None):
    """Point settings of a calibration: fixed-length runs (``fixed_time`` > 0, s) or the
    sweep's steady-state criterion (0)."""
    from tribosim.sweep.point import PointSettings
    from tribosim.sweep.steady_state import SteadyStateCriterion

    if fixed_time < 0.0 or fixed_time != fixed_time:
        raise ValueError(f"--fixed-time = {fixed_time!r}: expected >= 0 s")
    if fixed_time == 0.0:
        crit = SteadyStateCriterion.create(min_window=min_window)
    else:
        # a tolerance no envelope change meets: every point runs to the cap
        crit = SteadyStateCriterion.create(tolerance=1e-12, consecutive=1,
                                           min_window=min_window or min(0.1, fixed_time / 2),
                                           max_time=fixed_time)
    return PointSettings.create(criterion=crit, time_step=time_step)


def run(args: argparse.Namespace) -> int:
    from tribosim.config import load_config
    from tribosim.sweep.calibrate import Parameter, calibrate, load_targets
    from tribosim.sweep.grid import parse_speeds
    from tribosim.sweep.backends import check_scheduler
    from tribosim.sweep.runner import PointPool, default_workers

    check_scheduler(args.scheduler)
    cfg = load_config(args.config)
    only = None if args.only is None else [k.strip() for k in args.only.split(",")
                                            if k.strip()]
    targets = load_targets(args.targets, only)
    params = [Parameter.parse(v) for v in args.vary]
    settings = settings_for(args.fixed_time, args.min_window, args.time_step)
    workers = default_workers() if args.workers is None else args.workers
    if workers < 0:
        raise ValueError(f"--workers = {workers!r}: expected >= 0")
    grid = parse_speeds(args.speeds, "--speeds")
    print(f"calibrate: {', '.join(p.path for p in params)} against "
          f"{', '.join(t.key for t in targets)} ({workers} worker(s))")
    t0 = time.perf_counter()
    with PointPool(workers, "embedded", cfg.raw, scheduler=args.scheduler) as pool:
        res = calibrate(cfg.raw, targets, params, grid, settings, pool,
                        progress=progress_enabled(args),
                        base_dir=cfg.path.parent if cfg.path else None, start=args.start,
                        xtol=args.xtol)
    wall = time.perf_counter() - t0
    print(res.summary())
    print(f"wall time {wall:.1f} s (workers' start-up included)")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    conf = res.write_config(cfg.raw, out / "calibrated.yaml",
                            source=str(cfg.path) if cfg.path else "the preset")
    doc = res.to_dict() | {"wall_time_total_s": wall, "targets_file": str(args.targets)}
    (out / "calibration.json").write_text(json.dumps(doc, indent=1))
    print(f"written to {out}/: {conf.name}, calibration.json")
    return 0
