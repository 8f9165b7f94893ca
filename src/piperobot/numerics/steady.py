"""Exact drift per period from the period map of the velocity (spec section 9).

The displacement does not enter eqs (1)-(2), and the forcing repeats every
period P = 2*pi/w, so the motion over one period depends on the velocity at
its start alone: the period map F takes v(kP) to v((k+1)P), and the same
period also yields the displacement gained, dx(v). Both come from the
closed-form phases of :mod:`piperobot.numerics.phases` over one period
started at t = 0, walked on floats for one model and on arrays for many.
F is increasing (solutions of a one-dimensional equation cannot cross),
with slope exp(-integral of 2h over the period) in (0, 1] (the switches
add nothing: at v = 0 the two phases share v' = f sin(wt)). Its fixed
point, found by a bracketed Newton iteration in a few evaluations,
is the periodic orbit; iterating F from v0 gives the transient.
:func:`exact_drifts_batch` does the same for many models at once.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.model import moves_forward, phase_coefficients
from piperobot.numerics.phases import (
    MAX_STALLED_PHASES,
    Moving,
    displacement_of_phase,
    iter_phases,
    past_start,
    phase_ends,
    state_of_phase,
)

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
#: exact_drifts_batch leaves a point to exact_drifts when min(h1, h2) * P is
#: below this: its steady drift depends on the rounding of F, which the
#: floats and the arrays of the one engine round differently (measured with
#: numerics.phases: the batch and the single-point code differ by up to
#: 1.7e-9 below 1e-4, 8e-12 up to 1e-3, 8e-13 above), and where the slope
#: is 1 only the single-point code searches the range of fixed points.
WEAK_DAMPING = 1e-2
#: The batch code keeps this many switch times of a period as first guesses
#: for the next (a settled motion switches twice a period).
GUESSED_SWITCHES = 4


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
    x_end, v_end = state_of_phase(
        p.omega, p.f, last.t0, last.x0, last.v0, last.c, period, lib=math
    )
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


def _unmoved(gap: Any, scale: Any) -> Any:
    """Whether F moved v by no more than its own rounding (floats or elementwise on arrays)."""
    return abs(gap) <= ROUNDING_ULPS * EPS * scale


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


# ---------------------------------------------------------------------------
# Many models at once: the steps above on arrays of points, each loop
# running until its last point is done (a point that is done drops out).


class _Points(NamedTuple):
    """Constants of the models of a chunk, one entry per point."""

    omega: np.ndarray
    f: np.ndarray
    c_forward: np.ndarray  # 2 h2, while v > 0
    c_backward: np.ndarray  # 2 h1
    period: np.ndarray
    scale: np.ndarray  # _velocity_scale

    @classmethod
    def of(cls, models: Sequence[ModelParams]) -> _Points:
        omega, f, h1, h2, v0 = (
            np.array([getattr(p, name) for p in models], dtype=np.float64)
            for name in ("omega", "f", "h1", "h2", "v0")
        )
        c_forward, c_backward = phase_coefficients(h1, h2)
        return cls(
            omega, f, c_forward, c_backward, 2.0 * math.pi / omega, abs(v0) + abs(f) / omega
        )

    def take(self, rows) -> _Points:
        return _Points(*(a[rows] for a in self))

    def weakly_damped(self) -> np.ndarray:
        """Whether min(h1, h2) * P < WEAK_DAMPING, for each point (exact_drifts_batch)."""
        return 0.5 * np.minimum(self.c_forward, self.c_backward) * self.period < WEAK_DAMPING

    def starts_forward(self, v: np.ndarray) -> np.ndarray:
        """Whether a period started at velocity ``v`` (one per point) starts forward.

        The direction from rest at t = 0,
        :func:`~piperobot.numerics.model.moves_forward`, as for one run.
        """
        return moves_forward(v, self.f, self.omega, 0.0)


def exact_drifts_batch(
    models: Sequence[ModelParams], periods: float
) -> tuple[np.ndarray, np.ndarray]:
    """Compute :func:`exact_drifts` for many models at once, as arrays.

    The period maps of all points advance together as arrays, each phase's
    end found by the engine of :mod:`piperobot.numerics.phases` on arrays
    (:func:`~piperobot.numerics.phases.phase_ends`), which stops point by
    point. Points with a weakly damped phase, ``min(h1, h2) * P <``
    WEAK_DAMPING, are computed by :func:`exact_drifts` itself: their steady
    drift is only known to the rounding of F divided by 1 - slope, so only
    the same arithmetic reproduces it to 1e-12.

    Parameters
    ----------
    models : sequence of ModelParams
        The models and their initial states.
    periods : float
        Duration in periods, t_end = periods * P, the same for all.

    Returns
    -------
    last, steady : ndarray, shape (len(models),)
        Drift over the last period (NaN when ``periods`` < 1) and steady
        drift of each model, as :func:`exact_drifts` gives them.
    """
    points = _Points.of(models)
    v0 = np.array([p.v0 for p in models], dtype=np.float64)
    last, steady = np.full(len(v0), math.nan), np.full(len(v0), math.nan)
    weak = points.weakly_damped()
    for i in np.flatnonzero(weak).tolist():
        last[i], steady[i] = exact_drifts(models[i], periods)
    batch = np.flatnonzero(~weak)
    points, v0 = points.take(batch), v0[batch]
    if periods < 1.0:
        steady[batch] = _steady_drifts(points, v0)
        return last, steady
    whole = math.floor(periods - 1.0)
    v, settled, switches = _iterate_batch(points, v0, whole)
    window = (periods - whole) * points.period
    full = window == points.period
    # the period after the whole ones: the last one, the steady one where settled
    rows = np.flatnonzero(full | settled)
    dx = _period_maps(points.take(rows), v[rows], switches[rows])[0].dx
    last[batch[rows[full[rows]]]] = dx[full[rows]]
    steady[batch[rows[settled[rows]]]] = dx[settled[rows]]
    rows = np.flatnonzero(~full)
    x_end, _, _, x_back, _ = _walk_phases(
        points.take(rows), v[rows], window[rows], window[rows] - points.period[rows]
    )
    last[batch[rows]] = x_end - x_back
    rows = np.flatnonzero(~settled)
    steady[batch[rows]] = _steady_drifts(points.take(rows), v[rows], switches[rows])
    return last, steady


def last_switches_batch(
    models: Sequence[ModelParams], periods: int
) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`~piperobot.numerics.exact.ExactSolution.last_switches` of many runs at once.

    Each run goes from t = 0 to ``periods`` periods. Its last period starts
    from the velocity the period map reaches after the others (the
    iteration of :func:`exact_drifts_batch`); its switches are those the
    map finds, moved to absolute time. Where the last period holds no
    switch of a kind the last one lies further back: such runs are solved
    whole by :func:`solve_exact`. No other run needs to be: the whole
    solution and the map find their switches by the same engine, whose
    touch band follows the decay of the start's velocity (a forced motion
    far below the rounding of v0 switches in both), and the iterates of F
    only accumulate rounding, which no 1 - slope divides here (weakly
    damped runs included).

    Parameters
    ----------
    models : sequence of ModelParams
        The models and their initial states.
    periods : int
        Duration in whole periods, at least 1, the same for all.

    Returns
    -------
    backward, forward : ndarray, shape (len(models),)
        Time of each run's last switch into the backward phase (the phase
        with 2h = 2 h1) and into the forward one; NaN where there is none.
    """
    points = _Points.of(models)
    v = np.array([p.v0 for p in models], dtype=np.float64)
    if periods > 1:
        v = _iterate_batch(points, v, periods - 1)[0]
    switches = _period_maps(points, v)[1]
    # the phases alternate from the first (as _walk_phases picks it): switch
    # k (from 0) returns to its direction where k is odd
    first_forward = points.starts_forward(v)
    k = np.arange(switches.shape[1])
    into_forward = first_forward[:, None] != (k % 2 == 0)
    start = (periods - 1) * points.period
    found = ~np.isnan(switches)
    into_backward = ~into_forward
    last = []
    for kind in (into_backward, ~into_backward):
        local = np.where(found & kind, switches, -math.inf).max(axis=1)
        last.append(np.where(local > -math.inf, start + local, math.nan))
    backward, forward = last
    missing = np.flatnonzero(np.isnan(backward) | np.isnan(forward))
    for i in missing.tolist():
        p = models[i]
        backward[i], forward[i] = solve_exact(p, periods * p.period).last_switches()
    return backward, forward


def _iterate_batch(
    points: _Points, v: np.ndarray, count: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_iterate` for each point: F applied up to ``count`` times, and whether settled.

    Also returns the switch times of each point's last period.
    """
    v, settled = v.copy(), np.zeros(len(v), dtype=bool)
    switches = np.full((len(v), GUESSED_SWITCHES), math.nan)
    rows = np.arange(len(v))
    for _ in range(count):
        if not rows.size:
            break
        (v_end, _, slope), switches[rows] = _period_maps(points, v[rows], switches[rows])
        step = np.abs(v_end - v[rows])
        v[rows] = v_end
        # as _iterate: the estimate of the distance left only where F contracts
        with np.errstate(divide="ignore", invalid="ignore"):
            left = step * slope / (1.0 - slope)
        done = _unmoved(step, points.scale) & (slope < 1.0) & (left <= EPS * points.scale)
        if done.any():
            settled[rows[done]] = True
            rows, points = rows[~done], points.take(~done)
    return v, settled, switches


def _steady_drifts(
    points: _Points, v: np.ndarray, switches: np.ndarray | None = None
) -> np.ndarray:
    """:func:`drift_steady_exact` from velocity ``v`` of each point.

    ``switches`` are first guesses of the switch times, as :func:`_period_maps`
    takes them. F contracts (there are no weakly damped points here), so
    the search never meets a range of fixed points.
    """
    drift = np.full(len(v), math.nan)
    if switches is None:
        switches = np.full((len(v), GUESSED_SWITCHES), math.nan)
    rows = np.arange(len(v))
    lo, hi = np.full(len(v), -math.inf), np.full(len(v), math.inf)
    for _ in range(MAX_ITERATIONS):
        if not rows.size:
            return drift
        (v_end, dx, slope), switches = _period_maps(points, v, switches)
        gap = v_end - v
        correction = gap / (1.0 - slope)
        done = (np.abs(correction) <= FIXED_POINT_RTOL * points.scale) | _unmoved(
            gap, points.scale
        )
        drift[rows[done]] = dx[done]
        lo, hi = np.where(gap > 0.0, v, lo), np.where(gap > 0.0, hi, v)
        newton = v + correction
        v = np.where((lo < newton) & (newton < hi), newton, v_end)
        keep = ~done
        points = points.take(keep)
        rows, v, lo, hi, switches = (a[keep] for a in (rows, v, lo, hi, switches))
    raise RuntimeError(f"period map: no fixed point within {MAX_ITERATIONS} periods")


class PeriodSteps(NamedTuple):
    """:class:`PeriodStep` of many points: one entry per point in each array."""

    v_end: np.ndarray
    dx: np.ndarray
    slope: np.ndarray


def _period_maps(
    points: _Points, v_start: np.ndarray, guess: np.ndarray | None = None
) -> tuple[PeriodSteps, np.ndarray]:
    """:func:`period_map` for each point: arrays of F(v), dx and slope.

    Also returns the switch times in the period, as :func:`_walk_phases`
    does, which make good first guesses for the next period.
    """
    x_end, v_end, damping, _, switches = _walk_phases(points, v_start, points.period, guess=guess)
    return PeriodSteps(v_end, x_end, np.exp(-damping)), switches


class _Walk(NamedTuple):
    """Points walking through their phases, with the current phase of each."""

    point: np.ndarray  # position of the point in the arrays the walk returns
    omega: np.ndarray
    f: np.ndarray
    c_forward: np.ndarray
    c_backward: np.ndarray
    t_end: np.ndarray
    t_query: np.ndarray  # a time to report x at, or NaN
    t0: np.ndarray  # the current phase: start, state, direction, coefficient
    x0: np.ndarray
    v0: np.ndarray
    sign: np.ndarray
    c: np.ndarray
    damping: np.ndarray  # integral of c over the phases so far
    stalled: np.ndarray  # phases in a row that ended at their start (phases.past_start)

    def take(self, rows) -> _Walk:
        return _Walk(*(a[rows] for a in self))


def _walk_phases(
    points: _Points,
    v_start: np.ndarray,
    t_end: np.ndarray,
    t_query: np.ndarray | None = None,
    guess: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Walk the phases of each point from (0, ``v_start``) at t = 0 to ``t_end``.

    The phases are those of :func:`iter_phases`, one round of the loop per
    phase. Returns x and v at ``t_end``, the integral of c over [0, t_end],
    x at ``t_query`` (NaN where not given) and the first GUESSED_SWITCHES
    switch times, shape (n, GUESSED_SWITCHES), NaN-padded; ``guess`` gives
    first guesses of them in the same form.
    """
    n = len(v_start)
    forward = points.starts_forward(v_start)
    zeros = np.zeros(n)
    walk = _Walk(
        point=np.arange(n),
        omega=points.omega,
        f=points.f,
        c_forward=points.c_forward,
        c_backward=points.c_backward,
        t_end=t_end,
        t_query=np.full(n, math.nan) if t_query is None else t_query,
        t0=zeros,
        x0=zeros,
        v0=v_start,
        sign=np.where(forward, 1.0, -1.0),
        c=np.where(forward, points.c_forward, points.c_backward),
        damping=zeros,
        stalled=zeros,
    )
    x_end, v_end, damping, x_query = (np.full(n, math.nan) for _ in range(4))
    switches = np.full((n, GUESSED_SWITCHES), math.nan)
    phase = 0
    while walk.point.size:
        near = None
        if guess is not None and phase < GUESSED_SWITCHES:
            near = guess[walk.point, phase]
        moving = Moving.of(walk.omega, walk.f, walk.t0, walk.v0, walk.c, walk.sign)
        t_switch, stalled = past_start(phase_ends(moving, walk.t_end, near), walk.t0, walk.stalled)
        if (stalled > MAX_STALLED_PHASES).any():
            raise RuntimeError("exact solution: a phase that makes no progress")
        walk = walk._replace(stalled=stalled)
        if phase < GUESSED_SWITCHES:
            switches[walk.point, phase] = t_switch
        switched = ~np.isnan(t_switch)
        t_stop = np.where(switched, t_switch, walk.t_end)
        walk = walk._replace(damping=walk.damping + walk.c * (t_stop - walk.t0))
        if t_query is not None:
            # the phase in force at t_query, as ExactSolution.phase_index picks it
            asked = (walk.t0 <= walk.t_query) & (walk.t_query < t_stop)
            if asked.any():
                x_query[walk.point[asked]] = _displacement(walk.take(asked), walk.t_query[asked])
        if not switched.all():
            ended = walk.take(~switched) if switched.any() else walk
            x_end[ended.point], v_end[ended.point] = _state(ended, ended.t_end)
            damping[ended.point] = ended.damping
            if ended is walk:
                break
            walk, t_switch = walk.take(switched), t_switch[switched]
        sign = -walk.sign
        walk = walk._replace(
            t0=t_switch,
            x0=_displacement(walk, t_switch),
            v0=np.zeros(len(t_switch)),
            sign=sign,
            c=np.where(sign > 0.0, walk.c_forward, walk.c_backward),
        )
        phase += 1
    return x_end, v_end, damping, x_query, switches


def _state(walk: _Walk, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return x and v of each point's current phase at its time in ``t``."""
    return state_of_phase(walk.omega, walk.f, walk.t0, walk.x0, walk.v0, walk.c, t)


def _displacement(walk: _Walk, t: np.ndarray) -> np.ndarray:
    """Return x of each point's current phase at its time in ``t``."""
    return displacement_of_phase(walk.omega, walk.f, walk.t0, walk.x0, walk.v0, walk.c, t)
