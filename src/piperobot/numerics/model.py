"""Forcing and friction law of the pipe robot (spec section 1, eqs 1-4).

Nothing here steps in time: the integrators and the exact solution both
build on these definitions.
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


@overload
def friction_coefficient(p: ModelParams, v: float, a: float) -> float: ...
@overload
def friction_coefficient(p: ModelParams, v: np.ndarray, a: np.ndarray) -> np.ndarray: ...
def friction_coefficient(p, v, a):
    """Coefficient 2h of law (4) at one state (a float) or at arrays of states (an array).

    2*h2 where :func:`forward_phase` holds, 2*h1 elsewhere.
    """
    forward = forward_phase(v, a)
    if np.ndim(forward) == 0:
        return 2.0 * p.h2 if forward else 2.0 * p.h1
    return np.where(forward, 2.0 * p.h2, 2.0 * p.h1)


def quasi_static_velocity(f: float, h1: float, h2: float) -> float:
    """Mean velocity of the robot as omega -> 0: (|f|/pi) (1/(2 h2) - 1/(2 h1)).

    At very slow forcing the velocity follows the force, v = f sin(wt) / 2h,
    with 2h = 2 h2 while it is positive and 2 h1 while it is negative; its
    mean over a period is the expression above (spec section 9 writes it for
    f > 0; the sign of f only shifts the phase). Infinite for h2 = 0, minus
    infinity for h1 = 0 < h2.
    """
    forward = math.inf if h2 == 0.0 else 1.0 / (2.0 * h2)
    backward = math.inf if h1 == 0.0 else 1.0 / (2.0 * h1)
    if math.isinf(forward) and math.isinf(backward):
        return math.nan
    return abs(f) / math.pi * (forward - backward)
