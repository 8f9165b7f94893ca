"""Eqs (1)-(2) integrated by scipy's ``solve_ivp``, event-located or not: the solver driver.

The work-precision study (:mod:`piperobot.studies.workprecision`) runs it at
each solver and tolerance beside the Newmark integrators. scipy's
integrators are imported here and nowhere else in the package (its
statistics only in :mod:`piperobot.fit`), and only when :func:`ivp_solve`
runs: the jobs that import the study for its labels and tables (the LaTeX
tables, the other studies' macros) do not pay its half second of imports.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.model import (
    forcing,
    friction_coefficient,
    moves_forward,
    phase_coefficients,
)
from piperobot.numerics.model import rest_direction as _rest_direction


@dataclass(frozen=True)
class IvpRun:
    """The output of :func:`ivp_solve`.

    Attributes
    ----------
    t, x, v : ndarray, shape (n,)
        The solver's step points, over all segments (a restart point, which
        repeats the end of the segment before, appears once).
    drift : float
        x(t_end) - x(t_end - period), the second from the dense output.
    switches : ndarray, shape (m,)
        Event times, one per restart (empty without events).
    segment_coefficients : ndarray, shape (m + 1,)
        The coefficient 2h each segment held (without events: NaN, one).
    nfev, njev, nlu : int
        Sums over the segments of what ``solve_ivp`` reports.
    n_event_calls, rhs_calls : int
        Calls of the event function and of the right-hand side, counted.
    dense : tuple of scipy.integrate.OdeSolution
        Each segment's dense output, in time order (:meth:`x_at`).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    drift: float
    switches: np.ndarray
    segment_coefficients: np.ndarray
    nfev: int
    njev: int
    nlu: int
    n_event_calls: int
    rhs_calls: int
    dense: tuple = ()

    def x_at(self, times: np.ndarray) -> np.ndarray:
        """Displacement at ``times`` (within the run) from the solver's own dense output.

        A time shared by two segments (a restart) takes the later one's, whose
        start is the earlier one's interpolated state there.
        """
        times = np.asarray(times, dtype=float)
        x = np.full(times.shape, np.nan)
        for piece in self.dense:
            inside = (times >= piece.t_min) & (times <= piece.t_max)
            if inside.any():
                x[inside] = piece(times[inside])[0]
        return x


def rest_direction(p: ModelParams, t: float) -> float:
    """Return a number whose sign the velocity takes just after rest at ``t``.

    :func:`piperobot.numerics.model.rest_direction` of the model: the
    acceleration at rest, f sin(w t), or where that is zero its derivative
    f w cos(w t) (spec section 5).
    """
    return float(_rest_direction(p.f, p.omega, t))


def segment_coefficient(p: ModelParams, t0: float, v0: float) -> float:
    """Return the coefficient 2h of a segment that starts at ``t0`` with velocity ``v0``.

    Law (4) by :func:`piperobot.numerics.model.moves_forward`: the sign of
    v0, or at rest the direction the velocity takes next; the rule of every
    event-located restart, for ``solve_ivp`` and CVODE alike.
    """
    forward = moves_forward(v0, p.f, p.omega, t0)
    return phase_coefficients(p.h1, p.h2)[0 if forward else 1]


def ivp_solve(
    p: ModelParams, t_end: float, solver: str, rtol: float, atol: float, events: bool = True
) -> IvpRun:
    """Integrate eqs (1)-(2) on ``[0, t_end]`` with ``scipy.integrate.solve_ivp``.

    With ``events``, each segment holds one coefficient and ends at a
    terminal event v = 0 that fires in either direction; the next segment
    starts at the event time from the solver's state there (``y_events``),
    with v set to exactly 0 and the coefficient of the direction from rest,
    :func:`piperobot.numerics.model.moves_forward`, the exact solution's
    rule: law (4) with a = f sin(w t), except where that acceleration is 0
    (t = 0 for the paper's data). There (4) gives 2 h1, the paper's rule
    for Newmark's first step, but the velocity grows with the sign of the
    forcing's derivative; a solver that held 2 h1 there would stop on its
    event at once. So the derivative stands in for a there
    (:func:`rest_direction`).

    scipy does not skip an event at the start of an integration: with
    g(t0) = v = 0 the first step's sign change (up or down) counts, and the
    root found is t0 itself. The event function therefore returns, at
    exactly t0, the sign the velocity takes next (the direction above);
    elsewhere it returns v.

    Without events the right-hand side picks 2h by the sign of v at each
    call, by law (2) (at v = 0 the friction force 2h v is 0 whichever
    coefficient is taken), so the switch happens inside a step.

    Parameters
    ----------
    p : ModelParams
        Model and initial state.
    t_end : float
        End time (at least one period, for the drift).
    solver : str
        A ``solve_ivp`` method: ``RK45``, ``DOP853``, ``LSODA``, ``Radau``, ...
    rtol, atol : float
        Tolerances passed to ``solve_ivp``.
    events : bool
        Event-located (True) or a single integration (False).

    Returns
    -------
    IvpRun
        Step points, drift, switches and counts.

    Raises
    ------
    RuntimeError
        When a solver fails, or an event makes no progress (a motion that
        never leaves rest, such as f = 0 with v0 = 0).
    """
    from scipy.integrate import solve_ivp

    counts = {"rhs": 0, "event": 0}

    def rhs_with(coefficient):
        def rhs(t, y):
            counts["rhs"] += 1
            c = friction_coefficient(p, y[1], 0.0) if coefficient is None else coefficient
            return np.array([y[1], float(forcing(p, t)) - c * y[1]])

        return rhs

    t0, y0 = 0.0, np.array([p.x0, p.v0])
    pieces, switches, coefficients = [], [], []
    nfev = njev = nlu = 0
    while True:
        event, coefficient = None, None
        if events:
            start = y0[1] if y0[1] != 0.0 else rest_direction(p, t0)
            coefficient = segment_coefficient(p, t0, y0[1])
            event = _counted_event(counts, t0, start)
        coefficients.append(math.nan if coefficient is None else coefficient)
        sol = solve_ivp(
            rhs_with(coefficient),
            (t0, t_end),
            y0,
            method=solver,
            rtol=rtol,
            atol=atol,
            events=event,
            dense_output=True,
        )
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp {solver} failed at t = {sol.t[-1]:.6g}: {sol.message}")
        nfev, njev, nlu = nfev + sol.nfev, njev + sol.njev, nlu + sol.nlu
        pieces.append(sol)
        if sol.status == 0:
            break
        t_switch = float(sol.t_events[0][0])
        if not t_switch > t0:
            raise RuntimeError(f"solve_ivp {solver}: the event at t = {t0:.6g} makes no progress")
        switches.append(t_switch)
        if t_switch >= t_end:
            break
        t0, y0 = t_switch, np.array([sol.y_events[0][0][0], 0.0])

    t = np.concatenate([pieces[0].t] + [sol.t[1:] for sol in pieces[1:]])
    y = np.concatenate([pieces[0].y] + [sol.y[:, 1:] for sol in pieces[1:]], axis=1)
    t_back = t[-1] - p.period
    back = next(sol for sol in pieces if sol.t[0] <= t_back <= sol.t[-1])
    return IvpRun(
        t=t,
        x=y[0],
        v=y[1],
        drift=float(y[0, -1] - back.sol(t_back)[0]),
        switches=np.array(switches),
        segment_coefficients=np.array(coefficients),
        nfev=int(nfev),
        njev=int(njev),
        nlu=int(nlu),
        n_event_calls=counts["event"],
        rhs_calls=counts["rhs"],
        dense=tuple(sol.sol for sol in pieces),
    )


def _counted_event(counts: dict, t0: float, start: float):
    """Terminal event v = 0 in both directions, reporting ``start`` at exactly ``t0``."""

    def at_rest(t, y):
        counts["event"] += 1
        return y[1] if t != t0 else start

    # solve_ivp reads these attributes of the event function
    at_rest.terminal = True  # type: ignore[attr-defined]
    at_rest.direction = 0.0  # type: ignore[attr-defined]
    return at_rest
