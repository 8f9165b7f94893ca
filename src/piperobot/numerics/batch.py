"""Many cases advanced at once, as numpy arrays over cases (spec sections 3 and 9).

One Python iteration advances every case that has not reached its end by
one step with exactly the rules of :func:`piperobot.numerics.methods.step_loop`: the
coefficient from law (4) at the step's start, the last step shortened to end
at t_end (a full step that would end within ``MERGE_FRACTION * T`` of t_end
is merged into it), and for the improved method a reduced step (eqs 9-12)
wherever v changes sign strictly. Each case keeps its own model, time step,
duration and method; cases that reach their end leave the arrays. The
arithmetic is the single-case loop's, operation for operation, and the step
is :func:`piperobot.numerics.integrators.newmark_stepper`, so the samples agree with
:func:`piperobot.numerics.methods.simulate` to the last bit wherever ``np.sin`` and
``math.sin`` agree.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
import pandas as pd

from piperobot.config import Case
from piperobot.numerics.integrators import newmark_stepper, reduced_step
from piperobot.numerics.interpolation import hermite_interpolate
from piperobot.numerics.methods import initial_acceleration, last_full_start, loop_samples
from piperobot.numerics.model import forward_phase


def simulate_batch(cases: Sequence[Case]) -> list[pd.DataFrame]:
    """Integrate many cases at once and return the samples of each.

    Parameters
    ----------
    cases : sequence of Case
        Any mix of models, time steps, durations and methods.

    Returns
    -------
    list of pandas.DataFrame
        For each case, in order, the frame :func:`piperobot.numerics.methods.simulate`
        returns for it.
    """
    if not cases:
        return []
    history: list[tuple[np.ndarray, ...]] = []
    _run(cases, history)
    case, *columns = (np.concatenate(column) for column in zip(*history, strict=True))
    counts = np.bincount(case, minlength=len(cases))
    ends = np.cumsum(counts)
    # every running case takes one sample per iteration, so sample j of a
    # case comes from iteration j: it goes to row start + j of the output
    starts = ends - counts
    rows = np.concatenate([starts[record[0]] + j for j, record in enumerate(history)])
    t, x, v, a, coef, crossing = (np.empty_like(values) for values in columns)
    for out, values in zip((t, x, v, a, coef, crossing), columns, strict=True):
        out[rows] = values
    return [
        loop_samples(item.model, t[i:j], x[i:j], v[i:j], a[i:j], coef[i:j], crossing[i:j])
        for item, i, j in zip(cases, starts.tolist(), ends.tolist(), strict=True)
    ]


def drift_last_period_batch(cases: Sequence[Case]) -> np.ndarray:
    """Drift over the last excitation period of many cases, keeping no history.

    Parameters
    ----------
    cases : sequence of Case
        Any mix of models, time steps, durations and methods.

    Returns
    -------
    ndarray, shape (len(cases),)
        x(t_end) - x(t_end - 2*pi/w) of each case, with x at t_end - 2*pi/w
        from cubic Hermite interpolation on (x, v) over the step that
        contains it: the value that ``x_end - hermite_displacement(...)`` of
        :mod:`piperobot.metrics` gives on the case's samples. NaN where the
        run is shorter than one period.
    """
    x_end, x_back = _run(cases, None)
    return x_end - x_back


@dataclass
class _Running:
    """The cases still running: one entry per case in every array.

    Besides the state, each case carries the signs of v and the
    coefficient law (4) gives for its next step, so that a step only
    recomputes the few coefficients that change.
    """

    case: np.ndarray  # position in the input sequence
    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    positive: np.ndarray  # v > 0
    negative: np.ndarray  # v < 0
    forward: np.ndarray  # law (4) picks 2 h2 for the next step
    c: np.ndarray  # coefficient of the next step
    T: np.ndarray
    t_end: np.ndarray
    last_full_start: np.ndarray
    f: np.ndarray
    omega: np.ndarray
    c_forward: np.ndarray
    c_backward: np.ndarray
    improved: np.ndarray
    t_query: np.ndarray  # t_end - period until a step passes it, then +inf
    anchor: np.ndarray  # full steps end at anchor + steps * T (see step_loop)
    steps: np.ndarray  # full steps since anchor, as floats

    def keep(self, rows: np.ndarray) -> _Running:
        """Restrict every array to ``rows`` (a boolean mask or an order)."""
        return _Running(*(getattr(self, field.name)[rows] for field in fields(self)))


def _start(cases: Sequence[Case]) -> _Running:
    def column(values) -> np.ndarray:
        return np.array(list(values), dtype=np.float64)

    models = [item.model for item in cases]
    T = column(item.time_step for item in cases)
    t_end = column(item.t_end for item in cases)
    t_query = column(item.t_end - p.period for item, p in zip(cases, models, strict=True))
    v, a = column(p.v0 for p in models), column(initial_acceleration(p) for p in models)
    c_forward = column(2.0 * p.h2 for p in models)
    c_backward = column(2.0 * p.h1 for p in models)
    positive, negative = v > 0.0, v < 0.0
    forward = forward_phase(v, a)
    run = _Running(
        case=np.arange(len(cases)),
        t=np.zeros(len(cases)),
        x=column(p.x0 for p in models),
        v=v,
        a=a,
        positive=positive,
        negative=negative,
        forward=forward,
        c=np.where(forward, c_forward, c_backward),
        T=T,
        t_end=t_end,
        last_full_start=last_full_start(t_end, T),
        f=column(p.f for p in models),
        omega=column(p.omega for p in models),
        c_forward=c_forward,
        c_backward=c_backward,
        improved=np.array([item.method == "improved" for item in cases], dtype=bool),
        # shorter than a period: no x(t_end - period), the drift stays NaN
        t_query=np.where(t_query >= 0.0, t_query, math.inf),
        anchor=np.zeros(len(cases)),
        steps=np.zeros(len(cases)),
    )
    # Cases with the same phase step w*T (and method) share the phase w*t
    # of their steps, and np.sin runs about twice as fast when neighbouring
    # arguments fall in the same quarter period: keep such cases together.
    return run.keep(np.lexsort((run.improved, run.omega * T)))


def _run(
    cases: Sequence[Case], history: list[tuple[np.ndarray, ...]] | None
) -> tuple[np.ndarray, np.ndarray]:
    """Advance every case to its end.

    Returns x(t_end) and x(t_end - period) of each case; every sample
    (initial state included) is appended to ``history`` as the tuple
    ``(case, t, x, v, a, coef, crossing)`` of arrays, unless it is None;
    ``coef`` is the coefficient of the step that ended at the sample.
    """
    run = _start(cases)
    x_end = np.full(len(cases), math.nan)
    x_back = np.full(len(cases), math.nan)
    if history is not None:
        no_crossing = np.zeros(len(cases), dtype=bool)
        history.append((run.case, run.t, run.x, run.v, run.a, run.c.copy(), no_crossing))
    while run.case.size:
        t, x, v, a = run.t, run.x, run.v, run.a
        final = t > run.last_full_start
        any_final = final.any()
        steps = run.steps + 1.0
        t1 = run.anchor + steps * run.T
        if any_final:
            s = np.where(final, run.t_end - t, run.T)
            t1 = np.where(final, t + s, t1)
        else:
            s = run.T
        x1, v1, a1 = newmark_stepper(s, run.c)(x, v, a, run.f * np.sin(run.omega * t1))

        positive, negative = v1 > 0.0, v1 < 0.0
        crossed = run.improved & ((run.positive & negative) | (run.negative & positive))
        if crossed.any():
            i = np.flatnonzero(crossed)
            t1[i], x1[i], v1[i], a1[i] = reduced_step(
                t[i], x[i], v[i], a[i], s[i], x1[i], v1[i], a1[i]
            )
            positive[i] = negative[i] = False
            run.anchor[i], steps[i] = t1[i], 0.0
        if any_final:
            last = final & ~crossed
            t1[last] = run.t_end[last]  # t + (t_end - t) can miss t_end by one rounding

        passed = t1 > run.t_query
        if passed.any():
            # the step that contains t_end - period, picked as hermite_displacement does
            j = np.flatnonzero(passed)
            x_back[run.case[j]] = hermite_interpolate(
                t[j], x[j], v[j], t1[j], x1[j], v1[j], run.t_query[j]
            )
            run.t_query[j] = math.inf
        if history is not None:
            history.append((run.case, t1, x1, v1, a1, run.c.copy(), crossed))

        # eq (4) for the next step; only the cases whose choice flips need a new c
        forward = forward_phase(v1, a1)
        flipped = forward != run.forward
        if flipped.any():
            k = np.flatnonzero(flipped)
            run.c[k] = np.where(forward[k], run.c_forward[k], run.c_backward[k])
        run.t, run.x, run.v, run.a, run.steps = t1, x1, v1, a1, steps
        run.positive, run.negative, run.forward = positive, negative, forward

        # a full step ends short of t_end, so only a last step can finish a case
        if any_final and (done := t1 >= run.t_end).any():
            x_end[run.case[done]] = x1[done]
            run = run.keep(~done)
    return x_end, x_back
