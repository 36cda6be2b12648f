"""``tribosim modes``: natural frequencies of the shaft on its bearings and the
Campbell diagram.

Example::

    tribosim modes --model both --speed 12500 --out out/modes

At ``--speed`` (rpm) each bearing is linearised at the static operating point (weight +
mean mesh forces at that speed, static equilibrium of the whole shaft) and the table
of natural frequencies (Hz), kinds and whirl is printed per model. Over the speed
range (rpm) the Campbell diagram with the 1x and 17x (gear mesh) order lines is
written as PNG (and CSV), with the predicted crossing speeds printed.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from tribo_common.units import RPM

from .options import add_config

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--model", choices=("dry", "lubricated", "both"), default="both",
                        help="bearing model(s) (default both)")
    parser.add_argument("--speed", type=float, default=None, metavar="RPM",
                        help="speed of the frequency table, rpm (default simulation.speed)")
    add_config(parser)
    parser.add_argument("--out", default="out/modes", metavar="DIR",
                        help="output folder of campbell.png/.csv (default out/modes)")
    parser.add_argument("--n-modes", type=int, default=10, metavar="N",
                        help="modes shown (default 10)")
    parser.add_argument("--range", type=float, nargs=3, default=(1000.0, 21000.0, 250.0),
                        metavar=("START", "STOP", "STEP"),
                        help="Campbell speed range, rpm (default 1000 21000 250)")
    parser.add_argument("--orders", type=float, nargs="+", default=None, metavar="K",
                        help="order lines (default 1 and the pinion tooth count)")
    parser.add_argument("--no-plot", action="store_true", help="table only")


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from shaft_dynamics_node.assembly import ShaftModel
    from shaft_dynamics_node.campbell import plot_campbell

    from tribosim.composition.campbell import campbell_diagram, modes_at_speed
    from tribosim.config import load_config

    cfg = load_config(args.config)
    raw = cfg.raw
    speed = cfg.simulation.speed if args.speed is None else args.speed * RPM
    if not (math.isfinite(speed) and speed > 0.0):
        raise ValueError(f"--speed = {args.speed!r}: expected a speed > 0 rpm")
    if args.n_modes < 1:
        raise ValueError(f"--n-modes = {args.n_modes!r}: expected >= 1")
    start, stop, step = args.range
    if not (0.0 < start < stop and step > 0.0):
        raise ValueError(f"--range = {args.range!r}: expected 0 < START < STOP and STEP > 0, rpm")
    models = ("dry", "lubricated") if args.model == "both" else (args.model,)
    shaft = ShaftModel.from_parameters(cfg.shaft)
    teeth = cfg.shaft.pinion.teeth
    orders = tuple(args.orders) if args.orders else (1.0, float(teeth))
    print(f"shaft: {shaft.mesh.n_elements} Timoshenko elements, {shaft.n_dof} DOFs, "
          f"mass {shaft.total_mass():.3f} kg (pinion {shaft.disk.mass:.3f} kg), "
          f"gyroscopic {'on' if shaft.params.gyroscopic else 'off'}")
    for model in models:
        res = modes_at_speed(raw, model, speed, args.n_modes, shaft=shaft)
        kb = res.bearing_stiffness
        print(f"\n{model} bearings at {speed / RPM:.0f} rpm: K_b (bearing 0) = "
              f"[[{kb[0, 0, 0]:.4g}, {kb[0, 0, 1]:.4g}], [{kb[0, 1, 0]:.4g}, "
              f"{kb[0, 1, 1]:.4g}]] N/m")
        print(res.table())
    if args.no_plot:
        return 0
    speeds = np.arange(start, stop + 0.5 * step, step) * RPM
    results = []
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for model in models:
        r = campbell_diagram(raw, model, speeds, n_modes=args.n_modes, orders=orders)
        results.append(r)
        print()
        print(r.crossing_table())
        r.to_csv(out / f"campbell_{model}.csv")
    png = plot_campbell(results, out / "campbell.png")
    print(f"\nCampbell diagram written to {png} (data: campbell_<model>.csv)")
    return 0
