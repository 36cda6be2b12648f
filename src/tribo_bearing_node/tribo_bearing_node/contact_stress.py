"""Contact pressure and sub-surface stress of the roller-raceway line contacts
(docs/design/contact_stress.md).

Each roller touches the inner and the outer raceway. Both contacts carry the roller's
load Q (the model has no centrifugal roller load, docs/design/contact.md 4.1) over the
same slices: slice s carries the load per unit length w_s = w(delta - c_s) of the
contact law (contact.md 4.3-4.4, no tilt). Per slice and contact the Hertz line
contact of two cylinders (Johnson, Contact Mechanics, 1985, eqs. 4.43-4.45 with
E* = E'/2) gives

    b   = sqrt(8 w R_x / (pi E'))          half-width of the contact strip, m
    p_h = 2 w / (pi b) = sqrt(w E' / (2 pi R_x))   maximum pressure, Pa

with the equivalent radius in the rolling direction

    inner raceway (convex-convex):   R_x = R_i r / (R_i + r),  R_i = d_m/2 - D/2
    outer raceway (convex-concave):  R_x = R_o r / (R_o - r),  R_o = d_m/2 + D/2

(r = D/2). Below the surface of the elastic half-space the plane-strain field of that
elliptical pressure (McEwen 1949; Johnson 1985, eqs. 4.46-4.48) has

* its largest principal shear stress (sigma_x - sigma_z)/2 on the symmetry axis,
  MAX_SHEAR_STRESS_RATIO p_h at depth MAX_SHEAR_DEPTH_RATIO b (0.300 p_h at 0.786 b);
* its largest orthogonal shear stress |tau_xz| = ORTHOGONAL_SHEAR_RATIO p_h at depth
  ORTHOGONAL_SHEAR_DEPTH_RATIO b (0.25 p_h at 0.5 b, x = +-0.87 b); a point at that
  depth sees tau_xz swing between +-0.25 p_h as the roller passes: the amplitude.

These ratios do not depend on the load or on Poisson's ratio (plane strain: the
in-plane stresses are those of the Flamant kernel). The tests evaluate McEwen's field
numerically and find them again.

Valid for: smooth, homogeneous, isotropic elastic solids; contact strip narrow
against the radii (b << R_x) and the slice length (b << l_s is not needed: the slice
is a strip of the same plane-strain contact); no friction (pure rolling); no edge
stress (the slices' loads come from the contact law, which has none at the roller
ends). With a film the pressure is the Hertz pressure of the roller's load from the
co-simulation: the EHL pressure spike at the outlet and the inlet pressure build-up
are not modelled.

The per-roller table (:data:`tribo_common.bearing_exchange.CONTACT_STRESS_ROWS`) holds
per roller the most loaded slice's values: the bearing model's rollers are not tilted,
so that is the slice with the smallest crown drop, w_max = w(delta - min_s c_s)
(= Q / l_a for a uniform profile). :func:`slice_stresses` gives every slice.
Units SI: Pa, m.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numba import njit

from tribo_common.bearing_exchange import CONTACT_STRESS_ROWS, ROLLER_ROWS, ContactStressTable
from tribo_common.numba_cache import invalidate_if_changed

from . import contact
from .contact import (LOAD_DEFLECTION_CODES, PROFILE_UNIFORM, crown_profile, load_per_length,
                      profile_kind, slice_centres)

#: tau_1,max / p_h: the largest principal shear stress below a Hertz line contact.
MAX_SHEAR_STRESS_RATIO = 0.30028
#: z / b at that maximum.
MAX_SHEAR_DEPTH_RATIO = 0.78615
#: |tau_xz|_max / p_h: the largest orthogonal shear stress (its amplitude).
ORTHOGONAL_SHEAR_RATIO = 0.25
#: z / b at that maximum.
ORTHOGONAL_SHEAR_DEPTH_RATIO = 0.5

# entries of the stress geometry vector (:func:`stress_geometry`): E', R_x inner and
# outer, law code, l_a, smallest crown drop, uniform profile flag, then the factors of
# sqrt(w) of p_h and b per raceway (20.2: p_h = sqrt(E'/(2 pi R_x)) sqrt(w),
# b = sqrt(8 R_x/(pi E')) sqrt(w): one square root per roller for both raceways)
(G_E_RED, G_RX_INNER, G_RX_OUTER, G_LAW, G_ACTIVE_LENGTH, G_CROWN_MIN, G_UNIFORM,
 G_P_INNER, G_B_INNER, G_P_OUTER, G_B_OUTER) = range(11)
GEOMETRY_LENGTH = 11

#: Rows of the table per raceway, in CONTACT_STRESS_ROWS order.
_PER_RACEWAY = len(CONTACT_STRESS_ROWS) // 2


def contact_radii(pitch_diameter: float, roller_diameter: float) -> tuple[float, float]:
    """Equivalent radii R_x of the inner and the outer raceway contact, m.

    Parameters
    ----------
    pitch_diameter, roller_diameter : float
        d_m and D, m.

    Returns
    -------
    (float, float)
        R_i r / (R_i + r) and R_o r / (R_o - r), R_i = d_m/2 - D/2, R_o = d_m/2 + D/2,
        r = D/2.

    Examples
    --------
    >>> [round(1e3 * r, 4) for r in contact_radii(0.060, 0.0088)]
    [3.7547, 5.0453]
    """
    r = 0.5 * roller_diameter
    r_in = 0.5 * (pitch_diameter - roller_diameter)
    r_out = 0.5 * (pitch_diameter + roller_diameter)
    return r_in * r / (r_in + r), r_out * r / (r_out - r)


@njit(cache=True, error_model="numpy")
def hertz_line_contact(w: float, e_red: float, r_x: float) -> tuple[float, float]:
    """Maximum pressure p_h (Pa) and half-width b (m) of a Hertz line contact.

    p_h = sqrt(w E' / (2 pi R_x)),  b = 2 w / (pi p_h) = sqrt(8 w R_x / (pi E')).

    Parameters
    ----------
    w : float
        Load per unit length, N/m (0 or less: no contact, (0, 0)).
    e_red : float
        E' = 2 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2), Pa.
    r_x : float
        Equivalent radius in the rolling direction, m.

    Examples
    --------
    >>> p, b = hertz_line_contact(1.0e5, 230.8e9, 3.755e-3)
    >>> round(p / 1e6, 1), round(b * 1e6, 2)
    (989.1, 64.37)
    """
    if not w > 0.0:
        return 0.0, 0.0
    p = math.sqrt(w * e_red / (2.0 * math.pi * r_x))
    return p, 2.0 * w / (math.pi * p)


def stress_geometry(params) -> np.ndarray:
    """The vector :func:`fill_contact_stress` takes, from ``BearingParameters``:
    E' (Pa), R_x inner and outer (m), the load-deflection law code, l_a (m), the
    smallest crown drop over the slices (m) and 1.0 for a uniform profile (else 0.0).
    """
    b = params.bearing
    c = b.contact
    e_red = params.reduced_modulus
    x = slice_centres(c.active_length, c.slices)
    crown = crown_profile(c.crown, x, c.active_length, c.crown_drop, c.crown_design_load,
                          e_red)
    rx_in, rx_out = contact_radii(b.pitch_diameter, b.roller_diameter)
    g = np.empty(GEOMETRY_LENGTH)
    g[G_E_RED] = e_red
    g[G_RX_INNER] = rx_in
    g[G_RX_OUTER] = rx_out
    g[G_LAW] = LOAD_DEFLECTION_CODES[c.load_deflection]
    g[G_ACTIVE_LENGTH] = c.active_length
    g[G_CROWN_MIN] = float(crown.min())
    g[G_UNIFORM] = 1.0 if profile_kind(crown, x) == PROFILE_UNIFORM else 0.0
    for gp, gb, rx in ((G_P_INNER, G_B_INNER, rx_in), (G_P_OUTER, G_B_OUTER, rx_out)):
        g[gp] = math.sqrt(e_red / (2.0 * math.pi * rx))
        g[gb] = math.sqrt(8.0 * rx / (math.pi * e_red))
    return g


@njit(cache=True, error_model="numpy")
def fill_contact_stress(load: np.ndarray, deformation: np.ndarray, geo: np.ndarray,
                        out: np.ndarray) -> None:
    """Contact stress table of every roller of every bearing (module notes).

    Parameters
    ----------
    load, deformation : ndarray (n_b, Z)
        Roller contact force Q (N) and deformation delta (m) (the roller table's rows).
    geo : ndarray
        :func:`stress_geometry`.
    out : ndarray (len(CONTACT_STRESS_ROWS), n_b, Z)
        Filled with the rows of CONTACT_STRESS_ROWS (Pa, m, Pa, m, Pa per raceway).

    p_h and b of :func:`hertz_line_contact` as sqrt(w) times the geometry's factors
    (the same values to rounding).
    """
    la = geo[G_ACTIVE_LENGTH]
    inv_la = 1.0 / la
    law = int(geo[G_LAW])
    uniform = geo[G_UNIFORM] == 1.0
    cmin = geo[G_CROWN_MIN]
    e_red = geo[G_E_RED]
    p_in, b_in, p_out, b_out = geo[G_P_INNER], geo[G_B_INNER], geo[G_P_OUTER], geo[G_B_OUTER]
    k = _PER_RACEWAY
    for b in range(load.shape[0]):
        for j in range(load.shape[1]):
            q = load[b, j]
            if not q > 0.0:
                s = 0.0
            elif uniform:
                s = math.sqrt(q * inv_la)       # every slice carries Q / l_a
            else:
                s = math.sqrt(load_per_length(deformation[b, j] - cmin, law, e_red, la)[0])
            p = p_in * s
            half = b_in * s
            out[0, b, j] = p
            out[1, b, j] = half
            out[2, b, j] = MAX_SHEAR_STRESS_RATIO * p
            out[3, b, j] = MAX_SHEAR_DEPTH_RATIO * half
            out[4, b, j] = ORTHOGONAL_SHEAR_RATIO * p
            p = p_out * s
            half = b_out * s
            out[k, b, j] = p
            out[k + 1, b, j] = half
            out[k + 2, b, j] = MAX_SHEAR_STRESS_RATIO * p
            out[k + 3, b, j] = MAX_SHEAR_DEPTH_RATIO * half
            out[k + 4, b, j] = ORTHOGONAL_SHEAR_RATIO * p


_ROW_Q = ROLLER_ROWS.index("contact_force")
_ROW_DELTA = ROLLER_ROWS.index("deformation")


@njit(cache=True, error_model="numpy")
def roller_table_stress(table: np.ndarray, geo: np.ndarray) -> np.ndarray:
    """:func:`fill_contact_stress` of a roller table (len(ROLLER_ROWS), n_b, Z): a new
    (len(CONTACT_STRESS_ROWS), n_b, Z) array (one call from the bearing model)."""
    out = np.empty((2 * _PER_RACEWAY, table.shape[1], table.shape[2]))
    fill_contact_stress(table[_ROW_Q], table[_ROW_DELTA], geo, out)
    return out


def contact_stress_table(load: np.ndarray, deformation: np.ndarray,
                         geo: np.ndarray) -> ContactStressTable:
    """:class:`ContactStressTable` of roller loads and deformations (n_b, Z) (SI)."""
    load = np.ascontiguousarray(load, dtype=np.float64)
    out = np.empty((len(CONTACT_STRESS_ROWS),) + load.shape)
    fill_contact_stress(load, np.ascontiguousarray(deformation, dtype=np.float64), geo, out)
    return ContactStressTable(out)


def slice_loads(deformation: np.ndarray, params) -> np.ndarray:
    """Load per unit length of every slice, w(delta - c_s) (N/m), shape (..., slices).

    Parameters
    ----------
    deformation : array_like
        Roller contact deformations delta, m (any shape).
    params : BearingParameters
    """
    c = params.bearing.contact
    la = c.active_length
    e_red = params.reduced_modulus
    x = slice_centres(la, c.slices)
    crown = crown_profile(c.crown, x, la, c.crown_drop, c.crown_design_load, e_red)
    law = LOAD_DEFLECTION_CODES[c.load_deflection]
    d = np.ascontiguousarray(deformation, dtype=np.float64)
    w = np.empty(d.shape + crown.shape)
    _fill_slice_loads(d.reshape(-1), crown, law, e_red, la, w.reshape(-1, crown.size))
    return w


@njit(cache=True, error_model="numpy")
def _fill_slice_loads(deformation: np.ndarray, crown: np.ndarray, law: int, e_red: float,
                      active_length: float, out: np.ndarray) -> None:
    """out[i, s] = w(deformation[i] - crown[s]) of the contact law ``law``, N/m."""
    for i in range(deformation.shape[0]):
        for s in range(crown.shape[0]):
            out[i, s] = load_per_length(deformation[i] - crown[s], law, e_red,
                                        active_length)[0]


def slice_stresses(deformation: np.ndarray, params) -> dict[str, np.ndarray]:
    """Per slice and raceway: w (N/m), and for ``inner`` and ``outer`` p_h (Pa), b (m),
    the largest principal shear stress and its depth (Pa, m), the orthogonal shear
    amplitude (Pa); arrays of shape (..., slices) (:func:`slice_loads`)."""
    w = slice_loads(deformation, params)
    b = params.bearing
    e_red = params.reduced_modulus
    out: dict[str, np.ndarray] = {"load_per_length": w}
    for name, r_x in zip(("inner", "outer"), contact_radii(b.pitch_diameter,
                                                           b.roller_diameter)):
        p = np.sqrt(np.maximum(w, 0.0) * e_red / (2.0 * math.pi * r_x))
        half = np.where(p > 0.0, 2.0 * w / (math.pi * np.where(p > 0.0, p, 1.0)), 0.0)
        out[f"{name}_max_pressure"] = p
        out[f"{name}_half_width"] = half
        out[f"{name}_max_shear_stress"] = MAX_SHEAR_STRESS_RATIO * p
        out[f"{name}_max_shear_depth"] = MAX_SHEAR_DEPTH_RATIO * half
        out[f"{name}_orthogonal_shear_amplitude"] = ORTHOGONAL_SHEAR_RATIO * p
    return out


# these kernels call the contact law of contact.py: numba keys their cache on this file
# only, so rebuild it when that source changes (tribo_common.numba_cache, rule 2)
def _flush_stale_caches() -> None:
    sources = [Path(__file__), Path(contact.__file__)]
    for kernel in (fill_contact_stress, roller_table_stress, _fill_slice_loads):
        invalidate_if_changed(kernel, sources)


_flush_stale_caches()
