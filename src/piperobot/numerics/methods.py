"""The conventional and the improved stepping loops (spec section 3).

Both loops take full steps of length T, the last one shortened to end at
t_end. The improved loop additionally replaces any step across which the
velocity changes sign by a reduced step that ends at the zero-velocity
point (paper eqs 9-12), and stores that point as a sample.
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

from piperobot.config import Case, ModelParams
from piperobot.numerics.integrators import newmark_stepper, reduced_step
from piperobot.numerics.model import forward_phase, moves_forward, phase_coefficients
from piperobot.numerics.samples import as_frame, sample_columns, samples_frame
from piperobot.numerics.stepping import last_full_start

if TYPE_CHECKING:
    import pandas as pd

#: What picks a run's first coefficient (:func:`simulate`).
Start = Literal["law", "force"]


class SimulationError(ArithmeticError):
    """A run whose state left the floating-point range; the message is one line."""


def simulate(case: Case, start: Start = "law") -> pd.DataFrame:
    """Integrate one case and return its samples.

    Parameters
    ----------
    case : Case
        Model, time step, method and duration.
    start : {"law", "force"}
        What picks the first step's coefficient: law (4), as every step
        (the paper's rule: 2 h1 from rest at t = 0), or ``force``, the
        direction the motion leaves rest in (the forcing's derivative
        where the acceleration is zero), as the exact solution and the
        event-located solvers start. Only the work-precision study's
        start-up pair runs ``force``.

    Returns
    -------
    pandas.DataFrame
        One row per sample (the initial state, the end of every step and,
        for the improved method, every zero-velocity point), columns
        :data:`piperobot.numerics.samples.COLUMNS`.

    Raises
    ------
    SimulationError
        When the state overflows to an infinity or NaN.
    """
    return as_frame(simulate_columns(case, start))


def simulate_columns(case: Case, start: Start = "law") -> dict[str, np.ndarray]:
    """Return the samples of :func:`simulate` as arrays, without building a frame.

    A command that only writes them to Parquet (``piperobot simulate``, the
    ``simulate_case`` job) so never imports pandas.

    Returns
    -------
    dict of str to ndarray
        The columns :data:`piperobot.numerics.samples.COLUMNS`, in that order.

    Raises
    ------
    SimulationError
        When the state overflows to an infinity or NaN.
    """
    run = step_loop(case, start)
    # the arrays share the record's memory: no copy of a million floats
    t, x, v, a = (
        np.frombuffer(values, dtype=np.float64) for values in (run.t, run.x, run.v, run.a)
    )
    crossing = np.zeros(len(t), dtype=bool)
    crossing[run.crossing_rows] = True
    # the coefficient is constant over each stretch that starts at a row of coef_rows
    coef = np.repeat(run.coefs, np.diff([*run.coef_rows, len(t)]))
    check_finite(t, x, v, a)
    return sample_columns(case.model, t, x, v, a, coef, crossing)


def loop_samples(
    p: ModelParams,
    t: np.ndarray,
    x: np.ndarray,
    v: np.ndarray,
    a: np.ndarray,
    coef: np.ndarray,
    crossing: np.ndarray,
) -> pd.DataFrame:
    """Build the samples frame of a stepping loop's states.

    Parameters
    ----------
    p : ModelParams
        The model that was integrated.
    t, x, v, a : ndarray, shape (n,)
        States at the samples, in time order, starting with the initial one.
    coef : ndarray, shape (n,)
        The coefficient of the step that ended at each sample (at t = 0: the
        first step's).
    crossing : ndarray of bool, shape (n,)
        Flags of the zero-velocity points inserted by the improved method.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`piperobot.numerics.samples.COLUMNS`.

    Raises
    ------
    SimulationError
        When a state is an infinity or NaN.
    """
    check_finite(t, x, v, a)
    return samples_frame(p, t, x, v, a, coef, crossing)


def check_finite(t: np.ndarray, *states: np.ndarray) -> None:
    """Raise :class:`SimulationError` at the first sample where a state is not finite."""
    bad = ~np.isfinite(np.stack(states))
    if bad.any():
        row = int(np.flatnonzero(bad.any(axis=0))[0])
        raise SimulationError(
            f"the state overflowed at t = {t[row]:.6g} (sample {row}); "
            "the model's values are too large for floating point"
        )


@dataclass
class LoopRecord:
    """What :func:`step_loop` recorded, one entry per sample unless said otherwise.

    Attributes
    ----------
    t, x, v, a : array.array of doubles ('d')
        The samples, the initial state first: C doubles in a growing buffer,
        not a list of float objects, so that a long run holds 8 bytes a
        value and becomes an ndarray without a copy.
    coef_rows, coefs : list
        The coefficient of the steps: ``coefs[k]`` for the samples from row
        ``coef_rows[k]`` up to the next such row (row 0: the first step's).
    crossing_rows : list of int
        Rows of the zero-velocity points inserted by the improved method.
    """

    t: array
    x: array
    v: array
    a: array
    coef_rows: list[int] = field(default_factory=list)
    coefs: list[float] = field(default_factory=list)
    crossing_rows: list[int] = field(default_factory=list)


def step_loop(case: Case, start: Start = "law") -> LoopRecord:
    """Run the stepping loop of ``case.method`` on plain floats.

    Each pass chooses the coefficient by law (4) from the state at the start
    (the first pass, with ``start="force"``, by the direction from rest:
    :func:`~piperobot.numerics.model.moves_forward`),
    takes full steps that keep the sign of v on the fast path
    (:func:`_steps_keeping_sign`), and then one general step: the full step
    that leaves the sign (reduced to the zero of v by the improved method),
    or the last step, shortened to end at t_end.
    ``tests/test_methods.py`` checks the result bit for bit against the
    spec's loop written plainly on top of ``newmark_step``.
    """
    p = case.model
    improved = case.method == "improved"
    T, t_end = case.time_step, case.t_end
    f, omega = p.f, p.omega
    c_forward, c_backward = phase_coefficients(p.h1, p.h2)
    full_steps = {True: newmark_stepper(T, c_forward), False: newmark_stepper(T, c_backward)}
    last_start = last_full_start(t_end, T)

    now = _LoopState(0.0, p.x0, p.v0, initial_acceleration(p))
    grid = _StepGrid(T, last_start, f, omega)
    run = LoopRecord(
        array("d", [now.t]), array("d", [now.x]), array("d", [now.v]), array("d", [now.a])
    )
    while now.t < t_end:
        if start == "force" and not run.coefs:
            forward = bool(moves_forward(now.v, f, omega, now.t))
        else:
            forward = bool(forward_phase(now.v, now.a))
        c = c_forward if forward else c_backward
        # the stretch of this c starts at the next row; the first one at row 0,
        # whose sample records the first step's coefficient
        run.coef_rows.append(len(run.t) if run.coefs else 0)
        run.coefs.append(c)
        left = _steps_keeping_sign(full_steps[forward], forward, now, grid, run)
        t, x, v, a = now.t, now.x, now.v, now.a
        if left is not None:  # a full step that leaves the sign
            s, (x1, v1, a1) = T, left
            now.k += 1.0
            t1 = now.anchor + now.k * T
        else:  # the last step, shortened to end at t_end (the fast path stops short of it)
            s = t_end - t
            x1, v1, a1 = newmark_stepper(s, c)(x, v, a, f * math.sin(omega * (t + s)))
            t1 = t_end  # t + (t_end - t) can miss t_end by one rounding
        if improved and ((v < 0.0 < v1) or (v > 0.0 > v1)):
            t1, x1, v1, a1 = reduced_step(t, x, v, a, s, x1, v1, a1)
            run.crossing_rows.append(len(run.t))
            now.anchor, now.k = t1, 0.0
        run.t.append(t1)
        run.x.append(x1)
        run.v.append(v1)
        run.a.append(a1)
        now.t, now.x, now.v, now.a = t1, x1, v1, a1
    return run


@dataclass(slots=True)
class _LoopState:
    """The state of :func:`step_loop` between its stretches of one coefficient.

    Full steps end at ``anchor + k * T``, counted from the last sample that
    ended no full step (the start, a zero of v): a sum of k steps would
    drift by k roundings and leave a sliver of a last step on long runs. k
    is a float (whole numbers are exact far beyond MAX_STEPS), so that k T
    costs no conversion from int.
    """

    t: float
    x: float
    v: float
    a: float
    anchor: float = 0.0
    k: float = 0.0


@dataclass(frozen=True, slots=True)
class _StepGrid:
    """What the full steps of a run share: the step T, the latest start of one, the forcing."""

    T: float
    last_start: float
    f: float
    omega: float


def _steps_keeping_sign(
    step: Callable[[float, float, float, float], tuple[float, float, float]],
    forward: bool,
    now: _LoopState,
    grid: _StepGrid,
    run: LoopRecord,
) -> tuple[float, float, float] | None:
    """Take full steps from ``now`` while each ends with the sign that chose c.

    Moves ``now`` on to the state reached, recording each step in ``run``.
    Stops before a step that would leave that sign (forward: end with v <=
    0; backward: v >= 0), returning its end state ``(x1, v1, a1)`` without
    recording it, or once the next step is the last one (None).

    The state lives in local names while the loop runs, and goes back to
    ``now`` once, at the end: an attribute a step would cost a tenth of the
    loop.
    """
    sign = 1.0 if forward else -1.0
    sin = math.sin
    t, x, v, a, anchor, k = now.t, now.x, now.v, now.a, now.anchor, now.k
    T, last_start, f, omega = grid.T, grid.last_start, grid.f, grid.omega
    # bound once: a method lookup per append would cost a tenth of the loop
    t_append, x_append, v_append, a_append = run.t.append, run.x.append, run.v.append, run.a.append
    left = None
    while t <= last_start:
        t1 = anchor + (k + 1.0) * T
        x1, v1, a1 = step(x, v, a, f * sin(omega * t1))
        if sign * v1 <= 0.0:
            left = (x1, v1, a1)
            break
        t, k = t1, k + 1.0
        x, v, a = x1, v1, a1  # (three names swap without building a tuple)
        t_append(t)
        x_append(x)
        v_append(v)
        a_append(a)
    now.t, now.x, now.v, now.a, now.k = t, x, v, a, k
    return left


def initial_acceleration(p: ModelParams) -> float:
    """Acceleration at t = 0 from eq (1), with the coefficient law (4) picks there.

    Law (4) (:func:`~piperobot.numerics.model.forward_phase`), as every step of
    the loops: at v0 = 0 it gives 2 h1, the paper's first-step rule.
    """
    return float(start_acceleration(p.f, p.v0, *phase_coefficients(p.h1, p.h2)))


def start_acceleration(f, v0, c_forward, c_backward):
    """Acceleration at t = 0 from eq (1) of one model (floats) or many (arrays).

    f sin(0) - c v0, with c = ``c_forward`` (2 h2) where law (4) picks it at
    the start and ``c_backward`` (2 h1) elsewhere.
    """
    force0 = f * math.sin(0.0)
    return force0 - np.where(forward_phase(v0, force0), c_forward, c_backward) * v0
