"""``tribosim bearing``: quasi-static analysis of one bearing at one load and speed.

Example::

    tribosim bearing --speed 12500 --load 0 1500 --model lubricated

Speed in rpm and load in N at the edge (converted to rad/s here); prints the
equilibrium displacement (um), the bearing stiffness (N/m and N/um), the
per-roller table (angle deg, Q N, h um, delta um, K_c and K_EHL N/um, lambda), the
contact pressure and sub-surface stress per roller and raceway (MPa, um) with each
roller position's share of the fatigue damage, and the bearing's rating lives
(ISO 281, ISO/TS 16281; tribo_bearing_node.contact_stress, .rating_life).
"""
from __future__ import annotations

import argparse
import math
import sys

from tribo_common.kernel_start import run_fingerprint
from tribo_common.numba_cache import is_compiled, mark_compiled
from tribo_common.units import RPM

from .options import add_config

# Function-level imports: the configuration models, numpy, numba, the sweep and ROS are
# imported by the functions that run the command (``tribosim --help`` imports every
# command module: tribosim.commands).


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
    from tribo_bearing_node.validity import bounds_of, check_load, check_speed
    from tribosim.config import load_config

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
    _print_contact_life(model, result, args.speed * RPM)
    _print_film_corrections(model, result, args.speed * RPM)
    if args.csv:
        print(f"\nper-roller table written to {result.to_csv(args.csv)}")
    return 0 if result.converged else 1


def _print_contact_life(model, result, speed: float) -> None:
    """Per roller: Q, then per raceway p_h, b, the largest sub-surface shear stress and
    its depth, the orthogonal shear amplitude, and the roller position's damage share;
    then the bearing's rating lives at P = |load| (module notes)."""
    import numpy as np

    from tribo_bearing_node.contact_stress import contact_stress_table, slice_stresses
    from tribo_bearing_node.rating_life import (lamina_load_ratings, rate_bearing,
                                                roller_damage_shares)

    params = model.params
    r = result.rollers
    stress = contact_stress_table(r.contact_force[None], r.deformation[None],
                                  model.stress_geometry)
    w = slice_stresses(r.deformation, params)["load_per_length"]
    lam = np.where(r.contact_force[:, None] > 0.0, w, 0.0) * params.slice_length
    life = rate_bearing(params, max(speed, 1e-9), float(np.hypot(*result.load)), lam)
    b = params.bearing
    share = roller_damage_shares(lamina_load_ratings(
        life.dynamic_load_rating, b.roller_count, b.roller_diameter, b.pitch_diameter,
        lam.shape[1]), lam)
    print("\ncontact stress and life per roller (Hertz line contact at the most loaded "
          "slice; tau_1 the largest principal shear stress below the surface at depth z, "
          "tau_xz the orthogonal shear amplitude; damage: the roller position's share of "
          "the bearing's fatigue damage, ISO/TS 16281; L_j: the bearing's L_10r were every "
          "roller position loaded as this one, L_10r (Z share)^(-8/9)):")
    cols = [("p_h", "MPa", "max_pressure", 1e-6), ("b", "um", "half_width", 1e6),
            ("tau_1", "MPa", "max_shear_stress", 1e-6), ("z", "um", "max_shear_depth", 1e6),
            ("tau_xz", "MPa", "orthogonal_shear_amplitude", 1e-6)]
    heads = ["j", "Q [N]"] + [f"{race} {h} [{u}]" for race in ("in", "out")
                              for h, u, _, _ in cols] + ["damage [%]", "L_j [10^6 rev]"]
    rows = []
    for j in range(r.contact_force.shape[0]):
        cells = [f"{j}", f"{r.contact_force[j]:.6g}"]
        for race in ("inner", "outer"):
            cells += [f"{stress.row(f'{race}_{n}')[0, j] * sc:.4g}" for _, _, n, sc in cols]
        cells.append(f"{100.0 * share[j]:.3g}")
        lj = life.l10r * (share.size * share[j]) ** (-8.0 / 9.0) if share[j] > 0 else None
        cells.append("unloaded" if lj is None or not np.isfinite(lj) else f"{lj / 1e6:.4g}")
        rows.append(cells)
    widths = [max(len(heads[c]), *(len(x[c]) for x in rows)) for c in range(len(heads))]
    print("  ".join(h.rjust(wd) for h, wd in zip(heads, widths)))
    for x in rows:
        print("  ".join(c.rjust(wd) for c, wd in zip(x, widths)))
    if b.contact.crown != "flat":
        j = int(np.argmax(r.contact_force))
        ps = slice_stresses(r.deformation[j], params)["inner_max_pressure"]
        print(f"slices of roller {j} (most loaded), inner p_h [MPa]: "
              + " ".join(f"{v * 1e-6:.4g}" for v in ps))
    print()
    print(life.summary())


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
