"""Forcing and friction law of the pipe robot (spec section 1, eqs 1-4).

Nothing here steps in time: the integrators and the exact solution both
build on these definitions. The two rules at rest are written here once,
for floats and elementwise for arrays:

- law (4), :func:`forward_phase`: the coefficient of a Newmark step from
  (v, a); at v = 0 and a = 0 it gives 2 h1, the paper's rule for the first
  step. The stepping loops (``methods``, ``batch``) and the force-law
  residual of ``metrics`` use it.
- the direction from rest, :func:`moves_forward`: where the motion goes
  from velocity v at t, by the sign of v, or at rest of the acceleration
  f sin(wt), or where that vanishes of its derivative f w cos(wt)
  (:func:`rest_direction`). The exact solution (``phases``, for one run and
  for the period maps of ``steady``) and the event-located solvers of
  ``studies.workprecision`` use it.
"""

from __future__ import annotations

import math
from typing import overload

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.integrators import Value


def forcing(p: ModelParams, t):
    """Right-hand side f sin(w t) of eq (1), at one time or an array of times."""
    return p.f * np.sin(p.omega * np.asarray(t, dtype=np.float64))


def forward_phase(v: Value, a: Value) -> Value:
    """Whether law (4) picks the forward coefficient 2 h2: v > 0, or v = 0 and a > 0.

    The one place the law is written. Works on floats (returns a bool) and
    elementwise on arrays (returns a bool array); for v != 0 it is law (2).
    """
    return (v > 0.0) | ((v == 0.0) & (a > 0.0))


def rest_direction(f, omega, t):
    """Return a number whose sign the velocity takes just after rest at ``t``.

    The acceleration at rest, f sin(w t); where that is zero, its derivative
    f w cos(w t) (spec section 5). Floats or elementwise on arrays (``f``,
    ``omega`` and ``t`` broadcast together); the result is an ndarray (0-d
    for floats).
    """
    a = f * np.sin(omega * t)
    return np.where(a != 0.0, a, f * omega * np.cos(omega * t))


def moves_forward(v, f, omega, t):
    """Whether motion from velocity ``v`` at ``t`` goes forward: the direction from rest.

    v > 0, or v = 0 and :func:`rest_direction` > 0: law (4) with the
    derivative of the force standing in for a where a vanishes, so that a
    motion from rest at a zero of the force leaves it the way the force
    turns (law (4) itself gives 2 h1 there). Floats (returns a numpy bool)
    or elementwise on arrays.
    """
    return forward_phase(v, rest_direction(f, omega, t))


def phase_coefficients(h1, h2):
    """Return the coefficients 2h of the two phases, ``(2 h2, 2 h1)``: forward, backward.

    The one place they are formed; floats or arrays of h1 and h2.
    """
    return 2.0 * h2, 2.0 * h1


@overload
def friction_coefficient(p: ModelParams, v: float, a: float) -> float: ...
@overload
def friction_coefficient(p: ModelParams, v: np.ndarray, a: np.ndarray) -> np.ndarray: ...
def friction_coefficient(p, v, a):
    """Coefficient 2h of law (4) at one state (a float) or at arrays of states (an array).

    2*h2 where :func:`forward_phase` holds, 2*h1 elsewhere.
    """
    forward = forward_phase(v, a)
    c_forward, c_backward = phase_coefficients(p.h1, p.h2)
    if np.ndim(forward) == 0:
        return c_forward if forward else c_backward
    return np.where(forward, c_forward, c_backward)


def quasi_static_velocity(f: float, h1: float, h2: float) -> float:
    """Mean velocity of the robot as omega -> 0: (|f|/pi) (1/(2 h2) - 1/(2 h1)).

    At very slow forcing the velocity follows the force, v = f sin(wt) / 2h,
    with 2h = 2 h2 while it is positive and 2 h1 while it is negative; its
    mean over a period is the expression above (spec section 9 writes it for
    f > 0; the sign of f only shifts the phase). Infinite for h2 = 0, minus
    infinity for h1 = 0 < h2.
    """
    c_forward, c_backward = phase_coefficients(h1, h2)
    forward = math.inf if h2 == 0.0 else 1.0 / c_forward
    backward = math.inf if h1 == 0.0 else 1.0 / c_backward
    if math.isinf(forward) and math.isinf(backward):
        return math.nan
    return abs(f) / math.pi * (forward - backward)
