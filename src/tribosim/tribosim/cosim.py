"""The in-process co-simulation: excitation + flexible shaft + two bearings.

The three models are coupled through the same interfaces the ROS nodes use: a
bearing-force provider (``compute(kinematics) -> forces``, default the bearing
model :class:`tribo_bearing_node.bearing.BearingModel`) and an excitation provider
(``sample(step, time)``, default :class:`tribo_common.excitation.excitation_model.
Excitation`); the shaft side is :class:`shaft_dynamics_node.cosim_driver.CoSimDriver`
(docs/design/integrator.md 9.6).
The configuration is validated once (``tribosim.config.Config``, its overrides a new
Config) and the driver gets its parameter objects and the bearing model by injection
(no second parse, no probe driver).

Two ways to run the same steps, bit-identical (tested):

* ``path="provider"`` -- the per-step Python protocol, exactly what the ROS shaft
  node runs with ROS-backed providers;
* ``path="fused"`` -- one numba loop calling the bearing kernel directly (needs the
  default in-process bearing model and an excitation with ``evaluate``).

``path="auto"`` (default) takes the fused loop when it can.

Example
-------
>>> from tribosim.cosim import CoSimulation                     # doctest: +SKIP
>>> res = CoSimulation(model="lubricated", speed=12500 * RPM).run(0.05)  # doctest: +SKIP
>>> res.to_csv("out/run/timeseries.csv"); res.plot("out/run/result.png")  # doctest: +SKIP
"""
from __future__ import annotations

from pathlib import Path

from tribo_common.excitation.excitation_model import Excitation
from shaft_dynamics_node.cosim_driver import CoSimDriver
from tribo_bearing_node.bearing import BearingModel

from .composition.local_models import run_fused
from .config import Config, as_config
from .cosim_result import CoSimResult

PATHS = ("auto", "fused", "provider")


class CoSimulation:
    """Shaft on two bearings driven by the excitation, in one process.

    Parameters
    ----------
    config : Config, dict, path or None
        Configuration (default: the paper preset).
    model : {"dry", "lubricated"}, optional
        Bearing model (default ``simulation.model``).
    bearing_provider : BearingForceProvider, optional
        Default: ``BearingModel(config.bearing, model)``. A custom
        provider is also used for the static initial state.
    excitation_provider : ExcitationProvider, optional
        Default: ``Excitation.from_parameters(config.excitation)``. A custom provider's
        mean over one revolution (``evaluate`` or ``sample``) sets the static load.
    speed : float, optional
        Shaft speed, rad/s (default ``simulation.speed``).
    time_step : float, optional
        s (default ``simulation.time_step``).
    integrator : IntegratorParameters, optional
        Default from section ``integrator``.
    """

    def __init__(self, config: Config | dict | str | Path | None = None, model: str | None = None,
                 bearing_provider=None, excitation_provider=None, *, speed: float | None = None,
                 time_step: float | None = None, integrator=None):
        if model is not None and model not in ("dry", "lubricated"):
            raise ValueError(f"model = {model!r}: expected 'dry' or 'lubricated'")
        # validated once; the overrides give a new validated Config
        self.config = as_config(config).with_overrides(model=model, speed=speed,
                                                       time_step=time_step)
        self.config_path = self.config.path
        self.run_params = self.config.simulation
        self.integrator = integrator or self.config.integrator
        self.model = self.run_params.model
        self.speed = self.run_params.speed
        self.time_step = self.run_params.time_step
        self.default_duration = self.run_params.duration
        self._custom_bearings = bearing_provider is not None
        self._custom_excitation = excitation_provider is not None
        # the run's local models: the configured bearing model and excitation (also the
        # providers unless custom ones are given)
        self.local_bearing = BearingModel(self.config.bearing, self.model)
        self.configured_excitation = Excitation.from_parameters(self.config.excitation,
                                                                base_dir=self.config.base_dir)
        self.bearing_provider = bearing_provider or self.local_bearing
        self.excitation_provider = excitation_provider or self.configured_excitation
        self.driver = self._driver()

    @property
    def raw(self) -> dict:
        """The configuration's sections (with the overrides)."""
        return self.config.raw

    def _driver(self, duration: float | None = None):
        """The shaft side of a run, given this co-simulation's parameter objects and
        (when it is the in-process model) its bearing model."""
        cfg = self.config
        run = self.run_params.with_overrides(duration=duration)
        return CoSimDriver(run, cfg.shaft, self.integrator, bearing_model=self.local_bearing,
                           excitation_model=self.configured_excitation)

    def can_fuse(self) -> bool:
        """Whether the fused loop applies (default bearing model, vectorised excitation)."""
        return (isinstance(self.bearing_provider, BearingModel)
                and hasattr(self.excitation_provider, "evaluate"))

    def run(self, duration: float | None = None, progress: bool = False,
            path: str = "auto") -> CoSimResult:
        """Run from the initial state for ``duration`` s (default ``simulation.duration``).

        Parameters
        ----------
        duration : float, optional
            s.
        progress : bool
            Progress bar.
        path : {"auto", "fused", "provider"}

        Returns
        -------
        CoSimResult
        """
        if path not in PATHS:
            raise ValueError(f"path = {path!r}: expected one of {list(PATHS)}")
        if path == "fused" and not self.can_fuse():
            raise ValueError("path = 'fused': needs the in-process BearingModel as bearing "
                             "provider and an excitation with evaluate(); use 'provider'")
        drv = self._driver(duration)
        self.driver = drv
        mean = drv.mean_excitation(self.excitation_provider)
        static_b = self.bearing_provider
        if path == "provider" or (path == "auto" and not self.can_fuse()):
            hist = drv.run(self.bearing_provider, self.excitation_provider, progress=progress,
                           static_bearings=static_b, mean_exc=mean)
            used = "provider"
        else:
            hist = run_fused(drv, self.bearing_provider, self.excitation_provider,
                                 progress=progress, mean_exc=mean)
            used = "fused"
        meta = drv.metadata()
        meta["path"] = used
        return CoSimResult.from_history(hist, meta)
