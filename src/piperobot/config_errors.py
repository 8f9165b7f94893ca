"""Turning a pydantic validation error into the lines a user reads.

The config reader writes one line per problem, starting with the full key
path (``cases.grid.steps_per_period[1]: ...``); the command line writes one
line naming the option (``--h1: ...``). Both phrase the problem itself the
same way, with :func:`error_message`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, get_args

from pydantic import BaseModel, ValidationError

#: Keys that earlier versions accepted, with what to do instead.
REMOVED_KEYS = {
    "integrator": "removed: Newmark is the only integrator (spec section 2); delete this key",
}
#: Longest excerpt of a bad input that an error line repeats.
MAX_ECHO = 80
#: Bounds of pydantic's comparison errors, in words.
_BOUNDS = {
    "greater_than": ("gt", "greater than"),
    "greater_than_equal": ("ge", "greater than or equal to"),
    "less_than": ("lt", "less than"),
    "less_than_equal": ("le", "less than or equal to"),
}


def format_validation_error(
    error: ValidationError, model: type[BaseModel] | None = None, prefix: str = ""
) -> str:
    """Turn a pydantic error into one readable line per problem.

    Parameters
    ----------
    error : pydantic.ValidationError
        The error raised by ``model.model_validate``.
    model : type of BaseModel, optional
        The model validated, so that an unknown key can list the keys
        allowed at its place.
    prefix : str
        Key path prepended to every location (e.g. ``"cases.extra[0]"``).

    Returns
    -------
    str
        Lines of the form ``path: message``. A repeated input is cut to
        :data:`MAX_ECHO` characters.
    """
    lines = []
    for item in error.errors(include_url=False):
        path = _join_path(prefix, item["loc"])
        message = error_message(item)
        if item["type"] == "extra_forbidden":
            key = item["loc"][-1]
            allowed = allowed_keys(model, item["loc"][:-1]) if model else []
            message = REMOVED_KEYS.get(str(key)) or "unknown key" + (
                f"; allowed keys: {', '.join(allowed)}" if allowed else ""
            )
        elif item["type"] == "literal_error":
            message = message.replace("Input should be", "must be")
        if not isinstance(item.get("input", {}), dict) and item["type"] != "extra_forbidden":
            message += f" (got {short_repr(item['input'])})"
        lines.append(f"{path}: {message}" if path else message)
    return "\n".join(lines)


def option_error(error: ValidationError, options: Mapping[str, str], whole_run: str) -> str:
    """Phrase the first problem of ``error`` as one line naming a command-line option.

    Parameters
    ----------
    error : pydantic.ValidationError
        The error of validating the command's values.
    options : mapping of str to str
        The option of each field (``{"h1": "--h1", ...}``).
    whole_run : str
        The options a check of the whole run (e.g. the step limit) is about.
    """
    item = error.errors(include_url=False)[0]
    field = next((str(p) for p in reversed(item["loc"]) if isinstance(p, str)), "")
    option = options.get(field) or whole_run
    message = error_message(item).replace("Input should be", "must be")
    shown = field and not isinstance(item.get("input"), dict)
    got = f" (got {short_repr(item['input'])})" if shown else ""
    return f"{option}: {message}{got}"


def error_message(item: Mapping[str, Any]) -> str:
    """Phrase one pydantic error item, with bounds written as ``1e+100``."""
    if item["type"] in _BOUNDS:
        key, words = _BOUNDS[item["type"]]
        bound = item.get("ctx", {}).get(key)
        if isinstance(bound, int):
            return f"Input should be {words} {bound}"
        if isinstance(bound, float):
            return f"Input should be {words} {bound:g}"
    return str(item["msg"]).removeprefix("Value error, ")


def short_repr(value: object) -> str:
    """``repr(value)`` cut to :data:`MAX_ECHO` characters."""
    if isinstance(value, list | tuple | dict) and len(value) > MAX_ECHO:
        return f"a {type(value).__name__} of {len(value)} items"
    text = repr(value)
    return text if len(text) <= MAX_ECHO else text[: MAX_ECHO - 3] + "..."


def _join_path(prefix: str, loc: tuple) -> str:
    path = prefix
    for part in loc:
        if isinstance(part, int):
            path += f"[{part}]"
        else:
            path += f".{part}" if path else str(part)
    return path


def allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    """Field names of the model reached by following ``loc`` from ``model``."""
    current: type[BaseModel] | None = model
    for part in loc:
        if current is None:
            return []
        if isinstance(part, str):
            field = current.model_fields.get(part)
            current = _nested_model(field.annotation) if field else None
    return list(current.model_fields) if current is not None else []


def _nested_model(annotation: Any) -> type[BaseModel] | None:
    """Find the model inside an annotation such as ``Grid`` or ``list[ExtraCase]``."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return next((m for m in map(_nested_model, get_args(annotation)) if m), None)
