"""Cubic Hermite interpolation between samples (numerics.interpolation)."""

import math

import numpy as np
import pytest

from piperobot.metrics import (
    hermite_displacement,
)


def test_hermite_is_exact_for_cubics():
    t = np.array([0.0, 0.4, 1.1, 2.0])
    x = t**3 - 2 * t**2 + 0.5
    v = 3 * t**2 - 4 * t
    for q in (0.0, 0.2, 0.9, 1.7, 2.0):
        assert hermite_displacement(t, x, v, q) == pytest.approx(q**3 - 2 * q**2 + 0.5, abs=1e-14)
    assert math.isnan(hermite_displacement(t, x, v, -0.1))
