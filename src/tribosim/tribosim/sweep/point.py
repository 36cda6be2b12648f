"""One point of the sweep: a bearing model at one speed, run until steady state.

Embedded transport (:func:`run_point_embedded`): the in-process co-simulation's
driver (:class:`shaft_dynamics_node.cosim_driver.CoSimDriver`) is initialised as
``CoSimulation`` does (static equilibrium under the mean excitation, step-0
bearing evaluation), then advanced chunk by chunk with the fused numba loop
(:class:`tribosim.composition.fused_loop.FusedLoop`, the object ``composition.local_models.run_fused``
advances, here with the lockstep kernel) into history buffers of one chunk, reused for
every chunk; after each chunk the steady-state criterion (:mod:`.steady_state`) decides whether to stop. So a
point costs only the steps it needs, and the buffers hold exactly the analysis
window when it stops. (``CoSimDriver.run_fused`` always starts from the initial
state and runs a fixed duration; its continuation, ``run(..., initialize=False)``,
is the per-step Python path, slower than the fused loop
(benchmarks/RESULTS.md): hence the chunk loop here. The
steps are the same as ``CoSimulation.run``'s: tested bit for bit.)

ROS transport (:func:`run_point_ros`): one ``tribosim.launcher.run.run_ros`` per point
for the whole time cap (the ROS master runs a fixed number of steps), its history
read back and cut into the same chunks, and the same criterion applied after the
fact; the window is the last chunk.

Per-point run settings: ``integrator.output_decimation`` = 1 (envelopes need every
step: at 21,000 rpm a mesh period is 34 steps of 5 us), the tracked roller in the
analysed bearing, and the per-roller output decimation ``min(simulation.
roller_decimation, floor(T_mesh / (mesh_samples h)))`` (at least ``mesh_samples``
roller samples per mesh period).
"""
from __future__ import annotations

import math
import os
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from tribo_common.validation import format_validation_error

from tribo_common.bearing_exchange import RollerTable
from tribo_common.excitation.excitation_model import Excitation

from ..config import RPM, Config, as_config
from .envelope import mesh_period, window_steps
from .grid import rpm_label
from .signals import (CRITERION_SIGNALS, monitored_envelopes, not_converged_steps,
                      window_envelopes)
from .steady_state import SteadyStateCriterion, SteadyStateMonitor

# Function-level imports: the models (the shaft, the bearing and the fused loop: numba
# kernels) and the ROS launcher are imported by the functions that run a point, so that
# the sweep's parent process (the point and settings types, the report) loads neither.

MODELS = ("dry", "lubricated")


class PointSettings(BaseModel):
    """How every point of a sweep is run and analysed.

    Attributes
    ----------
    criterion : SteadyStateCriterion
    bearing : int
        Analysed bearing (0: the input, motor-side bearing); its roller 0 is tracked.
    mesh_samples : int
        Tracked-roller samples per mesh period at least (sets the roller decimation).
    time_step : float or None
        Integration time step, s (default ``simulation.time_step``).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    criterion: SteadyStateCriterion = SteadyStateCriterion()
    bearing: int = Field(0, ge=0)
    mesh_samples: int = Field(8, ge=1, le=1000)
    time_step: float | None = Field(None, gt=0.0, lt=1.0e-3, allow_inf_nan=False)

    @classmethod
    def create(cls, **fields: Any) -> "PointSettings":
        """Validated construction; ``ValueError`` naming ``sweep.<field>``."""
        try:
            return cls.model_validate({k: v for k, v in fields.items() if v is not None})
        except ValidationError as exc:
            raise ValueError(format_validation_error(exc, "sweep")) from None


@dataclass(frozen=True)
class SweepPoint:
    """A bearing model at a speed.

    Attributes
    ----------
    model : {"dry", "lubricated"}
    speed : float
        rad/s.
    """

    model: str
    speed: float

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ValueError(f"model = {self.model!r}: expected one of {list(MODELS)}")
        if not (math.isfinite(self.speed) and self.speed > 0.0):
            raise ValueError(f"speed = {self.speed!r}: expected a speed > 0 rad/s")

    @property
    def rpm(self) -> float:
        return self.speed / RPM

    @property
    def key(self) -> str:
        """``lubricated_12250rpm``."""
        return f"{self.model}_{rpm_label(self.speed)}rpm"


@dataclass
class PointResult:
    """Envelopes and run record of one point (SI).

    Attributes
    ----------
    model : str
    speed : float
        rad/s.
    envelopes : dict of str -> float
        :data:`.signals.ENVELOPE_FIELDS` over the analysis window.
    steady : bool
        The steady-state criterion was met (else the time cap was hit).
    simulated_time : float
        s.
    steps : int
        Time steps run.
    chunks : int
        Analysis windows run.
    chunk_steps : int
        Steps of one window.
    window_start, window_end : float
        The analysis window, s.
    last_change : float
        Largest relative envelope change at the last comparison, 1.
    worst_signal : str
        The signal that had it.
    spread : float
        Largest relative change of any watched envelope, acceleration extremes
        included, between the last two windows, 1 (the scatter of the envelope).
    changes : list of float
        Largest relative change at every comparison, 1.
    roller_decimation : int
    wall_time : float
        s (excluded from comparisons between runs).
    film_not_converged_steps : int
        Steps whose film iterations hit the cap (any bearing).
    newton_failures : int
    transport : str
    traces : dict of str -> ndarray
        The tracked roller over the window: ``time`` (s), ``angle`` (rad),
        ``contact_force`` (N), ``film_thickness`` (m), ``contact_stiffness`` (N/m),
        ``film_stiffness`` (K_EHL, N/m; 0 in the dry model), ``contact_pressure_inner``
        and ``_outer`` (p_h, Pa); the analysed bearing's inner race at every step of the
        window: ``step_time`` (s) and ``acceleration_y`` (m/s2; the order maps).
    """

    model: str
    speed: float
    envelopes: dict[str, float]
    steady: bool
    simulated_time: float
    steps: int
    chunks: int
    chunk_steps: int
    window_start: float
    window_end: float
    last_change: float
    worst_signal: str
    spread: float
    changes: list[float]
    roller_decimation: int
    wall_time: float
    film_not_converged_steps: int
    newton_failures: int
    transport: str = "embedded"
    traces: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def point(self) -> SweepPoint:
        return SweepPoint(self.model, self.speed)

    @property
    def rpm(self) -> float:
        return self.speed / RPM

    #: record fields written next to the envelopes (CSV/JSON), with units
    RECORD_FIELDS = (("steady", "-"), ("simulated_time", "s"), ("steps", "-"),
                     ("chunks", "-"), ("chunk_steps", "-"), ("window_start", "s"),
                     ("window_end", "s"), ("last_change", "1"), ("worst_signal", "-"),
                     ("spread", "1"),
                     ("roller_decimation", "-"), ("film_not_converged_steps", "-"),
                     ("newton_failures", "-"), ("wall_time", "s"), ("transport", "-"))

    def record(self) -> dict[str, Any]:
        """The run record (no envelopes, no traces)."""
        return {name: getattr(self, name) for name, _ in self.RECORD_FIELDS}


# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PointSetup:
    """One point's configuration, validated once: what the driver of the point is given.

    Attributes
    ----------
    config : Config
        The point's configuration (``simulation``/``integrator`` set as in the module
        notes), validated.
    chunk : int
        Steps per steady-state window.
    roller_decimation : int
        Per-roller output every N steps.
    time_step : float
        s.
    """

    config: Config
    chunk: int
    roller_decimation: int
    time_step: float

    @property
    def raw(self) -> dict[str, Any]:
        """The point's configuration sections."""
        return self.config.raw


def point_setup(config: Config | dict[str, Any], point: SweepPoint,
                settings: PointSettings) -> PointSetup:
    """The configuration of one point, validated once (module notes).

    Sets ``simulation`` model/speed/time step/roller decimation/one window of duration/
    K = 1 and ``integrator`` output decimation 1 and tracked bearing.
    """
    cfg = as_config(config).with_overrides(speed=float(point.speed), model=point.model,
                                           time_step=settings.time_step)
    h = cfg.simulation.time_step
    geo = cfg.bearing.bearing
    d = max(1, min(cfg.simulation.roller_decimation,
                   int(math.floor(mesh_period(point.speed, cfg.shaft.pinion.teeth)
                                  / (settings.mesh_samples * h)))))
    chunk = window_steps(point.speed, h, geo.roller_diameter, geo.pitch_diameter,
                         settings.criterion.min_window, d)
    # the sweep is the lockstep in both transports (its embedded loop is K = 1)
    cfg = cfg.with_overrides({"integrator": {"output_decimation": 1,
                                             "tracked_bearing": settings.bearing}},
                             roller_decimation=d, duration=chunk * h, exchange_every=1)
    return PointSetup(cfg, chunk, d, h)


def least_point_time(config: Config | dict[str, Any], speed: float,
                     settings: PointSettings) -> float:
    """Simulated time a point at ``speed`` (rad/s) runs at least, s: ``consecutive + 1``
    analysis windows (the criterion compares consecutive windows), each whole cage
    revolutions of at least ``min_window`` (:func:`.envelope.window_steps`). A time cap
    below it is not kept: :meth:`.steady_state.SteadyStateCriterion.max_chunks` runs
    that many windows whatever the cap."""
    setup = point_setup(config, SweepPoint(MODELS[0], float(speed)), settings)
    return (settings.criterion.consecutive + 1) * setup.chunk * setup.time_step


def check_time_cap(config: Config | dict[str, Any], speeds, settings: PointSettings) -> None:
    """Refuse a time cap (``--max-time``) that some point would exceed: the analysis
    windows' minimum (:func:`least_point_time`) wins over the cap, so the cap would not
    be one.

    Raises
    ------
    ValueError
        Naming the cap, the slowest point's speed, its window and the least cap that
        holds.
    """
    crit = settings.criterion
    least, at = max((least_point_time(config, float(w), settings), float(w)) for w in speeds)
    if least > crit.max_time * (1.0 + 1e-9):
        window = least / (crit.consecutive + 1)
        scale = 10.0 ** (math.floor(math.log10(least)) - 3)
        enough = math.ceil(least / scale * (1.0 - 1e-12)) * scale     # 4 digits, rounded up
        raise ValueError(
            f"--max-time = {crit.max_time:g} s: a point runs at least {crit.consecutive + 1} "
            f"analysis windows ({crit.consecutive} comparisons in a row, --consecutive, need "
            f"{crit.consecutive + 1}), each whole cage revolutions of at least --min-window "
            f"{crit.min_window:g} s: "
            f"{window:.4g} s at {at / RPM:.0f} rpm, so {least:.6g} s; that minimum wins over "
            f"the cap: expected --max-time >= {enough:.4g} s (or a smaller --consecutive, or "
            f"higher speeds)")


def point_config(config: Config | dict[str, Any], point: SweepPoint, settings: PointSettings
                 ) -> tuple[dict[str, Any], int, int, float]:
    """(configuration sections, chunk steps, roller decimation, time step) of one point
    (:func:`point_setup`)."""
    p = point_setup(config, point, settings)
    return p.raw, p.chunk, p.roller_decimation, p.time_step


def run_point_embedded(config: Config | dict[str, Any], point: SweepPoint,
                       settings: PointSettings | None = None,
                       base_dir: str | Path | None = None) -> PointResult:
    """Run one point in process until steady state or the time cap (module notes).

    Parameters
    ----------
    config : Config or dict
        Configuration (a dict of sections is validated here).
    point : SweepPoint
    settings : PointSettings
    base_dir : path, optional
        Directory of the configuration file (for a tabulated excitation; default the
        Config's).
    """
    from shaft_dynamics_node.cosim_driver import CoSimDriver
    from tribo_bearing_node.bearing import BearingModel

    from ..composition.fused_loop import FusedLoop

    t0 = _time.perf_counter()
    settings = settings or PointSettings()
    setup = point_setup(config, point, settings)
    cfg, chunk, d, h = setup.config, setup.chunk, setup.roller_decimation, setup.time_step
    base_dir = base_dir if base_dir is not None else cfg.base_dir
    excitation = Excitation.from_parameters(cfg.excitation, base_dir=base_dir)
    drv = CoSimDriver(cfg.simulation, cfg.shaft, cfg.integrator,
                      bearing_model=BearingModel(cfg.bearing, point.model),
                      excitation_model=excitation)
    if drv.n_steps != chunk:
        raise RuntimeError(f"driver has {drv.n_steps} steps for a window of {chunk}")
    crit = settings.criterion
    n_max = crit.max_chunks(chunk * h)
    # excitation at every step index (row = step), filled one window ahead of the loop
    exc = np.zeros((n_max * chunk + 1, 3))
    bm = drv.local_bearing_model()
    drv.initialize(bm, excitation, bm, drv.mean_excitation(excitation))
    loop = FusedLoop(drv, bm, exc, exchange=False)   # the lockstep kernel, K = 1
    monitor = SteadyStateMonitor(crit, CRITERION_SIGNALS)
    not_conv = 0
    while monitor.chunks < n_max:
        first = drv.integrator.step_index
        steps = np.arange(first, first + chunk + 1)
        ser = excitation.evaluate(steps * h, steps)
        exc[first:first + chunk + 1] = np.column_stack([ser.force_y, ser.force_z, ser.torque_x])
        loop.advance(chunk, rewind_history=True)   # history rows 0.. reused per window
        hist = drv.history.trimmed()
        not_conv += not_converged_steps(hist)
        if monitor.update(monitored_envelopes(hist, settings.bearing)):
            break
    hist = drv.history.trimmed()
    return _result(point, hist, bm, monitor, chunk, d, h, not_conv,
                   drv.integrator.newton_failures, _time.perf_counter() - t0, "embedded",
                   settings.bearing)


def analyse_history(hist, point: SweepPoint, bearing_model, settings: PointSettings,
                    chunk: int, roller_decimation: int, time_step: float,
                    wall_time: float = math.nan, newton_failures: int = 0,
                    transport: str = "ros") -> PointResult:
    """Apply the criterion after the fact to a whole run's history (row 0 = initial state).

    The history is cut into chunks of ``chunk`` steps from step 1; the analysis window
    is the last whole chunk; ``steady`` tells whether the last ``consecutive``
    comparisons passed.
    """
    from shaft_dynamics_node.history import HistoryBuffers

    n_chunks = (hist.step.size - 1) // chunk
    if n_chunks < 1:
        raise ValueError(f"history of {hist.step.size - 1} steps: expected at least one "
                         f"window of {chunk} steps")
    per = chunk // roller_decimation
    monitor = SteadyStateMonitor(settings.criterion, CRITERION_SIGNALS)
    not_conv = 0
    window = None
    for k in range(n_chunks):
        rows = slice(1 + k * chunk, 1 + (k + 1) * chunk)
        rr = slice(k * per, (k + 1) * per)
        window = HistoryBuffers(hist.step[rows], hist.time[rows], hist.seat[rows],
                                hist.force[rows], hist.stiffness[rows], hist.damping[rows],
                                hist.film[rows], hist.pinion[rows], hist.excitation[rows],
                                hist.evaluations[rows], hist.roller_step[rr],
                                hist.roller_kin[rr], hist.roller[rr], chunk, per)
        not_conv += not_converged_steps(window)
        monitor.update(monitored_envelopes(window, settings.bearing))
    return _result(point, window, bearing_model, monitor, chunk, roller_decimation, time_step,
                   not_conv, newton_failures, wall_time, transport, settings.bearing)


def _result(point, hist, bm, monitor, chunk, d, h, not_conv, newton_failures, wall, transport,
            bearing) -> PointResult:
    roughness = bm.params.bearing.composite_roughness
    env = window_envelopes(hist, point.speed, bm, roughness, bearing)
    r = hist.roller
    stress = bm.contact_stress(RollerTable(r.T[:, None, :]))
    traces = {"time": hist.roller_step * h, "angle": r[:, 0].copy(),
              "contact_force": r[:, 1].copy(), "film_thickness": r[:, 2].copy(),
              "contact_stiffness": r[:, 4].copy(), "film_stiffness": r[:, 5].copy(),
              "contact_pressure_inner": stress.row("inner_max_pressure")[0].copy(),
              "contact_pressure_outer": stress.row("outer_max_pressure")[0].copy(),
              "step_time": hist.step * h,
              "acceleration_y": hist.seat[:, bearing, 4].copy()}
    steps = int(hist.step[-1])
    return PointResult(
        model=point.model, speed=float(point.speed), envelopes=env, steady=monitor.steady,
        simulated_time=steps * h, steps=steps, chunks=monitor.chunks, chunk_steps=chunk,
        window_start=float(hist.step[0] - 1) * h, window_end=steps * h,
        last_change=float(monitor.last_change),
        worst_signal=monitor.worst[-1] if monitor.worst else "",
        spread=float(monitor.last_spread),
        changes=[float(c) for c in monitor.changes], roller_decimation=int(d),
        wall_time=float(wall), film_not_converged_steps=int(not_conv),
        newton_failures=int(newton_failures), transport=transport, traces=traces)


# ------------------------------------------------------------------------------------------
def run_point_ros(config: Config | dict[str, Any], point: SweepPoint,
                  settings: PointSettings | None = None,
                  config_path: str | Path | None = None, run_root: str | Path = "out/ros_runs",
                  timeout: float = 5.0) -> PointResult:
    """Run one point over ROS 2 for the whole time cap and analyse it (module notes).

    The nodes' files go to ``run_root/<point>_<pid>_<time>/`` (no bag is recorded);
    the ROS domain is the process's ``ROS_DOMAIN_ID``.
    """
    from tribo_bearing_node.bearing import BearingModel

    from ..launcher import run as ros_run

    t0 = _time.perf_counter()
    settings = settings or PointSettings()
    cfg = as_config(config)
    if config_path:
        cfg = Config(cfg.raw, Path(config_path))
    setup = point_setup(cfg, point, settings)
    chunk, d, h = setup.chunk, setup.roller_decimation, setup.time_step
    n_max = settings.criterion.max_chunks(chunk * h)
    cfg = setup.config.with_overrides(duration=n_max * chunk * h)
    name = f"{point.key}_{os.getpid()}_{_time.strftime('%Y%m%d_%H%M%S')}"
    res = ros_run.run_ros(cfg, run_name=name, record=False, quiet=True, timeout=timeout,
                          out_dir=Path(run_root))
    if res.returncode != 0:
        raise RuntimeError(f"ROS run of {point.key} failed (exit {res.returncode}): "
                           f"{res.message}")
    from shaft_dynamics_node.history_file import load_history

    hist = load_history(res.result_file)
    bm = BearingModel(cfg.bearing, point.model)
    return analyse_history(hist, point, bm, settings, chunk, d, h,
                           wall_time=_time.perf_counter() - t0, transport="ros")
