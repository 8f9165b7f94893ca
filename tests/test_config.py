import math

import pytest
from pydantic import ValidationError

from piperobot.config import Case, ModelParams, format_validation_error


def _message(model, values):
    with pytest.raises(ValidationError) as info:
        model.model_validate(values)
    return format_validation_error(info.value)


def test_paper_defaults():
    case = Case(steps_per_period=40)
    assert case.model == ModelParams(omega=1.0, f=1.0, h1=1.0, h2=0.1, x0=0.0, v0=0.0)
    assert case.time_step == 2 * math.pi / 40
    assert case.t_end == 10 * 2 * math.pi
    assert case.method == "improved"


@pytest.mark.parametrize("field", ["omega", "f", "h1", "h2", "x0", "v0"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_model_values_are_rejected(field, bad):
    message = _message(Case, {"steps_per_period": 40, "model": {field: bad}})
    assert message.startswith(f"model.{field}: ")
    assert "finite" in message


@pytest.mark.parametrize(
    "values, path, allowed",
    [
        ({"model": {"omega": 0.0}}, "model.omega", "greater than or equal to 1e-100"),
        ({"model": {"h1": -0.5}}, "model.h1", "greater than or equal to 0"),
        ({"model": {"h2": -1e-9}}, "model.h2", "greater than or equal to 0"),
        ({"steps_per_period": 0}, "steps_per_period", "greater than 0"),
        ({"steps_per_period": 2.5}, "steps_per_period", "integer"),
        ({"periods": -1}, "periods", "greater than 0"),
        ({"method": "better"}, "method", "'conventional' or 'improved'"),
        ({"integrator": "newmark"}, "integrator", "removed: Newmark is the only integrator"),
        ({"steps_per_period": True}, "steps_per_period", "valid integer"),
        ({"steps_per_period": "40"}, "steps_per_period", "valid integer"),
        ({"model": {"h1": True}}, "model.h1", "valid number"),
        ({"periods": 1e9}, "periods", "less than or equal to 100000"),
        ({"model": {"f": 1e308}}, "model.f", "less than or equal to 1e+100"),
    ],
)
def test_bad_values_name_the_field_and_what_is_allowed(values, path, allowed):
    values = {"steps_per_period": 40, **values}
    message = _message(Case, values)
    assert message.startswith(f"{path}: ")
    assert allowed in message


def test_unknown_keys_are_rejected_with_the_allowed_ones():
    message = _message(Case, {"steps_per_period": 40, "model": {"omgea": 1.0}})
    assert message.startswith("model.omgea: unknown key")
    assert "omega, f, h1, h2, x0, v0" in message
    message = _message(Case, {"steps_per_period": 40, "mehtod": "improved"})
    assert message.startswith("mehtod: unknown key")
    assert "method" in message


@pytest.mark.parametrize("values", [{}, {"steps_per_period": 40, "T": 0.1}])
def test_exactly_one_time_step(values):
    assert "exactly one of steps_per_period" in _message(Case, values)


def test_time_step_given_directly():
    assert Case(T=0.25).time_step == 0.25
    assert "T: " in _message(Case, {"T": 0.0})
