"""Contact pressure, sub-surface stress and rating life of a sweep point's analysis
window (docs/design/contact_stress.md, docs/design/rating_life.md).

From the window of :mod:`.signals` (HistoryBuffers layout), for the analysed bearing:

* the largest Hertz pressure p_h of the inner and the outer raceway contact and, below
  the inner one (the higher pressure: the smaller R_x), the largest principal shear
  stress and its depth and the orthogonal shear stress amplitude: from the largest
  roller load of every step (the film columns), at that roller's most loaded slice;
* the rating lives, once per window: ISO 281's L_10 and L_nm at the equivalent load
  P = (<|F|^(10/3)>)^(3/10) (the race force magnitude's mean of the 10/3 power over
  the window's steps, ISO 281's variable-load mean), and ISO/TS 16281's L_10r and
  L_10mr from the slice loads of every roller at every roller-output state of the
  window (the recorded race position and shaft angle, ``roller_kin``: the bearing
  model's roller table there, the tracked roller's recorded values bit for bit).

Both models use the lubricant's viscosity for kappa (the oil is in the bearing in both;
the dry model only leaves out the film's stiffness in the co-simulation), so the
lives differ through the loads alone. Lives in revolutions, stresses in Pa, lengths m.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

# Function-level imports: the bearing and shaft packages' kernel modules (numba) and
# scipy are imported by the functions that evaluate a window, so that the sweep's
# parent process, which imports the point and settings types, loads neither.

#: Envelope values added by this module: (name, unit, description), CSV order.
CONTACT_LIFE_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("contact_pressure_inner_max", "Pa",
     "Hertz pressure p_h, inner raceway, max over all rollers and steps"),
    ("contact_pressure_outer_max", "Pa",
     "Hertz pressure p_h, outer raceway, max over all rollers and steps"),
    ("contact_half_width_inner_at_max", "m", "half-width b of the inner contact at that max"),
    ("subsurface_shear_stress_max", "Pa",
     "largest principal shear stress below the inner raceway (0.300 p_h)"),
    ("subsurface_shear_depth_at_max", "m", "its depth below the surface (0.786 b)"),
    ("orthogonal_shear_amplitude_max", "Pa",
     "orthogonal shear stress amplitude below the inner raceway (0.25 p_h)"),
    ("equivalent_load", "N", "ISO 281 equivalent load P, 10/3-power mean of |F| over the window"),
    ("basic_rating_life", "rev", "ISO 281 L_10 = (C_r/P)^(10/3) 10^6"),
    ("life_modification_factor", "1", "ISO 281 a_ISO at e_C C_u / P"),
    ("modified_rating_life", "rev", "ISO 281 L_nm = a_1 a_ISO L_10"),
    ("viscosity_ratio", "1", "kappa = nu/nu_1 (ISO's a_ISO takes 4 above 4)"),
    ("reference_rating_life", "rev", "ISO/TS 16281 L_10r from the rollers' slice loads"),
    ("reference_life_modification_factor", "1", "a_ISO at e_C C_u / P_ref"),
    ("modified_reference_rating_life", "rev", "ISO/TS 16281 L_10mr = a_1 a_ISO L_10r"),
)
CONTACT_LIFE_NAMES = tuple(f[0] for f in CONTACT_LIFE_FIELDS)


def deformation_of_load(q: float, bearing_model) -> float:
    """Contact deformation delta of a roller carrying ``q``, m (inverse load-deflection).

    Solves Q(delta) = q for the model's sliced, untilted roller contact
    (``tribo_bearing_node.contact.roller_contact``: crown, power-fit or Lundberg law),
    Q rising monotonically with delta. 0 for q <= 0.

    For a flat power-fit roller this is the closed form delta = (q / c)^(1/1.11)
    (source eq. 16; checked in the unit tests).
    """
    from scipy.optimize import brentq
    from tribo_bearing_node.contact import LOAD_DEFLECTION_CODES, roller_contact

    if not (q > 0.0 and math.isfinite(q)):
        return 0.0
    p = bearing_model.params
    law = LOAD_DEFLECTION_CODES[p.bearing.contact.load_deflection]
    crown, x = bearing_model.kernel_crown, bearing_model.kernel_slice_x
    la = p.bearing.contact.active_length
    e_red = p.reduced_modulus

    def residual(delta: float) -> float:
        return roller_contact(delta, 0.0, crown, x, law, e_red, la)[0] - q

    lo = float(np.min(crown))
    hi = lo + 1e-7
    while residual(hi) < 0.0:
        hi = lo + 2.0 * (hi - lo)
        if hi - lo > 1e-2:
            raise ValueError(f"contact load = {q!r} N: expected a load the roller can carry "
                             f"with delta < 10 mm")
    return float(brentq(residual, lo, hi, xtol=1e-16, rtol=1e-12))


def _pressure_of_load(q: float, bearing_model) -> tuple[float, float, float, float]:
    """(p_h inner, b inner, p_h outer, b outer) of a roller carrying ``q`` (N), at its
    most loaded slice (the deformation from the inverse load-deflection law)."""
    from tribo_bearing_node.contact_stress import G_UNIFORM, contact_stress_table

    if not (q > 0.0 and math.isfinite(q)):
        return 0.0, 0.0, 0.0, 0.0
    geo = bearing_model.stress_geometry
    delta = 0.0 if geo[G_UNIFORM] == 1.0 else deformation_of_load(q, bearing_model)
    t = contact_stress_table(np.array([[q]]), np.array([[delta]]), geo)
    return (float(t.row("inner_max_pressure")[0, 0]), float(t.row("inner_half_width")[0, 0]),
            float(t.row("outer_max_pressure")[0, 0]), float(t.row("outer_half_width")[0, 0]))


def window_roller_loads(roller_kin: np.ndarray, speed: float,
                        bearing_model) -> tuple[np.ndarray, np.ndarray]:
    """Contact force Q (N) and deformation delta (m) of every roller at the recorded
    states of one bearing, shape (m, Z) each.

    Parameters
    ----------
    roller_kin : ndarray (m, 5)
        y, z (m), ydot, zdot (m/s), shaft angle (rad) of the bearing's evaluations
        (``HistoryBuffers.roller_kin[:, b]``).
    speed : float
        rad/s.
    """
    from tribo_bearing_node.race_force import R_DELTA, R_Q

    kin = np.asarray(roller_kin, dtype=float)
    q = np.empty((kin.shape[0], bearing_model.roller_count))
    d = np.empty_like(q)
    for i in range(kin.shape[0]):
        tab = bearing_model.rollers_table(float(kin[i, 0]), float(kin[i, 1]),
                                          float(kin[i, 2]), float(kin[i, 3]), float(speed),
                                          float(kin[i, 4]))
        q[i] = tab[:, R_Q]
        d[i] = tab[:, R_DELTA]
    return q, d


def lamina_loads(load: np.ndarray, deformation: np.ndarray, params) -> np.ndarray:
    """Lamina (slice) loads w_s l_s of rollers, N, shape load.shape + (slices,).

    A uniform profile gives Q / n_s on every slice; any other the contact law at
    delta - c_s (:func:`tribo_bearing_node.contact_stress.slice_loads`)."""
    from tribo_bearing_node.contact_stress import G_UNIFORM, slice_loads, stress_geometry

    n = params.bearing.contact.slices
    q = np.asarray(load, dtype=float)
    if stress_geometry(params)[G_UNIFORM] == 1.0:
        return np.repeat(np.maximum(q, 0.0)[..., None] / n, n, axis=-1)
    return slice_loads(deformation, params) * params.slice_length


def equivalent_load(force: np.ndarray) -> float:
    """ISO 281's mean load over a window of equal steps: (<|F|^(10/3)>)^(3/10), N.

    >>> round(equivalent_load(np.array([[3.0, 4.0], [0.0, 5.0]])), 12)
    5.0
    """
    mag = np.hypot(force[:, 0], force[:, 1])
    if mag.size == 0:
        return math.nan
    return float(np.mean(mag ** (10.0 / 3.0)) ** 0.3)


def window_contact_life(hist: Any, speed: float, bearing_model,
                        bearing: int = 0) -> dict[str, float]:
    """:data:`CONTACT_LIFE_FIELDS` over a window (module notes). A life is inf where no
    roller carries load; ISO's clamps (kappa to 4, a_ISO to 50) are visible in the
    values (``viscosity_ratio`` is kept unclamped)."""
    from tribo_bearing_node.contact_stress import (MAX_SHEAR_DEPTH_RATIO,
                                                   MAX_SHEAR_STRESS_RATIO,
                                                   ORTHOGONAL_SHEAR_RATIO)
    from shaft_dynamics_node.history import FILM_COLUMNS
    from tribo_bearing_node.rating_life import rate_bearing

    e: dict[str, float] = {}
    qmax = hist.film[:, bearing, FILM_COLUMNS.index("max_contact_force")]
    if qmax.size:
        p_in, b_in, p_out, _ = _pressure_of_load(float(np.nanmax(qmax)), bearing_model)
        e.update(contact_pressure_inner_max=p_in, contact_pressure_outer_max=p_out,
                 contact_half_width_inner_at_max=b_in,
                 subsurface_shear_stress_max=MAX_SHEAR_STRESS_RATIO * p_in,
                 subsurface_shear_depth_at_max=MAX_SHEAR_DEPTH_RATIO * b_in,
                 orthogonal_shear_amplitude_max=ORTHOGONAL_SHEAR_RATIO * p_in)
    force = hist.force[:, bearing]
    if force.shape[0] and hist.roller_kin.shape[0]:
        params = bearing_model.params
        q, d = window_roller_loads(hist.roller_kin[:, bearing], speed, bearing_model)
        life = rate_bearing(params, speed, equivalent_load(force), lamina_loads(q, d, params))
        e.update(equivalent_load=life.load, basic_rating_life=life.l10,
                 life_modification_factor=life.a_iso, modified_rating_life=life.lnm,
                 viscosity_ratio=life.kappa, reference_rating_life=life.l10r,
                 reference_life_modification_factor=life.a_iso_reference,
                 modified_reference_rating_life=life.l10mr)
    return {name: float(e.get(name, math.nan)) for name in CONTACT_LIFE_NAMES}
