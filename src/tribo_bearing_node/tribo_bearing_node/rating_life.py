"""Fatigue rating life of the cylindrical roller bearing: ISO 281 basic and modified
rating life, ISO/TS 16281 reference rating life from the roller (slice) loads
(docs/design/rating_life.md).

Lives are numbers of inner-ring revolutions (SI: a count, "rev"); :func:`hours`
converts at a speed. Inputs SI (N, m, m^2/s, rad/s); the standards' formulas are
written in N, mm, rpm and mm^2/s and converted here.

ISO 281:2007 (radial roller bearing, alpha = 0, i rows)

    C_r  = b_m f_c (i L_we)^(7/9) Z^(3/4) D_we^(29/27)                  (N, mm)
    f_c  = 0.83 * 0.377 * 551.13373 * gamma^(2/9) (1 - gamma)^(29/27) (1 + gamma)^(-1/4)
           * [1 + (1.04 ((1 - gamma)/(1 + gamma))^(143/108))^(9/2)]^(-2/9),
           gamma = D_we / d_m, b_m = 1.1 (cylindrical roller bearings)
    L_10 = (C_r / P)^(10/3) 10^6 rev,  P = F_r
    L_nm = a_1 a_ISO L_10
    a_1  = 0.95 (ln(100/S) / ln(100/90))^(2/3) + 0.05   (reliability S %, Table 12)
    nu_1 = 45000 n^-0.83 d_m^-0.5 (n < 1000 rpm),  4500 n^-0.5 d_m^-0.5 (n >= 1000)
    kappa = nu / nu_1,  nu = eta_0 / rho
    a_ISO = 0.1 [1 - (1.5859 - 1.3993 kappa^-0.054381) (e_C C_u / P)^0.4]^-9.185   0.1 <= kappa < 0.4
          = 0.1 [1 - (1.5859 - 1.2348 kappa^-0.19087)  (e_C C_u / P)^0.4]^-9.185   0.4 <= kappa < 1
          = 0.1 [1 - (1.5859 - 1.2348 kappa^-0.071739) (e_C C_u / P)^0.4]^-9.185   1 <= kappa <= 4
    kappa > 4 is taken as 4, a_ISO is limited to 50 (both stated as clamped);
    kappa < 0.1 is outside the formula (ValueError).

The f_c expression is ISO/TR 1281-1's closed form of ISO 281's Table 7 with the
reduction factor lambda nu = 0.83 of line contacts (it reproduces the table to its
three digits). C_u defaults to C_0 / 8.2 (ISO 281:2007 Annex B, roller bearings,
d_m <= 100 mm; times (100/d_m)^0.3 above), C_0 the ISO 76 static load rating.

ISO/TS 16281:2008 (lamina method, clause 5.3-5.4; rotating inner ring)

    Q_ci = C_r / (lambda nu 0.378 Z i^(7/9)) [1 + (1.038 ((1-g)/(1+g))^(143/108))^(9/2)]^(2/9)
    Q_ce = C_r / (lambda nu 0.364 Z i^(7/9)) [1 + (1.038 ((1-g)/(1+g))^(143/108))^(-9/2)]^(2/9)
    q_c  = Q_c n_s^(-7/9)                                    per lamina, lambda nu = 0.83
    q_ei,k = (<(1/Z) sum_j q_jk^4>)^(1/4),  q_ee,k = (<(1/Z) sum_j q_jk^(9/2)>)^(2/9)
    L_10r = [sum_k (q_ci / q_ei,k)^(-9/2) + (q_ce / q_ee,k)^(-9/2)]^(-8/9) 10^6 rev
    L_10mr = a_1 a_ISO(kappa, e_C C_u / P_ref) L_10r,  P_ref = C_r (L_10r / 10^6)^(-3/10)

<.> is the average over the recorded states of the window (the rollers cross every
position in whole cage revolutions; a rotating inner ring sees each load with the
exponent 4, the stationary outer ring the exponent 9/2); the stress-riser factors of
edge loading (ISO/TS 16281 eqs. 58-60) are 1: the slices' loads come from the contact
law, which has no edge stress.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tribo_common.units import RPM

from .validity import static_load_rating

#: Weibull exponent of the life-load relation of roller bearings.
LIFE_EXPONENT = 10.0 / 3.0
#: Material factor b_m of cylindrical roller bearings (ISO 281:2007 Table 1).
MATERIAL_FACTOR = 1.1
#: Reduction factor lambda nu of line contacts (ISO 281 Table 7 / ISO/TS 16281).
LINE_CONTACT_REDUCTION = 0.83
#: The constant 0.483 B_1 of ISO/TR 1281-1 for f_c in N with lengths in mm.
_FC_CONSTANT = 551.13373
#: Validity of the a_ISO formula in kappa, and the largest a_ISO (ISO 281:2007 9.3.3).
KAPPA_MIN, KAPPA_MAX, A_ISO_MAX = 0.1, 4.0, 50.0
#: Lamina exponents of the rotating and the stationary raceway (ISO/TS 16281 5.3.4).
ROTATING_EXPONENT, STATIONARY_EXPONENT = 4.0, 4.5
#: Weibull slope of the lamina lives' combination (ISO/TS 16281 5.4): e = 9/8.
LAMINA_WEIBULL = 9.0 / 8.0
MILLION = 1.0e6


def dynamic_load_rating(roller_diameter: float, pitch_diameter: float, roller_count: int,
                        effective_length: float, rows: int = 1) -> float:
    """ISO 281 basic dynamic radial load rating C_r of a cylindrical roller bearing, N.

    Parameters
    ----------
    roller_diameter, pitch_diameter, effective_length : float
        D_we, d_m, L_we, m.
    roller_count, rows : int
        Z and i.

    Examples
    --------
    >>> round(dynamic_load_rating(0.0088, 0.060, 17, 0.0138))
    64537
    """
    g = roller_diameter / pitch_diameter
    fc = (LINE_CONTACT_REDUCTION * 0.377 * _FC_CONSTANT
          * g ** (2.0 / 9.0) * (1.0 - g) ** (29.0 / 27.0) / (1.0 + g) ** 0.25
          * (1.0 + (1.04 * ((1.0 - g) / (1.0 + g)) ** (143.0 / 108.0)) ** 4.5) ** (-2.0 / 9.0))
    return (MATERIAL_FACTOR * fc * (rows * effective_length * 1e3) ** (7.0 / 9.0)
            * roller_count ** 0.75 * (roller_diameter * 1e3) ** (29.0 / 27.0))


def fatigue_load_limit(static_rating: float, pitch_diameter: float) -> float:
    """C_u of a roller bearing from its static load rating C_0 (N), ISO 281:2007 Annex B:
    C_0 / 8.2, times (100 mm / d_m)^0.3 for d_m > 100 mm. N.

    >>> round(fatigue_load_limit(77514.0, 0.060))
    9453
    """
    cu = static_rating / 8.2
    dm_mm = pitch_diameter * 1e3
    return cu if dm_mm <= 100.0 else cu * (100.0 / dm_mm) ** 0.3


def reliability_factor(reliability: float) -> float:
    """Life modification factor a_1 for a reliability S (%, 90 <= S <= 99.95).

    a_1 = 0.95 (ln(100/S) / ln(100/90))^(2/3) + 0.05, the curve of ISO 281:2007 Table 12.

    >>> reliability_factor(90.0), round(reliability_factor(99.0), 2)
    (1.0, 0.25)
    """
    if not 90.0 <= reliability <= 99.95:
        raise ValueError(f"bearing.life.reliability = {reliability!r}: expected 90 to "
                         f"99.95 % (ISO 281:2007 Table 12)")
    return 0.95 * (math.log(100.0 / reliability) / math.log(100.0 / 90.0)) ** (2.0 / 3.0) + 0.05


def rated_viscosity(speed: float, pitch_diameter: float) -> float:
    """Reference kinematic viscosity nu_1 of ISO 281:2007 (9.3.3), m^2/s.

    nu_1 = 45000 n^-0.83 d_m^-0.5 (n < 1000 rpm) or 4500 n^-0.5 d_m^-0.5 mm^2/s
    (n in rpm, d_m in mm).

    Parameters
    ----------
    speed : float
        Inner-ring speed, rad/s (> 0).
    pitch_diameter : float
        d_m, m.

    >>> round(rated_viscosity(1000.0 * RPM, 0.060) * 1e6, 3)
    18.371
    """
    n = speed / RPM
    if not n > 0.0:
        raise ValueError(f"speed = {speed!r} rad/s: expected a speed > 0 for the reference "
                         f"viscosity nu_1 of ISO 281")
    dm = pitch_diameter * 1e3
    nu1 = 45000.0 * n ** -0.83 * dm ** -0.5 if n < 1000.0 else 4500.0 * n ** -0.5 * dm ** -0.5
    return nu1 * 1e-6


def life_modification_factor(kappa: float, load_ratio: float,
                             notes: list[str] | None = None, label: str = "a_ISO") -> float:
    """a_ISO of a radial roller bearing (ISO 281:2007 9.3.3, module notes).

    Parameters
    ----------
    kappa : float
        Viscosity ratio nu / nu_1; above 4 it is taken as 4 (noted as clamped).
    load_ratio : float
        e_C C_u / P (>= 0; inf for P = 0).
    notes : list of str, optional
        Receives a sentence for every value ISO clamps.
    label : str
        The factor's name in those sentences.

    Raises
    ------
    ValueError
        kappa < 0.1 (or not finite): outside the formula.

    Examples
    --------
    >>> round(life_modification_factor(1.0, 0.1), 4)
    0.3986
    """
    notes = notes if notes is not None else []
    if not (math.isfinite(kappa) and kappa >= KAPPA_MIN):
        raise ValueError(f"viscosity ratio kappa = nu/nu_1 = {kappa!r}: expected at least "
                         f"{KAPPA_MIN} (below it ISO 281's a_ISO formula does not apply; "
                         f"raise lubricant.dynamic_viscosity or lower lubricant.density)")
    if kappa > KAPPA_MAX:
        notes.append(f"kappa = {kappa:.4g} clamped to {KAPPA_MAX:g} (ISO 281:2007 9.3.3: "
                     f"the a_ISO formula uses kappa = 4 above 4)")
        kappa = KAPPA_MAX
    if kappa < 0.4:
        c = 1.5859 - 1.3993 * kappa ** -0.054381
    elif kappa < 1.0:
        c = 1.5859 - 1.2348 * kappa ** -0.19087
    else:
        c = 1.5859 - 1.2348 * kappa ** -0.071739
    inner = 1.0 - c * load_ratio ** 0.4 if math.isfinite(load_ratio) else -math.inf
    a = 0.1 * inner ** -9.185 if inner > 0.0 else math.inf
    if not a <= A_ISO_MAX:
        value = f"= {a:.4g}" if math.isfinite(a) else "(unbounded: the formula's bracket <= 0)"
        at = (f"e_C C_u/P = {load_ratio:.4g}" if math.isfinite(load_ratio)
              else "P = 0 (e_C C_u/P unbounded)")
        notes.append(f"{label} {value} at {at} clamped to {A_ISO_MAX:g} (ISO 281:2007 "
                     f"9.3.3 limits a_ISO to 50)")
        a = A_ISO_MAX
    return a


def basic_rating_life(rating: float, load: float) -> float:
    """L_10 = (C_r / P)^(10/3) 10^6, revolutions; inf at zero load (no fatigue)."""
    if not rating > 0.0:
        raise ValueError(f"bearing.life.dynamic_load_rating = {rating!r}: expected a "
                         f"positive load rating, N")
    if not load >= 0.0:
        raise ValueError(f"equivalent load P = {load!r} N: expected >= 0")
    if load == 0.0:
        return math.inf
    return (rating / load) ** LIFE_EXPONENT * MILLION


def lamina_load_ratings(rating: float, roller_count: int, roller_diameter: float,
                        pitch_diameter: float, laminae: int,
                        rows: int = 1) -> tuple[float, float]:
    """Dynamic load ratings (q_ci, q_ce) of one lamina of the inner and the outer
    raceway contact, N (ISO/TS 16281 5.3.1-5.3.2, module notes).

    >>> [round(q) for q in lamina_load_ratings(64537.0, 17, 0.0088, 0.060, 1)]
    [12608, 18653]
    """
    g = roller_diameter / pitch_diameter
    base = 1.038 * ((1.0 - g) / (1.0 + g)) ** (143.0 / 108.0)
    den = LINE_CONTACT_REDUCTION * roller_count * rows ** (7.0 / 9.0)
    q_ci = rating / (0.378 * den) * (1.0 + base ** 4.5) ** (2.0 / 9.0)
    q_ce = rating / (0.364 * den) * (1.0 + base ** -4.5) ** (2.0 / 9.0)
    s = laminae ** (-7.0 / 9.0)
    return q_ci * s, q_ce * s


def lamina_equivalent_loads(lamina_loads: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Equivalent lamina loads (q_ei, q_ee) of the rotating inner and the stationary
    outer raceway, N, shape (n_s,).

    Parameters
    ----------
    lamina_loads : ndarray (n_states, Z, n_s)
        Load of lamina k of roller j at each recorded state, N (w_s l_s).
    """
    q = np.maximum(np.asarray(lamina_loads, dtype=float), 0.0)
    if q.ndim == 2:
        q = q[None]
    qi = np.mean(q ** ROTATING_EXPONENT, axis=(0, 1)) ** (1.0 / ROTATING_EXPONENT)
    qe = np.mean(q ** STATIONARY_EXPONENT, axis=(0, 1)) ** (1.0 / STATIONARY_EXPONENT)
    return qi, qe


def reference_rating_life(ratings: tuple[float, float], q_ei: np.ndarray,
                          q_ee: np.ndarray) -> tuple[float, float, float]:
    """(L_10r, inner raceway life, outer raceway life), revolutions (inf: unloaded).

    L = [sum_k (q_c / q_e,k)^(-9/2)]^(-8/9) 10^6 per raceway; the bearing's
    L_10r = (L_i^(-9/8) + L_e^(-9/8))^(-8/9).
    """
    q_ci, q_ce = ratings
    di = float(np.sum((np.asarray(q_ei) / q_ci) ** 4.5))
    de = float(np.sum((np.asarray(q_ee) / q_ce) ** 4.5))

    def life(d: float) -> float:
        return d ** (-1.0 / LAMINA_WEIBULL) * MILLION if d > 0.0 else math.inf

    return life(di + de), life(di), life(de)


def roller_damage_shares(ratings: tuple[float, float], lamina_loads: np.ndarray) -> np.ndarray:
    """Each roller position's share of the bearing's fatigue damage rate 1/L_10r^(9/8)
    (sums to 1; zeros when unloaded), shape (Z,).

    Parameters
    ----------
    ratings : (q_ci, q_ce)
        :func:`lamina_load_ratings`, N.
    lamina_loads : ndarray (Z, n_s)
        One state's lamina loads, N.

    The outer (stationary) raceway's damage is a sum over the roller positions,
    sum_k (1/Z) (q_jk / q_ce)^(9/2); the inner (rotating) raceway's,
    sum_k (q_ei,k / q_ci)^(9/2) with q_ei,k^4 = (1/Z) sum_j q_jk^4, is split in
    proportion to each roller's q_jk^4.
    """
    q_ci, q_ce = ratings
    q = np.maximum(np.asarray(lamina_loads, dtype=float), 0.0)
    z = q.shape[0]
    q4 = q ** ROTATING_EXPONENT
    tot4 = q4.sum(axis=0)
    qei = (tot4 / z) ** (1.0 / ROTATING_EXPONENT)
    inner = (qei / q_ci) ** 4.5 * np.divide(q4, tot4, out=np.zeros_like(q4), where=tot4 > 0.0)
    outer = (q / q_ce) ** 4.5 / z
    d = (inner + outer).sum(axis=1)
    total = d.sum()
    return d / total if total > 0.0 else np.zeros(z)


def hours(revolutions: float, speed: float) -> float:
    """A life in revolutions as hours at ``speed`` (rad/s)."""
    return revolutions / (speed / (2.0 * math.pi)) / 3600.0


@dataclass
class RatingLife:
    """The rating lives of one bearing at one operating point (SI; lives in rev).

    Attributes
    ----------
    speed : float
        rad/s.
    load : float
        Equivalent dynamic load P (= the radial load F_r), N.
    dynamic_load_rating, fatigue_load_limit : float
        C_r, C_u, N.
    contamination_factor, reliability_factor : float
        e_C, a_1.
    viscosity, rated_viscosity : float
        nu = eta_0/rho and nu_1, m^2/s.
    kappa : float
        nu / nu_1 as computed (before ISO's clamp to 4).
    a_iso, a_iso_reference : float
        a_ISO with e_C C_u / P and with e_C C_u / P_ref.
    l10, lnm : float
        ISO 281 basic and modified rating life, rev.
    l10r, l10r_inner, l10r_outer, l10mr : float
        ISO/TS 16281 reference rating life (bearing, inner, outer raceway) and the
        modified reference rating life, rev.
    reference_load : float
        P_ref = C_r (L_10r/10^6)^(-3/10), N.
    notes : list of str
        Values ISO clamps, and why a life is infinite.
    """

    speed: float
    load: float
    dynamic_load_rating: float
    fatigue_load_limit: float
    contamination_factor: float
    reliability_factor: float
    viscosity: float
    rated_viscosity: float
    kappa: float
    a_iso: float
    l10: float
    lnm: float
    l10r: float
    l10r_inner: float
    l10r_outer: float
    reference_load: float
    a_iso_reference: float
    l10mr: float
    notes: list[str] = field(default_factory=list)

    def summary(self) -> str:
        """The lives and their inputs as text (10^6 rev and hours)."""
        def life(v: float) -> str:
            if not math.isfinite(v):
                return "infinite (see the notes)"
            return f"{v / MILLION:.4g} x 10^6 rev ({hours(v, self.speed):.4g} h)"

        lines = [
            f"rating life (ISO 281:2007, ISO/TS 16281:2008) at {self.speed / RPM:.6g} rpm, "
            f"P = {self.load:.6g} N:",
            f"  C_r = {self.dynamic_load_rating:.6g} N, C_u = {self.fatigue_load_limit:.6g} N, "
            f"e_C = {self.contamination_factor:g}, a_1 = {self.reliability_factor:.4g}",
            f"  nu = {self.viscosity * 1e6:.4g} mm2/s, nu_1 = {self.rated_viscosity * 1e6:.4g}"
            f" mm2/s, kappa = {self.kappa:.4g}",
            f"  L_10   = {life(self.l10)}",
            f"  L_nm   = {life(self.lnm)} (a_ISO = {self.a_iso:.4g})",
            f"  L_10r  = {life(self.l10r)} (inner raceway {life(self.l10r_inner)}, outer "
            f"{life(self.l10r_outer)})",
            f"  L_10mr = {life(self.l10mr)} (a_ISO = {self.a_iso_reference:.4g} at P_ref = "
            f"{self.reference_load:.6g} N)",
        ]
        lines += [f"  note: {n}" for n in self.notes]
        return "\n".join(lines)


def rate_bearing(params, speed: float, load: float, lamina_loads: np.ndarray) -> RatingLife:
    """Every rating life of a bearing (module notes) from the validated parameters.

    Parameters
    ----------
    params : BearingParameters
        ``bearing.life`` (C_r, C_u, e_C, reliability), the geometry, the lubricant
        (nu = eta_0 / rho).
    speed : float
        Inner-ring speed, rad/s (> 0).
    load : float
        Equivalent dynamic load P of ISO 281 (the radial load), N.
    lamina_loads : ndarray (n_states, Z, n_s) or (Z, n_s)
        Lamina (slice) loads of the rollers, N.

    Raises
    ------
    ValueError
        kappa below 0.1, a negative load or speed (naming the field).
    """
    b = params.bearing
    lp = b.life
    rating = lp.dynamic_load_rating or default_dynamic_load_rating(params)
    cu = lp.fatigue_load_limit or default_fatigue_load_limit(params)
    a1 = reliability_factor(lp.reliability)
    lub = params.lubricant
    nu = lub.dynamic_viscosity / lub.density
    nu1 = rated_viscosity(speed, b.pitch_diameter)
    kappa = nu / nu1
    notes: list[str] = []
    if not load >= 0.0:
        raise ValueError(f"load = {load!r} N: expected an equivalent load >= 0")
    l10 = basic_rating_life(rating, load)
    ratio = lp.contamination_factor * cu / load if load > 0.0 else math.inf
    a_iso = life_modification_factor(kappa, ratio, notes, "a_ISO of L_nm")
    lnm = a1 * a_iso * l10
    q = np.asarray(lamina_loads, dtype=float)
    ratings = lamina_load_ratings(rating, b.roller_count, b.roller_diameter, b.pitch_diameter,
                                  q.shape[-1])
    l10r, li, le = reference_rating_life(ratings, *lamina_equivalent_loads(q))
    p_ref = rating * (l10r / MILLION) ** (-1.0 / LIFE_EXPONENT) if math.isfinite(l10r) else 0.0
    ref_notes: list[str] = []
    a_ref = life_modification_factor(kappa, lp.contamination_factor * cu / p_ref
                                     if p_ref > 0.0 else math.inf, ref_notes, "a_ISO of L_10mr")
    notes += [n for n in ref_notes if n not in notes]
    l10mr = a1 * a_ref * l10r
    if not math.isfinite(l10):
        notes.append("L_10 and L_nm are infinite: the equivalent load P is zero (no "
                     "external load, no fatigue in ISO 281's sense)")
    if not math.isfinite(l10r):
        notes.append("L_10r and L_10mr are infinite: no roller carries load (no rolling "
                     "contact fatigue)")
    return RatingLife(speed=float(speed), load=float(load), dynamic_load_rating=rating,
                      fatigue_load_limit=cu, contamination_factor=lp.contamination_factor,
                      reliability_factor=a1, viscosity=nu, rated_viscosity=nu1, kappa=kappa,
                      a_iso=a_iso, l10=l10, lnm=lnm, l10r=l10r, l10r_inner=li, l10r_outer=le,
                      reference_load=p_ref, a_iso_reference=a_ref, l10mr=l10mr, notes=notes)


def default_dynamic_load_rating(params) -> float:
    """:func:`dynamic_load_rating` of the parameters' geometry (L_we = l_a), N."""
    b = params.bearing
    return dynamic_load_rating(b.roller_diameter, b.pitch_diameter, b.roller_count,
                               b.contact.active_length)


def default_fatigue_load_limit(params) -> float:
    """:func:`fatigue_load_limit` from the ISO 76 static rating of the geometry, N."""
    b = params.bearing
    c0 = static_load_rating(b.roller_diameter, b.pitch_diameter, b.roller_count,
                            b.contact.active_length)
    return fatigue_load_limit(c0, b.pitch_diameter)
