"""The Campbell diagram and the modes of a configuration: the shaft, its bearing model
linearised at the static operating point and the configured excitation's mean load at
each speed (``shaft_dynamics_node.campbell`` holds the analysis itself)."""
from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from shaft_dynamics_node import campbell as _campbell
from shaft_dynamics_node.assembly import ShaftModel
from shaft_dynamics_node.static import mean_excitation
from shaft_dynamics_node.modal import ModalResult
from shaft_dynamics_node.parameters import ShaftParameters

from .local_models import bearing_model, configured_excitation


def _mean_excitation_at(raw: dict[str, Any]):
    def at(speed: float) -> np.ndarray:
        return mean_excitation(configured_excitation(raw, speed), speed)
    return at


def modes_at_speed(raw: dict[str, Any], model: str, speed: float, n_modes: int = 10,
                   shaft: ShaftModel | None = None, damped: bool = False) -> ModalResult:
    """Modal analysis at ``speed`` (rad/s) of the configuration ``raw`` on its ``model``
    ("dry" or "lubricated") bearings (``shaft_dynamics_node.campbell.modes_at_speed``)."""
    shaft = shaft or ShaftModel.from_parameters(ShaftParameters.from_config(raw))
    return _campbell.modes_at_speed(shaft, bearing_model(raw, model), _mean_excitation_at(raw),
                                    speed, n_modes=n_modes, damped=damped)


def campbell_diagram(raw: dict[str, Any], model: str, speeds: Sequence[float],
                     n_modes: int = 10, orders: Sequence[float] = (1.0, 17.0),
                     refine: bool = True) -> _campbell.CampbellResult:
    """The Campbell diagram of the configuration ``raw`` on its ``model`` bearings over
    ``speeds`` (rad/s) (``shaft_dynamics_node.campbell.campbell_diagram``)."""
    shaft = ShaftModel.from_parameters(ShaftParameters.from_config(raw))
    return _campbell.campbell_diagram(shaft, bearing_model(raw, model),
                                      _mean_excitation_at(raw), speeds, n_modes=n_modes,
                                      orders=orders, refine=refine)
