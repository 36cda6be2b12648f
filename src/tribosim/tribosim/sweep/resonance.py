"""Resonances of the sweep: detected from the acceleration envelope, predicted by Campbell.

Detection: the resonance of a model is the speed of the largest inner-race
acceleration envelope (peak-to-peak, max - min, over the analysis window; y by
default) over the swept speeds, refined by the vertex of the parabola through the
peak and its two neighbours when both lie within ``max_spacing`` (default 250 rpm,
the study's refined band): a resonance peak of the preset is only a few hundred rpm
wide (half-power width about 2 zeta n, zeta ~ 1 %), so a parabola through points
1000 rpm apart says nothing about it; elsewhere, and at the ends of the grid, the
grid speed is reported with its spacing. Its gear-mesh frequency
is f = z_p n / 60 (n in rpm; z_p = 17): the resonance is the mesh order exciting a
mode. The shift is lubricated minus dry.

Prediction: ``tribosim.composition.campbell.campbell_diagram`` (bearings linearised
at the static operating point of each speed) gives the speeds where an excitation
order line crosses a natural frequency: the gear mesh (z_p per revolution) and the
torque ripple (harmonic order x pole pairs per revolution, 24 in the preset; the
ripple modulates the mesh force, so it excites the lateral modes too). Every local
maximum of the envelope over speed is listed with the nearest predicted crossing.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, Sequence

import numpy as np

from shaft_dynamics_node.campbell import Crossing
from tribo_common.excitation.excitation_model import Excitation

from ..config import RPM, as_config


def parabolic_peak(x: Sequence[float], y: Sequence[float]) -> tuple[float, float]:
    """Vertex (x, y) of the parabola through three points (any spacing).

    Raises
    ------
    ValueError
        When the points are collinear or do not bracket a maximum.

    Examples
    --------
    >>> parabolic_peak([1.0, 2.0, 4.0], [-(1 - 2.5) ** 2 + 3, -(2 - 2.5) ** 2 + 3,
    ...                                  -(4 - 2.5) ** 2 + 3])
    (2.5, 3.0)
    """
    x0, x1, x2 = (float(v) for v in x)
    y0, y1, y2 = (float(v) for v in y)
    if not (x0 < x1 < x2):
        raise ValueError(f"x = {list(x)!r}: expected three increasing abscissae")
    # divided differences: y = y0 + d1 (x - x0) + d2 (x - x0)(x - x1)
    d01 = (y1 - y0) / (x1 - x0)
    d12 = (y2 - y1) / (x2 - x1)
    d2 = (d12 - d01) / (x2 - x0)
    if not d2 < 0.0:
        raise ValueError(f"y = {list(y)!r}: the parabola has no maximum")
    xv = 0.5 * (x0 + x1) - d01 / (2.0 * d2)
    yv = y0 + d01 * (xv - x0) + d2 * (xv - x0) * (xv - x1)
    return xv, yv


@dataclass(frozen=True)
class Resonance:
    """A detected resonance of one model.

    Attributes
    ----------
    model : str
    signal : str
        Envelope value whose maximum over speed marks it.
    speed : float
        Refined resonance speed, rad/s.
    grid_speed : float
        Swept speed of the largest value, rad/s.
    amplitude : float
        The largest swept value (unit of the signal).
    mesh_frequency : float
        z_p n / 60 at ``speed``, Hz.
    refined : bool
        Parabolic refinement applied (False at a grid end or without a maximum).
    spacing : float
        Grid spacing around the peak (larger of the two neighbours' distances), rad/s.
    grid_end : str
        ``"lowest"`` or ``"highest"`` when the largest value is at that end of the swept
        speeds (the envelope may rise beyond it: the band's edge, not a located peak);
        ``""`` inside.
    """

    model: str
    signal: str
    speed: float
    grid_speed: float
    amplitude: float
    mesh_frequency: float
    refined: bool
    spacing: float
    grid_end: str = ""

    @property
    def rpm(self) -> float:
        return self.speed / RPM

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["speed_rpm"] = self.rpm
        d["grid_speed_rpm"] = self.grid_speed / RPM
        return d


#: Fewest swept speeds from which a resonance is reported: a maximum needs a speed on
#: each side of it (one or two speeds only say which end is larger).
MIN_SPEEDS = 3


def detect_resonance(speeds: Sequence[float], values: Sequence[float], teeth: int,
                     model: str = "", signal: str = "acceleration_y_p2p",
                     max_spacing: float = 250.0 * RPM * (1.0 + 1e-9)) -> Resonance:
    """The resonance of one model from its envelope over speed (module notes).

    Parameters
    ----------
    speeds : sequence of float
        Increasing swept speeds, rad/s.
    values : sequence of float
        Envelope value at each speed (e.g. acceleration peak-to-peak, m/s2).
    teeth : int
        Pinion teeth z_p (mesh order).
    max_spacing : float
        Largest distance of the neighbours for the parabolic refinement, rad/s.

    Examples
    --------
    >>> w = np.array([11750.0, 12000.0, 12250.0, 12500.0]) * RPM
    >>> r = detect_resonance(w, -(w / RPM - 12100.0) ** 2 + 1e6, 17)
    >>> round(r.rpm, 6), round(r.mesh_frequency, 3)      # 17 * 12100 / 60
    (12100.0, 3428.333)
    >>> w2 = np.array([11000.0, 12000.0, 13000.0]) * RPM       # 1000 rpm apart
    >>> r = detect_resonance(w2, -(w2 / RPM - 11900.0) ** 2, 17)
    >>> round(r.rpm, 6), r.refined
    (12000.0, False)
    """
    w = np.asarray(speeds, dtype=float)
    v = np.asarray(values, dtype=float)
    if w.ndim != 1 or w.shape != v.shape or w.size == 0:
        raise ValueError(f"speeds, values: expected two 1-D arrays of the same length, got "
                         f"{w.shape} and {v.shape}")
    if np.any(np.diff(w) <= 0.0):
        raise ValueError("speeds: expected increasing speeds (rad/s)")
    finite = np.isfinite(v)
    if not np.any(finite):
        raise ValueError(f"values of {signal}: no finite value")
    i = int(np.nanargmax(np.where(finite, v, -np.inf)))
    speed, refined = float(w[i]), False
    spacing = float(max(w[i] - w[i - 1] if i > 0 else 0.0,
                        w[i + 1] - w[i] if i + 1 < w.size else 0.0))
    if 0 < i < w.size - 1 and np.all(finite[i - 1:i + 2]) and spacing <= max_spacing:
        try:
            xv, _ = parabolic_peak(w[i - 1:i + 2], v[i - 1:i + 2])
            speed, refined = float(min(max(xv, w[i - 1]), w[i + 1])), True
        except ValueError:
            pass
    end = "lowest" if i == 0 and w.size > 1 else ("highest" if i == w.size - 1 and w.size > 1
                                                  else "")
    return Resonance(model, signal, speed, float(w[i]), float(v[i]),
                     teeth * speed / (2.0 * math.pi), refined, spacing, end)


def resonance_caveat(r: Resonance) -> str:
    """How far a detected resonance can be trusted, in words ("" when it was refined);
    the report and the sweep's terminal summary say the same.

    >>> r = Resonance("dry", "a", 21000 * RPM, 21000 * RPM, 9.0, 5950.0, False, 1000 * RPM, "highest")
    >>> resonance_caveat(r)  # doctest: +ELLIPSIS
    'at the highest swept speed: the envelope may still rise beyond it, so this is the edge of the band...'
    >>> resonance_caveat(Resonance("dry", "a", 1.0, 1.0, 1.0, 1.0, False, 1000 * RPM))
    'a grid point, known to +- 500 rpm (run with --resolve-resonance to add 250 rpm points around it)'
    """
    if r.refined:
        return ""
    if r.grid_end:
        return (f"at the {r.grid_end} swept speed: the envelope may still rise beyond it, so "
                f"this is the edge of the band, not a located peak (widen --speeds to find "
                f"the peak)")
    return (f"a grid point, known to +- {0.5 * r.spacing / RPM:.0f} rpm (run with "
            f"--resolve-resonance to add 250 rpm points around it)")


def campbell_crossings(raw: dict[str, Any], model: str, speed_range: tuple[float, float],
                       orders: Sequence[float], step: float = 250.0 * RPM, n_modes: int = 10
                       ) -> list[Crossing]:
    """Crossings of the ``orders`` lines with the modes over ``speed_range`` (rad/s).

    Uses ``tribosim.composition.campbell.campbell_diagram`` on a grid of ``step``
    (refined by Brent's method there; :func:`campbell_prediction`).
    """
    return campbell_prediction(raw, model, speed_range, orders, step, n_modes)["crossings"]


def campbell_prediction(raw: dict[str, Any], model: str, speed_range: tuple[float, float],
                        orders: Sequence[float], step: float = 250.0 * RPM, n_modes: int = 10
                        ) -> dict[str, Any]:
    """:func:`campbell_crossings` and the mode lines they come from, in one Campbell
    computation: ``{"crossings": [Crossing], "speed": [rad/s], "frequency": [[Hz per
    mode] per speed], "kind": [[str per mode] per speed]}`` (the order maps draw the
    bending modes' lines)."""
    from ..composition.campbell import campbell_diagram  # the bearing model's kernels (numba)

    lo, hi = speed_range
    grid = np.arange(lo, hi + 0.5 * step, step)
    if grid.size < 2:
        grid = np.array([lo, max(hi, lo + step)])
    res = campbell_diagram(raw, model, grid, n_modes=n_modes,
                           orders=tuple(float(o) for o in orders))
    return {"crossings": sorted(res.crossings, key=lambda c: c.speed),
            "speed": [float(w) for w in res.speeds],
            "frequency": [[float(f) for f in row] for row in res.frequencies],
            "kind": [[str(k) for k in row] for row in res.kinds]}


def excitation_orders(raw: dict[str, Any]) -> tuple[float, ...]:
    """Orders per revolution of the excitation: gear mesh z_p, and the torque ripple
    (harmonic order x pole pairs) when its amplitude is not zero.

    Uses the excitation model of ``tribo_common.excitation`` (its mesh and ripple
    frequencies at 1 rev/s).
    """
    exc = Excitation.from_parameters(as_config(raw).excitation, speed=2.0 * math.pi)
    orders = []
    if exc.mesh_frequency:
        orders.append(float(exc.mesh_frequency))
    ripple = raw.get("motor", {}).get("ripple", {})
    if exc.ripple_frequency and float(ripple.get("amplitude", 1.0)) != 0.0:
        orders.append(float(exc.ripple_frequency))
    return tuple(round(o, 9) for o in orders)


def local_peaks(values: Sequence[float]) -> list[int]:
    """Indices of the local maxima of a sequence (larger than both neighbours; an end
    counts when larger than its one neighbour).

    Examples
    --------
    >>> local_peaks([1.0, 3.0, 2.0, 2.5, 4.0])
    [1, 4]
    """
    v = np.asarray(values, dtype=float)
    out = []
    for i in range(v.size):
        left = i == 0 or v[i] > v[i - 1]
        right = i == v.size - 1 or v[i] > v[i + 1]
        if left and right and np.isfinite(v[i]) and v.size > 1:
            out.append(i)
    return out


def refinement_speeds(speeds: Sequence[float], resonance: Resonance,
                      step: float = 250.0 * RPM) -> np.ndarray:
    """Speeds on a ``step`` grid strictly between the neighbours of an unrefined peak.

    Empty when the resonance was refined or lies at an end of the grid.

    Examples
    --------
    >>> w = np.array([10000.0, 11000.0, 12000.0, 12250.0]) * RPM
    >>> r = Resonance("dry", "a", 11000 * RPM, 11000 * RPM, 1.0, 3116.7, False, 1000 * RPM)
    >>> (refinement_speeds(w, r) / RPM).round(6).tolist()
    [10250.0, 10500.0, 10750.0, 11250.0, 11500.0, 11750.0]
    """
    w = np.asarray(speeds, dtype=float)
    i = int(np.argmin(np.abs(w - resonance.grid_speed)))
    if resonance.refined or i == 0 or i == w.size - 1:
        return np.zeros(0)
    lo, hi = w[i - 1], w[i + 1]
    n0 = math.ceil(lo / step - 1e-9)
    cand = np.arange(n0, math.floor(hi / step + 1e-9) + 1) * step
    cand = cand[(cand > lo * (1 + 1e-9)) & (cand < hi * (1 - 1e-9))]
    return np.array([c for c in cand if np.min(np.abs(w - c)) > 1e-6 * c])


def nearest_crossing(crossings: Sequence[Crossing], speed: float,
                     kind: str = "bending", order: float | None = None
                     ) -> Crossing | None:
    """The crossing of a ``kind`` mode (and ``order``, if given) nearest to ``speed``
    (rad/s), or None."""
    cands = [c for c in crossings if c.kind == kind and (order is None or c.order == order)]
    if not cands:
        return None
    return min(cands, key=lambda c: abs(c.speed - speed))
