"""The study's signals at the inner-race centre of the input bearing, and their envelopes.

From the time histories of one analysis window (``shaft_dynamics_node.history.
HistoryBuffers`` layout: every step for the seat, race force, tangents and film
columns; every ``roller_decimation``-th step for the tracked roller), the
envelope values of a sweep point (docs/design/sweep.md 12.4; y, the gear tangential direction,
is the primary axis, z is kept):

* single roller-race contact: contact stiffness K_c of the tracked roller (max,
  min; the window holds whole cage revolutions, so the roller crosses the load
  zone), contact force (max over all rollers and steps; the tracked roller's min,
  0 when it separates), film thickness (min over all rollers and steps, the
  tracked roller's max), lambda = h_min / composite roughness, the ratio of the
  EHL film stiffness to the contact stiffness of the tracked roller (docs/design/film_load.md 5.5;
  min over its loaded samples, and at its largest load). With h ~ Q^-0.1 and
  Q ~ delta^1.11 that ratio is about 9 delta / h: large in the load zone, small on
  the unloaded side where the film carries most of delta;
* inner race: bearing stiffness K_yy, K_zz -- the elastic stiffness of the whole
  bearing, -dF/d(y, z) of the bearing model at the recorded race position and
  cage angle with zero race velocity (sum of the rollers' approach stiffnesses with
  the film feedback, no damping term), at the roller-output samples; also the
  co-simulation's tangent K_yy (which adds the derivative of the Kramer damping
  force f_damp K_c(delta) adot with respect to the position: spikes where a roller
  enters contact, since dK_c/d delta is unbounded at delta -> 0);
* inner race displacement, acceleration (min, max, peak-to-peak, RMS about the
  mean) and race force, y and z;
* contact pressure, sub-surface stress and rating lives (:mod:`.contact_life`);
* for the headline figures (:mod:`.headline`): the largest race force magnitude
  |F| = sqrt(F_y^2 + F_z^2), the contact deformation delta of the most loaded roller
  at the step of that peak (the inverse of the roller's load-deflection law at the
  recorded largest roller load of that step: delta = h_c - C + a/2 is the solids'
  deformation, a function of the load alone, docs/design/contact.md 4.1-4.5), and the window
  average of the tracked roller's EHL film stiffness K_EHL (lubricated model).

All values SI: m, m/s2, N, N/m, 1.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .contact_life import CONTACT_LIFE_FIELDS, deformation_of_load, window_contact_life
from .envelope import envelope, peak_to_peak, rms_about_mean

# HistoryBuffers columns (shaft_dynamics_node.history): seat y z ydot zdot yddot zddot;
# film iterations converged min_film max_force; roller angle Q h delta K_c K_EHL lambda
_SEAT_Y, _SEAT_Z, _SEAT_AY, _SEAT_AZ = 0, 1, 4, 5
_FILM_CONVERGED, _FILM_MIN, _FILM_QMAX = 1, 2, 3
_R_ANGLE, _R_Q, _R_H, _R_KC, _R_KEHL = 0, 1, 2, 4, 5
_K_YY, _K_ZZ = 0, 3

#: Envelope values of a point: (name, unit, description), in CSV column order.
ENVELOPE_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("contact_stiffness_max", "N/m", "K_c of the tracked roller, max"),
    ("contact_stiffness_min", "N/m", "K_c of the tracked roller, min"),
    ("contact_force_max", "N", "contact force Q, max over all rollers"),
    ("roller_contact_force_min", "N", "Q of the tracked roller, min"),
    ("roller_unloaded_fraction", "1", "share of the tracked roller's samples with Q = 0"),
    ("film_thickness_min", "m", "h_c, min over all rollers"),
    ("film_thickness_max", "m", "h_c of the tracked roller, max"),
    ("lambda_min", "1", "h_c,min / composite roughness"),
    ("film_stiffness_ratio_min", "1", "K_EHL / K_c of the loaded tracked roller, min"),
    ("film_stiffness_ratio_peak", "1", "K_EHL / K_c of the tracked roller at its largest Q"),
    ("bearing_stiffness_yy_min", "N/m", "elastic inner race stiffness K_yy, min"),
    ("bearing_stiffness_yy_max", "N/m", "elastic inner race stiffness K_yy, max"),
    ("bearing_stiffness_zz_min", "N/m", "elastic inner race stiffness K_zz, min"),
    ("bearing_stiffness_zz_max", "N/m", "elastic inner race stiffness K_zz, max"),
    ("tangent_stiffness_yy_min", "N/m", "co-simulation tangent K_yy, min"),
    ("tangent_stiffness_yy_max", "N/m", "co-simulation tangent K_yy, max"),
    ("displacement_y_min", "m", "inner race displacement y, min"),
    ("displacement_y_max", "m", "inner race displacement y, max"),
    ("displacement_z_min", "m", "inner race displacement z, min"),
    ("displacement_z_max", "m", "inner race displacement z, max"),
    ("acceleration_y_min", "m/s2", "inner race acceleration y, min"),
    ("acceleration_y_max", "m/s2", "inner race acceleration y, max"),
    ("acceleration_y_p2p", "m/s2", "inner race acceleration y, max - min"),
    ("acceleration_y_rms", "m/s2", "inner race acceleration y, RMS about the mean"),
    ("acceleration_z_min", "m/s2", "inner race acceleration z, min"),
    ("acceleration_z_max", "m/s2", "inner race acceleration z, max"),
    ("acceleration_z_p2p", "m/s2", "inner race acceleration z, max - min"),
    ("acceleration_z_rms", "m/s2", "inner race acceleration z, RMS about the mean"),
    ("race_force_y_min", "N", "race force on the shaft F_y, min"),
    ("race_force_y_max", "N", "race force on the shaft F_y, max"),
    ("race_force_z_min", "N", "race force on the shaft F_z, min"),
    ("race_force_z_max", "N", "race force on the shaft F_z, max"),
    ("race_force_magnitude_max", "N", "race force magnitude sqrt(F_y^2 + F_z^2), max"),
    ("deformation_at_race_force_peak", "m",
     "contact deformation delta of the most loaded roller at the race force peak"),
    ("film_stiffness_avg", "N/m", "EHL film stiffness K_EHL of the tracked roller, "
                                  "window average"),
) + CONTACT_LIFE_FIELDS
ENVELOPE_NAMES = tuple(f[0] for f in ENVELOPE_FIELDS)
ENVELOPE_UNITS = {f[0]: f[1] for f in ENVELOPE_FIELDS}


#: Signals the steady-state criterion judges (keys of :func:`monitored_envelopes`).
#: The acceleration extremes are left out: in the dry model they come from rollers
#: entering and leaving contact (the power-law contact and the Kramer damping
#: f_damp K_c adot switch on steeply), sampled at the time step, and scatter by a
#: few per cent from window to window without decaying -- not a transient; the
#: accelerations' RMS carries their transient instead. The bearing tangent is left
#: out for its damping-derivative spikes (module notes).
CRITERION_SIGNALS = ("displacement_y", "displacement_z", "race_force_y", "race_force_z",
                     "contact_force_max", "film_thickness_min", "contact_stiffness",
                     "acceleration_y_rms", "acceleration_z_rms")


def monitored_envelopes(hist: Any, bearing: int = 0) -> dict[str, tuple[float, float]]:
    """(min, max) over ``hist`` of the signals watched between windows.

    Displacement, acceleration and race force (y, z), the largest contact force and
    the thinnest film over the rollers, the tracked roller's contact stiffness, and
    the accelerations' RMS about the mean as ``(rms, rms)``. The criterion judges
    :data:`CRITERION_SIGNALS`; the spread covers them all.
    """
    seat = hist.seat[:, bearing]
    force = hist.force[:, bearing]
    film = hist.film[:, bearing]
    ry = rms_about_mean(seat[:, _SEAT_AY])
    rz = rms_about_mean(seat[:, _SEAT_AZ])
    out = {"displacement_y": envelope(seat[:, _SEAT_Y]),
           "displacement_z": envelope(seat[:, _SEAT_Z]),
           "acceleration_y": envelope(seat[:, _SEAT_AY]),
           "acceleration_z": envelope(seat[:, _SEAT_AZ]),
           "acceleration_y_rms": (ry, ry),
           "acceleration_z_rms": (rz, rz),
           "race_force_y": envelope(force[:, 0]),
           "race_force_z": envelope(force[:, 1]),
           "contact_force_max": envelope(film[:, _FILM_QMAX]),
           "film_thickness_min": envelope(film[:, _FILM_MIN])}
    if hist.roller.shape[0]:
        out["contact_stiffness"] = envelope(hist.roller[:, _R_KC])
    return out


def elastic_bearing_stiffness(roller_kin: np.ndarray, speed: float, bearing_model) -> np.ndarray:
    """Elastic bearing stiffness [K_yy, K_zz] at recorded race states, N/m.

    Parameters
    ----------
    roller_kin : ndarray (m, 5)
        Race y, z (m), ydot, zdot (m/s; not used: zero velocity), shaft angle (rad)
        of one bearing (``HistoryBuffers.roller_kin[:, b]``).
    speed : float
        Shaft speed, rad/s.
    bearing_model : tribo_bearing_node.bearing.BearingModel

    Returns
    -------
    ndarray (m, 2)
    """
    # the bearing's kernels (numba) only here: the sweep's parent imports this module
    from tribo_bearing_node.race_force import OUT_LENGTH, evaluate_bearing

    kin = np.asarray(roller_kin, dtype=float)
    out = np.empty(OUT_LENGTH)
    res = np.empty((kin.shape[0], 2))
    kp, crown, sx = bearing_model.kernel_params, bearing_model.kernel_crown, \
        bearing_model.kernel_slice_x
    for i in range(kin.shape[0]):
        evaluate_bearing(float(kin[i, 0]), float(kin[i, 1]), 0.0, 0.0, float(speed),
                         float(kin[i, 4]), kp, crown, sx, out)
        res[i, 0] = out[2]
        res[i, 1] = out[5]
    return res


def window_envelopes(hist: Any, speed: float, bearing_model, roughness: float,
                     bearing: int = 0) -> dict[str, float]:
    """Every envelope value of :data:`ENVELOPE_FIELDS` over the window ``hist`` (SI).

    Parameters
    ----------
    hist : HistoryBuffers (trimmed to the window)
        The tracked roller must belong to ``bearing``.
    speed : float
        rad/s.
    bearing_model : BearingModel
        The run's model (for the elastic bearing stiffness).
    roughness : float
        Composite roughness of roller and inner race, m.
    bearing : int
        Bearing index (0: the input, motor-side bearing).
    """
    seat = hist.seat[:, bearing]
    force = hist.force[:, bearing]
    film = hist.film[:, bearing]
    stiff = hist.stiffness[:, bearing]
    roll = hist.roller
    e: dict[str, float] = {}
    if roll.shape[0]:
        kc = roll[:, _R_KC]
        q = roll[:, _R_Q]
        h = roll[:, _R_H]
        e["contact_stiffness_min"], e["contact_stiffness_max"] = envelope(kc)
        e["roller_contact_force_min"] = envelope(q)[0]
        e["roller_unloaded_fraction"] = float(np.mean(q <= 0.0))
        e["film_thickness_max"] = envelope(h)[1]
        loaded = (kc > 0.0) & (h > 0.0)
        ratio = np.where(loaded, roll[:, _R_KEHL] / np.where(loaded, kc, 1.0), np.nan)
        if np.any(loaded):
            e["film_stiffness_ratio_min"] = float(np.nanmin(ratio))
            e["film_stiffness_ratio_peak"] = float(ratio[int(np.argmax(q))])
        if np.any(h > 0.0):
            e["film_stiffness_avg"] = float(np.mean(roll[:, _R_KEHL]))
        kb = elastic_bearing_stiffness(hist.roller_kin[:, bearing], speed, bearing_model)
        e["bearing_stiffness_yy_min"], e["bearing_stiffness_yy_max"] = envelope(kb[:, 0])
        e["bearing_stiffness_zz_min"], e["bearing_stiffness_zz_max"] = envelope(kb[:, 1])
    e["contact_force_max"] = envelope(film[:, _FILM_QMAX])[1]
    e["film_thickness_min"] = envelope(film[:, _FILM_MIN])[0]
    e["lambda_min"] = e["film_thickness_min"] / roughness
    e["tangent_stiffness_yy_min"], e["tangent_stiffness_yy_max"] = envelope(stiff[:, _K_YY])
    for axis, col, acol in (("y", _SEAT_Y, _SEAT_AY), ("z", _SEAT_Z, _SEAT_AZ)):
        e[f"displacement_{axis}_min"], e[f"displacement_{axis}_max"] = envelope(seat[:, col])
        a = seat[:, acol]
        e[f"acceleration_{axis}_min"], e[f"acceleration_{axis}_max"] = envelope(a)
        e[f"acceleration_{axis}_p2p"] = peak_to_peak(a)
        e[f"acceleration_{axis}_rms"] = rms_about_mean(a)
    e["race_force_y_min"], e["race_force_y_max"] = envelope(force[:, 0])
    e["race_force_z_min"], e["race_force_z_max"] = envelope(force[:, 1])
    mag = np.hypot(force[:, 0], force[:, 1])
    if mag.size:
        i = int(np.argmax(mag))
        e["race_force_magnitude_max"] = float(mag[i])
        e["deformation_at_race_force_peak"] = deformation_of_load(float(film[i, _FILM_QMAX]),
                                                                  bearing_model)
    e.update(window_contact_life(hist, speed, bearing_model, bearing))
    return {name: float(e.get(name, math.nan)) for name in ENVELOPE_NAMES}


def not_converged_steps(hist: Any) -> int:
    """Recorded steps whose last bearing evaluation hit the film iteration cap."""
    return int(np.sum(np.any(hist.film[:, :, _FILM_CONVERGED] == 0.0, axis=1)))
