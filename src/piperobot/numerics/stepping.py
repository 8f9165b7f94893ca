"""The steps of a run: the last-step merge rule, in one place (a leaf: no package imports).

Every loop takes full steps of length T and shortens the last one to end at
t_end. A full step that would stop closer than :data:`MERGE_FRACTION` of T
short of t_end is merged into the last step, so rounding in t never leaves a
vanishing last step. The loops of :mod:`piperobot.numerics.methods` and
:mod:`piperobot.numerics.batch` stop their full steps at
:func:`last_full_start`; :func:`full_steps` counts the steps they take, for
the step limit of :class:`piperobot.config.Case`; :func:`step_offset` says
where a time falls inside its step (the studies' switch offsets).
"""

from __future__ import annotations

import math

#: Fraction of T within which a full step ending short of t_end is merged into the last step.
MERGE_FRACTION = 1e-9


def last_full_start(t_end, T):
    """Latest start of a full step: one starting later is the last step, merged up to t_end.

    Floats or arrays. A full step that would end within ``MERGE_FRACTION * T``
    of t_end would leave a vanishing last step, so it is merged into it.
    """
    return t_end - T - MERGE_FRACTION * T


def full_steps(t_end: float, T: float) -> float:
    """Count the steps of length T that reach ``t_end``, as the stepping loop takes them.

    The last step is shortened to end at t_end, and a full step ending within
    :data:`MERGE_FRACTION` of T of t_end is merged into it, so t_end = N T
    takes N steps even where rounding makes t_end / T a hair above N.
    Infinite where t_end / T overflows. (The improved method adds a reduced
    step at each switch on top of these.)
    """
    ratio = t_end / T
    return max(1, math.ceil(ratio - MERGE_FRACTION)) if math.isfinite(ratio) else math.inf


def step_offset(t: float, T: float) -> float:
    """Position of time ``t`` inside its step, steps of length ``T`` counted from 0.

    Parameters
    ----------
    t : float
        A time, or NaN.
    T : float
        The step length.

    Returns
    -------
    float
        The offset in [0, 1) of ``t`` in its step, as a fraction of T; NaN for NaN.
    """
    if math.isnan(t):
        return math.nan
    steps = t / T
    return float(steps - math.floor(steps))
