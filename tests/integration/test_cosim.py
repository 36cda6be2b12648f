"""In-process co-simulation: fused loop vs provider path (bit-identical), static
settling onto the bearing model's quasi-static solution, time-step sensitivity of the
steady-state envelope, result I/O and the CLI."""

import numpy as np
import pytest

from tribo_common.excitation_exchange import ExcitationSample
from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.parameters import BearingParameters
from tribo_bearing_node.quasi_static import solve_quasi_static
from tribosim.config import RPM, load_yaml
from tribosim.cosim import CoSimulation
from tribosim.cosim_result import CoSimResult

FIELDS = ("seat_y", "seat_z", "seat_ydot", "seat_zdot", "seat_yddot", "seat_zddot",
          "race_force", "stiffness", "damping", "film_iterations", "min_film_thickness",
          "max_contact_force", "pinion_y", "pinion_z", "pinion_twist", "force_y", "evaluations")


@pytest.fixture(scope="module")
def raw():
    return load_yaml()


def with_sections(raw, **sections):
    out = dict(raw)
    for name, fields in sections.items():
        out[name] = {**raw.get(name, {}), **fields}
    return out


@pytest.mark.parametrize("model,integ", [
    ("lubricated", {}),
    ("dry", {}),
    ("lubricated", {"mode": "newton", "newton_tolerance": 1e-9}),
    ("dry", {"scheme": "hht", "hht_alpha": -0.1, "output_decimation": 3}),
    ("lubricated", {"reduction": "craig_bampton", "interior_modes": 12}),
])
def test_fused_and_provider_paths_bit_identical(raw, model, integ):
    # the lockstep (K > 1: tests/integration/test_exchange.py)
    cfg = with_sections(raw, integrator=integ, simulation={"roller_decimation": 7,
                                                           "exchange_every": 1})
    res = {}
    for path in ("fused", "provider"):
        res[path] = CoSimulation(cfg, model=model).run(0.0025, path=path)
        assert res[path].metadata["path"] == path
    a, b = res["fused"], res["provider"]
    assert a.time.size == 500 // integ.get("output_decimation", 1) + 1
    for name in FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for name in ("step", "angle", "contact_force", "film_thickness", "deformation",
                 "contact_stiffness", "film_stiffness", "lambda_ratio"):
        assert np.array_equal(getattr(a.rollers, name), getattr(b.rollers, name)), name
    assert a.rollers.step.size == 500 // 7
    assert np.all(np.isfinite(a.seat_y)) and np.any(a.seat_y != a.seat_y[0])
    if integ.get("mode") == "newton":
        assert np.all(a.evaluations[1:] >= 2)
    else:
        assert np.all(a.evaluations[1:] == 1)


class ConstantExcitation:
    """Constant pinion forces (no ripple, no mesh fluctuation): sample and evaluate."""

    def __init__(self, fy, fz, tx, speed):
        self.f = (fy, fz, tx)
        self.speed = speed

    def sample(self, step, time):
        return ExcitationSample(step, time, self.speed, self.speed * time, self.f[2],
                                self.f[2], self.f[0], self.f[1], self.f[0], self.f[1], self.f[2])

    def evaluate(self, t, step=None):
        class S:
            pass
        s = S()
        t = np.asarray(t, dtype=float)
        s.force_y, s.force_z, s.torque_x = (np.full(t.shape, v) for v in self.f)
        return s


@pytest.mark.parametrize("model,rpm", [("dry", 100.0), ("lubricated", 12500.0)])
def test_static_load_settles_to_quasi_static_bearing_solution(raw, model, rpm):
    """From rest, a constant pinion load (the mean mesh forces) plus the weight:
    after the transient (heavily damped here, 30 % Rayleigh -- damping does not change
    the static solution) each seat sits where the bearing model's own quasi-static
    solver puts an inner race under half the load (the shaft is symmetric and
    statically determinate on two bearings)."""
    cfg = with_sections(raw, integrator={"initial_state": "rest"},
                        shaft={"rayleigh_damping": {"ratios": [0.3, 0.3],
                                                    "frequencies": [400.0, 6000.0]}})
    speed = rpm * RPM
    fy, fz = 1200.0, 440.0
    cs = CoSimulation(cfg, model=model, speed=speed,
                      excitation_provider=ConstantExcitation(fy, fz, 40.0, speed))
    res = cs.run(0.02)
    weight = cs.driver.shaft.total_mass() * float(raw["shaft"].get("gravity", 9.81))
    bm = BearingModel(BearingParameters.from_config(raw), model)
    t_end = float(res.time[-1])
    for b in range(2):
        qs = solve_quasi_static(bm, fy / 2, (fz - weight) / 2, speed,
                                shaft_angle=speed * t_end)
        assert qs.converged
        got = np.array([res.seat_y[-1, b], res.seat_z[-1, b]])
        assert np.allclose(got, qs.displacement, rtol=2e-3, atol=1e-3 * np.abs(qs.displacement).max())
        # settled: velocity tiny compared with the displacement over a millisecond
        assert abs(res.seat_ydot[-1, b]) * 1e-3 < 1e-3 * abs(got[0])
        assert np.allclose(res.race_force[-1, b], [-fy / 2, -(fz - weight) / 2], rtol=2e-3)


def test_time_step_sensitivity_of_the_steady_state_envelope(raw):
    """Preset (lubricated, 12,500 rpm, 1.7 % above the 17x crossing of the third bending
    mode at 12,289 rpm): doubling the step from 5 us to 10 us changes the steady-state
    envelope (min and max over the last half) of the seat displacement and race force
    by less than 6 % of its peak-to-peak amplitude; from 2.5 us to 5 us by less than
    1.5 %; and the change falls about fourfold per halving (second order).

    Documented tolerance: Newmark's relative period error is (w h)^2 / 12, 1.6e-3 at
    the mesh frequency (3.5 kHz) for h = 10 us; the response sits on the flank of a
    resonance, which amplifies a frequency error into an amplitude error by about
    1 / ((f_m / f_n)^2 - 1) ~ 29 this close to the crossing: 4.6 % and 1.2 %
    expected for the two changes, 4.47 % and 1.19 % measured (ratio 3.8). Against a
    1.25 us reference: 6.0 % at 10 us, 1.5 % at 5 us (the default step), 0.30 % at
    2.5 us."""
    env = {}
    for h in (10e-6, 5e-6, 2.5e-6):
        r = CoSimulation(raw, time_step=h).run(0.04)
        sig = {"y": r.seat_y[:, 0], "Fy": r.race_force[:, 0, 0], "z": r.seat_z[:, 0]}
        env[h] = {k: np.array(r.envelope(v)) for k, v in sig.items()}
    for k in ("y", "Fy", "z"):
        p2p = env[2.5e-6][k][1] - env[2.5e-6][k][0]
        assert p2p > 0.1 * np.abs(env[2.5e-6][k]).max()       # a real dynamic response
        d_coarse = np.abs(env[10e-6][k] - env[5e-6][k]).max()
        d_fine = np.abs(env[5e-6][k] - env[2.5e-6][k]).max()
        assert d_coarse < 0.06 * p2p, k
        assert d_fine < 0.015 * p2p, k
        assert 3.0 < d_coarse / d_fine < 5.5, k


def test_result_outputs(raw, tmp_path):
    res = CoSimulation(raw, model="dry").run(0.002)
    csv = res.to_csv(tmp_path / "ts.csv")
    data = np.genfromtxt(csv, delimiter=",", names=True)
    assert data.size == res.time.size
    assert np.allclose(data["b0_y_m"], res.seat_y[:, 0], rtol=1e-11)
    rollers = np.genfromtxt(tmp_path / "ts_rollers.csv", delimiter=",", names=True)
    assert rollers.size == res.rollers.step.size
    back = CoSimResult.from_npz(res.to_npz(tmp_path / "r.npz"))
    for name in FIELDS:
        assert np.array_equal(getattr(back, name), getattr(res, name)), name
    assert back.metadata["model"] == "dry"
    png = res.plot(tmp_path / "r.png")
    assert png.stat().st_size > 10_000
    s = res.summary()
    assert s["b0"]["Fy_N"][1] <= s["b0"]["Fy_N"][0] <= s["b0"]["Fy_N"][2]
    assert s["b0"]["min_film_m"] == [0.0, 0.0]        # dry: no film
    assert "bearing 0" in res.summary_text()


def test_driver_save_is_readable(raw, tmp_path):
    """The file the ROS shaft node writes (CoSimDriver.save) loads as a CoSimResult."""
    from tribosim.composition.local_models import inprocess_driver

    drv = inprocess_driver(with_sections(raw, simulation={"exchange_every": 1}), "lubricated",
                           duration=0.001)     # the lockstep: after_step at every step
    bm = drv.local_bearing_model()
    from tribo_common.excitation.excitation_model import Excitation

    calls = []
    drv.run(bm, Excitation.from_config(raw, speed=drv.speed),
            after_step=lambda n, t, f: calls.append((n, t, f.rollers is not None)))
    assert [c[0] for c in calls] == list(range(1, drv.n_steps + 1))
    assert all(c[2] == (c[0] % drv.roller_decimation == 0) for c in calls)
    res = CoSimResult.from_npz(drv.save(tmp_path / "result.npz"))
    assert res.time.size == drv.n_steps + 1
    assert res.metadata["n_steps"] == drv.n_steps


def test_cli_run_and_modes(tmp_path, capsys):
    from tribosim.cli import main

    assert main(["run", "--transport", "embedded", "--speed", "9000", "--model", "dry",
                 "--duration", "0.002", "--out", str(tmp_path), "--name", "r1"]) == 0
    for f in ("timeseries.csv", "timeseries_rollers.csv", "result.npz", "result.png",
              "summary.json"):
        assert (tmp_path / "r1" / f).is_file()
    out = capsys.readouterr().out
    assert "9000 rpm" in out and "bearing 0" in out
    assert main(["modes", "--model", "lubricated", "--speed", "9000", "--range", "8000",
                 "14000", "1000", "--n-modes", "8", "--out", str(tmp_path / "m")]) == 0
    out = capsys.readouterr().out
    assert "17x" in out and "torsion" in out
    assert (tmp_path / "m" / "campbell.png").is_file()
    assert main(["run", "--speed", "-5"]) == 2
