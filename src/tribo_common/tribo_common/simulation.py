"""The operating point and run control of a co-simulation (section ``simulation``).

The one model of the section: the ROS shaft master and the in-process co-simulation
(``shaft_dynamics_node.cosim_driver``) run on it, and ``tribosim.config.Config``
composes it with the other sections (docs/design/system.md 1.4, communication_step.md).
Errors are ``ValueError`` with one ``simulation.field = value: message`` part per
problem (``tribo_common.validation.format_validation_error``).
"""
from __future__ import annotations

from typing import Any, Literal

from pydantic import (BaseModel, ConfigDict, Field, PrivateAttr, ValidationError,
                      model_validator)

from .validation import format_validation_error, section


#: Largest ``exchange_delay`` d: the answers a client may have outstanding. Below the
#: depth of the default service QoS's response queue (keep last 10), so that no answer
#: of a pipelined run is dropped by the client's own queue
#: (docs/design/communication_step.md 16.9).
MAX_EXCHANGE_DELAY = 8


#: The communication step K that ``exchange_every: auto`` gives each model, by exchange
#: delay d = 0, 1, 2 (the index): the largest K of the accuracy study (K = 1, 2, 5, 10)
#: whose sweep envelopes stay within 1 % of the lockstep's at 1,000 rpm, the lubricated
#: resonance and 21,000 rpm (benchmarks/RESULTS.md, "Communication step accuracy";
#: docs/design/communication_step.md 16.9). Lubricated: 0.17 % at K = 10, d = 0, but
#: 1.8 % at K = 10, d = 1 (0.19 % at K = 5); dry: 0.69 / 0.62 % at K = 2, d = 0 / 1, and
#: 1.5 % at K = 2, d = 2 (0.11 % at K = 1).
AUTO_EXCHANGE_EVERY = {"lubricated": (10, 5, 5), "dry": (2, 2, 1)}


def auto_exchange_every(model: str, delay: int = 0) -> int:
    """K of ``exchange_every: auto`` for ``model`` at exchange delay ``delay``
    (:data:`AUTO_EXCHANGE_EVERY`); 1 (exchange every step) for a delay the study did not
    cover (d > 2: the answer's extrapolation then spans the most steps).

    >>> auto_exchange_every("lubricated"), auto_exchange_every("lubricated", 1)
    (10, 5)
    >>> auto_exchange_every("dry", 2), auto_exchange_every("dry", 3)
    (1, 1)
    """
    ks = AUTO_EXCHANGE_EVERY.get(model)
    if ks is None or not 0 <= int(delay) < len(ks):
        return 1
    return ks[int(delay)]


class SimulationParameters(BaseModel):
    """Operating point and run control (section ``simulation``).

    Attributes
    ----------
    speed : float
        Shaft speed, rad/s.
    model : {"dry", "lubricated"}
        Bearing model.
    time_step : float
        Integration time step, s.
    duration : float
        Simulated time, s.
    roller_decimation : int
        Per-roller output every N steps.
    exchange_every : int
        Communication step K: structural steps per exchange with the bearing
        (1 = lockstep; in between, the bearing's tangent model about the last
        exchange, ``shaft_dynamics_node.exchange``). ``auto`` in a configuration:
        :func:`auto_exchange_every` of the model and the exchange delay.
    exchange_delay : int
        d, exchanges between sending the kinematics and applying the answer
        (pipelining: up to d requests outstanding; the answer of exchange n - d,
        extrapolated to the present step, is applied at exchange n; 0 = lockstep,
        ``shaft_dynamics_node.exchange``, "Delayed answers").
    exchange_angle_tangent : bool
        Extrapolate between exchanges with the answer's dF/d(shaft angle) as well
        (E1 + G0 (angle - angle0)); False: the displacement and velocity terms only.
    exchange_tolerance : float
        Adaptive early exchange when a seat displacement moves more than this from
        the last exchange point, m (0 = off).
    exchange_contact_rule : bool
        Adaptive early exchange when a roller changes contact state.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)
    _auto_exchange: bool = PrivateAttr(False)

    speed: float = Field(gt=0.0, allow_inf_nan=False, description="shaft speed, rad/s")
    model: Literal["dry", "lubricated"] = "lubricated"
    time_step: float = Field(5.0e-6, gt=0.0, lt=1.0e-3, allow_inf_nan=False,
                             description="integration time step, s")
    duration: float = Field(0.2, gt=0.0, allow_inf_nan=False, description="simulated time, s")
    roller_decimation: int = Field(10, ge=1, description="per-roller output every N steps")
    exchange_every: int = Field(1, ge=1, le=100, description="communication step K: "
                                "structural steps per exchange with the bearing (1 = lockstep)")
    exchange_delay: int = Field(0, ge=0, le=MAX_EXCHANGE_DELAY,
                                description="exchanges between a request and the step its "
                                "answer is applied at (pipelining; 0 = lockstep)")
    exchange_angle_tangent: bool = Field(True, description="extrapolate between exchanges "
                                         "with the answer's dF/d(shaft angle) too")
    exchange_tolerance: float = Field(0.0, ge=0.0, allow_inf_nan=False,
                                      description="early exchange when a seat displacement "
                                      "moves more than this from the last exchange, m (0 = off)")
    exchange_contact_rule: bool = Field(False, description="early exchange when a roller "
                                        "changes contact state")

    @classmethod
    def from_config(cls, raw: dict[str, Any], **overrides: Any) -> "SimulationParameters":
        """Validate section ``simulation``; keyword overrides (not None) replace fields.

        Raises
        ------
        ValueError
            One ``simulation.field = value: message`` part per invalid field.
        """
        data = dict(section(raw, "simulation"))
        data.update({k: v for k, v in overrides.items() if v is not None})
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ValueError(format_validation_error(exc, "simulation")) from None

    @model_validator(mode="wrap")
    @classmethod
    def _resolve_auto_exchange(cls, data: Any, handler):
        """``exchange_every: auto`` -> the K of the model and the exchange delay
        (:func:`auto_exchange_every`)."""
        auto = isinstance(data, dict) and data.get("exchange_every") == "auto"
        if auto:
            model = data.get("model", "lubricated")
            delay = data.get("exchange_delay", 0)
            delay = delay if isinstance(delay, int) and not isinstance(delay, bool) else 0
            data = {**data, "exchange_every": auto_exchange_every(model, delay)}
        params = handler(data)
        if auto:
            params._auto_exchange = True
        return params

    @property
    def exchange_every_auto(self) -> bool:
        """Whether K came from ``exchange_every: auto`` (then a new model picks its own)."""
        return self._auto_exchange

    def with_overrides(self, **overrides: Any) -> "SimulationParameters":
        """A validated copy with the given fields (not None) replaced (same messages)."""
        if all(v is None for v in overrides.values()):
            return self
        data = self.model_dump()
        if self._auto_exchange:
            data["exchange_every"] = "auto"
        return type(self).from_config({"simulation": data}, **overrides)
