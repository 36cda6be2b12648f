"""``tribosim bearing``: quasi-static analysis of one bearing at one load and speed.

Example::

    tribosim bearing --speed 12500 --load 0 1500 --model lubricated

Speed in rpm and load in N at the edge (converted to rad/s here); prints the
equilibrium displacement (um), the bearing stiffness (N/m and N/um) and the
per-roller table (angle deg, Q N, h um, delta um, K_c and K_EHL N/um, lambda).
"""
from __future__ import annotations

import argparse
import math
import sys

from .options import add_config


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--speed", type=float, required=True, metavar="RPM",
                        help="shaft (inner race) speed, rpm")
    parser.add_argument("--load", type=float, nargs=2, required=True, metavar=("FY", "FZ"),
                        help="radial load on the inner race along +y and +z, N")
    parser.add_argument("--model", choices=("dry", "lubricated"), default=None,
                        help="bearing model (default: simulation.model of the config)")
    add_config(parser)
    parser.add_argument("--clearance", type=float, default=None, metavar="C",
                        help="override bearing.radial_clearance, m (negative = preload, "
                             "write --clearance=-2e-6 for the study's 2 um interference)")
    parser.add_argument("--rule", choices=("maintain_contact", "separate"), default=None,
                        help="override film_solver.unloaded_rule")
    parser.add_argument("--thermal", choices=("isothermal", "murch_wilson", "gupta"),
                        default=None, help="override lubricant.thermal (inlet shear heating)")
    parser.add_argument("--starvation", choices=("flooded", "chevalier"), default=None,
                        help="override lubricant.starvation")
    parser.add_argument("--inlet-oil-layer", type=float, default=None, metavar="H",
                        help="override lubricant.inlet_oil_layer, m (starvation supply)")
    parser.add_argument("--shaft-angle", type=float, default=0.0, metavar="DEG",
                        help="shaft angle, deg (positions the roller set; default 0)")
    parser.add_argument("--csv", default=None, metavar="FILE",
                        help="also write the per-roller table (SI units) to FILE")


def run(args: argparse.Namespace) -> int:
    from tribo_bearing_node.bearing import BearingModel
    from tribo_bearing_node.quasi_static import solve_quasi_static

    from tribo_common.kernel_start import run_fingerprint
    from tribo_common.numba_cache import is_compiled, mark_compiled

    from tribosim.config import RPM, load_config

    from tribo_bearing_node.validity import bounds_of, check_load, check_speed

    if not math.isfinite(args.speed) or args.speed < 0.0:
        raise ValueError(f"--speed = {args.speed!r}: expected a speed >= 0 rpm")
    cfg = load_config(args.config)
    params = cfg.bearing
    max_speed, max_load = bounds_of(params)
    check_speed("--speed", args.speed * RPM, max_speed)
    check_load("--load", args.load[0], args.load[1], max_load)
    if args.clearance is not None:
        params = params.replace("bearing", radial_clearance=args.clearance)
    if args.rule is not None:
        params = params.replace("film_solver", unloaded_rule=args.rule)
    lub = {k: v for k, v in (("thermal", args.thermal), ("starvation", args.starvation),
                             ("inlet_oil_layer", args.inlet_oil_layer)) if v is not None}
    if lub:
        params = params.replace("lubricant", **lub)
    model_name = args.model or cfg.simulation.model
    model = BearingModel(params, model_name)
    fp = run_fingerprint()
    compiled = is_compiled("run", fp) or is_compiled("bearing", fp)
    if not compiled:
        print("tribosim bearing: loading the bearing kernels, or compiling them if this is a "
              "new machine or a source changed (about 15 s, once)", file=sys.stderr, flush=True)
    result = solve_quasi_static(model, args.load[0], args.load[1], args.speed * RPM,
                                shaft_angle=math.radians(args.shaft_angle))
    if not compiled:
        mark_compiled("bearing", fp)
    print(result)
    _print_film_corrections(model, result, args.speed * RPM)
    if args.csv:
        print(f"\nper-roller table written to {result.to_csv(args.csv)}")
    return 0 if result.converged else 1


def _print_film_corrections(model, result, speed: float) -> None:
    """With a thermal or starvation correction on (lubricated model): per roller the
    isothermal film, phi_T, phi_S and the corrected film (um)."""
    lub = model.params.lubricant
    if model.model != "lubricated" or (lub.thermal == "isothermal"
                                       and lub.starvation == "flooded"):
        return
    from tribo_bearing_node.film_load import film_breakdown

    q = result.rollers.contact_force
    fb = film_breakdown(model.kernel_params, speed, q)
    print(f"\nfilm corrections: thermal {lub.thermal} (L = {fb.thermal_loading:.4g}, "
          f"beta = {lub.temperature_viscosity:g} 1/K, k_f = {lub.thermal_conductivity:g} "
          f"W/(m K)), starvation {lub.starvation}"
          + (f" (h_oil = {lub.inlet_oil_layer * 1e6:g} um, gamma = "
             f"{lub.starvation_exponent:g})" if lub.starvation != "flooded" else ""))
    print(f"{'j':>3}  {'Q [N]':>10}  {'h_iso [um]':>10}  {'phi_T [-]':>9}  {'phi_S [-]':>9}"
          f"  {'h [um]':>10}")
    for j in range(q.shape[0]):
        print(f"{j:>3}  {q[j]:>10.6g}  {fb.h_isothermal[j] * 1e6:>10.6g}  "
              f"{fb.phi_thermal[j]:>9.6g}  {fb.phi_starvation[j]:>9.6g}  "
              f"{result.rollers.film_thickness[j] * 1e6:>10.6g}")
