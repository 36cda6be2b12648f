"""Validated parameters of the excitation model (YAML sections ``motor`` and ``gear``).

``ExcitationParameters.from_config(raw)`` reads the sections ``motor`` and
``gear`` and the shaft speed ``simulation.speed`` (rad/s) of a configuration
dict (as returned by ``tribosim.config.load_yaml``). Every problem is reported
at once, one ``section.field = value: expected ...`` part per problem, in a
single :class:`ValueError`.

The geometric and physical consistency checks (tip above pitch circle, meshing
pair, rated power reachable, speed within the motor's range) are those of the
physics classes (:mod:`tribo_common.excitation.gear`, :mod:`tribo_common.excitation.motor`),
run from the models' validators, so a directly built object and a configured
one are checked identically.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from tribo_common.validation import format_validation_error
from tribo_common.excitation.gear import GearPair, SpurGear
from tribo_common.excitation.mesh_stiffness import fluctuation_from_contact_ratio
from tribo_common.excitation.motor import TorqueRipple, TorqueSpeedCurve

_FROZEN = ConfigDict(extra="forbid", frozen=True)
_FLUCTUATION_EXPECTED = ("expected a fraction of the mean force, 0 <= mesh_fluctuation < 1, "
                         "or 'contact_ratio'")


def _section(raw: Any, name: str) -> Any:
    if not isinstance(raw, Mapping):
        raise ValueError(f"configuration: expected a mapping of sections, got {type(raw).__name__}")
    return raw.get(name)


def _validate(model: type[BaseModel], data: Any, section: str,
              rename: Mapping[str, str] | None = None) -> Any:
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ValueError(format_validation_error(exc, section, rename)) from None


class RippleParameters(BaseModel):
    """Torque ripple (``motor.ripple``); the defaults and their reasons are in
    :mod:`tribo_common.excitation.motor`."""

    model_config = _FROZEN

    pole_pairs: int = Field(4, ge=1, description="rotor pole pairs p")
    harmonic_order: int = Field(6, ge=1, description="ripple order per electrical revolution k")
    amplitude: float = Field(0.05, ge=0.0, lt=1.0, allow_inf_nan=False,
                             description="ripple amplitude, fraction of the mean torque")
    phase: float = Field(0.0, allow_inf_nan=False, description="ripple phase at shaft angle 0, rad")

    def torque_ripple(self) -> TorqueRipple:
        """The ripple model."""
        return TorqueRipple(self.pole_pairs, self.harmonic_order, self.amplitude, self.phase)


class MotorParameters(BaseModel):
    """PMSM (section ``motor``): torque-speed curve and ripple (docs/design/excitation.md 11.1-11.2)."""

    model_config = _FROZEN

    peak_torque: float = Field(gt=0.0, allow_inf_nan=False, description="N m")
    rated_power: float = Field(gt=0.0, allow_inf_nan=False, description="W")
    max_speed: float = Field(gt=0.0, allow_inf_nan=False, description="rad/s")
    ripple: RippleParameters = RippleParameters()

    @model_validator(mode="after")
    def _consistent(self) -> MotorParameters:
        self.torque_curve()
        return self

    def torque_curve(self) -> TorqueSpeedCurve:
        """The torque-speed curve."""
        return TorqueSpeedCurve(self.peak_torque, self.rated_power, self.max_speed)

    @classmethod
    def from_config(cls, raw: Mapping[str, Any]) -> MotorParameters:
        """Validate section ``motor`` of a configuration dict (ValueError naming the field)."""
        return _validate(cls, _section(raw, "motor"), "motor")


class SpurGearParameters(BaseModel):
    """One gear (``gear.pinion`` or ``gear.wheel``); lengths in m, angles in rad."""

    model_config = _FROZEN

    teeth: int = Field(ge=1)
    module: float = Field(gt=0.0, allow_inf_nan=False, description="normal module, m")
    pressure_angle: float = Field(gt=0.0, lt=math.pi / 2, allow_inf_nan=False,
                                  description="rad (20 deg = 0.349 rad)")
    helix_angle: float = Field(0.0, allow_inf_nan=False, description="rad; must be 0")
    tip_diameter: float = Field(gt=0.0, allow_inf_nan=False, description="active tip diameter, m")
    root_diameter: float = Field(gt=0.0, allow_inf_nan=False, description="active root diameter, m")
    width: float = Field(gt=0.0, allow_inf_nan=False, description="face width, m")

    @field_validator("helix_angle")
    @classmethod
    def _spur_only(cls, value: float) -> float:
        if value != 0.0:
            raise ValueError("expected 0: only spur gears are modelled (a helical pair's "
                             "axial force and overlap are not part of the excitation)")
        return value

    @model_validator(mode="after")
    def _geometry(self) -> SpurGearParameters:
        self.gear()
        return self

    def gear(self) -> SpurGear:
        """The gear's geometry."""
        return SpurGear(self.teeth, self.module, self.pressure_angle, self.tip_diameter,
                        self.root_diameter, self.width)


class TableParameters(BaseModel):
    """Tabulated excitation (``gear.table``): a CSV file from an external transmission
    model replacing the analytic motor and mesh forces (format in
    :mod:`tribo_common.excitation.tabulated`)."""

    model_config = _FROZEN

    file: str = Field(min_length=1, description="CSV path; relative to the config's directory")
    periodic: bool = True
    period: float | None = Field(None, gt=0.0, allow_inf_nan=False,
                                 description="s; default the table's span")


class GearParameters(BaseModel):
    """Spur gear pair and mesh fluctuation (section ``gear``)."""

    model_config = _FROZEN

    pinion: SpurGearParameters
    wheel: SpurGearParameters
    mesh_fluctuation: float | Literal["contact_ratio"] = Field(
        description="amplitude of the mesh-frequency fluctuation, fraction of the mean force, "
                    "0 <= b < 1; or 'contact_ratio' to derive it from the contact ratio")
    mesh_phase: float = Field(0.0, allow_inf_nan=False,
                              description="phase of the mesh fluctuation at shaft angle 0, rad")
    table: TableParameters | None = None

    @field_validator("mesh_fluctuation", mode="before")
    @classmethod
    def _fraction_or_keyword(cls, value: Any) -> Any:
        if isinstance(value, str) and value != "contact_ratio":
            raise ValueError(_FLUCTUATION_EXPECTED)
        return value

    @field_validator("mesh_fluctuation")
    @classmethod
    def _fraction(cls, value: float | str) -> float | str:
        if isinstance(value, float) and not (math.isfinite(value) and 0.0 <= value < 1.0):
            raise ValueError(_FLUCTUATION_EXPECTED)
        return value

    @model_validator(mode="after")
    def _meshing(self) -> GearParameters:
        self.pair()
        return self

    def pair(self) -> GearPair:
        """The gear pair."""
        return GearPair(self.pinion.gear(), self.wheel.gear())

    @property
    def fluctuation_amplitude(self) -> float:
        """Mesh fluctuation amplitude ``b``, fraction of the mean force.

        ``contact_ratio`` is resolved with
        :func:`~tribo_common.excitation.mesh_stiffness.fluctuation_from_contact_ratio`.
        """
        if self.mesh_fluctuation == "contact_ratio":
            return fluctuation_from_contact_ratio(self.pair().contact_ratio)
        return float(self.mesh_fluctuation)

    @classmethod
    def from_config(cls, raw: Mapping[str, Any]) -> GearParameters:
        """Validate section ``gear`` of a configuration dict (ValueError naming the field)."""
        return _validate(cls, _section(raw, "gear"), "gear")


class ExcitationParameters(BaseModel):
    """Everything the excitation model needs: motor, gear pair and shaft speed."""

    model_config = _FROZEN

    motor: MotorParameters
    gear: GearParameters
    speed: float = Field(ge=0.0, allow_inf_nan=False, description="imposed shaft speed, rad/s")

    @model_validator(mode="after")
    def _speed_in_range(self) -> ExcitationParameters:
        self.motor.torque_curve().check_speed(self.speed)
        return self

    def with_speed(self, speed: float) -> ExcitationParameters:
        """The same parameters at another shaft speed (rad/s), validated."""
        return _validate(ExcitationParameters,
                         {"motor": self.motor, "gear": self.gear, "speed": speed}, "")

    @classmethod
    def from_config(cls, raw: Mapping[str, Any], speed: float | None = None
                    ) -> ExcitationParameters:
        """Validate sections ``motor``, ``gear`` and ``simulation.speed``.

        Parameters
        ----------
        raw : mapping
            Configuration sections (``tribosim.config.load_yaml``).
        speed : float, optional
            Shaft speed, rad/s, used instead of ``simulation.speed`` (which is then
            not read); errors name it ``speed``.

        Raises
        ------
        ValueError
            Naming every bad field as ``section.field = value: expected ...``.
        """
        simulation = _section(raw, "simulation")
        data: dict[str, Any] = {k: raw[k] for k in ("motor", "gear") if k in raw}
        if speed is not None:
            data["speed"] = speed
            rename = None
        else:
            if isinstance(simulation, Mapping) and "speed" in simulation:
                data["speed"] = simulation["speed"]
            rename = {"speed": "simulation.speed"}
        return _validate(cls, data, "", rename=rename)
