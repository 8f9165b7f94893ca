"""The Newmark step and the reduced step (numerics.integrators)."""

import math

import numpy as np
import pytest

from piperobot.numerics.integrators import newmark_step, reduced_step


def test_newmark_step_follows_the_spec_formulas():
    t0, x0, v0, a0, s, c, f, w = 0.3, 0.1, -0.2, 0.4, 0.05, 1.7, 1.2, 0.9
    t1 = t0 + s
    x1, v1, a1 = newmark_step(x0, v0, a0, s, c, f * math.sin(w * t1))
    assert a1 == pytest.approx(
        (f * math.sin(w * t1) - c * (v0 + 0.5 * s * a0)) / (1 + 0.5 * s * c), rel=1e-15
    )
    assert v1 == pytest.approx(v0 + s * (0.5 * a0 + 0.5 * a1), rel=1e-15)
    assert x1 == pytest.approx(x0 + s * v0 + s * s * 0.25 * (a0 + a1), rel=1e-15)
    # average acceleration satisfies eq (1) at the end of the step
    assert a1 + c * v1 == pytest.approx(f * math.sin(w * t1), abs=1e-15)


def test_newmark_step_on_arrays_equals_the_scalar_step():
    rng = np.random.default_rng(3)
    x0, v0, a0, force1 = rng.normal(size=(4, 50))
    s, c = rng.uniform(0.01, 0.5, 50), rng.uniform(0.0, 3.0, 50)
    arrays = newmark_step(x0, v0, a0, s, c, force1)
    scalars = [
        newmark_step(*map(float, args)) for args in zip(x0, v0, a0, s, c, force1, strict=True)
    ]
    # the same operations in the same order: equal to the last bit
    assert np.array_equal(np.array(arrays), np.array(scalars).T)


def test_reduced_step_ends_at_the_zero_of_the_interpolated_velocity():
    t0, x0, v0, a0, s, x1, v1, a1 = 1.0, 0.2, -0.3, 0.9, 0.1, 0.19, 0.6, 0.7
    t, x, v, a = reduced_step(t0, x0, v0, a0, s, x1, v1, a1)
    fraction = (t - t0) / s
    assert fraction == pytest.approx(1 / 3, rel=1e-15)  # eq (9): -v0 / (v1 - v0)
    # eqs (10)-(12): x and a linear in the fraction of the step, v exactly 0
    assert x == pytest.approx(x0 + (x1 - x0) * fraction, rel=1e-15)
    assert a == pytest.approx(a0 + (a1 - a0) * fraction, rel=1e-15)
    assert v == 0.0 and math.copysign(1.0, v) == 1.0  # +0.0, whatever the sign of v0


def test_reduced_step_on_arrays_equals_the_scalar_step():
    rng = np.random.default_rng(5)
    t0, x0, a0, x1, a1 = rng.normal(size=(5, 40))
    v0, v1 = -rng.uniform(0.1, 1, 40), rng.uniform(0.1, 1, 40)
    s = rng.uniform(0.01, 0.5, 40)
    t, x, v, a = reduced_step(t0, x0, v0, a0, s, x1, v1, a1)
    for k in range(40):
        scalar = reduced_step(*(float(q[k]) for q in (t0, x0, v0, a0, s, x1, v1, a1)))
        assert (t[k], x[k], v, a[k]) == scalar


def test_the_step_gives_the_bits_of_the_spec_formulas_as_written():
    # the package takes 12 operations where the formulas of spec section 2
    # take 17; the weights 1/2 and 1/4 are powers of two, so the results are
    # the same to the last bit wherever nothing is subnormal or overflows
    rng = np.random.default_rng(11)
    n = 200_000
    x0, v0, a0, force1 = rng.normal(size=(4, n)) * 10.0 ** rng.uniform(-100, 100, size=(4, n))
    s, c = 10.0 ** rng.uniform(-6, 1, n), rng.uniform(0.0, 50.0, n)
    gamma, beta = 0.5, 0.25
    a1 = (force1 - c * (v0 + (1 - gamma) * s * a0)) / (1 + gamma * s * c)
    v1 = v0 + s * ((1 - gamma) * a0 + gamma * a1)
    x1 = x0 + s * v0 + s * s * ((0.5 - beta) * a0 + beta * a1)
    ours = newmark_step(x0, v0, a0, s, c, force1)
    for got, spec in zip(ours, (x1, v1, a1), strict=True):
        assert np.array_equal(got, spec)
    # and on floats, case by case
    for k in range(0, n, 997):
        args = (float(q[k]) for q in (x0, v0, a0, s, c, force1))
        assert newmark_step(*args) == (x1[k], v1[k], a1[k])
