"""Forcing and friction law of the pipe robot (spec section 1, eqs 1-4).

Nothing here steps in time: the integrators and the exact solution both
build on these definitions.
"""

from __future__ import annotations

import numpy as np

from piperobot.config import ModelParams


def forcing(p: ModelParams, t):
    """Right-hand side f sin(w t) of eq (1), at one time or an array of times."""
    return p.f * np.sin(p.omega * np.asarray(t, dtype=np.float64))


def friction_coefficient(p: ModelParams, v: float, a: float) -> float:
    """Coefficient 2h of the improved law (4).

    2*h2 when v > 0, or when v = 0 and a > 0; 2*h1 otherwise. For v != 0
    this equals the conventional law (2).
    """
    if v > 0.0 or (v == 0.0 and a > 0.0):
        return 2.0 * p.h2
    return 2.0 * p.h1


def friction_coefficients(p: ModelParams, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Vectorised :func:`friction_coefficient` over arrays of states."""
    forward = (v > 0.0) | ((v == 0.0) & (a > 0.0))
    return np.where(forward, 2.0 * p.h2, 2.0 * p.h1)
