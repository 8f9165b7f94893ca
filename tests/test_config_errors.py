"""Pydantic errors phrased as the lines a user reads (config_errors)."""

import pytest
from messages import validation_message

from piperobot.config import Case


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
    message = validation_message(Case, values)
    assert message.startswith(f"{path}: ")
    assert allowed in message


def test_unknown_keys_are_rejected_with_the_allowed_ones():
    message = validation_message(Case, {"steps_per_period": 40, "model": {"omgea": 1.0}})
    assert message.startswith("model.omgea: unknown key")
    assert "omega, f, h1, h2, x0, v0" in message
    message = validation_message(Case, {"steps_per_period": 40, "mehtod": "improved"})
    assert message.startswith("mehtod: unknown key")
    assert "method" in message
