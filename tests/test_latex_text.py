"""LaTeX building blocks (latex.text): numbers, escapes, macro files."""

import math
import re
from decimal import Decimal

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from quickloop import examples

from piperobot.latex.text import format_number


def test_numbers_in_tables_have_three_significant_digits():
    assert format_number(34.70478163939056, "num3") == "34.7"
    assert format_number(0.0014950079, "sci") == r"\ensuremath{1.50\times10^{-3}}"
    assert format_number(0.2316855, "sci") == "0.232"
    assert format_number(-0.01911, "sci") == r"\ensuremath{-0.0191}"
    assert format_number(math.nan) == "---"


@pytest.mark.parametrize("kind", ["num", "num3", "sig", "sci"])
@settings(max_examples=examples(300), deadline=None)
@given(value=st.floats(allow_nan=False, allow_infinity=False))
def test_every_finite_number_formats_to_its_digits(kind, value):
    text = format_number(value, kind)
    assert text and not re.search(r"\de[+-]?\d", text)  # never Python's 1e+06
    # what the text says is the value to the digits of its kind
    plain = text.removeprefix(r"\ensuremath{").removesuffix("}")
    mantissa, _, exponent = plain.partition(r"\times10^")
    power = int(exponent.strip("{}") or 0)
    # compare mantissas (in decimal: 1.80e308 and 2.2e-309 lie beyond a float's range)
    scaled = float(Decimal(value).scaleb(-power))
    digits = 6 if kind in ("num", "sig") else 3
    assert float(mantissa) == pytest.approx(scaled, rel=10.0 ** (1 - digits))


@pytest.mark.parametrize("kind", ["num", "num3", "sig", "sci"])
@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize(
    "size", [0.01, 0.0099999, 999.4999, 999.5, 999.9, 999.96, 999.99999, 1000.0, 1e100]
)
def test_the_boundaries_of_the_forms(kind, sign, size):
    value = sign * size
    text = format_number(value, kind)
    rounds_to_1000 = size >= 999.5 and kind in ("num3", "sci")
    if kind in ("num", "sig") and size < 1e6 or 0.01 <= size < 999.5:
        assert r"\times" not in text  # a plain decimal
    if rounds_to_1000 and size < 1e100:
        assert text.endswith(r"1.00\times10^{3}}")
    assert text.startswith(r"\ensuremath{-") == (sign < 0)


def test_missing_values_print_as_a_dash_and_infinities_as_infinity():
    assert format_number(None) == "---" == format_number(math.nan, "sci")
    assert format_number(math.inf, "sci") == r"\ensuremath{\infty}"
    assert format_number(-math.inf) == r"\ensuremath{-\infty}"
    assert format_number(0.0, "sci") == "0" and format_number(0.0, "num3") == "0.00"
