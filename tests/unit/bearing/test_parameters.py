"""Parameter validation: the preset loads, bad values raise ValueError naming the field."""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from tribo_bearing_node.bearing import BearingModel
from tribo_bearing_node.contact import PROFILE_SYMMETRIC, PROFILE_UNIFORM
from tribo_bearing_node.kernel_layout import (P_CLEARANCE, P_PROFILE, P_TRIG, P_Z,
                                              params_length)
from tribo_bearing_node.parameters import BearingParameters


def test_preset_values_and_derived_quantities(params):
    b = params.bearing
    assert b.roller_count == 17 and b.radial_clearance == 0.0
    assert b.contact.slices == 20 and b.contact.crown == "flat"
    assert params.film_solver.unloaded_rule == "maintain_contact"
    assert params.inner_raceway_radius == pytest.approx(0.0256, rel=1e-14)
    assert params.roller_radius == pytest.approx(0.0044, rel=1e-14)
    assert params.equivalent_radius == pytest.approx(0.0256 * 0.0044 / 0.03, rel=1e-14)
    assert params.reduced_modulus == pytest.approx(210e9 / 0.91, rel=1e-14)
    assert params.slice_length == pytest.approx(0.0138 / 20, rel=1e-14)


def test_kernel_vector_layout(params):
    model = BearingModel(params, "lubricated")
    p = model.kernel_params
    assert p.shape == (params_length(17),) and p[P_Z] == 17 and p[P_CLEARANCE] == 0.0
    assert p[P_PROFILE] == PROFILE_UNIFORM
    j = np.arange(17)
    assert np.allclose(p[P_TRIG::2][:17], np.cos(2 * np.pi * j / 17), atol=1e-15)
    assert np.allclose(p[P_TRIG + 1::2][:17], np.sin(2 * np.pi * j / 17), atol=1e-15)
    assert model.kernel_crown.shape == (20,) and model.kernel_slice_x.shape == (20,)
    crowned = BearingModel(params.replace("bearing", contact={
        **params.bearing.contact.model_dump(), "crown": "circular", "crown_drop": 4e-6}))
    assert crowned.kernel_params[P_PROFILE] == PROFILE_SYMMETRIC


def _err(raw, section, field, value, nested=False):
    r = copy.deepcopy(raw)
    (r[section]["contact"] if nested else r[section])[field] = value
    with pytest.raises(ValueError) as exc:
        BearingParameters.from_config(r)
    return str(exc.value)


@pytest.mark.parametrize("section, field, value, expect", [
    ("bearing", "pitch_diameter", float("nan"), "bearing.pitch_diameter = nan"),
    ("bearing", "pitch_diameter", -0.06, "bearing.pitch_diameter = -0.06"),
    ("bearing", "roller_diameter", 0.04, "bearing.roller_diameter = 0.04: expected less than "
                                         "pitch_diameter/2"),
    ("bearing", "bore_diameter", 0.06, "bearing.bore_diameter = 0.06: expected less than the "
                                       "inner raceway diameter"),
    ("bearing", "roller_count", 2, "bearing.roller_count = 2"),
    ("bearing", "roller_count", 17.5, "bearing.roller_count = 17.5"),
    ("bearing", "radial_clearance", float("inf"), "bearing.radial_clearance = inf"),
    ("bearing", "composite_roughness", 0.0, "bearing.composite_roughness = 0.0"),
    ("bearing", "damping_factor", -1e-5, "bearing.damping_factor = -1e-05"),
    ("bearing", "speed", 3.0, "bearing.speed = 3.0: Extra inputs are not permitted"),
    ("solids", "poisson_ratio", 0.5, "solids.poisson_ratio = 0.5"),
    ("solids", "elastic_modulus", "steel", "solids.elastic_modulus = 'steel'"),
    ("lubricant", "dynamic_viscosity", 0.0, "lubricant.dynamic_viscosity = 0.0"),
    ("lubricant", "pressure_viscosity", float("nan"), "lubricant.pressure_viscosity = nan"),
    ("film_solver", "tolerance", 0.0, "film_solver.tolerance = 0.0"),
    ("film_solver", "max_iterations", 0, "film_solver.max_iterations = 0"),
    ("film_solver", "unloaded_rule", "drop", "film_solver.unloaded_rule = 'drop'"),
    ("film_solver", "film_cutoff_load", -1.0, "film_solver.film_cutoff_load = -1.0"),
])
def test_bad_values_name_the_field(raw, section, field, value, expect):
    assert expect in _err(raw, section, field, value)


@pytest.mark.parametrize("field, value, expect", [
    ("slices", 0, "bearing.contact.slices = 0"),
    ("active_length", 0.02, "bearing.contact.active_length = 0.02: expected at most "
                            "roller_length = 0.015"),
    ("crown", "barrel", "bearing.contact.crown = 'barrel'"),
    ("crown_drop", 1e-3, "bearing.contact.crown_drop = 0.001: expected at most 5 %"),
    ("load_deflection", "hertz", "bearing.contact.load_deflection = 'hertz'"),
])
def test_bad_contact_values_name_the_field(raw, field, value, expect):
    assert expect in _err(raw, "bearing", field, value, nested=True)


def test_every_problem_is_reported_and_sections_are_required(raw):
    r = copy.deepcopy(raw)
    r["bearing"]["pitch_diameter"] = math.nan
    r["lubricant"]["density"] = -1.0
    del r["solids"]
    with pytest.raises(ValueError) as exc:
        BearingParameters.from_config(r)
    msg = str(exc.value)
    assert "bearing.pitch_diameter = nan" in msg and "lubricant.density = -1.0" in msg
    assert "solids: missing section" in msg
    r = copy.deepcopy(raw)
    del r["bearing"]["roller_count"]
    with pytest.raises(ValueError, match="bearing.roller_count: missing"):
        BearingParameters.from_config(r)
    with pytest.raises(ValueError, match="expected a mapping"):
        BearingParameters.from_config({**raw, "solids": [1, 2]})
    # film_solver may be omitted: defaults
    r = copy.deepcopy(raw)
    del r["film_solver"]
    assert BearingParameters.from_config(r).film_solver.max_iterations == 50


def test_replace_validates(params):
    p2 = params.replace("bearing", radial_clearance=-2e-6)
    assert p2.bearing.radial_clearance == -2e-6 and params.bearing.radial_clearance == 0.0
    with pytest.raises(ValueError, match="bearing.radial_clearance = nan"):
        params.replace("bearing", radial_clearance=math.nan)
    with pytest.raises(ValueError, match="section = 'shaft'"):
        params.replace("shaft", seat_length=0.01)


def test_parameters_are_frozen(params):
    from pydantic import ValidationError
    with pytest.raises(ValidationError, match="frozen"):
        params.bearing.roller_count = 10
