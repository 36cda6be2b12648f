"""The study's signals from a history window: every envelope value comes from the right
column, and the elastic bearing stiffness is the finite-difference derivative of the
race force at rest."""

import math

import numpy as np
import pytest

from shaft_dynamics_node.history import HistoryBuffers
from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.parameters import BearingParameters
from tribosim.config import RPM, load_yaml
from tribosim.sweep.signals import (CRITERION_SIGNALS, ENVELOPE_NAMES,
                                    elastic_bearing_stiffness, monitored_envelopes,
                                    window_envelopes)

ROUGH = 91.3e-9


@pytest.fixture(scope="module")
def models():
    params = BearingParameters.from_config(load_yaml())
    return {m: BearingModel(params, m) for m in ("dry", "lubricated")}


def synthetic_history(n=2000, m=200, nb=2):
    t = np.arange(n) * 5e-6
    seat = np.zeros((n, nb, 6))
    seat[:, 0, 0] = 1e-6 + 2e-7 * np.sin(2 * np.pi * 500 * t)       # y: [0.8, 1.2] um
    seat[:, 0, 1] = -3e-7 + 1e-7 * np.cos(2 * np.pi * 500 * t)      # z
    seat[:, 0, 4] = 40.0 * np.sin(2 * np.pi * 3000 * t) + 5.0       # yddot
    seat[:, 0, 5] = 10.0 * np.sin(2 * np.pi * 3000 * t)             # zddot
    seat[:, 1, :] = 99.0                                            # other bearing: ignored
    force = np.zeros((n, nb, 2))
    force[:, 0, 0] = -600.0 + 50.0 * np.sin(2 * np.pi * 500 * t)
    force[:, 0, 1] = -200.0 + 20.0 * np.sin(2 * np.pi * 500 * t)
    stiff = np.zeros((n, nb, 4))
    stiff[:, 0, 0] = 1.5e9 + 1e7 * np.sin(2 * np.pi * 500 * t)
    film = np.zeros((n, nb, 4))
    film[:, :, 0] = 3
    film[:, :, 1] = 1.0
    film[:, 0, 2] = 2.0e-6 - 1e-8 * np.sin(2 * np.pi * 500 * t)     # min film over rollers
    film[:, 0, 3] = 1200.0 + 30.0 * np.sin(2 * np.pi * 500 * t)     # max force over rollers
    film[5, 1, 1] = 0.0                                             # one not converged
    roller = np.zeros((m, 7))
    ang = np.linspace(0.0, 2 * np.pi, m)
    roller[:, 0] = ang
    roller[:, 1] = np.maximum(1000.0 * np.cos(ang), 0.0)            # Q, 0 on the far side
    roller[:, 2] = 2.0e-6 + 1e-7 * (1 - np.cos(ang))
    roller[:, 4] = np.where(roller[:, 1] > 0, 4e8, 0.0)             # K_c
    roller[:, 5] = np.where(roller[:, 1] > 0, 4e9, 0.0)             # K_EHL
    roller[:, 6] = roller[:, 2] / ROUGH
    kin = np.zeros((m, nb, 5))
    kin[:, 0, 0] = 1e-6
    kin[:, 0, 1] = -3e-7
    kin[:, 0, 4] = ang
    step = np.arange(1, n + 1)
    return HistoryBuffers(step, t, seat, force, stiff, np.zeros((n, nb, 4)), film,
                          np.zeros((n, 3)), np.zeros((n, 3)), np.ones(n, dtype=np.int64),
                          step[::10][:m], kin, roller, n, m)


def test_window_envelopes_map_the_columns(models):
    h = synthetic_history()
    e = window_envelopes(h, 12000 * RPM, models["lubricated"], ROUGH, bearing=0)
    assert set(e) == set(ENVELOPE_NAMES)
    assert e["displacement_y_min"] == pytest.approx(0.8e-6, rel=1e-6)
    assert e["displacement_y_max"] == pytest.approx(1.2e-6, rel=1e-6)
    assert e["acceleration_y_max"] == pytest.approx(45.0, rel=1e-4)
    assert e["acceleration_y_p2p"] == pytest.approx(80.0, rel=1e-4)
    assert e["acceleration_y_rms"] == pytest.approx(40.0 / math.sqrt(2), rel=1e-3)
    assert e["acceleration_z_p2p"] == pytest.approx(20.0, rel=1e-4)
    assert e["race_force_y_min"] == pytest.approx(-650.0, rel=1e-5)
    assert e["race_force_z_max"] == pytest.approx(-180.0, rel=1e-5)
    assert e["contact_force_max"] == pytest.approx(1230.0, rel=1e-6)
    assert e["film_thickness_min"] == pytest.approx(1.99e-6, rel=1e-6)
    assert e["lambda_min"] == pytest.approx(1.99e-6 / ROUGH, rel=1e-6)
    assert e["film_thickness_max"] == pytest.approx(2.2e-6, rel=1e-4)
    assert e["contact_stiffness_max"] == 4e8 and e["contact_stiffness_min"] == 0.0
    assert e["roller_contact_force_min"] == 0.0
    assert 0.4 < e["roller_unloaded_fraction"] < 0.6          # cos < 0 on half the circle
    assert e["film_stiffness_ratio_min"] == pytest.approx(10.0)
    assert e["tangent_stiffness_yy_max"] == pytest.approx(1.51e9, rel=1e-6)
    m = monitored_envelopes(h, 0)
    assert set(CRITERION_SIGNALS) <= set(m)
    assert m["acceleration_y"] == (e["acceleration_y_min"], e["acceleration_y_max"])


@pytest.mark.parametrize("model", ["dry", "lubricated"])
def test_elastic_bearing_stiffness_is_the_derivative_at_rest(models, model):
    bm = models[model]
    w = 12000 * RPM
    y, z, angle = 1.2e-6, -0.4e-6, 0.37
    kin = np.array([[y, z, 3e-3, -1e-3, angle]])          # velocity must not matter
    k = elastic_bearing_stiffness(kin, w, bm)[0]
    eps = 2e-10
    fy = [bm.evaluate(y + s * eps, z, 0.0, 0.0, w, angle)[0] for s in (1, -1)]
    fz = [bm.evaluate(y, z + s * eps, 0.0, 0.0, w, angle)[1] for s in (1, -1)]
    assert k[0] == pytest.approx(-(fy[0] - fy[1]) / (2 * eps), rel=1e-5)
    assert k[1] == pytest.approx(-(fz[0] - fz[1]) / (2 * eps), rel=1e-5)
    # with velocity, the tangent differs by the damping term's position derivative
    moving = bm.evaluate(y, z, 3e-3, -1e-3, w, angle)
    assert moving[2] != pytest.approx(k[0], rel=1e-9)
