"""Validated descriptions of the model and of one simulation case.

This module is the one place that knows which inputs are admissible
(spec section 1). Every model forbids unknown keys, so a typo such as
``omgea`` is an error rather than a silently ignored value, and every
float must be finite.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

Method = Literal["conventional", "improved"]
Integrator = Literal["newmark"]

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]


class StrictModel(BaseModel):
    """Base class: unknown keys are rejected, values are checked on assignment."""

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


class Case(StrictModel):
    """One simulation: model, time step, friction method and duration.

    Give exactly one of ``steps_per_period`` (T = period / steps_per_period)
    or ``T`` (the time step itself).
    """

    model: ModelParams = ModelParams()
    steps_per_period: Annotated[int, Field(gt=0, le=10_000_000)] | None = None
    T: PositiveFloat | None = None
    method: Method = "improved"
    integrator: Integrator = "newmark"
    periods: PositiveFloat = 10.0

    @model_validator(mode="after")
    def _one_time_step(self) -> Case:
        if (self.steps_per_period is None) == (self.T is None):
            raise ValueError(
                "give exactly one of steps_per_period (a positive integer) "
                "or T (a positive time step)"
            )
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
        message = item["msg"]
        if item["type"] == "extra_forbidden":
            allowed = _allowed_keys(error.title, item["loc"][:-1])
            message = "unknown key" + (f"; allowed keys: {', '.join(allowed)}" if allowed else "")
        elif item["type"] == "literal_error":
            message = message.replace("Input should be", "must be")
        if "input" in item and item["type"] not in ("extra_forbidden", "missing"):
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


_MODELS: dict[str, type[BaseModel]] = {
    "ModelParams": ModelParams,
    "Case": Case,
    "ExactRun": ExactRun,
}


def _allowed_keys(title: str, loc: tuple) -> list[str]:
    """Field names of the model found by following ``loc`` from model ``title``."""
    model = _MODELS.get(title)
    for part in loc:
        if model is None or isinstance(part, int):
            return []
        annotation = model.model_fields[part].annotation
        model = annotation if isinstance(annotation, type) else None
    return list(model.model_fields) if model is not None else []
