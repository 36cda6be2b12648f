"""The study's figures of a sweep (PNG, matplotlib Agg; rpm, um, N/um on the axes).

* ``contact_stiffness_max.png`` -- contact stiffness of a roller-race contact, max;
* ``contact_stiffness_min.png`` -- the same, min (0 where the roller separates);
* ``contact_force_increase.png`` -- percentage increase of the maximum contact force,
  lubricated vs dry;
* ``inner_race_stiffness.png`` -- inner race (bearing) stiffness envelope, y and z;
* ``inner_race_displacement.png`` -- inner race displacement envelope, y and z;
* ``inner_race_acceleration.png`` -- inner race acceleration envelope, y and z, with
  the detected resonances and the Campbell crossings of the mesh order;
* ``film_thickness.png`` -- film thickness envelope and lambda over speed;
* ``film_vs_force_<rpm>rpm.png`` -- film thickness and contact force of the tracked
  roller over the analysis window (lubricated), at 21,000 rpm and at the resonance.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config import RPM
from .result import SweepResult

#: Line colour and marker of each model in every sweep figure.
MODEL_STYLE = {"dry": dict(color="C0", marker="o"), "lubricated": dict(color="C3", marker="s")}


def pyplot():
    """matplotlib's pyplot with the file-only Agg backend (the sweep figures' one import)."""
    import matplotlib  # here: only what plots pays for matplotlib's import (start-up time)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig, path: Path) -> Path:
    """Write ``fig`` to ``path`` (PNG, 110 dpi, folders made) and close it."""
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    pyplot().close(fig)
    return path


def plot_line(ax, res: SweepResult, model: str, name: str, scale: float,
              label: str | None = None, **kw):
    """Envelope value ``name`` of ``model`` times ``scale`` against the speed, rpm."""
    st = dict(MODEL_STYLE.get(model, {}), ms=3, lw=1.2)
    st.update(kw)
    ax.plot(res.speeds(model) / RPM, scale * res.values(model, name),
            label=label if label is not None else model, **st)


def _band(ax, res: SweepResult, model: str, lo: str, hi: str, scale: float, label: str):
    c = MODEL_STYLE.get(model, {}).get("color", "k")
    rpm = res.speeds(model) / RPM
    a, b = scale * res.values(model, lo), scale * res.values(model, hi)
    ax.fill_between(rpm, a, b, color=c, alpha=0.25, lw=0)
    ax.plot(rpm, a, color=c, lw=1.0, ls="--")
    ax.plot(rpm, b, color=c, lw=1.0, label=label)


def finish_axes(ax, ylabel: str, title: str | None = None):
    """Speed axis label, ``ylabel``, optional title, grid and legend."""
    ax.set_xlabel("shaft speed [rpm]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)


def contact_stiffness(res: SweepResult, out: Path, which: str) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for m in res.models:
        plot_line(ax, res, m, f"contact_stiffness_{which}", 1e-6)
    finish_axes(ax, f"contact stiffness K_c, {which} [N/um]",
            f"Roller-race contact stiffness ({which} over the window), tracked roller, "
            f"input bearing")
    return save_figure(fig, out / f"contact_stiffness_{which}.png")


def contact_force_increase(res: SweepResult, out: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    diff = res.differences()
    if diff:
        rpm = np.array([d["speed"] for d in diff]) / RPM
        ax.plot(rpm, [d["contact_force_max"] for d in diff], "k-o", ms=3,
                label="max contact force")
        ax.plot(rpm, [d["race_force_y_max"] for d in diff], "C2--^", ms=3,
                label="race force F_y, max")
    ax.axhline(0.0, color="0.6", lw=0.6)
    finish_axes(ax, "lubricated vs dry [%]",
            "Increase of the contact force with lubrication, 100 (lub - dry) / dry")
    return save_figure(fig, out / "contact_force_increase.png")


def inner_race_stiffness(res: SweepResult, out: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for m in res.models:
        _band(ax[0], res, m, "bearing_stiffness_yy_min", "bearing_stiffness_yy_max", 1e-6,
              f"{m} (max solid, min dashed)")
        _band(ax[1], res, m, "bearing_stiffness_zz_min", "bearing_stiffness_zz_max", 1e-6, m)
    finish_axes(ax[0], "K_yy [N/um]", "Inner race stiffness envelope, y")
    finish_axes(ax[1], "K_zz [N/um]", "Inner race stiffness envelope, z")
    return save_figure(fig, out / "inner_race_stiffness.png")


def inner_race_displacement(res: SweepResult, out: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for m in res.models:
        _band(ax[0], res, m, "displacement_y_min", "displacement_y_max", 1e6,
              f"{m} (max solid, min dashed)")
        _band(ax[1], res, m, "displacement_z_min", "displacement_z_max", 1e6, m)
    finish_axes(ax[0], "y [um]", "Inner race displacement envelope, y")
    finish_axes(ax[1], "z [um]", "Inner race displacement envelope, z")
    return save_figure(fig, out / "inner_race_displacement.png")


def inner_race_acceleration(res: SweepResult, out: Path) -> Path:
    plt = pyplot()
    fig = plt.figure(figsize=(12, 8.5))
    gs = fig.add_gridspec(2, 2, height_ratios=(1.0, 0.9))
    ay, az, ap = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, :])
    for m in res.models:
        _band(ay, res, m, "acceleration_y_min", "acceleration_y_max", 1.0,
              f"{m} (max solid, min dashed)")
        _band(az, res, m, "acceleration_z_min", "acceleration_z_max", 1.0, m)
        plot_line(ap, res, m, "acceleration_y_p2p", 1.0, f"{m}, y")
    reson = res.resonances()
    for m, r in reson.items():
        c = MODEL_STYLE.get(m, {}).get("color", "k")
        ap.axvline(r.rpm, color=c, lw=1.0, ls=":",
                   label=f"{m} resonance {r.rpm:.0f} rpm ({res.teeth}x mesh "
                         f"{r.mesh_frequency:.0f} Hz)")
    lo, hi = (min(p.rpm for p in res.points), max(p.rpm for p in res.points))
    markers = {float(res.teeth): "^"}
    for m, cs in res.campbell.items():
        c = MODEL_STYLE.get(m, {}).get("color", "k")
        seen: set[float] = set()
        for cr in cs:
            if cr.kind != "bending" or not lo <= cr.rpm <= hi:
                continue
            mk = markers.get(cr.order, "v")
            ap.plot([cr.rpm], [0.0], mk, color=c, ms=7, mfc="none", clip_on=False,
                    transform=ap.get_xaxis_transform(),
                    label=None if cr.order in seen else
                    f"{m}: Campbell {cr.order:g}x crossing (bending mode)")
            seen.add(cr.order)
    ap.set_yscale("log")
    vmax = max((float(np.nanmax(res.values(m, "acceleration_y_p2p"))) for m in res.models),
               default=1.0)
    if np.isfinite(vmax) and vmax > 0:
        ap.set_ylim(top=30.0 * vmax)      # room for the legend above the curves
    finish_axes(ay, "y acceleration [m/s2]", "Inner race acceleration envelope, y")
    finish_axes(az, "z acceleration [m/s2]", "Inner race acceleration envelope, z")
    finish_axes(ap, "y acceleration, max - min [m/s2]",
            "Acceleration envelope (peak-to-peak), detected resonances and predicted "
            "order-line crossings")
    ap.legend(fontsize=7, ncol=2, loc="upper left")
    return save_figure(fig, out / "inner_race_acceleration.png")


def film_thickness(res: SweepResult, out: Path, study: dict | None = None) -> Path | None:
    if "lubricated" not in res.models:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    _band(ax[0], res, "lubricated", "film_thickness_min", "film_thickness_max", 1e6,
          "lubricated (max solid, min dashed)")
    plot_line(ax[1], res, "lubricated", "lambda_min", 1.0, "lambda of the thinnest film")
    if study:
        ax[0].plot([21000.0], [study["film_21000_um"]], "k*", ms=10,
                   label=f"study: {study['film_21000_um']} um at 21,000 rpm")
        ax[1].plot([1000.0], [study["lambda_1000"]], "k*", ms=10,
                   label=f"study: lambda {study['lambda_1000']} at 1000 rpm")
    finish_axes(ax[0], "film thickness h_c [um]", "EHL film thickness envelope (input bearing)")
    finish_axes(ax[1], "lambda = h_c / roughness [-]", "Lambda ratio, thinnest film")
    return save_figure(fig, out / "film_thickness.png")


def _first_revolutions(tr: dict, revs: float) -> np.ndarray:
    """Mask of the trace samples in the first ``revs`` cage revolutions of the window."""
    ang = np.unwrap(np.asarray(tr["angle"], dtype=float))
    return np.abs(ang - ang[0]) <= 2.0 * np.pi * revs


def film_vs_force(res: SweepResult, out: Path, speed: float, title: str,
                  revs: float = 2.0) -> Path | None:
    """Film thickness and contact force of the tracked roller over ``revs`` cage
    revolutions at the start of the analysis window."""
    if "lubricated" not in res.models:
        return None
    p = res.point("lubricated", speed)
    tr = p.traces
    if not tr or tr["time"].size == 0:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    sel = _first_revolutions(tr, revs)
    t = 1e3 * (tr["time"][sel] - tr["time"][0])
    ax.plot(t, tr["contact_force"][sel], "k-", lw=0.9, label="contact force Q")
    ax.set_ylabel("contact force Q [N]")
    a2 = ax.twinx()
    a2.plot(t, 1e6 * tr["film_thickness"][sel], "C3-", lw=0.9, label="film thickness h_c")
    a2.set_ylabel("film thickness h_c [um]", color="C3")
    if res.of("dry"):
        pd = res.point("dry", speed)
        if pd.traces and pd.traces["time"].size:
            sd = _first_revolutions(pd.traces, revs)
            td = 1e3 * (pd.traces["time"][sd] - pd.traces["time"][0])
            ax.plot(td, pd.traces["contact_force"][sd], color="C0", lw=0.6, alpha=0.7,
                    label="contact force Q, dry")
    ax.set_xlabel("time in the analysis window [ms]")
    ax.set_title(f"{title}: tracked roller, lubricated, {p.rpm:.0f} rpm "
                 f"({revs:g} cage revolutions)", fontsize=10)
    ax.grid(True, lw=0.3)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = a2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper right")
    return save_figure(fig, out / f"film_vs_force_{p.rpm:.0f}rpm.png")


def write_figures(res: SweepResult, out: str | Path, study: dict | None = None) -> list[Path]:
    """Every figure of the module notes into ``out``; returns the files written."""
    out = Path(out)
    files = [contact_stiffness(res, out, "max"), contact_stiffness(res, out, "min"),
             contact_force_increase(res, out), inner_race_stiffness(res, out),
             inner_race_displacement(res, out), inner_race_acceleration(res, out),
             film_thickness(res, out, study)]
    if "lubricated" in res.models:
        w = res.speeds("lubricated")
        files.append(film_vs_force(res, out, float(w.max()), "Highest speed"))
        r = res.resonances().get("lubricated")
        if r is not None:
            files.append(film_vs_force(res, out, r.grid_speed, "At the resonance"))
    return [f for f in dict.fromkeys(files) if f is not None]
