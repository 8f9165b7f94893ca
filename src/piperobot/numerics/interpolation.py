"""Cubic Hermite interpolation of the displacement between samples (spec section 6)."""

from __future__ import annotations

import math

import numpy as np


def hermite_displacement(t: np.ndarray, x: np.ndarray, v: np.ndarray, t_query: float) -> float:
    """Displacement at ``t_query`` by cubic Hermite interpolation on (x, v).

    The interval is the one whose start is the last sample at or before
    ``t_query`` (the last interval where ``t_query`` is the last sample).
    Returns NaN when ``t_query`` lies outside ``[t[0], t[-1]]``.
    """
    if not t[0] <= t_query <= t[-1]:
        return math.nan
    i = min(int(np.searchsorted(t, t_query, side="right")) - 1, len(t) - 2)
    if t[i + 1] == t[i]:
        return float(x[i])
    return float(hermite_interpolate(t[i], x[i], v[i], t[i + 1], x[i + 1], v[i + 1], t_query))


def hermite_displacements(
    t: np.ndarray, x: np.ndarray, v: np.ndarray, t_query: np.ndarray
) -> np.ndarray:
    """Displacement at each of ``t_query`` by cubic Hermite interpolation on (x, v).

    :func:`hermite_displacement` for many times at once, on the same
    intervals; NaN outside ``[t[0], t[-1]]``. A zero-length interval (a
    sample repeated at a switch) gives its first displacement.
    """
    t_query = np.asarray(t_query, dtype=float)
    i = np.clip(np.searchsorted(t, t_query, side="right") - 1, 0, len(t) - 2)
    t0, t1 = t[i], t[i + 1]
    width = t1 - t0
    safe = np.where(width > 0, t1, t0 + 1.0)
    values = hermite_interpolate(t0, x[i], v[i], safe, x[i + 1], v[i + 1], t_query)
    values = np.where(width > 0, values, x[i])
    return np.where((t_query >= t[0]) & (t_query <= t[-1]), values, np.nan)


def hermite_interpolate(t0, x0, v0, t1, x1, v1, t_query):
    """Cubic Hermite interpolation of x on one interval ``[t0, t1]`` (t1 > t0).

    Works on floats and elementwise on arrays, with the same operations in
    the same order, so both give the same bits.
    """
    h = t1 - t0
    s = (t_query - t0) / h
    one_minus_s = 1.0 - s
    h00 = (1.0 + 2.0 * s) * (one_minus_s * one_minus_s)
    h10 = s * (one_minus_s * one_minus_s)
    h01 = s * s * (3.0 - 2.0 * s)
    h11 = s * s * (s - 1.0)
    return h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1
