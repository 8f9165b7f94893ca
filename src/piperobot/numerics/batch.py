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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields

import numpy as np
import pandas as pd

from piperobot.config import Case
from piperobot.numerics.integrators import newmark_factors, newmark_stepper, reduced_step
from piperobot.numerics.interpolation import hermite_interpolate
from piperobot.numerics.methods import (
    SimulationError,
    last_full_start,
    loop_samples,
    start_acceleration,
)
from piperobot.numerics.model import forward_phase, phase_coefficients


def simulate_batch(
    cases: Sequence[Case], names: Sequence[str] | None = None
) -> list[pd.DataFrame]:
    """Integrate many cases at once and return the samples of each.

    Parameters
    ----------
    cases : sequence of Case
        Any mix of models, time steps, durations and methods.
    names : sequence of str, optional
        What to call each case (e.g. its id) in the error of a run that
        overflows, ``case <name>: the state overflowed ...``; without them
        the error is that of :func:`piperobot.numerics.methods.simulate`.

    Returns
    -------
    list of pandas.DataFrame
        For each case, in order, the frame :func:`piperobot.numerics.methods.simulate`
        returns for it.

    Raises
    ------
    SimulationError
        When the state of a case overflows to an infinity or NaN.
    """
    if not cases:
        return []
    history = _run_history(cases)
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
    frames = []
    for k, (item, i, j) in enumerate(zip(cases, starts.tolist(), ends.tolist(), strict=True)):
        try:
            frames.append(
                loop_samples(item.model, t[i:j], x[i:j], v[i:j], a[i:j], coef[i:j], crossing[i:j])
            )
        except SimulationError as error:
            if names is None:
                raise
            # many cases share the run: the error alone would not say whose it is
            raise SimulationError(f"case {names[k]}: {error}") from None
    return frames


def drift_last_period_batch(
    cases: Sequence[Case], progress: Callable[[int], None] | None = None
) -> np.ndarray:
    """Drift over the last excitation period of many cases, keeping no history.

    Parameters
    ----------
    cases : sequence of Case
        Any mix of models, time steps, durations and methods.
    progress : callable, optional
        Called as ``progress(steps)`` with the steps taken so far, every
        :data:`PROGRESS_EVERY` steps: a call costs nothing beside a step of
        the whole batch, and the batch is not split for it.

    Returns
    -------
    ndarray, shape (len(cases),)
        x(t_end) - x(t_end - 2*pi/w) of each case, with x at t_end - 2*pi/w
        from cubic Hermite interpolation on (x, v) over the step that
        contains it: the value that ``x_end - hermite_displacement(...)`` of
        :mod:`piperobot.metrics` gives on the case's samples. NaN where the
        run is shorter than one period.
    """
    x_end, x_back = _run_drift(cases, progress)
    return x_end - x_back


@dataclass
class _Running:
    """The cases still running: one entry per case along the last axis of every array.

    Besides the state, each case carries what law (4) chose for its next
    step: the sign of v the choice is for (+1.0 forward, -1.0 backward),
    the coefficient c and the Newmark factor 1 + gamma T c, and the same
    for either choice in a table (backward in row 0, forward in row 1), so
    that a switch is a look-up.
    """

    case: np.ndarray  # position in the input sequence
    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    sign: np.ndarray
    c: np.ndarray
    denominator: np.ndarray
    sign_table: np.ndarray  # shape (2, cases), as the three below
    c_table: np.ndarray
    denominator_table: np.ndarray
    T: np.ndarray
    predictor_factor: np.ndarray  # (1 - gamma) T, from newmark_factors
    beta_step_squared: np.ndarray  # beta T^2, from newmark_factors
    t_end: np.ndarray
    last_full_start: np.ndarray
    f: np.ndarray
    omega: np.ndarray
    improved: np.ndarray
    t_query: np.ndarray  # t_end - period until a step passes it, then +inf
    anchor: np.ndarray  # full steps end at anchor + steps * T (see step_loop)
    steps: np.ndarray  # full steps since anchor, as floats

    def keep(self, rows: np.ndarray) -> _Running:
        """Restrict every array to ``rows`` (indices, in the order wanted)."""
        # take keeps the tables C-contiguous (indexing [..., rows] would not),
        # so that choose_phase can look them up flattened without a copy
        return _Running(*(getattr(self, f.name).take(rows, axis=-1) for f in fields(self)))

    def choose_phase(self, rows: np.ndarray, forward: np.ndarray) -> None:
        """Give ``rows`` the phase law (4) chose, ``forward`` (bool, one per row)."""
        entries = forward * self.case.size + rows  # into the tables, flattened
        for chosen, table in (
            (self.sign, self.sign_table),
            (self.c, self.c_table),
            (self.denominator, self.denominator_table),
        ):
            chosen[rows] = table.ravel().take(entries)

    def quiet_steps(self) -> int:
        """Count the steps from now in which no case can start its last step or pass t_query.

        Each step advances t by at most T (a full step, up to rounding) and a
        case's last step starts after ``last_full_start``, so the case
        nearest to either mark needs at least this many steps to reach it;
        one step is kept in hand for the rounding of t.
        """
        margin = np.minimum(self.last_full_start, self.t_query) - self.t
        fewest = float(np.min(margin / self.T))
        return max(int(fewest) - 1, 0) if math.isfinite(fewest) else 0


def _start(cases: Sequence[Case]) -> _Running:
    n = len(cases)
    # one pass over the cases, one row of floats each (the columns are views
    # of it until keep() below takes them apart)
    rows = [
        (item.time_step, item.periods, p.period, p.f, p.omega, p.h1, p.h2, p.x0, p.v0)
        for item in cases
        for p in (item.model,)
    ]
    T, periods, period, f, omega, h1, h2, x0, v0 = np.array(rows, dtype=np.float64).reshape(n, 9).T
    t_end = periods * period  # Case.t_end, operation for operation
    t_query = t_end - period
    c_forward, c_backward = phase_coefficients(h1, h2)
    a0 = start_acceleration(f, v0, c_forward, c_backward)
    predictor_factor, _, beta_step_squared = newmark_factors(T, np.zeros(n))
    c_table = np.array([c_backward, c_forward])
    run = _Running(
        case=np.arange(n),
        t=np.zeros(n),
        x=x0,
        v=v0,
        a=a0,
        sign=np.empty(n),
        c=np.empty(n),
        denominator=np.empty(n),
        sign_table=np.array([np.full(n, -1.0), np.full(n, 1.0)]),
        c_table=c_table,
        denominator_table=newmark_factors(T, c_table)[1],
        T=T,
        predictor_factor=predictor_factor,
        beta_step_squared=beta_step_squared,
        t_end=t_end,
        last_full_start=last_full_start(t_end, T),
        f=f,
        omega=omega,
        improved=np.array([item.method == "improved" for item in cases], dtype=bool),
        # shorter than a period: no x(t_end - period), the drift stays NaN
        t_query=np.where(t_query >= 0.0, t_query, math.inf),
        anchor=np.zeros(n),
        steps=np.zeros(n),
    )
    run.choose_phase(np.arange(n), forward_phase(v0, a0))
    # Cases with the same phase step w*T (and method) share the phase w*t
    # of their steps, and np.sin runs about twice as fast when neighbouring
    # arguments fall in the same quarter period: keep such cases together.
    return run.keep(np.lexsort((run.improved, omega * T)))


#: No rows: the last steps of an iteration in which none can come.
_NONE = np.zeros(0, dtype=np.intp)
#: Steps of a batch run between two calls of its progress callback.
PROGRESS_EVERY = 256


class _Stepper:
    """The step of every running case, shared by both modes of the batch solver.

    Most steps of most cases are full steps that keep the sign of v, and
    :meth:`advance` is written for them: whole-array arithmetic (the time,
    the forcing, the Newmark update, and the product sign * v1 that tells
    which cases left the sign their coefficient was chosen for), then work
    on index arrays only for the few cases that left it. A case's last step
    (and the step past t_end - period, which the drift mode looks for) is
    looked for only once :meth:`_Running.quiet_steps` says that one of them
    can come.
    """

    def __init__(self, cases: Sequence[Case]) -> None:
        self.run = _start(cases)
        # scratch arrays, sliced to the cases still running: allocating
        # arrays of this size costs about as much as the arithmetic on them
        size = len(cases)
        self._product, self._left_flags = np.empty(size), np.empty(size, dtype=bool)
        self._quiet = 0

    def advance(self, t_buffer: np.ndarray, force_buffer: np.ndarray) -> _Step:
        """Take one step of every running case, into ``t_buffer`` (t1) and ``force_buffer`` (a1).

        The state of :attr:`run` is left as it was; :meth:`finish` moves
        it on.
        """
        run = self.run
        n = run.case.size
        product, left_flags = self._product[:n], self._left_flags[:n]
        t, x, v, a = run.t, run.x, run.v, run.a
        if self._quiet == 0:
            self._quiet = run.quiet_steps()
        watch = self._quiet == 0  # a case may take its last step or pass t_query now
        self._quiet = max(self._quiet - 1, 0)
        c = run.c

        np.add(run.steps, 1.0, out=run.steps)
        t1 = np.multiply(run.steps, run.T, out=t_buffer)
        t1 += run.anchor
        force = np.multiply(run.omega, t1, out=force_buffer)
        np.sin(force, out=force)
        force *= run.f
        factors = (run.predictor_factor, run.denominator, run.beta_step_squared)
        x1, v1, a1 = newmark_stepper(run.T, c, factors)(x, v, a, force)
        final = np.flatnonzero(t > run.last_full_start) if watch else _NONE
        if final.size:  # the last step, shortened to end at t_end
            s_final = run.t_end[final] - t[final]
            t1[final] = t[final] + s_final
            force_final = run.f[final] * np.sin(run.omega[final] * t1[final])
            x1[final], v1[final], a1[final] = newmark_stepper(s_final, c[final])(
                x[final], v[final], a[final], force_final
            )

        # the cases whose v1 left the sign their coefficient was chosen for:
        # v1 <= 0 forward, v1 >= 0 backward (NaN goes on unseen: such a run
        # is refused by check_finite or gives a NaN drift anyway)
        np.multiply(run.sign, v1, out=product)
        np.less_equal(product, 0.0, out=left_flags)
        left = np.flatnonzero(left_flags)
        # a strict change of sign: v0 had the phase's sign (it was not 0)
        crossed = left[(product[left] < 0.0) & (v[left] != 0.0) & run.improved[left]]
        if crossed.size:
            s = run.T[crossed]
            if final.size:  # a last step that crosses is reduced from its own length
                at_end = np.isin(crossed, final, assume_unique=True)
                s[at_end] = run.t_end[crossed[at_end]] - t[crossed[at_end]]
            t1[crossed], x1[crossed], v1[crossed], a1[crossed] = reduced_step(
                t[crossed],
                x[crossed],
                v[crossed],
                a[crossed],
                s,
                x1[crossed],
                v1[crossed],
                a1[crossed],
            )
            run.anchor[crossed], run.steps[crossed] = t1[crossed], 0.0
        if final.size:
            last = np.setdiff1d(final, crossed, assume_unique=True)
            t1[last] = run.t_end[last]  # t + (t_end - t) can miss t_end by one rounding
        return _Step(t1, x1, v1, a1, c, left, crossed, final, watch)

    def finish(self, step: _Step) -> tuple[np.ndarray, np.ndarray]:
        """Move :attr:`run` on to the end of ``step``; drop the cases it ended.

        Returns
        -------
        tuple of ndarray
            The rows (of the run before the step) of the cases that reached
            their end, and those cases' positions in the input sequence.
        """
        run = self.run
        # eq (4) for the next step: only the cases that left their sign can switch
        left = step.left
        run.choose_phase(left, forward_phase(step.v1[left], step.a1[left]))
        run.t, run.x, run.v, run.a = step.t1, step.x1, step.v1, step.a1
        # a full step ends short of t_end, so only a last step can finish a case
        final = step.final
        if final.size and (done := final[step.t1[final] >= run.t_end[final]]).size:
            running = np.ones(run.case.size, dtype=bool)
            running[done] = False
            self.run = run.keep(np.flatnonzero(running))
            return done, run.case[done]
        return _NONE, _NONE


@dataclass
class _Step:
    """One step of :meth:`_Stepper.advance`: the states at its end and the rows it picked.

    ``c`` is the coefficient of the step; ``left``, ``crossed`` and
    ``final`` are rows of the running cases: those whose v1 left the sign
    their coefficient was chosen for, those the improved method reduced to
    the zero of v, and those that took their last step; ``watch`` says
    whether the last steps and t_query were looked for in this step.
    """

    t1: np.ndarray
    x1: np.ndarray
    v1: np.ndarray
    a1: np.ndarray
    c: np.ndarray
    left: np.ndarray
    crossed: np.ndarray
    final: np.ndarray
    watch: bool


def _run_history(cases: Sequence[Case]) -> list[tuple[np.ndarray, ...]]:
    """Advance every case to its end, keeping every sample.

    Returns one tuple ``(case, t, x, v, a, coef, crossing)`` of arrays per
    iteration, the initial states first; ``coef`` is the coefficient of the
    step that ended at the sample.
    """
    stepper = _Stepper(cases)
    run = stepper.run
    # no x(t_end - period) to find: its mark need not stop the quiet steps
    run.t_query[:] = math.inf
    no_crossing = np.zeros(len(cases), dtype=bool)
    history: list[tuple[np.ndarray, ...]] = [
        (run.case, run.t, run.x, run.v, run.a, run.c.copy(), no_crossing)
    ]
    while stepper.run.case.size:
        n = stepper.run.case.size
        # the samples are kept: new arrays for each step
        step = stepper.advance(np.empty(n), np.empty(n))
        crossing = np.zeros(n, dtype=bool)
        crossing[step.crossed] = True
        history.append(
            (stepper.run.case, step.t1, step.x1, step.v1, step.a1, step.c.copy(), crossing)
        )
        stepper.finish(step)
    return history


def _run_drift(
    cases: Sequence[Case], progress: Callable[[int], None] | None
) -> tuple[np.ndarray, np.ndarray]:
    """Advance every case to its end, keeping no samples: x(t_end) and x(t_end - period)."""
    stepper = _Stepper(cases)
    x_end = np.full(len(cases), math.nan)
    x_back = np.full(len(cases), math.nan)
    # The time and the forcing (which the step turns into a1) take turns in
    # two buffers each, so that a step never writes over the state it starts from.
    size = len(cases)
    turns = [(np.empty(size), np.empty(size)) for _ in range(2)]
    iteration = 0
    while stepper.run.case.size:
        n = stepper.run.case.size
        step = stepper.advance(*(buffer[:n] for buffer in turns[iteration % 2]))
        iteration += 1
        if progress is not None and iteration % PROGRESS_EVERY == 0:
            progress(iteration)
        run = stepper.run
        if step.watch and (passed := np.flatnonzero(step.t1 > run.t_query)).size:
            # the step that contains t_end - period, picked as hermite_displacement does
            x_back[run.case[passed]] = hermite_interpolate(
                run.t[passed],
                run.x[passed],
                run.v[passed],
                step.t1[passed],
                step.x1[passed],
                step.v1[passed],
                run.t_query[passed],
            )
            run.t_query[passed] = math.inf
        done, ended = stepper.finish(step)
        x_end[ended] = step.x1[done]
    return x_end, x_back
