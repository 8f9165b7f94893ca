"""The closed form of a phase and the one rule that finds its end (spec section 5).

Within a phase the coefficient c = 2h is constant and eq (1) is linear
(eqs 5-6 of the text):

    v(t) = A exp(-c (t - t0)) + vp(t),  vp(t) = k (c sin wt - w cos wt),  k = f / (c^2 + w^2)

and x follows by integration. A phase ends where v changes sign; the next
phase starts there at rest with the other coefficient.

This module is the one engine of the closed form. :func:`iter_phases`
walks the phases of one run (:func:`~piperobot.numerics.exact.solve_exact`,
:func:`~piperobot.numerics.steady.period_map`); the period maps of many
models at once (:mod:`piperobot.numerics.steady`) walk theirs on arrays,
one entry per model, and find each phase's end with :func:`phase_ends`.
Both find it with the same functions, :func:`bracket_end` and
:func:`locate_end`, written once on an arithmetic ``lib``: numpy for arrays,
:data:`FLOATS` (the ``math`` module and Python conditionals) for the floats
of one run, where a numpy call on one point would cost about a microsecond
each and make a long run several times slower.

Why no switch can be missed. With g = sign * v (>= 0 while the phase
holds), h = g exp(c (t - t0)) has h' = exp(c (t - t0)) sign f sin(wt): h is
monotone between consecutive multiples of P/2 = pi/w, where sin(wt) = 0, so
g changes sign at most once between them, and every sign change shows in
the values of g at t0, at the multiples of P/2 after it and at t_end. The
bracket is read off those values alone, whatever c, w and the length of
the phase (no scan spacing to choose, no dip between scan points to look
for). The one value read as no change is one in the band [-noise, 0) of
:func:`touch_band`, NOISE_ULPS rounding units of the size of the
velocity's terms there: rounding cannot tell such a velocity from zero, and
with it or without a switch there the motions differ by about that rounding
(a touch, such as the undamped forward phase's v = (f/w)(1 - cos wt) at
t = P). A crossing of the forced motion leaves it below zero up to the
next multiple of P/2, where it is still |f| w / (c^2 + w^2) (the forced
motion lags the force): the bound h / w <= MAX_DAMPING of the
configuration keeps that at least 2.5e-13 of the forced scale
2 |f| / sqrt(c^2 + w^2), over ten times the band once the start's term
has decayed (within the phase's first few 1/c, the band with it), so for
every admissible model such a crossing ends its half period outside the
band.

The two drivers differ only in where Newton starts inside the bracket:
on floats, by regula falsi on the cell of a finer grid that holds the sign
change (:func:`_start_cell`, the scan of the code before this engine, so
that single runs keep their bits), on arrays by regula falsi on the
bracket itself or at the previous period's switch time (as the batch code
before it did). Newton converges to the same root to machine precision
from either start.

The two arithmetics. ``np.exp``, ``np.sin`` and ``np.cos`` differ from
``math``'s in the last bit on a few percent of arguments. Both drivers
compare the same values with the same rules, and run the same safeguarded
Newton iteration, which stops at the root to machine precision: a last-bit
difference in g (or another start) moves the root by about that rounding
over |g'|, and can flip a comparison only for a value within rounding of 0
or of -noise, where the velocity is zero to rounding either way. A period map on arrays therefore
gives the single run's velocity, displacement and switches to rounding
(``tests/test_steady.py`` holds them to 1e-12, measured <= 2e-13), except
where a fixed point divides that rounding by 1 - slope
(:data:`~piperobot.numerics.steady.WEAK_DAMPING`).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Iterator
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, NamedTuple

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.model import moves_forward, phase_coefficients

#: A velocity of the wrong sign counts as a sign change only beyond this
#: many rounding units of the velocity scale; smaller ones are the rounding
#: noise of a velocity that only touches zero.
NOISE_ULPS = 64
EPS = np.finfo(np.float64).eps
TINY = np.finfo(np.float64).tiny
#: Newton steps before the root search takes its last iterate as the root;
#: each step that leaves the bracket bisects it, so far fewer are needed.
MAX_NEWTON_STEPS = 200
#: Phases in a row that may last less than one rounding unit of t before the
#: solution gives up: a handful happen where t cannot resolve 1/(2h).
MAX_STALLED_PHASES = 64


def _where(condition: Any, yes: Any, no: Any) -> Any:
    return yes if condition else no


def _divide(a: float, b: float) -> float:
    # numpy's a / 0 is an infinity, which the Newton step rejects as leaving the bracket
    return a / b if b != 0.0 else math.inf


#: The operations of the engine on Python floats, under numpy's names.
FLOATS = SimpleNamespace(
    exp=math.exp,
    expm1=math.expm1,
    sin=math.sin,
    cos=math.cos,
    sqrt=math.sqrt,
    floor=math.floor,
    where=_where,
    minimum=min,
    maximum=max,
    spacing=math.ulp,  # np.spacing of the times (>= 0) the engine asks it of
    nextafter=math.nextafter,
    isnan=math.isnan,
    any=bool,
    divide=_divide,
)


# ---------------------------------------------------------------------------
# The formulas of a phase. Every argument may be an array (broadcast
# together), so that many models are evaluated at once; ``lib`` is numpy,
# or for floats ``math`` or FLOATS, several times faster there.


def phase_constants(omega, f, t0, c, lib=np):
    """Return the t-free constants of a phase's velocity: k = f / (c^2 + w^2) and vp(t0).

    Computed once per phase by the root search rather than at every time it tries.
    """
    k = f / (c * c + omega * omega)
    return k, k * (c * lib.sin(omega * t0) - omega * lib.cos(omega * t0))


def _velocity_and_sine(omega, t0, v0, c, k, forced_0, t, lib):
    """Velocity at ``t`` from the constants of :func:`phase_constants`, and sin(wt).

    Written so that ``t = t0`` returns ``v0`` without rounding.
    """
    decay = lib.exp(-c * (t - t0))
    sine = lib.sin(omega * t)
    forced_t = k * (c * sine - omega * lib.cos(omega * t))
    return v0 * decay + (forced_t - forced_0 * decay), sine


def velocity_of_phase(omega, f, t0, v0, c, t, lib=np):
    """Velocity at times ``t`` of phases (start ``t0``, ``v0``, coefficient ``c``)."""
    k, forced_0 = phase_constants(omega, f, t0, c, lib)
    return _velocity_and_sine(omega, t0, v0, c, k, forced_0, t, lib)[0]


def _expm1_ratio(c, tau, lib=np):
    """(1 - exp(-c tau)) / c, with its limit tau at c = 0."""
    if np.ndim(c) == 0:
        return tau if c == 0.0 else -lib.expm1(-c * tau) / c
    safe = np.where(c == 0.0, 1.0, c)
    return np.where(c == 0.0, tau, -np.expm1(-safe * tau) / safe)


def displacement_of_phase(omega, f, t0, x0, v0, c, t, lib=np):
    """Displacement at times ``t`` of phases: the x of :func:`state_of_phase`."""
    w = omega
    k, forced_0 = phase_constants(omega, f, t0, c, lib)
    return (
        x0
        + (v0 - forced_0) * _expm1_ratio(c, t - t0, lib)
        - k * ((c / w) * (lib.cos(w * t) - lib.cos(w * t0)) + (lib.sin(w * t) - lib.sin(w * t0)))
    )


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
        ``numpy`` (default) or, for floats only, ``math`` (or :data:`FLOATS`),
        several times faster there and the same values to the last bit or so.

    Returns
    -------
    x, v : ndarray or float
        State at ``t``.
    """
    x = displacement_of_phase(omega, f, t0, x0, v0, c, t, lib)
    return x, velocity_of_phase(omega, f, t0, v0, c, t, lib)


# ---------------------------------------------------------------------------
# The end of a phase: one rule, on floats (lib = FLOATS) or arrays (numpy).


class Moving(NamedTuple):
    """Phases as the search for their ends sees them (floats, or arrays over models).

    ``sign`` is +1.0 forward, -1.0 backward; ``k`` and ``forced_0`` are
    :func:`phase_constants`.
    """

    omega: Any
    f: Any
    t0: Any
    v0: Any
    c: Any
    sign: Any
    k: Any
    forced_0: Any

    @classmethod
    def of(cls, omega, f, t0, v0, c, sign, lib=np) -> Moving:
        """Build the phases started at ``(t0, v0)`` with coefficient ``c``, direction ``sign``."""
        k, forced_0 = phase_constants(omega, f, t0, c, lib)
        return cls(omega, f, t0, v0, c, sign, k, forced_0)

    def take(self, rows) -> Moving:
        """Return the phases of ``rows`` (arrays only)."""
        return Moving(*(a[rows] for a in self))

    def signed_velocity(self, t, lib=np):
        """Return g = sign * v at ``t`` (>= 0 while the phase holds), and sin(wt)."""
        v, sine = _velocity_and_sine(
            self.omega, self.t0, self.v0, self.c, self.k, self.forced_0, t, lib
        )
        return self.sign * v, sine

    def signed_velocity_and_slope(self, t, lib=np):
        """Return g and g' = sign * a = sign * f sin(wt) - c g at ``t``."""
        g, sine = self.signed_velocity(t, lib)
        return g, self.sign * self.f * sine - self.c * g


def touch_band(ph: Moving, t, lib=np):
    """Size of the band [-noise, 0) of g at ``t`` that counts as a touch of zero, not a switch.

    NOISE_ULPS rounding units of the size of the terms of the velocity at
    ``t``: the start's |v0| exp(-c tau), tau = t - t0, times 1 + c tau (the
    rounding of its exponent), and twice the forced amplitude
    |f| / sqrt(c^2 + w^2). The start's term decays (it is at most its size
    at t0, where the scan of the code before this engine held it all
    along): where it dominated the rounding at t0 it no longer hides a
    crossing of the forced motion later, at a multiple of P/2 (module
    docstring).
    """
    exponent = ph.c * (t - ph.t0)
    start = abs(ph.v0) * lib.exp(-exponent) * (1.0 + exponent)
    scale = start + 2.0 * abs(ph.f) / lib.sqrt(ph.c * ph.c + ph.omega * ph.omega)
    return NOISE_ULPS * EPS * lib.maximum(scale, TINY)


def bracket_end(ph: Moving, t_end, lib=np):
    """Bracket the first sign change of g in ``(t0, t_end]``, by the rule of the module docstring.

    Walks t0, the multiples of P/2 after it and ``t_end`` in order (all
    phases at once on arrays): the bracket closes at the first value below
    ``-noise`` and opens at the last one before it that is >= 0 (values in
    between are a touch).

    Returns
    -------
    found, lo, hi, g_lo, g_hi
        Whether a sign change was found, the bracket and g at its ends
        (``hi`` and ``g_hi`` NaN where none was).
    """
    half = math.pi / ph.omega
    column = lib.floor(ph.t0 / half) + 1.0  # the next multiple of P/2, counted in P/2
    lo, g_lo = ph.t0, ph.sign * ph.v0  # >= 0: a phase starts at rest or moving its way
    hi = g_hi = ph.t0 * math.nan
    looking = ph.t0 < t_end
    found = ph.t0 != ph.t0  # false
    while lib.any(looking):
        t = lib.minimum(column * half, t_end)
        g = ph.signed_velocity(t, lib)[0]
        noise = touch_band(ph, t, lib)
        crossed = looking & (g < -noise)
        hi, g_hi = lib.where(crossed, t, hi), lib.where(crossed, g, g_hi)
        moving = looking & (g >= 0.0)
        lo, g_lo = lib.where(moving, t, lo), lib.where(moving, g, g_lo)
        found = found | crossed
        looking = looking & (g >= -noise) & (t < t_end)
        column = column + 1.0
    return found, lo, hi, g_lo, g_hi


def locate_end(ph: Moving, lo, hi, g_lo, g_hi, guess=None, lib=np):
    """Zero of g in ``[lo, hi]`` (g(lo) >= 0 > g(hi)) to machine precision.

    Newton's method on the analytic derivative, started by regula falsi (or
    at ``guess`` where it lies inside the bracket), falling back to
    bisection whenever a step leaves the bracket; it stops where g = 0, the
    bracket is two rounding units wide or the step is below one. g(lo) = 0
    only for a phase at rest whose first stretch ends within the noise of
    zero: the search starts inside, not at rest. On arrays a phase that has
    stopped keeps its root but stays in the arrays: on a chunk's few hundred
    points, taking the others apart would cost more numpy calls than the
    steps left.
    """
    t = lib.where(g_lo > 0.0, lo + g_lo / (g_lo - g_hi) * (hi - lo), lo + 0.5 * (hi - lo))
    if guess is not None:
        t = lib.where((lo < guess) & (guess < hi), guess, t)
    root = t * math.nan  # NaN until found
    for _ in range(MAX_NEWTON_STEPS):
        g, slope = ph.signed_velocity_and_slope(t, lib)
        lo, hi = lib.where(g > 0.0, t, lo), lib.where(g < 0.0, t, hi)
        step = lib.divide(g, slope)
        done = (g == 0.0) | (hi - lo <= 2.0 * lib.spacing(hi)) | (abs(step) <= lib.spacing(t))
        root = lib.where(done & lib.isnan(root), t, root)
        if not lib.any(lib.isnan(root)):
            return root
        t_new = t - step
        t = lib.where((lo < t_new) & (t_new < hi), t_new, lo + 0.5 * (hi - lo))
    return lib.where(lib.isnan(root), t, root)


def phase_ends(ph: Moving, t_end: np.ndarray, guess: np.ndarray | None = None) -> np.ndarray:
    """First time in ``(t0, t_end]`` where the velocity of each phase changes sign, or NaN.

    The driver on arrays, one entry per phase; ``guess`` gives first guesses
    of the roots (NaN: none), used where they fall inside the bracket.
    """
    found, lo, hi, g_lo, g_hi = bracket_end(ph, t_end)
    t_switch = np.full(len(found), math.nan)
    rows = np.flatnonzero(found)
    if rows.size:
        if rows.size < len(found):
            ph, lo, hi, g_lo, g_hi = ph.take(rows), lo[rows], hi[rows], g_lo[rows], g_hi[rows]
            guess = None if guess is None else guess[rows]
        with np.errstate(divide="ignore", invalid="ignore"):
            t_switch[rows] = locate_end(ph, lo, hi, g_lo, g_hi, guess)
    return t_switch


def past_start(t_switch, t0, stalled, lib=np):
    """Return the end of a phase made to lie past its start, and the stalled phases in a row.

    Under strong damping a switch can fall within 1/(2h) of a zero of the
    forcing, which t cannot resolve: a phase whose end is not past its start
    ends one rounding unit of t later instead, and ``stalled`` (the count of
    such phases in a row before this one) grows by one; any other end
    resets it. NaN (no end) passes. The walks give up beyond
    MAX_STALLED_PHASES.
    """
    short = t_switch <= t0
    return lib.where(short, lib.nextafter(t0, math.inf), t_switch), lib.where(
        short, stalled + 1, 0
    )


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


def next_switch(p: ModelParams, phase: Phase, t_end: float) -> float | None:
    """First time in ``(t0, t_end]`` where the velocity of ``phase`` changes sign, or None.

    The driver on floats: :func:`bracket_end` and :func:`locate_end` with
    ``lib`` = :data:`FLOATS`, Newton started on the cell of :func:`_start_cell`.
    """
    ph = Moving.of(p.omega, p.f, phase.t0, phase.v0, phase.c, float(phase.sign), FLOATS)
    found, lo, hi, _, _ = bracket_end(ph, t_end, FLOATS)
    if not found:
        return None
    lo, hi = _start_cell(ph, lo, hi, t_end)
    g_lo, g_hi = ph.signed_velocity(lo, FLOATS)[0], ph.signed_velocity(hi, FLOATS)[0]
    if g_lo <= 0.0:
        # a phase at rest whose first cell holds its end: it rises (g' > 0)
        # before it falls back through zero, so start from the maximum between
        lo = _bisect(lambda t: ph.signed_velocity_and_slope(t, FLOATS)[1] < 0.0, lo, hi)
        g_lo = ph.signed_velocity(lo, FLOATS)[0]
    return float(locate_end(ph, lo, hi, g_lo, g_hi, lib=FLOATS))


#: The cells the floats driver starts Newton on: this many a period.
START_CELLS_PER_PERIOD = 64


def _start_cell(ph: Moving, lo: float, hi: float, t_end: float) -> tuple[float, float]:
    """Return the cell of the start grid inside the bracket ``(lo, hi)`` where g changes sign.

    The start grid is the scan of the code before this engine, which the
    floats driver keeps as its Newton start so that its roots (and every
    output of ``solve_exact``) keep their bits: START_CELLS_PER_PERIOD
    points a period from t0, restarted each period, and in a phase's first
    period also the times 1/c, 2/c, ..., 40/c where the exponential is
    faster than the spacing. The bracket still decides whether and where
    the phase ends; the grid only narrows it, by bisection on the sign of g
    (about six evaluations): regula falsi on a 64th of a period starts
    Newton within a few steps of the root.
    """
    w, c, t0 = ph.omega, ph.c, ph.t0
    coarse = 2.0 * math.pi / w / START_CELLS_PER_PERIOD
    tau = coarse * np.arange(1, START_CELLS_PER_PERIOD + 1)
    span = float(tau[-1])
    t_lo = t0
    while t_lo + span <= lo:  # periods of the grid wholly before the bracket
        t_lo = t_lo + span
    points: list[float] = []
    while True:
        offsets = tau
        if t_lo == t0 and c * coarse > 1.0:
            fine = np.arange(1, 41) / c
            offsets = np.union1d(fine[fine < tau[-1]], tau)
        grid = t_lo + np.concatenate(([0.0], offsets))
        if grid[-1] >= t_end:
            grid = np.append(grid[grid < t_end], t_end)
        points += grid.tolist()[1 if points else 0 :]
        if grid[-1] >= min(hi, t_end):
            break
        t_lo = float(grid[-1])
    # bisect for the cell of the grid where g changes sign, between the
    # grid points around the bracket (lo itself where g < 0 at the one before)
    left = bisect.bisect_right(points, lo) - 1  # the grid is sorted
    right = bisect.bisect_left(points, hi)
    if ph.signed_velocity(points[left], FLOATS)[0] < 0.0:
        points[left] = lo
    while right - left > 1:
        middle = (left + right) // 2
        if ph.signed_velocity(points[middle], FLOATS)[0] >= 0.0:
            left = middle
        else:
            right = middle
    start, end = points[left], points[right]
    slope_start, slope_end = (ph.signed_velocity_and_slope(t, FLOATS)[1] for t in (start, end))
    if slope_start < 0.0 < slope_end:
        # g falls through zero to a minimum inside the cell and rises again
        # (as it does past a zero of the force): end the cell at the minimum
        bottom = _bisect(lambda t: ph.signed_velocity_and_slope(t, FLOATS)[1] > 0.0, start, end)
        # (by the band at t0, as the scan did)
        if ph.signed_velocity(bottom, FLOATS)[0] < -touch_band(ph, t0, FLOATS):
            return start, bottom
    if end > hi and ph.signed_velocity(end, FLOATS)[0] >= 0.0:
        end = hi  # back above zero past the bracket: end at the bracket
    return start, end


def _bisect(is_right, lo: float, hi: float) -> float:
    """Boundary of a predicate that is False at ``lo`` and True at ``hi``."""
    while True:
        middle = lo + 0.5 * (hi - lo)
        if middle <= lo or middle >= hi:
            return hi
        if is_right(middle):
            hi = middle
        else:
            lo = middle


def iter_phases(p: ModelParams, t_end: float, x0: float, v0: float) -> Iterator[Phase]:
    """Yield the phases of the motion from ``(x0, v0)`` at t = 0, in order, up to ``t_end``.

    The first phase's direction is the direction from rest,
    :func:`~piperobot.numerics.model.moves_forward`; the phases alternate
    after it.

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
    c_forward, c_backward = phase_coefficients(p.h1, p.h2)
    coefficient = {1: c_forward, -1: c_backward}
    sign = 1 if moves_forward(v0, p.f, p.omega, 0.0) else -1
    phase = Phase(0.0, x0, v0, sign, coefficient[sign])
    yield phase
    stalled = 0
    while (t_switch := next_switch(p, phase, t_end)) is not None:
        t_switch, stalled = past_start(t_switch, phase.t0, stalled, FLOATS)
        if stalled > MAX_STALLED_PHASES:
            raise RuntimeError(f"exact solution: no progress past t = {phase.t0!r} ({p})")
        x_switch = displacement_of_phase(
            p.omega, p.f, phase.t0, phase.x0, phase.v0, phase.c, t_switch, lib=math
        )
        phase = Phase(t_switch, float(x_switch), 0.0, -phase.sign, coefficient[-phase.sign])
        yield phase
