"""The figures a bearing engineer and an NVH engineer read next (PNG, matplotlib Agg):

* ``contact_pressure.png`` -- largest Hertz pressure of the inner and outer raceway and
  the largest sub-surface shear stress over speed (MPa), dry and lubricated;
* ``rating_life.png`` -- ISO/TS 16281 L_10r and L_10mr and ISO 281 L_10 over speed
  (10^6 rev), dry and lubricated; a_ISO of L_10mr below;
* ``order_map_<model>.png`` -- the inner-race y acceleration as a colour map over speed
  (rpm) and order (dB re 1 m/s2) with the excitation orders, the roller-pass orders and
  the Campbell bending modes drawn over it;
* ``order_cut.png`` -- the amplitude of the mesh order (and the ripple order) over
  speed, dry and lubricated (m/s2).

Speeds in rpm on the axes, every figure with units, legend and (maps) colour bar.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config import RPM
from .figures import MODEL_STYLE, finish_axes, plot_line, pyplot, save_figure
from .order_map import (bending_mode_orders, order_cut, order_map, point_spectrum,
                        roller_pass_orders)
from .result import SweepResult

#: Orders shown on the maps (0 .. MAX_ORDER) and their grid step.
MAX_ORDER = 50.0
ORDER_STEP = 0.05
#: Dynamic range of the maps' colour scale, dB below the largest amplitude.
MAP_RANGE_DB = 80.0


def contact_pressure(res: SweepResult, out: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for m in res.models:
        plot_line(ax[0], res, m, "contact_pressure_inner_max", 1e-6, f"{m}, inner raceway")
        plot_line(ax[0], res, m, "contact_pressure_outer_max", 1e-6, f"{m}, outer raceway",
              ls="--", mfc="none")
        plot_line(ax[1], res, m, "subsurface_shear_stress_max", 1e-6,
              f"{m}, principal shear (0.300 p_h at 0.786 b)")
        plot_line(ax[1], res, m, "orthogonal_shear_amplitude_max", 1e-6,
              f"{m}, orthogonal shear amplitude (0.25 p_h at 0.5 b)", ls="--", mfc="none")
    finish_axes(ax[0], "max Hertz pressure p_h [MPa]",
            "Contact pressure, most loaded roller and slice (input bearing)")
    finish_axes(ax[1], "sub-surface shear stress [MPa]", "Sub-surface shear stress, inner raceway")
    return save_figure(fig, out / "contact_pressure.png")


def _finite_log(values: np.ndarray) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    return np.where(np.isfinite(v) & (v > 0.0), v, np.nan)


def rating_life(res: SweepResult, out: Path) -> Path:
    plt = pyplot()
    fig, (ax, aa) = plt.subplots(2, 1, figsize=(9, 8), sharex=True,
                                 gridspec_kw={"height_ratios": (2.2, 1.0)})
    for m in res.models:
        c = MODEL_STYLE.get(m, {}).get("color", "k")
        rpm = res.speeds(m) / RPM
        for name, ls, label in (("modified_reference_rating_life", "-", "L_10mr (ISO/TS 16281)"),
                                ("reference_rating_life", "--", "L_10r (ISO/TS 16281)"),
                                ("basic_rating_life", ":", "L_10 (ISO 281, race force)")):
            ax.plot(rpm, _finite_log(res.values(m, name)) / 1e6, color=c, ls=ls,
                    marker=MODEL_STYLE.get(m, {}).get("marker"), ms=3, lw=1.2, label=f"{m}, {label}")
        aa.plot(rpm, res.values(m, "reference_life_modification_factor"), color=c,
                marker=MODEL_STYLE.get(m, {}).get("marker"), ms=3, lw=1.2,
                label=f"{m}, a_ISO at P_ref (L_10mr)")
    ax.set_yscale("log")
    ax.set_title("Rating life of the input bearing (lives of 10^6 inner-ring revolutions)",
                 fontsize=10)
    ax.set_ylabel("rating life [10^6 rev]")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7, ncol=2)
    aa.axhline(50.0, color="0.5", lw=0.8, ls=":", label="a_ISO limit 50 (ISO 281)")
    finish_axes(aa, "a_ISO [-]")
    return save_figure(fig, out / "rating_life.png")


def order_map_figure(res: SweepResult, out: Path, model: str) -> Path | None:
    """The order map of one model (module notes)."""
    pts = [p for p in res.of(model) if p.traces.get("acceleration_y") is not None]
    if len(pts) < 2:
        return None
    plt = pyplot()
    orders = np.arange(0.0, MAX_ORDER + 0.5 * ORDER_STEP, ORDER_STEP)
    amp = order_map(pts, orders)
    rpm = np.array([p.rpm for p in pts])
    db = 20.0 * np.log10(np.maximum(amp, 1e-12))
    top = float(np.nanmax(db))
    edges = np.concatenate([[max(rpm[0] - 0.5 * (rpm[1] - rpm[0]), 0.0)],
                            0.5 * (rpm[1:] + rpm[:-1]), [rpm[-1] + 0.5 * (rpm[-1] - rpm[-2])]])
    fig, ax = plt.subplots(figsize=(10, 6))
    order_edges = np.append(orders - 0.5 * ORDER_STEP, orders[-1] + 0.5 * ORDER_STEP)
    mesh = ax.pcolormesh(edges, order_edges, db.T, shading="flat", cmap="viridis",
                         vmin=top - MAP_RANGE_DB, vmax=top)
    cb = fig.colorbar(mesh, ax=ax)
    cb.set_label("inner-race y acceleration amplitude [dB re 1 m/s2]")
    teeth = float(res.teeth)
    ax.axhline(teeth, color="w", lw=1.2, label=f"gear mesh {teeth:g}x")
    ax.axhline(2 * teeth, color="w", lw=0.8, ls=(0, (6, 3)), label=f"2x mesh {2 * teeth:g}x")
    ripple = res.metadata.get("ripple_order")
    if ripple:
        ax.axhline(float(ripple), color="orange", lw=1.2, ls="--",
                   label=f"torque ripple {float(ripple):g}x")
    geo = res.metadata.get("bearing_geometry") or {}
    if geo:
        for (name, o), ls in zip(roller_pass_orders(geo["roller_count"],
                                                    geo["roller_diameter"],
                                                    geo["pitch_diameter"]).items(),
                                 (":", "-.", (0, (1, 3)))):
            ax.axhline(o, color="r", lw=1.0, ls=ls, label=f"roller {name} {o:.3f}x")
    fine = np.linspace(rpm[0], rpm[-1], 400)
    for i, curve in enumerate(bending_mode_orders(res.campbell_modes.get(model, {}), fine)):
        ax.plot(fine, curve, color="w", lw=0.8, ls=":", alpha=0.9,
                label="Campbell bending modes f_n / (n/60)" if i == 0 else None)
    ax.set_ylim(0.0, MAX_ORDER)
    ax.set_xlim(edges[0], edges[-1])
    ax.set_xlabel("shaft speed [rpm]")
    ax.set_ylabel("order [per shaft revolution]")
    res_o = [point_spectrum(p, 1.0)[2] for p in pts]
    ax.set_title(f"Order map, inner-race y acceleration, {model} (input bearing; order "
                 f"resolution {min(res_o):.3f} to {max(res_o):.3f})", fontsize=10)
    ax.legend(fontsize=7, loc="upper right", framealpha=0.6)
    return save_figure(fig, out / f"order_map_{model}.png")


def order_cut_figure(res: SweepResult, out: Path) -> Path | None:
    if not any(p.traces.get("acceleration_y") is not None for p in res.points):
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.8))
    teeth = float(res.teeth)
    ripple = res.metadata.get("ripple_order")
    for m in res.models:
        pts = res.of(m)
        st = dict(MODEL_STYLE.get(m, {}), ms=3, lw=1.2)
        rpm = [p.rpm for p in pts]
        ax.plot(rpm, order_cut(pts, teeth), label=f"{m}, {teeth:g}x (gear mesh)", **st)
        if ripple:
            st.update(ls="--", mfc="none")
            ax.plot(rpm, order_cut(pts, float(ripple)),
                    label=f"{m}, {float(ripple):g}x (torque ripple)", **st)
    ax.set_yscale("log")
    finish_axes(ax, "acceleration amplitude [m/s2]",
            f"Order cut of the inner-race y acceleration at {teeth:g}x (input bearing)")
    return save_figure(fig, out / "order_cut.png")


def write_engineering_figures(res: SweepResult, out: str | Path) -> list[Path]:
    """Every figure of the module notes into ``out``; returns the files written."""
    out = Path(out)
    files = [contact_pressure(res, out), rating_life(res, out)]
    files += [order_map_figure(res, out, m) for m in res.models]
    files.append(order_cut_figure(res, out))
    return [f for f in files if f is not None]


def order_resolutions(res: SweepResult) -> list[tuple[str, float, float, float]]:
    """(model, rpm, window s, order resolution) of every point with a trace."""
    rows = []
    for p in res.points:
        a = p.traces.get("acceleration_y")
        if a is None or len(a) < 4:
            continue
        rows.append((p.model, p.rpm, p.window_end - p.window_start,
                     point_spectrum(p, 1.0)[2]))
    return rows
