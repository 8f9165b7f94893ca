"""Pydantic errors phrased as the lines a user reads (config_errors), and --config text typed."""

import math

import pytest
from messages import validation_message

from piperobot.config import Case
from piperobot.configfile import retype_cli_values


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


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("0.2", 0.2),
        ("1.0e-1", 0.1),
        ("1e-3", 1e-3),
        ("-5", -5),
        ("+7", 7),
        ("007", 7),
        ("0x1f", 31),
        ("0o17", 15),
        ("true", True),
        ("False", False),
        ("null", None),
        (".inf", math.inf),
        ("-.Inf", -math.inf),
        # YAML 1.1's words and forms stay text in YAML 1.2's core schema
        ("yes", "yes"),
        ("on", "on"),
        ("1:20", "1:20"),
        ("0.2.1", "0.2.1"),
        ("n40-improved", "n40-improved"),
        ("", ""),
    ],
)
def test_config_text_is_typed_by_yaml_1_2_core(text, value):
    typed = retype_cli_values({"model": {"h1": text}, "cases": {"extra": [{"name": text}]}})
    assert typed["model"]["h1"] == value and type(typed["model"]["h1"]) is type(value)
    assert typed["cases"]["extra"][0]["name"] == value


def test_config_nan_text_is_a_float_and_typed_values_stay_as_they_are():
    assert math.isnan(retype_cli_values(".nan"))
    assert retype_cli_values({"paper": {"pdf": "never"}, "n": 3, "x": 0.5}) == {
        "paper": {"pdf": "never"},
        "n": 3,
        "x": 0.5,
    }
