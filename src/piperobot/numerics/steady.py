"""Exact drift per period from the period map of the velocity (spec section 9).

The displacement does not enter eqs (1)-(2), and the forcing repeats every
period P = 2*pi/w, so the motion over one period depends on the velocity at
its start alone: the period map F takes v(kP) to v((k+1)P), and the same
period also yields the displacement gained, dx(v). Both come from the
closed-form phases of :mod:`piperobot.numerics.exact` over one period started at
t = 0. F is increasing (solutions of a one-dimensional equation cannot
cross), with slope exp(-integral of 2h over the period) in (0, 1] (the
switches add nothing: at v = 0 the two phases share v' = f sin(wt)). Its
fixed point, found by a bracketed Newton iteration in a few evaluations,
is the periodic orbit; iterating F from v0 gives the transient.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.exact import iter_phases, phase_state, solve_exact

#: The fixed point is accepted once the Newton correction is below this
#: fraction of the velocity scale (rounding in F is about 1e-16 of it, and
#: the correction divides that by 1 - slope), or once F moves v by no more
#: than its own rounding, ROUNDING_ULPS units of the scale: near an
#: undamped phase the slope tends to 1 and the correction is all noise.
FIXED_POINT_RTOL = 1e-13
ROUNDING_ULPS = 4
#: Bracketed Newton converges in a handful of steps where F contracts; near
#: an undamped phase (h1 or h2 = 0) it slows down to a linear rate of about
#: 1/3 per step.
MAX_ITERATIONS = 200
EPS = np.finfo(np.float64).eps


class PeriodStep(NamedTuple):
    """One application of the period map.

    Attributes
    ----------
    v_end : float
        Velocity one period later, F(v).
    dx : float
        Displacement gained over the period.
    slope : float
        dF/dv = exp(-integral of 2h over the period).
    """

    v_end: float
    dx: float
    slope: float


def period_map(p: ModelParams, v_start: float) -> PeriodStep:
    """Apply the period map to the velocity ``v_start`` at a multiple of the period.

    Parameters
    ----------
    p : ModelParams
        The model (its x0 and v0 are not used).
    v_start : float
        Velocity at t = kP.

    Returns
    -------
    PeriodStep
        Velocity at (k+1)P, displacement gained, and slope of the map.
    """
    period = p.period
    phases = list(iter_phases(p, period, 0.0, v_start))
    ends = [phase.t0 for phase in phases[1:]] + [period]
    damping = sum(phase.c * (end - phase.t0) for phase, end in zip(phases, ends, strict=True))
    last = phases[-1]
    x_end, v_end = phase_state(p, last.t0, last.x0, last.v0, last.c, period, lib=math)
    return PeriodStep(v_end, x_end, math.exp(-damping))


def drift_steady_exact(p: ModelParams, v_start: float | None = None) -> float:
    """Steady drift per period x(t + P) - x(t) on the periodic orbit.

    The orbit is the one the motion settles on from velocity ``v_start``
    (default: the model's v0) at a multiple of the period: the first fixed
    point of the period map in the direction F moves it. It is unique when
    h1, h2 > 0; with an undamped phase a whole range of velocities can be
    fixed, and the iterates of F stop at its near end.

    Parameters
    ----------
    p : ModelParams
        The model and its initial state.
    v_start : float, optional
        Velocity to start the search from.

    Returns
    -------
    float
        Displacement per period on the periodic orbit.
    """
    scale = _velocity_scale(p)
    lo, hi = -math.inf, math.inf
    v = p.v0 if v_start is None else v_start
    moved = None  # the last velocity that F still moved
    for _ in range(MAX_ITERATIONS):
        v_end, dx, slope = period_map(p, v)
        gap = v_end - v
        correction = gap / (1.0 - slope) if slope < 1.0 else gap
        if abs(correction) <= FIXED_POINT_RTOL * scale or _unmoved(gap, scale):
            if slope == 1.0 and moved is not None:
                # a period without friction: Newton may have jumped into a
                # range of fixed points, past the end the iterates stop at
                return _near_end_of_fixed_range(p, moved, v, dx, scale)
            return dx
        moved = v
        if gap > 0.0:
            lo = v
        else:
            hi = v
        newton = v + correction
        # F(v) lies between v and the fixed point it moves toward, so it
        # is a safe step whenever Newton's leaves the bracket
        v = newton if lo < newton < hi else v_end
    raise RuntimeError(f"period map: no fixed point within {MAX_ITERATIONS} periods ({p})")


def _unmoved(gap: float, scale: float) -> bool:
    """Whether F moved v by no more than its own rounding."""
    return bool(abs(gap) <= ROUNDING_ULPS * EPS * scale)


def _near_end_of_fixed_range(
    p: ModelParams, moved: float, fixed: float, dx: float, scale: float
) -> float:
    """Drift at the fixed point nearest ``moved`` between it and ``fixed``, by bisection."""
    while abs(fixed - moved) > FIXED_POINT_RTOL * scale:
        middle = moved + 0.5 * (fixed - moved)
        v_end, dx_middle, _ = period_map(p, middle)
        if _unmoved(v_end - middle, scale):
            fixed, dx = middle, dx_middle
        else:
            moved = middle
    return dx


def drift_exact_last_period(p: ModelParams, periods: float) -> float:
    """x(t_end) - x(t_end - P) of the exact solution from (x0, v0) at t = 0.

    Parameters
    ----------
    p : ModelParams
        The model and its initial state.
    periods : float
        Duration in periods, t_end = periods * P.

    Returns
    -------
    float
        Displacement over the last period; NaN when ``periods`` < 1.
    """
    return exact_drifts(p, periods, steady=False)[0]


def exact_drifts(p: ModelParams, periods: float, steady: bool = True) -> tuple[float, float]:
    """Compute the drift over the last period and the steady drift, sharing their periods.

    Parameters
    ----------
    p : ModelParams
        The model and its initial state.
    periods : float
        Duration in periods, t_end = periods * P.
    steady : bool, optional
        Whether to compute the steady drift too (NaN otherwise).

    Returns
    -------
    tuple of float
        ``(drift_exact_last_period(p, periods), drift_steady_exact(p))``.
        Where the iterates of F have settled before the last period, the
        steady drift is read off them instead of searched for.
    """
    if periods < 1.0:
        return math.nan, (drift_steady_exact(p) if steady else math.nan)
    whole = math.floor(periods - 1.0)  # whole periods before the last one
    v, settled = _iterate(p, p.v0, whole)
    window = (periods - whole) * p.period
    if window == p.period:
        last = period_map(p, v).dx
    else:
        solution = solve_exact(p.model_copy(update={"x0": 0.0, "v0": v}), window)
        x, _, _ = solution(np.array([window - p.period, window]))
        last = float(x[1] - x[0])
    if not steady:
        return last, math.nan
    if settled:
        return last, (last if window == p.period else period_map(p, v).dx)
    return last, drift_steady_exact(p, v)


def _iterate(p: ModelParams, v: float, count: int) -> tuple[float, bool]:
    """F applied ``count`` times to ``v``, stopping early once the iterates have settled.

    Returns the last iterate and whether it has settled: once a step is
    down to rounding and the distance left to the fixed point, estimated
    from the step and the slope, is below one rounding unit of the velocity
    scale, the remaining iterates repeat it. (The step alone would not do
    where the slope is near 1, the estimate alone not where the slope
    changes from one period to the next, as it does from rest.)
    """
    scale = _velocity_scale(p)
    for _ in range(count):
        v_end, _, slope = period_map(p, v)
        step, v = v_end - v, v_end
        if (
            _unmoved(step, scale)
            and slope < 1.0
            and abs(step) * slope / (1.0 - slope) <= EPS * scale
        ):
            return v, True
    return v, False


def _velocity_scale(p: ModelParams) -> float:
    """Size of the velocities the motion reaches: |v0| plus the forced amplitude bound |f|/w."""
    return abs(p.v0) + abs(p.f) / p.omega
