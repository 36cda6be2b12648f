"""Fixtures of the bearing-model tests: the paper preset and variants of it."""
from __future__ import annotations

import copy
import math

import pytest

from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.parameters import BearingParameters
from tribosim.config import load_yaml

RPM = 2.0 * math.pi / 60.0


@pytest.fixture(scope="session")
def raw():
    """The paper preset as a dict (copy it before editing)."""
    return load_yaml()


@pytest.fixture(scope="session")
def params(raw):
    return BearingParameters.from_config(raw)


@pytest.fixture(scope="session")
def make_params(raw):
    """``make_params(contact={...}, bearing={...}, film_solver={...}, ...)``: the preset
    with some fields of the named sections replaced."""
    def make(**sections):
        r = copy.deepcopy(raw)
        for name, fields in sections.items():
            if name == "contact":
                r["bearing"]["contact"].update(fields)
            else:
                r[name].update(fields)
        return BearingParameters.from_config(r)
    return make


@pytest.fixture(scope="session")
def make_model(make_params):
    """``make_model("dry", contact={...}, ...)``: a BearingModel of a preset variant."""
    def make(model="lubricated", **sections):
        return BearingModel(make_params(**sections), model)
    return make
