"""One time step of x'' + c x' = f sin(w t) with c held constant, and the reduced step.

The Newmark step of spec section 2 is written once, in
:func:`newmark_stepper`; :func:`newmark_step` is the same step as one call.
The reduced step of the improved method (eqs 9-12) is written once, in
:func:`reduced_step`.
The caller supplies the forcing at the end of the step, so the same code
advances one case on Python floats (forcing from ``math.sin``) or many
cases at once on numpy arrays (forcing from ``np.sin``). Newmark is the only
integrator, and no option names one; another would add its step here, an
option to choose it, and its tests.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import numpy as np

# Newmark's average-acceleration parameters (spec section 2).
BETA = 0.25
GAMMA = 0.5

#: A float, or an array with one entry per case.
Value = TypeVar("Value", float, np.ndarray)


def newmark_factors(s: Value, c: Value) -> tuple[Value, Value, Value]:
    """Return the factors of a Newmark step that depend on ``s`` and ``c`` alone.

    ``((1 - gamma) s, 1 + gamma s c, beta s^2)``, each evaluated as the
    formulas of spec section 2 write it.
    """
    return (1.0 - GAMMA) * s, 1.0 + GAMMA * s * c, BETA * (s * s)


def newmark_stepper(
    s: Value, c: Value, factors: tuple[Value, Value, Value] | None = None
) -> Callable[..., tuple[Value, Value, Value]]:
    """Return the Newmark step (beta = 1/4, gamma = 1/2) of length ``s`` with coefficient ``c``.

    The factors that depend on ``s`` and ``c`` alone (:func:`newmark_factors`)
    are computed once, here or by the caller, so a loop of equal steps pays
    only for the update itself.

    The update takes 12 operations where the formulas of spec section 2, as
    written, take 17, and gives the same bits. With gamma = 1 - gamma = 1/2
    and 1/2 - beta = beta = 1/4, both weighted sums of the accelerations are
    a power of two times a0 + a1; a product with a power of two is exact, so
    ``s (a0/2 + a1/2)`` equals ``(s/2) (a0 + a1)`` and
    ``s^2 (a0/4 + a1/4)`` equals ``(s^2/4) (a0 + a1)`` to the last bit
    (unless an acceleration is subnormal, below 2.2e-308, or a0 + a1
    overflows). Another beta or gamma would need the formulas as written.

    The update is written in augmented assignments: on floats they are the
    plain arithmetic, on arrays they work in place, so a step on arrays
    allocates two results and two temporaries instead of one array per
    operation (an allocation of a large array can cost as much as the
    operation). An array ``force1`` is overwritten: it becomes ``a1``.

    Parameters
    ----------
    s : float or ndarray
        Step length.
    c : float or ndarray
        Friction coefficient 2h, held over the step.
    factors : tuple, optional
        ``newmark_factors(s, c)``, when the caller keeps them (the batch
        solver keeps them per case and renews them only where c changes).

    Returns
    -------
    callable
        ``step(x0, v0, a0, force1) -> (x1, v1, a1)``: the state at the end
        of a step that starts from displacement, velocity and acceleration
        ``(x0, v0, a0)``, where ``force1`` is the forcing f sin(w t1) at the
        step's end t1 = t0 + s. Floats and arrays (one entry per case) mix
        by numpy broadcasting.
    """
    if factors is None:
        factors = newmark_factors(s, c)
    predictor_factor, denominator, beta_s_squared = factors

    def step(x0: Value, v0: Value, a0: Value, force1: Value) -> tuple[Value, Value, Value]:
        # a1 = (force1 - c (v0 + (1 - gamma) s a0)) / (1 + gamma s c)
        friction = predictor_factor * a0
        friction += v0
        friction *= c
        a1 = force1
        a1 -= friction
        a1 /= denominator
        # (1 - gamma) a0 + gamma a1 and (1/2 - beta) a0 + beta a1, up to a power of two
        both = a0 + a1
        # v1 = v0 + s ((1 - gamma) a0 + gamma a1)
        v1 = predictor_factor * both
        v1 += v0
        # x1 = x0 + s v0 + s^2 ((1/2 - beta) a0 + beta a1)
        x1 = s * v0
        x1 += x0
        both *= beta_s_squared
        x1 += both
        return x1, v1, a1

    return step


def newmark_step(
    x0: Value, v0: Value, a0: Value, s: Value, c: Value, force1: Value
) -> tuple[Value, Value, Value]:
    """Advance one Newmark step (beta = 1/4, gamma = 1/2), spec section 2.

    Parameters
    ----------
    x0, v0, a0 : float or ndarray
        Displacement, velocity and acceleration at the start of the step.
    s : float or ndarray
        Step length.
    c : float or ndarray
        Friction coefficient 2h, held over the step.
    force1 : float or ndarray
        Forcing f sin(w t1) at the end of the step, t1 = t0 + s.

    Returns
    -------
    tuple
        ``(x1, v1, a1)`` at the end of the step: with t1 = t0 + s,

        a1 = (force1 - c (v0 + (1 - gamma) s a0)) / (1 + gamma s c),
        v1 = v0 + s ((1 - gamma) a0 + gamma a1),
        x1 = x0 + s v0 + s^2 ((1/2 - beta) a0 + beta a1).
    """
    if isinstance(force1, np.ndarray):
        force1 = force1.copy()  # the step overwrites an array force1
    return newmark_stepper(s, c)(x0, v0, a0, force1)


def reduced_step(
    t0: Value, x0: Value, v0: Value, a0: Value, s: Value, x1: Value, v1: Value, a1: Value
) -> tuple[Value, Value, float, Value]:
    """Shorten a step across which v changes sign so that it ends where v = 0 (eqs 9-12).

    Parameters
    ----------
    t0, x0, v0, a0 : float or ndarray
        State at the start of the step.
    s : float or ndarray
        Length of the full step that was taken.
    x1, v1, a1 : float or ndarray
        State at the end of the full step; v1 has the other sign than v0.

    Returns
    -------
    tuple
        ``(t, x, v, a)`` at the end of the reduced step of length
        Tr = -v0 / (v1 - v0) s (eq 9): x and a interpolated linearly
        (eqs 10, 12), and v = 0.0 exactly (eq 11), a float that broadcasts
        into an array.
    """
    Tr = -v0 / (v1 - v0) * s  # eq (9)
    x = x0 + (x1 - x0) * Tr / s  # eq (10)
    a = a0 + (a1 - a0) * Tr / s  # eq (12)
    return t0 + Tr, x, 0.0, a  # eq (11): v = 0
