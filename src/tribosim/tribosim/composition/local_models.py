"""The local models of a run and the driver composed with them.

A co-simulation driver (``shaft_dynamics_node.cosim_driver.CoSimDriver``) takes the
run's bearing model and configured excitation as objects; this module builds them
from the configuration's sections (``tribo_bearing_node.bearing.BearingModel`` and
``tribo_common.excitation.excitation_model.Excitation`` at the run's speed), composes the
driver, and runs it in the fused numba loop (:mod:`.fused_loop`).
"""
from __future__ import annotations

import time as _time
from pathlib import Path
from typing import Any

import numpy as np

from tribo_common.excitation.excitation_model import Excitation
from tribo_common.excitation.parameters import ExcitationParameters
from shaft_dynamics_node.cosim_driver import CoSimDriver, progress_bar
from shaft_dynamics_node.history import HistoryBuffers
from shaft_dynamics_node.parameters import IntegratorParameters, ShaftParameters
from tribo_common.simulation import SimulationParameters
from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.parameters import BearingParameters

from .fused_loop import FusedLoop


def bearing_model(raw: dict[str, Any], model: str) -> BearingModel:
    """The bearing model of the sections ``bearing``/``solids``/``lubricant``/
    ``film_solver`` of ``raw`` for ``model`` ("dry" or "lubricated")."""
    if model not in ("dry", "lubricated"):
        raise ValueError(f"model = {model!r}: expected 'dry' or 'lubricated'")
    return BearingModel(BearingParameters.from_config(raw), model)


def configured_excitation(raw: dict[str, Any], speed: float,
                          base_dir: str | Path | None = None) -> Excitation:
    """The excitation of the sections ``motor``/``gear`` of ``raw`` at shaft speed
    ``speed`` (rad/s); a relative ``gear.table.file`` is read from ``base_dir``."""
    return Excitation.from_parameters(ExcitationParameters.from_config(raw, speed=speed),
                                      speed=speed, base_dir=base_dir)


def inprocess_driver(raw: dict[str, Any], model: str | None = None, *,
                     speed: float | None = None, time_step: float | None = None,
                     duration: float | None = None,
                     integrator: IntegratorParameters | None = None,
                     base_dir: str | Path | None = None) -> CoSimDriver:
    """A driver of the sections of ``raw`` composed with its local bearing model and
    configured excitation: the in-process form of what the ROS shaft node builds
    (``shaft_dynamics_node.cosim_driver.build_driver``). The overrides ``model``,
    ``speed`` (rad/s), ``time_step`` (s) and ``duration`` (s) apply when not None."""
    run = SimulationParameters.from_config(raw, model=model, speed=speed, time_step=time_step,
                                           duration=duration)
    return CoSimDriver(run, ShaftParameters.from_config(raw),
                       integrator or IntegratorParameters.from_config(raw),
                       bearing_model=bearing_model(raw, run.model),
                       excitation_model=configured_excitation(raw, run.speed, base_dir))


def run_fused(driver: CoSimDriver, bearing=None, excitation=None, progress: bool = False,
              chunk: int = 4000, mean_exc: np.ndarray | None = None) -> HistoryBuffers:
    """Run all steps of ``driver`` in the fused numba loop (bit-identical to
    ``driver.run`` with the same ``BearingModel`` and excitation model as providers).

    Parameters
    ----------
    driver : CoSimDriver
    bearing : tribo_bearing_node.bearing.BearingModel, optional
        Default: the driver's local bearing model.
    excitation : excitation model with ``evaluate(t)`` and ``sample(step, t)``, optional
        Default: the driver's configured excitation.
    progress : bool
        Progress bar.
    chunk : int
        Steps per call of the numba loop (progress granularity).
    mean_exc : ndarray (3,), optional
        Mean excitation of the static solve (default: that of ``excitation``).

    Returns
    -------
    HistoryBuffers
        Trimmed to the filled rows.
    """
    t0 = _time.perf_counter()
    bm = bearing or driver.local_bearing_model()
    driver.use_roller_set(bm.roller_set)     # the run's bearing; checks integrator.tracked_roller
    if excitation is None:
        excitation = driver.configured_excitation()
    integ = driver.integrator
    steps = np.arange(driver.n_steps + 1)
    ser = excitation.evaluate(steps * driver.time_step, steps)
    exc = np.ascontiguousarray(np.column_stack([ser.force_y, ser.force_z, ser.torque_x]))
    t1 = _time.perf_counter()
    driver.exchange = driver.exchange_state()
    forces0 = driver.initialize(bm, excitation, bm, mean_exc)
    loop = FusedLoop(driver, bm, exc, exchange=True, forces0=forces0)
    t2 = _time.perf_counter()
    bar = progress_bar(progress, driver.n_steps)
    while integ.step_index < driver.n_steps:
        n = min(chunk, driver.n_steps - integ.step_index)
        loop.advance(n)
        if bar is not None:
            bar.update(n)
    if bar is not None:
        bar.close()
    driver.count_not_converged()
    t3 = _time.perf_counter()
    driver.wall_time = t3 - t0
    driver.timing = {"excitation": t1 - t0, "initialize": t2 - t1, "loop": t3 - t2}
    return driver.history.trimmed()
