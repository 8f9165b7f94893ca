"""The forcing and the friction law (numerics.model)."""

import math

import numpy as np
import pytest

from piperobot.config import ModelParams
from piperobot.numerics.model import forward_phase, friction_coefficient, quasi_static_velocity


def test_quasi_static_limit_uses_the_size_of_the_force():
    assert quasi_static_velocity(1.0, 1.0, 0.1) == pytest.approx((5 - 0.5) / math.pi)
    assert quasi_static_velocity(-1.0, 1.0, 0.1) == quasi_static_velocity(1.0, 1.0, 0.1)
    assert quasi_static_velocity(1.0, 1.0, 0.0) == math.inf


@pytest.mark.parametrize(
    "v, a, forward",
    [
        (0.5, -3.0, True),
        (-0.5, 3.0, False),
        (0.0, 1e-300, True),
        (0.0, 0.0, False),
        (0.0, -1.0, False),
    ],
)
def test_law_4_on_floats_and_on_arrays_alike(v, a, forward):
    p = ModelParams(h1=0.7, h2=0.2)
    assert forward_phase(v, a) == forward
    expected = 2 * p.h2 if forward else 2 * p.h1
    coefficient = friction_coefficient(p, v, a)
    assert isinstance(coefficient, float) and coefficient == expected
    # the same law elementwise, in the middle of an array of other states
    vs, as_ = np.array([1.0, v, -1.0]), np.array([0.0, a, 0.0])
    assert forward_phase(vs, as_).tolist() == [True, forward, False]
    assert friction_coefficient(p, vs, as_).tolist() == [2 * p.h2, expected, 2 * p.h1]


def test_law_4_is_law_2_away_from_rest():
    rng = np.random.default_rng(1)
    v, a = rng.normal(size=(2, 1000))
    assert np.array_equal(forward_phase(v, a), v > 0)
