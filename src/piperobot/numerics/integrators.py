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


def newmark_stepper(s: Value, c: Value) -> Callable[..., tuple[Value, Value, Value]]:
    """Return the Newmark step (beta = 1/4, gamma = 1/2) of length ``s`` with coefficient ``c``.

    The factors that depend on ``s`` and ``c`` alone are computed here once,
    so a loop of equal steps pays only for the update itself. They are the
    spec's subexpressions, evaluated in the same order as the formulas of
    section 2, so the results equal those formulas to the last bit.

    Parameters
    ----------
    s : float or ndarray
        Step length.
    c : float or ndarray
        Friction coefficient 2h, held over the step.

    Returns
    -------
    callable
        ``step(x0, v0, a0, force1) -> (x1, v1, a1)``: the state at the end
        of a step that starts from displacement, velocity and acceleration
        ``(x0, v0, a0)``, where ``force1`` is the forcing f sin(w t1) at the
        step's end t1 = t0 + s. Floats and arrays (one entry per case) mix
        by numpy broadcasting.
    """
    predictor_factor = (1.0 - GAMMA) * s
    denominator = 1.0 + GAMMA * s * c
    s_squared = s * s

    def step(x0: Value, v0: Value, a0: Value, force1: Value) -> tuple[Value, Value, Value]:
        a1 = (force1 - c * (v0 + predictor_factor * a0)) / denominator
        v1 = v0 + s * ((1.0 - GAMMA) * a0 + GAMMA * a1)
        x1 = x0 + s * v0 + s_squared * ((0.5 - BETA) * a0 + BETA * a1)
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
