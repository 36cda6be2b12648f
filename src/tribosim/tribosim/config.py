"""The shared configuration (``config/paper.yaml``): one typed run configuration.

One YAML file holds every section. :class:`Config` composes the section models of the
physics packages -- ``tribo_common.simulation.SimulationParameters`` (``simulation``),
``shaft_dynamics_node.parameters.ShaftParameters`` (``shaft`` + ``gear.pinion``) and
``IntegratorParameters`` (``integrator``), ``tribo_bearing_node.parameters.
BearingParameters`` (``bearing``, ``solids``, ``lubricant``, ``film_solver``),
``tribo_common.excitation.parameters.ExcitationParameters`` (``motor``, ``gear`` at
``simulation.speed``) -- into one object validated once, at load: the errors of all
sections are reported together, one line per bad field, naming the dotted field, the
value and what was expected (``tribo_common.validation.format_validation_error``).
Overrides (the CLI's ``--speed``, ``--model``, ...; a sweep point) give a new validated
Config (:meth:`Config.with_overrides`; docs/design/system.md 1.5). A ROS node builds the
same models from its ROS parameters, so it validates them identically
(docs/architecture.md, configuration).
"""
from __future__ import annotations

import copy
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import annotated_types as at
import yaml
from pydantic import BaseModel
from shaft_dynamics_node.parameters import IntegratorParameters, ShaftParameters
from tribo_bearing_node.parameters import BearingParameters
from tribo_common.excitation.parameters import ExcitationParameters
from tribo_common.preset import packaged_preset
from tribo_common.simulation import SimulationParameters
from tribo_common.units import RPM  # noqa: F401 - the CLI and the sweep take it from here

#: The preset of the study: package data of tribosim (``tribosim/data/paper.yaml``; the
#: repository's ``config/paper.yaml`` is a link to it), found by the one lookup of the project.
DEFAULT_CONFIG = packaged_preset()

#: Sections without which no co-simulation can be built (the others have defaults).
REQUIRED_SECTIONS = ("shaft", "gear", "simulation")

#: Top-level sections a configuration file may have.
SECTIONS = ("bearing", "solids", "lubricant", "film_solver", "shaft", "gear", "motor",
            "simulation", "integrator")


def load_yaml(path: str | Path | None = None) -> dict[str, Any]:
    """Read a configuration file into a dict and check its top-level sections.

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        If it is not a mapping or has an unknown section.
    """
    path = Path(path) if path is not None else DEFAULT_CONFIG
    if not path.is_file():
        raise FileNotFoundError(f"config file {str(path)!r} does not exist")
    with path.open() as fh:
        try:
            raw = yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ValueError(yaml_error_text(path, exc)) from None
    if not isinstance(raw, dict):
        raise ValueError(f"config file {str(path)!r}: expected a mapping of sections, "
                         f"got {type(raw).__name__}")
    unknown = sorted(set(raw) - set(SECTIONS))
    if unknown:
        raise ValueError(f"config file {str(path)!r}: unknown section(s) {unknown}; "
                         f"expected some of {list(SECTIONS)}")
    missing = [s for s in REQUIRED_SECTIONS if s not in raw]
    if missing:     # one line per missing section, not one per field of it
        raise ValueError("\n".join(f"config file {str(path)!r}: section {s!r} is missing "
                                    f"(required sections: {', '.join(REQUIRED_SECTIONS)})"
                                    for s in missing))
    return raw


def yaml_error_text(path: Path, exc: Exception) -> str:
    """One line for a YAML syntax error: file, line and column (1-based), the problem."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    where = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    context = getattr(exc, "context", None)
    return (f"config file {str(path)!r}{where}: YAML syntax error: {problem}"
            + (f" ({context})" if context else ""))


def section_models() -> dict[str, Callable[[dict[str, Any]], Any]]:
    """The typed sections of a :class:`Config`: attribute -> its validator from the raw
    sections (each raises ``ValueError`` with ``"; "``-separated field parts)."""
    return {"simulation": SimulationParameters.from_config,
            "shaft": ShaftParameters.from_config,
            "integrator": IntegratorParameters.from_config,
            "bearing": BearingParameters.from_config,
            "excitation": ExcitationParameters.from_config}   # at simulation.speed


@dataclass(frozen=True)
class FieldBound:
    """The numeric bounds of one configuration field, as its section model declares them.

    Attributes
    ----------
    path : str
        Dotted YAML path (``simulation.exchange_every``).
    integer : bool
        An integer field.
    lower, upper : float or None
        The bounds (None: unbounded on that side), in the field's SI unit.
    lower_inclusive, upper_inclusive : bool
        The bound itself is admitted.
    finite : bool
        Infinity and NaN are refused.
    """

    path: str
    integer: bool
    lower: float | None = None
    lower_inclusive: bool = True
    upper: float | None = None
    upper_inclusive: bool = True
    finite: bool = False

    def text(self) -> str:
        """The admitted range, bounds written exactly (shortest round-trip float), e.g.
        ``1 <= x <= 100``, ``0.0 < x < 0.001, finite``.

        >>> FieldBound("a", True, 1, True, 100, True).text()
        '1 <= x <= 100'
        >>> FieldBound("b", False, 0.0, False, finite=True).text()
        '0.0 < x, finite'
        """
        def num(v: float) -> str:
            return str(int(v)) if self.integer else repr(float(v))

        parts = []
        if self.lower is not None:
            parts.append(f"{num(self.lower)} {'<=' if self.lower_inclusive else '<'} ")
        parts.append("x")
        if self.upper is not None:
            parts.append(f" {'<=' if self.upper_inclusive else '<'} {num(self.upper)}")
        return "".join(parts) + (", finite" if self.finite else "")


def _section_roots() -> list[tuple[type, str, dict[str, str]]]:
    """(section model, YAML prefix of its fields, fields read from elsewhere) of every
    model a :class:`Config` composes (:func:`section_models`)."""
    return [(SimulationParameters, "simulation", {}),
            (ShaftParameters, "shaft", {"pinion": "gear.pinion"}),
            (IntegratorParameters, "integrator", {}),
            (BearingParameters, "", {}),                 # its fields are top-level sections
            (ExcitationParameters, "", {"speed": "simulation.speed"})]


def model_bounds(model: type, prefix: str = "", moved: Mapping[str, str] | None = None,
                 out: dict[str, FieldBound] | None = None) -> dict[str, FieldBound]:
    """The numeric bounds (``gt``, ``ge``, ``lt``, ``le``, ``allow_inf_nan``) of every
    field of a pydantic model and of the models nested in it, by dotted path; a path
    bounded by two models gets the tighter bound of each side."""
    out = {} if out is None else out
    for name, info in model.model_fields.items():
        path = (moved or {}).get(name) or (f"{prefix}.{name}" if prefix else name)
        args = typing.get_args(info.annotation) or (info.annotation,)
        for sub in args:
            if isinstance(sub, type) and issubclass(sub, BaseModel):
                model_bounds(sub, path, None, out)
        lo = hi = None
        lo_inc = hi_inc = True
        finite = False
        for m in info.metadata:
            if isinstance(m, (at.Gt, at.Ge)):
                lo, lo_inc = float(getattr(m, "gt", getattr(m, "ge", None))), isinstance(m, at.Ge)
            elif isinstance(m, (at.Lt, at.Le)):
                hi, hi_inc = float(getattr(m, "lt", getattr(m, "le", None))), isinstance(m, at.Le)
            elif getattr(m, "allow_inf_nan", True) is False:
                finite = True
        if lo is None and hi is None:
            continue
        integer = int in args and float not in args
        old = out.get(path)
        if old is not None:
            if old.lower is not None and (lo is None or (old.lower, not old.lower_inclusive)
                                          > (lo, not lo_inc)):
                lo, lo_inc = old.lower, old.lower_inclusive
            if old.upper is not None and (hi is None or (old.upper, old.upper_inclusive)
                                          < (hi, hi_inc)):
                hi, hi_inc = old.upper, old.upper_inclusive
            finite = finite or old.finite
        out[path] = FieldBound(path, integer, lo, lo_inc, hi, hi_inc, finite)
    return out


def field_bounds() -> list[FieldBound]:
    """The numeric bounds of every field of the configuration file that a section model
    declares (``Field(gt=..., le=...)``), by YAML path, sorted; the table of
    docs/design/system.md 1.6. Checks of a model's own validators (a range that depends
    on another field, e.g. the speed up to ``motor.max_speed``) are not among them."""
    out: dict[str, FieldBound] = {}
    for model, prefix, moved in _section_roots():
        model_bounds(model, prefix, moved, out)
    return sorted(out.values(), key=lambda b: b.path)


def _field_of(part: str) -> str:
    """The dotted field an error part names (``"a.b = 1: ..."`` or ``"a.b: missing"``)."""
    return part.split(" = ", 1)[0].split(": ", 1)[0]


def validate_sections(raw: dict[str, Any]) -> dict[str, Any]:
    """Every section model of ``raw``, validated; all errors raised together.

    Returns
    -------
    dict
        Attribute name (``simulation``, ``shaft``, ``integrator``, ``bearing``,
        ``excitation``) -> validated model.

    Raises
    ------
    ValueError
        One line per bad field over all sections; a field two models read (e.g.
        ``gear.pinion.teeth``: shaft and excitation; ``simulation.speed``: simulation
        and the motor's speed range) is named once, by the first.
    """
    built: dict[str, Any] = {}
    parts: list[str] = []
    for name, validate in section_models().items():
        try:
            built[name] = validate(raw)
        except ValueError as exc:
            named = {_field_of(p) for p in parts}
            parts += [p for p in str(exc).split("; ") if _field_of(p) not in named]
    if parts:
        raise ValueError("\n".join(parts))
    return built


@dataclass(frozen=True)
class Config:
    """A loaded configuration: its raw sections and every section model, validated once.

    Parameters
    ----------
    raw : dict
        The sections (copied; ``raw`` is what the ROS parameter files are written from).
    path : Path, optional
        The file it was read from (relative excitation tables are found next to it).

    Attributes
    ----------
    simulation : SimulationParameters
    shaft : ShaftParameters
    integrator : IntegratorParameters
    bearing : BearingParameters
    excitation : ExcitationParameters
        At ``simulation.speed``.

    Raises
    ------
    ValueError
        One line per bad field over all sections (:func:`validate_sections`).
    """

    raw: dict[str, Any]
    path: Path | None = None
    simulation: SimulationParameters = field(init=False)
    shaft: ShaftParameters = field(init=False)
    integrator: IntegratorParameters = field(init=False)
    bearing: BearingParameters = field(init=False)
    excitation: ExcitationParameters = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.raw, dict):
            raise ValueError(f"config = {self.raw!r}: expected a mapping of sections")
        object.__setattr__(self, "raw", copy.deepcopy(self.raw))
        for name, model in validate_sections(self.raw).items():
            object.__setattr__(self, name, model)

    @property
    def base_dir(self) -> Path | None:
        """Directory of the configuration file (None for a configuration built in memory)."""
        return self.path.parent if self.path is not None else None

    def with_overrides(self, sections: Mapping[str, Mapping[str, Any]] | None = None,
                       **simulation: Any) -> "Config":
        """A new, validated Config with some fields replaced.

        Parameters
        ----------
        sections : mapping, optional
            Section -> fields to replace in it (e.g. ``{"integrator":
            {"output_decimation": 1}}``).
        **simulation
            Fields of ``simulation`` (``speed`` rad/s, ``model``, ``time_step`` s,
            ``duration`` s, ``exchange_every``, ...); None keeps the configured value.

        Raises
        ------
        ValueError
            As the constructor, naming the section's fields (``simulation.speed``).
        """
        if not sections and all(v is None for v in simulation.values()):
            return self
        raw = dict(self.raw)
        changes = {name: dict(fields) for name, fields in (sections or {}).items()}
        sim = {k: v for k, v in simulation.items() if v is not None}
        if sim:
            changes["simulation"] = {**changes.get("simulation", {}), **sim}
        for name, fields in changes.items():
            current = raw.get(name) or {}
            if not isinstance(current, dict):
                raise ValueError(f"{name} = {current!r}: expected a mapping of fields")
            raw[name] = {**current, **fields}
        return Config(raw, self.path)


def as_config(config: "Config | dict[str, Any] | str | Path | None") -> Config:
    """A :class:`Config` from a Config, a dict of sections, a file path or None (preset)."""
    if isinstance(config, Config):
        return config
    if isinstance(config, dict):
        return Config(config)
    if config is None or isinstance(config, (str, Path)):
        return load_config(config)
    raise ValueError(f"config = {config!r}: expected a Config, a dict of sections or a path")


def load_config(path: str | Path | None = None) -> Config:
    """Load and validate a configuration file (default: the paper preset)."""
    p = Path(path) if path is not None else DEFAULT_CONFIG
    return Config(load_yaml(p), p)
