"""Validated descriptions of the model, of one case, and of the whole ``config.yaml``.

This module is the one place that knows which inputs are admissible: the
physical ranges of the model (w > 0, h1, h2 >= 0, T > 0, a positive
duration, f any real number), the case list of the pipeline, and the paper
settings. Every model forbids unknown keys, so a typo such as ``omgea`` is
an error rather than a silently ignored value, and every float must be
finite. :func:`format_validation_error` turns pydantic's errors into lines
that start with the full key path.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal, get_args

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

Method = Literal["conventional", "improved"]
Integrator = Literal["newmark"]
PdfMode = Literal["auto", "always", "never"]

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
StepsPerPeriod = Annotated[int, Field(gt=0, le=10_000_000)]
CaseName = Annotated[str, Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]*$", max_length=64)]


class StrictModel(BaseModel):
    """Base class: unknown keys are rejected and validated values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class ModelParams(StrictModel):
    """Parameters of eq (1)-(2) and the initial state.

    Attributes
    ----------
    omega : float
        Excitation frequency w > 0 (rad per unit time).
    f : float
        Excitation amplitude; any finite real number.
    h1, h2 : float
        Friction coefficients (>= 0); 2*h2 acts while the velocity is positive,
        2*h1 otherwise.
    x0, v0 : float
        Initial displacement and velocity.
    """

    omega: PositiveFloat = 1.0
    f: FiniteFloat = 1.0
    h1: NonNegativeFloat = 1.0
    h2: NonNegativeFloat = 0.1
    x0: FiniteFloat = 0.0
    v0: FiniteFloat = 0.0

    @property
    def period(self) -> float:
        """Excitation period 2*pi/omega."""
        return 2.0 * math.pi / self.omega


def _check_one_time_step(item: BaseModel) -> None:
    if (item.steps_per_period is None) == (item.T is None):
        raise ValueError(
            "give exactly one of steps_per_period (a positive integer) or T (a positive time step)"
        )


class Case(StrictModel):
    """One simulation: model, time step, friction method and duration.

    Give exactly one of ``steps_per_period`` (T = period / steps_per_period)
    or ``T`` (the time step itself).
    """

    model: ModelParams = ModelParams()
    steps_per_period: StepsPerPeriod | None = None
    T: PositiveFloat | None = None
    method: Method = "improved"
    integrator: Integrator = "newmark"
    periods: PositiveFloat = 10.0

    @model_validator(mode="after")
    def _one_time_step(self) -> Case:
        _check_one_time_step(self)
        return self

    @property
    def time_step(self) -> float:
        """The time step T."""
        if self.T is not None:
            return self.T
        return self.model.period / self.steps_per_period

    @property
    def t_end(self) -> float:
        """End time: periods * 2*pi/omega."""
        return self.periods * self.model.period


class ExactRun(StrictModel):
    """The exact solution of a model sampled on a uniform grid over ``periods``."""

    model: ModelParams = ModelParams()
    periods: PositiveFloat = 10.0
    points_per_period: Annotated[int, Field(ge=2, le=1_000_000)] = 400

    @property
    def t_end(self) -> float:
        """End time: periods * 2*pi/omega."""
        return self.periods * self.model.period


class SimulationSettings(StrictModel):
    """Settings shared by every case: duration and integrator."""

    periods: PositiveFloat = 10.0
    integrator: Integrator = "newmark"


class ModelOverrides(StrictModel):
    """Model values that one extra case changes; unset ones are inherited."""

    omega: PositiveFloat | None = None
    f: FiniteFloat | None = None
    h1: NonNegativeFloat | None = None
    h2: NonNegativeFloat | None = None
    x0: FiniteFloat | None = None
    v0: FiniteFloat | None = None


class SimulationOverrides(StrictModel):
    """Simulation settings that one extra case changes."""

    periods: PositiveFloat | None = None
    integrator: Integrator | None = None


class Grid(StrictModel):
    """Every combination of step size and method; step sizes vary slowest."""

    steps_per_period: list[StepsPerPeriod] = [40, 80]
    method: list[Method] = ["conventional", "improved"]


class ExtraCase(StrictModel):
    """One case beyond the grid, with optional name and overrides."""

    name: CaseName | None = None
    steps_per_period: StepsPerPeriod | None = None
    T: PositiveFloat | None = None
    method: Method
    model: ModelOverrides = ModelOverrides()
    simulation: SimulationOverrides = SimulationOverrides()

    @model_validator(mode="after")
    def _one_time_step(self) -> ExtraCase:
        _check_one_time_step(self)
        if self.T is not None and self.name is None:
            raise ValueError("a case given by T needs a name (letters, digits, '_', '-', '.')")
        return self


class CaseList(StrictModel):
    """The cases of a pipeline run: a grid, then extra items."""

    grid: Grid = Grid()
    extra: list[ExtraCase] = []

    @model_validator(mode="after")
    def _unique_ids(self) -> CaseList:
        ids = self.ids()
        if not ids:
            raise ValueError("none given; add cases.grid values or cases.extra items")
        repeated = sorted({i for i in ids if ids.count(i) > 1})
        if repeated:
            raise ValueError(f"case ids must be unique; repeated: {', '.join(repeated)}")
        return self

    def ids(self) -> list[str]:
        """Case ids in figure order: ``n<steps>-<method>`` or the item's name."""
        grid = [f"n{n}-{m}" for n in self.grid.steps_per_period for m in self.grid.method]
        return grid + [x.name or f"n{x.steps_per_period}-{x.method}" for x in self.extra]


class PaperSettings(StrictModel):
    """Whether to compile the PDF: ``auto`` when latexmk is installed."""

    pdf: PdfMode = "auto"


class PipelineConfig(StrictModel):
    """The whole ``config.yaml``; its defaults are the paper's study."""

    model: ModelParams = ModelParams()
    simulation: SimulationSettings = SimulationSettings()
    cases: CaseList = CaseList()
    paper: PaperSettings = PaperSettings()

    def case_list(self) -> dict[str, Case]:
        """Cases by id, in figure order: the grid, then the extra items."""
        shared = self.simulation.model_dump()
        cases = [
            Case(model=self.model, steps_per_period=n, method=method, **shared)
            for n in self.cases.grid.steps_per_period
            for method in self.cases.grid.method
        ]
        for item in self.cases.extra:
            model = self.model.model_dump() | item.model.model_dump(exclude_none=True)
            settings = shared | item.simulation.model_dump(exclude_none=True)
            cases.append(
                Case(
                    model=model,
                    steps_per_period=item.steps_per_period,
                    T=item.T,
                    method=item.method,
                    **settings,
                )
            )
        return dict(zip(self.cases.ids(), cases, strict=True))


class ConfigError(ValueError):
    """An invalid pipeline configuration; the message names every bad key path."""


def load_pipeline_config(values: dict) -> PipelineConfig:
    """Validate a parsed ``config.yaml`` (or a merge of several).

    Raises
    ------
    ConfigError
        With one line per problem, each starting with the full key path.
    """
    try:
        return PipelineConfig.model_validate(values)
    except ValidationError as error:
        raise ConfigError(format_validation_error(error)) from None


def load_config_file(path: str | Path) -> PipelineConfig:
    """Read and validate a YAML config file; missing keys take the paper's defaults.

    Error lines do not repeat ``path``: the caller names the file.
    """
    try:
        values = yaml.safe_load(Path(path).read_text()) or {}
    except (OSError, yaml.YAMLError) as error:
        raise ConfigError("cannot read: " + " ".join(str(error).split())) from None
    if not isinstance(values, dict):
        raise ConfigError("the top level must be a mapping of keys")
    return load_pipeline_config(values)


def config_schema() -> dict:
    """JSON Schema of ``config.yaml``, for editors and for checking by hand."""
    schema = PipelineConfig.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "piperobot config.yaml"
    return schema


def format_validation_error(error: ValidationError, prefix: str = "") -> str:
    """Turn a pydantic error into one readable line per problem.

    Parameters
    ----------
    error : pydantic.ValidationError
        The error raised by ``Model.model_validate``.
    prefix : str
        Key path prepended to every location (e.g. ``"cases.extra[0]"``).

    Returns
    -------
    str
        Lines of the form ``path: message``; an unknown key lists the keys
        that are allowed at that place.
    """
    lines = []
    for item in error.errors(include_url=False):
        path = _join_path(prefix, item["loc"])
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            allowed = _allowed_keys(error.title, item["loc"][:-1])
            message = "unknown key" + (f"; allowed keys: {', '.join(allowed)}" if allowed else "")
        elif item["type"] == "literal_error":
            message = message.replace("Input should be", "must be")
        if not isinstance(item.get("input", {}), dict) and item["type"] != "extra_forbidden":
            message += f" (got {item['input']!r})"
        lines.append(f"{path}: {message}" if path else message)
    return "\n".join(lines)


def _join_path(prefix: str, loc: tuple) -> str:
    path = prefix
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        else:
            path += f".{part}" if path else str(part)
    return path


def _allowed_keys(title: str, loc: tuple) -> list[str]:
    """Field names of the model reached by following ``loc`` from model ``title``."""
    model = next((m for m in _strict_models() if m.__name__ == title), None)
    for part in loc:
        if model is None:
            return []
        if isinstance(part, str):
            model = _nested_model(model.model_fields[part].annotation)
    return list(model.model_fields) if model is not None else []


def _strict_models() -> list[type[StrictModel]]:
    found, todo = [], [StrictModel]
    while todo:
        subclasses = todo.pop().__subclasses__()
        found += subclasses
        todo += subclasses
    return found


def _nested_model(annotation) -> type[BaseModel] | None:
    """Find the model inside an annotation such as ``Grid`` or ``list[ExtraCase]``."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return next((m for m in map(_nested_model, get_args(annotation)) if m), None)
