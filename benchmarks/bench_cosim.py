"""Steps per second of the in-process co-simulation vs ROSS Newmark on the same shaft.

Subject: the preset system (paper.yaml: lubricated bearings, both bearings, default
mesh, 12,500 rpm, h = 5 us) run by ``tribosim.cosim.CoSimulation``
  * fused path   -- one numba loop with the bearing kernel called directly;
  * provider path -- the per-step protocol the ROS transport uses (Python objects
                     per step, BearingModel.compute, Excitation.sample);
  * Newton mode and the Craig-Bampton condensed model (fused) for reference.
Baselines, same process: ROSS (ross-rotordynamics, benchmarks/requirements.txt)
``Rotor.integrate_system`` -- its Newmark time response -- on the same stepped shaft
(same nodes, diameters, material, pinion disk, Rayleigh coefficients) on *linear*
bearings (the lubricated bearings' tangent stiffness and damping at the static
operating point), driven by the same pinion forces, for the same number of steps.
Beside it, the same linear problem on ROSS's own matrices and DOFs, integrated by a
Newmark that factors the effective matrix once (SciPy LU, one lu_solve per step):
ROSS / SciPy is what ROSS loses to its algorithm (a dense solve, Newton-checked, every
step), SciPy / ours what is left to the implementation (a Python loop of LAPACK calls
against one numba loop with a Woodbury update for the bearings -- ours also evaluates
the nonlinear bearings every step, which the linear baselines do not).
As a cross-check, our integrator runs the same linear-bearing problem and the two
seat histories are compared (asserted in tests/integration/test_ross_crosscheck.py
against stored ROSS results, benchmarks/ross_reference.py).

Then the profile: per-step cost of the parts of the fused step (bearing
evaluation, shaft solve, recording) from jitted micro-loops, and a cProfile of the
provider path.

Run: .venv/bin/python benchmarks/bench_cosim.py [--steps N] [--provider-steps N]
     [--ross-steps N]   (ROSS's import prints REFPROP warnings from a dependency, ccp)
"""
from __future__ import annotations

import argparse
import math
import contextlib
import cProfile
import io
import os
import pstats
import sys
import time
import warnings
from pathlib import Path

import numpy as np

from tribosim.config import RPM, load_yaml
from tribosim.cosim import CoSimulation


def banner(text: str) -> None:
    print(f"\n== {text} " + "=" * max(0, 74 - len(text)))


def bench_paths(raw, n_steps: int, n_provider: int, repeats: int = 5):
    """Steps/s of each in-process path, best of ``repeats`` runs (this 2-core machine's
    speed moves within seconds: the best run is the one least disturbed)."""
    h = float(raw["simulation"]["time_step"])
    out = {}
    CoSimulation(raw).run(20 * h)                                  # compile / load caches
    CoSimulation(raw).run(20 * h, path="provider")
    for label, cfg, path, steps in (
            ("fused (linearly implicit)", raw, "fused", n_steps),
            ("provider path (ROS protocol)", raw, "provider", n_provider),
            ("fused, Newton mode", {**raw, "integrator": {"mode": "newton",
                                                          "newton_tolerance": 1e-9}},
             "fused", n_steps // 2),
            ("fused, Craig-Bampton (15 + 20 DOFs)",
             {**raw, "integrator": {"reduction": "craig_bampton", "interior_modes": 20}},
             "fused", n_steps)):
        CoSimulation(cfg).run(20 * h, path=path)                   # warm this variant
        wall = loop = math.inf
        for _ in range(repeats):
            cs = CoSimulation(cfg)
            t0 = time.perf_counter()
            res = cs.run(steps * h, path=path)
            wall = min(wall, time.perf_counter() - t0)
            tm = cs.driver.timing
            loop = min(loop, tm["loop"])
        out[label] = dict(steps=steps, wall=wall, loop=loop, init=tm["initialize"],
                          exc=tm["excitation"], evals=float(np.mean(res.evaluations[1:])),
                          ndof=cs.driver.system.n_dof)
        print(f"{label:<38} {steps:>7} steps  total {wall:7.3f} s  "
              f"({steps / wall:9.0f} steps/s)  loop only {steps / loop:9.0f} steps/s  "
              f"[init {1e3 * tm['initialize']:.1f} ms, excitation {1e3 * tm['excitation']:.1f} ms, "
              f"{out[label]['evals']:.2f} bearing calls/bearing/step, {out[label]['ndof']} DOFs]")
    return out


def ross_rotor(raw, Kb, Cb, rayleigh: bool = True):
    """The same stepped shaft in ROSS, on linear bearings (Kb, Cb per bearing)."""
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()), \
            warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import ross as rs
    from shaft_dynamics_node.assembly import ShaftModel

    model = ShaftModel.from_config(raw)
    p = model.params
    mat = rs.Material(name="bench_steel", rho=p.density, E=p.elastic_modulus,
                      Poisson=p.poisson_ratio)
    a, b = model.rayleigh if rayleigh else (0.0, 0.0)
    shaft = [rs.ShaftElement(L=float(L), idl=0.0, odl=float(d), material=mat,
                             shear_effects=True, rotary_inertia=True,
                             gyroscopic=p.gyroscopic, shear_method_calc="cowper",
                             alpha=a, beta=b)
             for L, d in zip(model.mesh.element_length, model.mesh.element_diameter)]
    dk = model.disk
    disk = rs.DiskElement(n=model.mesh.pinion_node, m=dk.mass, Id=dk.diametral_inertia,
                          Ip=dk.polar_inertia)
    brgs = [rs.BearingElement(n=int(node), kxx=K[0, 0], kyy=K[1, 1], kxy=K[0, 1],
                              kyx=K[1, 0], cxx=C[0, 0], cyy=C[1, 1], cxy=C[0, 1], cyx=C[1, 0])
            for node, K, C in zip(model.mesh.bearing_nodes, Kb, Cb)]
    return rs.Rotor(shaft, [disk], brgs), model, rs


def linear_bearings(raw):
    """The preset's operating point: (speed rad/s, time step s, Excitation, ShaftModel,
    K_b (n_b, 2, 2) N/m, C_b N s/m) -- the lubricated bearings' tangents at the static
    equilibrium under the mean excitation."""
    from tribo_common.excitation.excitation_model import Excitation
    from shaft_dynamics_node.assembly import ShaftModel
    from shaft_dynamics_node.campbell import operating_point
    from shaft_dynamics_node.static import mean_excitation
    from tribo_bearing_node.bearing import BearingModel
    from tribo_bearing_node.parameters import BearingParameters

    speed = float(raw["simulation"]["speed"])
    h = float(raw["simulation"]["time_step"])
    bm = BearingModel(BearingParameters.from_config(raw), "lubricated")
    exc = Excitation.from_config(raw, speed=speed)
    shaft = ShaftModel.from_config(raw)
    sol = operating_point(shaft, bm, mean_excitation(exc, speed), speed)
    return (speed, h, exc, shaft, np.asarray(sol.forces.stiffness),
            np.asarray(sol.forces.damping))


def scipy_newmark(M, C, K, F, h, beta=0.25, gamma=0.5):
    """Linear Newmark (average acceleration) with the effective matrix factored once
    (scipy.linalg.lu_factor) and one lu_solve per step, from rest with zero acceleration
    as ROSS starts; the same equations as ROSS's ``newmark`` on the same matrices.

    Returns the displacement history (n_steps + 1, ndof), m."""
    from scipy.linalg import lu_factor, lu_solve

    a0, a1 = 1.0 / (beta * h * h), gamma / (beta * h)
    a2, a3 = 1.0 / (beta * h), 0.5 / beta - 1.0
    a4, a5 = gamma / beta - 1.0, h * (0.5 * gamma / beta - 1.0)
    lu = lu_factor(K + a1 * C + a0 * M)
    n = F.shape[0]
    q, v, a = np.zeros(K.shape[0]), np.zeros(K.shape[0]), np.zeros(K.shape[0])
    out = np.zeros((n, K.shape[0]))
    for k in range(1, n):
        rhs = F[k] + M @ (a0 * q + a2 * v + a3 * a) + C @ (a1 * q + a4 * v + a5 * a)
        q_new = lu_solve(lu, rhs)
        a_new = a0 * (q_new - q) - a2 * v - a3 * a
        v = v + h * ((1.0 - gamma) * a + gamma * a_new)
        q, a = q_new, a_new
        out[k] = q
    return out


def bench_ross(raw, n_steps: int):
    from shaft_dynamics_node.integrator import ShaftIntegrator
    from shaft_dynamics_node.structural_system import StructuralSystem
    from shaft_dynamics_node.parameters import IntegratorParameters
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from doubles import LinearBearingProvider   # the tests' linear-bearing double

    speed, h, exc, shaft, Kb, Cb = linear_bearings(raw)
    rotor, model, rs = ross_rotor(raw, Kb, Cb)
    nd = rotor.number_dof
    t = np.arange(n_steps + 1) * h
    ser = exc.evaluate(t)
    F = np.zeros((t.size, rotor.ndof))
    pn = model.mesh.pinion_node
    F[:, nd * pn + 0] = ser.force_y
    F[:, nd * pn + 1] = ser.force_z
    # warm-up (ROSS jit-compiles its Newmark kernel without a cache)
    with contextlib.redirect_stdout(io.StringIO()):
        rotor.integrate_system(speed, F[:50], t[:50])
        t0 = time.perf_counter()
        _, yout = rotor.integrate_system(speed, F, t)
        wall = time.perf_counter() - t0
    # the same work factored once: ROSS's own matrices (integrate_system's C + G speed, K),
    # the same DOFs, a SciPy LU factorisation and one lu_solve per step
    M, C, K = rotor.M(), rotor.C(speed) + rotor.G() * speed, rotor.K(speed)
    scipy_newmark(M, C, K, F[:50], h)
    t0 = time.perf_counter()
    y_sp = scipy_newmark(M, C, K, F, h)
    wall_sp = time.perf_counter() - t0
    diff_sp = np.abs(y_sp - yout).max() / np.abs(yout).max()
    # cross-check: the same linear problem in both codes from rest, without Rayleigh
    # damping (ROSS damps the shaft elements only, not the disk) and at zero speed
    # (ROSS always adds the disk's gyroscopic matrix), our initial acceleration set to
    # zero as ROSS starts
    rotor0, _, _ = ross_rotor(raw, Kb, Cb, rayleigh=False)
    with contextlib.redirect_stdout(io.StringIO()):
        _, yout = rotor0.integrate_system(0.0, F, t)
    full = StructuralSystem.from_shaft(shaft, speed)
    sysm = StructuralSystem(full.mass, np.zeros_like(full.mass), full.stiffness, full.seat_dofs,
                            full.excitation_dofs, np.zeros(full.n_dof))
    integ = ShaftIntegrator(sysm, IntegratorParameters(), h, speed)
    prov = LinearBearingProvider(Kb, Cb)
    q0 = np.zeros(sysm.n_dof)
    integ.initialize(q0, None, prov.compute(integ.initial_kinematics(q0)), exc.sample(0, 0.0))
    integ.a[:] = 0.0
    ours = np.zeros((t.size, 2))
    for k in range(1, t.size):
        integ.step(prov, exc)
        ours[k] = integ.q[sysm.seat_dofs[0]]
    b0 = model.mesh.bearing_nodes[0]
    theirs = yout[:, [nd * b0 + 0, nd * b0 + 1]]
    diff = np.abs(ours - theirs).max() / np.abs(theirs).max()
    # and the undamped natural frequencies on the same bearing stiffness
    from shaft_dynamics_node.modal import modal_analysis
    rotor_k, _, _ = ross_rotor(raw, Kb, np.zeros_like(Cb), rayleigh=False)
    with contextlib.redirect_stdout(io.StringIO()):
        m = rotor_k.run_modal(0.0, num_modes=40)
    f_ross = np.sort(m.wn / (2 * np.pi))
    f_ours = modal_analysis(shaft, Kb, n_modes=12)
    bend = np.array([f for f, kd in zip(f_ours.frequencies, f_ours.kinds) if kd == "bending"])
    match = [float(np.min(np.abs(f_ross - f) / f)) for f in bend]
    return dict(steps=n_steps, wall=wall, ndof=rotor.ndof, diff=diff, kb=Kb[0],
                bend=bend, match=max(match), wall_sp=wall_sp, diff_sp=diff_sp)


def profile_parts(raw, n: int = 20000):
    """Per-step cost of the parts of the fused step, from jitted micro-loops."""
    from numba import njit

    from tribosim.composition.local_models import inprocess_driver
    from shaft_dynamics_node.history import HistoryBuffers, kernel_record
    from shaft_dynamics_node.step_kernels import kernel_finish, kernel_start_step
    from tribo_bearing_node.race_force import OUT_LENGTH, evaluate_bearing

    @njit
    def bearing_loop(n, kp, cr, sx, speed, h, y, z):
        out = np.empty(OUT_LENGTH)
        acc = 0.0
        for k in range(n):
            ang = speed * (k * h)
            for _b in range(2):
                evaluate_bearing(y + 1e-12 * (k % 5), z, 1e-4, -1e-4, speed, ang, kp, cr, sx, out)
                acc += out[0]
        return acc

    @njit
    def shaft_loop(n, ops, state, F, Kb, Cb, fexc):
        for _k in range(n):
            kernel_start_step(ops, state)
            kernel_finish(ops, state, fexc, F, Kb, Cb)
        return state.q[0]

    @njit
    def record_loop(n, ops, state, Kb, Cb, film, fexc, hist):
        for k in range(n):
            kernel_record(k % hist.step.size, k, k * 1e-6, ops, state, Kb, Cb, film, fexc, 1,
                          hist)
        return hist.time[0]

    drv = inprocess_driver(raw, duration=1e-4)
    bm = drv.local_bearing_model()
    from tribo_common.excitation.excitation_model import Excitation
    exc = Excitation.from_config(raw, speed=drv.speed)
    drv.initialize(bm, exc)
    integ, o = drv.integrator, drv.integrator.ops
    qs = integ.q[o.seat.ravel()]
    F = integ.bearing_force_flat.copy()
    out = bm.evaluate(qs[0], qs[1], 0.0, 0.0, drv.speed, 0.0)
    Kb = np.array([out[2:6].reshape(2, 2)] * 2)
    Cb = np.array([out[6:10].reshape(2, 2)] * 2)
    fexc = np.array([1213.0, 441.0, 41.0])
    res = {}
    for name, fn, args in (
            ("2 x bearing evaluation (lubricated)", bearing_loop,
             (bm.kernel_params, bm.kernel_crown, bm.kernel_slice_x, drv.speed, drv.time_step,
              qs[0], qs[1])),
            ("shaft step (predict + Woodbury solve + update)", shaft_loop,
             (o, integ.state.copy(), F.copy(), Kb, Cb, fexc))):
        fn(10, *args)
        t0 = time.perf_counter()
        fn(n, *args)
        res[name] = (time.perf_counter() - t0) / n
    hb = HistoryBuffers.allocate(1000, 2, 1, 10)
    film = np.zeros((2, 4))
    rargs = (o, integ.state, Kb, Cb, film, fexc, hb.arrays)
    record_loop(10, *rargs)
    t0 = time.perf_counter()
    record_loop(n, *rargs)
    res["record one output row"] = (time.perf_counter() - t0) / n
    return res, integ.q.size


def profile_provider(raw, n_steps: int = 3000):
    cs = CoSimulation(raw)
    cs.run(20 * cs.time_step, path="provider")
    pr = cProfile.Profile()
    pr.enable()
    cs.run(n_steps * cs.time_step, path="provider")
    pr.disable()
    s = io.StringIO()
    st = pstats.Stats(pr, stream=s)
    st.sort_stats("tottime").print_stats(12)
    lines = [ln for ln in s.getvalue().splitlines() if ln.strip()]
    start = next(i for i, ln in enumerate(lines) if ln.lstrip().startswith("ncalls"))
    return "\n".join(lines[start:start + 13])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=40000, help="fused-path steps (default 40000)")
    ap.add_argument("--provider-steps", type=int, default=10000)
    ap.add_argument("--ross-steps", type=int, default=None,
                    help="ROSS steps (default: the same as --steps)")
    ap.add_argument("--repeats", type=int, default=5,
                    help="runs of each in-process path, the best one reported (default 5)")
    args = ap.parse_args()
    raw = load_yaml()
    sim = raw["simulation"]
    print(f"machine: {os.cpu_count()} CPU(s), python {sys.version.split()[0]}, "
          f"numpy {np.__version__}")
    print(f"preset: {sim['model']} bearings, {float(sim['speed']) / RPM:.0f} rpm, "
          f"h = {float(sim['time_step']) * 1e6:.1f} us, "
          f"{raw['shaft']['elements_per_half_span']} elements per half span")

    banner("in-process co-simulation (this project)")
    ours = bench_paths(raw, args.steps, args.provider_steps, args.repeats)

    banner("ROSS Newmark, same shaft, linear bearings")
    try:
        import importlib.metadata as md
        ross_version = md.version("ross-rotordynamics")
        r = bench_ross(raw, args.ross_steps or args.steps)
    except ImportError as exc:
        print(f"ROSS not available ({exc}); pip install -r benchmarks/requirements.txt")
        r = None
    if r is not None:
        print(f"ROSS {ross_version}: {r['steps']} steps in {r['wall']:.3f} s "
              f"({r['steps'] / r['wall']:.0f} steps/s, {r['ndof']} DOFs)")
        print(f"cross-check on the same linear bearings (K_b = {r['kb'][0, 0]:.4g} N/m): "
              f"bending frequencies {np.round(r['bend'], 1).tolist()} Hz, ROSS's within "
              f"{r['match']:.1e} (relative); seat-0 history from rest, max difference "
              f"{r['diff']:.1e} of the peak")
        t_sp = r["wall_sp"] / r["steps"]
        print(f"SciPy Newmark, factored once, ROSS's matrices ({r['ndof']} DOFs): "
              f"{r['steps'] / r['wall_sp']:.0f} steps/s; its history equals ROSS's within "
              f"{r['diff_sp']:.1e} of the peak (the same work)")
        banner("ratios (per step)")
        t_ross = r["wall"] / r["steps"]
        print(f"{'ROSS / SciPy factor-once':<38} {1e6 * t_sp:8.2f} us/step   "
              f"{t_ross / t_sp:7.1f} x  (algorithm: re-solving the dense system every step)")
        for label, d in ours.items():
            t = d["wall"] / d["steps"]
            print(f"{label:<38} {1e6 * t:8.2f} us/step   {t_ross / t:7.1f} x faster than ROSS "
                  f"({1e6 * t_ross:.1f} us/step), {t_sp / t:6.1f} x faster than SciPy "
                  f"factor-once (linear bearings)")
        fused = ours["fused (linearly implicit)"]
        sps = fused["steps"] / fused["wall"]
        print(f"target >= 5x ROSS: {'met' if t_ross * sps >= 5 else 'NOT met'}; "
              f"target >= 20,000 steps/s: {'met' if sps >= 20000 else 'NOT met'} "
              f"({sps:.0f} steps/s)")

    banner("profile: fused step, per part (jitted micro-loops)")
    parts, n = profile_parts(raw)
    total = sum(parts.values())
    for k, v in parts.items():
        print(f"  {k:<48} {1e6 * v:7.2f} us  ({100 * v / total:4.1f} %)")
    fused = ours["fused (linearly implicit)"]
    print(f"  {'sum of parts':<48} {1e6 * total:7.2f} us; measured fused loop "
          f"{1e6 * fused['loop'] / fused['steps']:.2f} us/step ({n} DOFs)")
    banner("profile: provider path (cProfile, top 12 by own time)")
    print(profile_provider(raw))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
