"""Exact piecewise solution of eqs (1)-(2) (spec section 5).

Within a phase the coefficient c = 2h is constant and eq (1) is linear:

    v(t) = A exp(-c (t - t0)) + vp(t),  vp(t) = f (c sin wt - w cos wt) / (c^2 + w^2)

and x follows by integration. A phase ends where v changes sign; the next
phase starts there with v = 0 and the other coefficient. The solution is
stored as breakpoints plus the state at each, and evaluated at any times
with ``searchsorted``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pandas as pd

from piperobot.config import ModelParams
from piperobot.numerics.model import forcing
from piperobot.numerics.samples import samples_frame

#: Coarse scan spacing, as a fraction of the excitation period.
SCAN_POINTS_PER_PERIOD = 64
#: A sampled velocity of the wrong sign counts as a sign change only beyond
#: this many rounding units of the velocity scale; smaller dips are the
#: rounding noise of a velocity that only touches zero.
NOISE_ULPS = 64
EPS = np.finfo(np.float64).eps
#: Phases in a row that may last less than one rounding unit of t before the
#: solution gives up: a handful happen where t cannot resolve 1/(2h).
MAX_STALLED_PHASES = 64


@dataclass(frozen=True)
class Phase:
    """A stretch of constant coefficient ``c`` starting at ``(t0, x0, v0)``.

    ``sign`` is +1 for the forward phase (v >= 0, c = 2 h2) and -1 for the
    backward one (v <= 0, c = 2 h1).
    """

    t0: float
    x0: float
    v0: float
    sign: int
    c: float


def _expm1_ratio(c, tau, lib=np):
    """(1 - exp(-c tau)) / c, with its limit tau at c = 0."""
    if np.ndim(c) == 0:
        return tau if c == 0.0 else -lib.expm1(-c * tau) / c
    safe = np.where(c == 0.0, 1.0, c)
    return np.where(c == 0.0, tau, -np.expm1(-safe * tau) / safe)


def phase_velocity(p: ModelParams, t0, v0, c, t, lib=np):
    """Velocity at times ``t`` of a phase of the model ``p``: :func:`velocity_of_phase`."""
    return velocity_of_phase(p.omega, p.f, t0, v0, c, t, lib)


def phase_state(p: ModelParams, t0, x0, v0, c, t, lib=np):
    """Displacement and velocity at times ``t`` of phases of ``p``: :func:`state_of_phase`."""
    return state_of_phase(p.omega, p.f, t0, x0, v0, c, t, lib)


def velocity_of_phase(omega, f, t0, v0, c, t, lib=np):
    """Velocity at times ``t`` of phases; ``lib`` is ``numpy`` or ``math``.

    Every argument may be an array (broadcast together), so that many
    models are evaluated at once. Written so that ``t = t0`` returns ``v0``
    without rounding. The ``math`` version serves the scalar root finder,
    where it is several times faster.
    """
    w = omega
    k = f / (c * c + w * w)
    decay = lib.exp(-c * (t - t0))
    vp_t = k * (c * lib.sin(w * t) - w * lib.cos(w * t))
    vp_0 = k * (c * lib.sin(w * t0) - w * lib.cos(w * t0))
    return v0 * decay + (vp_t - vp_0 * decay)


def state_of_phase(omega, f, t0, x0, v0, c, t, lib=np):
    """Displacement and velocity at times ``t`` of phases (vectorised).

    Parameters
    ----------
    omega, f : float or ndarray
        Forcing frequency and amplitude of each phase's model.
    t0, x0, v0, c : float or ndarray
        Start time, start state and coefficient of the phase of each time.
    t : float or ndarray
        Evaluation times (broadcast against the phase arrays).
    lib : module, optional
        ``numpy`` (default) or, for scalars only, ``math``, which is several
        times faster there and gives the same values.

    Returns
    -------
    x, v : ndarray or float
        State at ``t``.
    """
    x = displacement_of_phase(omega, f, t0, x0, v0, c, t, lib)
    return x, velocity_of_phase(omega, f, t0, v0, c, t, lib)


def displacement_of_phase(omega, f, t0, x0, v0, c, t, lib=np):
    """Displacement at times ``t`` of phases: the x of :func:`state_of_phase`."""
    w = omega
    k = f / (c * c + w * w)
    vp_0 = k * (c * lib.sin(w * t0) - w * lib.cos(w * t0))
    return (
        x0
        + (v0 - vp_0) * _expm1_ratio(c, t - t0, lib)
        - k * ((c / w) * (lib.cos(w * t) - lib.cos(w * t0)) + (lib.sin(w * t) - lib.sin(w * t0)))
    )


@dataclass(frozen=True)
class ExactSolution:
    """Piecewise closed-form solution on ``[0, t_end]``.

    Attributes
    ----------
    params : ModelParams
        The model solved.
    t_end : float
        End of the solved interval.
    starts, x_starts, v_starts, coefs : ndarray, shape (m,)
        Start time, state and coefficient of each of the m phases.
    """

    params: ModelParams
    t_end: float
    starts: np.ndarray
    x_starts: np.ndarray
    v_starts: np.ndarray
    coefs: np.ndarray

    @property
    def switch_times(self) -> np.ndarray:
        """Times where the velocity changes sign, shape (m - 1,)."""
        return self.starts[1:]

    def last_switches(self) -> tuple[float, float]:
        """Return the times of the last switches into the backward and the forward phase.

        Returns
        -------
        backward, forward : float
            The last switch into a phase with 2h = 2 h1, and the last one
            into any other phase; NaN where there is none.
        """
        backward = self.coefs[1:] == 2.0 * self.params.h1
        last = [
            float(times[-1]) if times.size else math.nan
            for times in (self.switch_times[backward], self.switch_times[~backward])
        ]
        return last[0], last[1]

    def phase_index(self, t, side: Literal["left", "right"] = "right") -> np.ndarray:
        """Index of the phase in force at ``t``.

        ``side="right"`` picks the phase that starts at a switch time,
        ``side="left"`` the one that ends there.
        """
        i = np.searchsorted(self.starts, np.asarray(t, dtype=np.float64), side=side) - 1
        return np.clip(i, 0, len(self.starts) - 1)

    def __call__(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Evaluate displacement, velocity and acceleration at times ``t``.

        Parameters
        ----------
        t : array_like of float
            Times in ``[0, t_end]``.

        Returns
        -------
        x, v, a : ndarray
            Same shape as ``t``; a = f sin(w t) - c v.
        """
        t = np.asarray(t, dtype=np.float64)
        i = self.phase_index(t)
        x, v = phase_state(
            self.params, self.starts[i], self.x_starts[i], self.v_starts[i], self.coefs[i], t
        )
        a = forcing(self.params, t) - self.coefs[i] * v
        return x, v, a


def solve_exact(p: ModelParams, t_end: float) -> ExactSolution:
    """Build the exact solution of the model on ``[0, t_end]``.

    Parameters
    ----------
    p : ModelParams
        Model and initial state.
    t_end : float
        End time (> 0).

    Returns
    -------
    ExactSolution
        Phases with switches located to machine precision.
    """
    phases = list(iter_phases(p, t_end, p.x0, p.v0))
    return ExactSolution(
        params=p,
        t_end=t_end,
        starts=np.array([ph.t0 for ph in phases]),
        x_starts=np.array([ph.x0 for ph in phases]),
        v_starts=np.array([ph.v0 for ph in phases]),
        coefs=np.array([ph.c for ph in phases]),
    )


def iter_phases(p: ModelParams, t_end: float, x0: float, v0: float) -> Iterator[Phase]:
    """Yield the phases of the motion from ``(x0, v0)`` at t = 0, in order, up to ``t_end``.

    Parameters
    ----------
    p : ModelParams
        Model (its own x0 and v0 are not used).
    t_end : float
        End time (> 0).
    x0, v0 : float
        State at t = 0.

    Yields
    ------
    Phase
        Each stretch of constant coefficient, switches located to machine
        precision.
    """
    coefficient = {1: 2.0 * p.h2, -1: 2.0 * p.h1}
    sign = 1 if _starts_forward(p, 0.0, v0) else -1
    phase = Phase(0.0, x0, v0, sign, coefficient[sign])
    yield phase
    stalled = 0
    while (t_switch := _next_switch(p, phase, t_end)) is not None:
        if not t_switch > phase.t0:
            # the phase is shorter than the rounding unit of t: under strong
            # damping a switch falls within 1/(2h) of a zero of the forcing,
            # which t cannot resolve. It ends one unit later instead.
            stalled += 1
            if stalled > MAX_STALLED_PHASES:
                raise RuntimeError(f"exact solution: no progress past t = {phase.t0!r} ({p})")
            t_switch = math.nextafter(phase.t0, math.inf)
        else:
            stalled = 0
        x_switch, _ = phase_state(p, phase.t0, phase.x0, phase.v0, phase.c, t_switch, lib=math)
        phase = Phase(t_switch, float(x_switch), 0.0, -phase.sign, coefficient[-phase.sign])
        yield phase


def exact_samples(solution: ExactSolution, points_per_period: int) -> pd.DataFrame:
    """Sample the exact solution on a uniform grid plus every switch point.

    Parameters
    ----------
    solution : ExactSolution
        The solution to sample.
    points_per_period : int
        Uniform samples per excitation period.

    Returns
    -------
    pandas.DataFrame
        The columns of :data:`piperobot.numerics.samples.COLUMNS`; switch points have
        v = 0 and ``crossing`` set, and ``coef`` is the coefficient of the
        phase that ends at each sample.
    """
    p = solution.params
    n = max(1, math.ceil(solution.t_end / p.period * points_per_period))
    switches = solution.switch_times
    t = np.union1d(np.linspace(0.0, solution.t_end, n + 1), switches)
    crossing = np.isin(t, switches)
    x, v, _ = solution(t)
    v[crossing] = 0.0
    coef = solution.coefs[solution.phase_index(t, side="left")]
    a = forcing(p, t) - coef * v
    return samples_frame(p, t, x, v, a, coef, crossing)


def _starts_forward(p: ModelParams, t: float, v: float) -> bool:
    """Whether motion from velocity ``v`` at ``t`` begins in the forward phase.

    At v = 0 the sign of a = f sin(wt) decides, or where that is 0 the sign of
    its derivative f w cos(wt) (spec section 5).
    """
    if v != 0.0:
        return v > 0.0
    a = float(forcing(p, t))
    if a != 0.0:
        return a > 0.0
    return p.f * p.omega * math.cos(p.omega * t) > 0.0


def _next_switch(p: ModelParams, phase: Phase, t_end: float) -> float | None:
    """First time in ``(t0, t_end]`` where the velocity of ``phase`` changes sign."""
    sign, c, w, f = phase.sign, phase.c, p.omega, p.f
    coarse = 2.0 * math.pi / w / SCAN_POINTS_PER_PERIOD
    v_scale = abs(phase.v0) + 2.0 * abs(f) / math.sqrt(c * c + w * w)
    noise = NOISE_ULPS * EPS * max(v_scale, np.finfo(np.float64).tiny)

    def g_grid_at(t):  # signed velocity: >= 0 while the phase holds
        return sign * velocity_of_phase(w, f, phase.t0, phase.v0, c, t)

    def g(t):
        return sign * velocity_of_phase(w, f, phase.t0, phase.v0, c, t, lib=math)

    def dg(t):  # g' = sign * a = sign * f sin(wt) - c g
        return sign * f * math.sin(w * t) - c * g(t)

    def dg_grid_at(t, g_t):
        return sign * f * np.sin(w * t) - c * g_t

    tau = coarse * np.arange(1, SCAN_POINTS_PER_PERIOD + 1)
    if c * coarse > 1.0:
        # resolve the fast exponential at the start of a strongly damped phase
        fine = np.arange(1, 41) / c
        tau_first = np.union1d(fine[fine < tau[-1]], tau)
    else:
        tau_first = tau
    t_lo = phase.t0
    while t_lo < t_end:
        t_grid = t_lo + np.concatenate(([0.0], tau_first if t_lo == phase.t0 else tau))
        if t_grid[-1] >= t_end:
            t_grid = np.append(t_grid[t_grid < t_end], t_end)
        g_grid = g_grid_at(t_grid)
        bracket = _first_bracket(t_grid, g_grid, dg_grid_at(t_grid, g_grid), g, dg, noise)
        if bracket is not None:
            return _locate_root(g, dg, *bracket)
        t_lo = t_grid[-1]
    return None


def _first_bracket(t_grid, g_grid, dg_grid, g, dg, noise):
    """First interval ``(lo, hi)`` with g(lo) >= 0 > g(hi), or None.

    A sign change hidden between two scan points shows as a local minimum of
    g (dg going from negative to positive); such minima are located and
    tested too.
    """
    bad = np.flatnonzero(g_grid < -noise)
    end = bad[0] if bad.size else len(t_grid) - 1
    dips = np.flatnonzero((dg_grid[:end] < 0.0) & (dg_grid[1 : end + 1] > 0.0))
    for i in dips:
        t_min = _bisect(lambda t: dg(t) > 0.0, t_grid[i], t_grid[i + 1])
        if g(t_min) < -noise:
            return t_grid[i], t_min
    if not bad.size:
        return None
    j = bad[0] - 1
    while j > 0 and g_grid[j] < 0.0:
        j -= 1
    lo, hi = t_grid[j], t_grid[j + 1]
    if g_grid[j] <= 0.0:
        # a phase starting at rest rises (dg > 0) before it falls back
        # through zero: bracket from the maximum in between
        lo = _bisect(lambda t: dg(t) < 0.0, lo, hi)
    return lo, hi


def _bisect(is_right, lo: float, hi: float) -> float:
    """Boundary of a predicate that is False at ``lo`` and True at ``hi``."""
    while True:
        mid = lo + 0.5 * (hi - lo)
        if mid <= lo or mid >= hi:
            return hi
        if is_right(mid):
            hi = mid
        else:
            lo = mid


def _locate_root(g, dg, lo: float, hi: float) -> float:
    """Zero of g in ``[lo, hi]`` (g(lo) >= 0 > g(hi)), to machine precision.

    Newton's method on the analytic derivative, falling back to bisection
    whenever a Newton step leaves the bracket.
    """
    g_lo, g_hi = float(g(lo)), float(g(hi))
    t = lo + g_lo / (g_lo - g_hi) * (hi - lo)
    for _ in range(200):
        g_t = float(g(t))
        if g_t == 0.0:
            return t
        if g_t > 0.0:
            lo = t
        else:
            hi = t
        if hi - lo <= 2.0 * np.spacing(hi):
            break
        slope = float(dg(t))
        if slope == 0.0 or not math.isfinite(slope):  # no Newton step: bisect
            t = lo + 0.5 * (hi - lo)
            continue
        step = g_t / slope
        if abs(step) <= np.spacing(t):
            break
        t_new = t - step
        t = t_new if lo < t_new < hi else lo + 0.5 * (hi - lo)
    return float(t)
