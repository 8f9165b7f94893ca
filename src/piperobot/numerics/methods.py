"""The conventional and the improved stepping loops (spec section 3).

Both loops take full steps of length T, the last one shortened to end at
t_end. The improved loop additionally replaces any step across which the
velocity changes sign by a reduced step that ends at the zero-velocity
point (paper eqs 9-12), and stores that point as a sample.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from piperobot.config import Case, ModelParams
from piperobot.numerics.integrators import newmark_stepper
from piperobot.numerics.model import friction_coefficient, friction_coefficients
from piperobot.numerics.samples import samples_frame

#: A full step that would stop closer than this fraction of T short of t_end
#: is stretched to end at t_end instead, so rounding in t never leaves a
#: vanishing last step.
MERGE_FRACTION = 1e-9


class SimulationError(ArithmeticError):
    """A run whose state left the floating-point range; the message is one line."""


def simulate(case: Case) -> pd.DataFrame:
    """Integrate one case and return its samples.

    Parameters
    ----------
    case : Case
        Model, time step, method and duration.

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
    *state, crossing_rows = step_loop(case)
    t, x, v, a = (_to_array(values) for values in state)
    crossing = np.zeros(len(t), dtype=bool)
    crossing[crossing_rows] = True
    return loop_samples(case.model, t, x, v, a, crossing)


def loop_samples(
    p: ModelParams, t: np.ndarray, x: np.ndarray, v: np.ndarray, a: np.ndarray, crossing
) -> pd.DataFrame:
    """Build the samples frame of a stepping loop's states, with each step's coefficient.

    Parameters
    ----------
    p : ModelParams
        The model that was integrated.
    t, x, v, a : ndarray, shape (n,)
        States at the samples, in time order, starting with the initial one.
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
    # the coefficient of each step was chosen from the state at its start,
    # which is the previous sample (at t = 0: the first step's own)
    coef = np.empty_like(t)
    coef[0] = friction_coefficient(p, v[0], a[0])
    coef[1:] = friction_coefficients(p, v[:-1], a[:-1])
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


def step_loop(case: Case) -> tuple[list, list, list, list, list]:
    """Run the stepping loop of ``case.method`` on plain floats.

    Every step goes through :func:`piperobot.numerics.integrators.newmark_stepper`,
    whose two full-length steps (one per coefficient) are built once. The
    full steps that keep the sign of v (so the coefficient of law (4) cannot
    change) run in a tight inner loop without the switching tests; the step
    that leaves the sign, and the last step, go through the general path.
    ``tests/test_methods.py`` checks the result bit for bit against the
    spec's loop written plainly on top of ``newmark_step``.

    Returns
    -------
    tuple of list
        ``(t, x, v, a, crossing_rows)``: per-sample values, and the row
        numbers of the zero-velocity points inserted by the improved method.
    """
    p = case.model
    improved = case.method == "improved"
    T, t_end = case.time_step, case.t_end
    f, omega, sin = p.f, p.omega, math.sin
    c_forward, c_backward = 2.0 * p.h2, 2.0 * p.h1
    full_forward, full_backward = newmark_stepper(T, c_forward), newmark_stepper(T, c_backward)
    last_full_start = t_end - T - MERGE_FRACTION * T

    t, x, v, a = 0.0, p.x0, p.v0, initial_acceleration(p)
    ts, xs, vs, as_, crossing_rows = [t], [x], [v], [a], []
    # bound once: a method lookup per append would cost a tenth of the loop
    t_append, x_append, v_append, a_append = ts.append, xs.append, vs.append, as_.append
    while t < t_end:
        # eq (4), from the state at the start of the step
        forward = v > 0.0 or (v == 0.0 and a > 0.0)
        c = c_forward if forward else c_backward
        full_step = full_forward if forward else full_backward
        sign = 1.0 if forward else -1.0

        # fast path: full steps whose end keeps the sign that chose c
        s, final = T, False
        while t <= last_full_start:
            t1 = t + T
            x1, v1, a1 = full_step(x, v, a, f * sin(omega * t1))
            if sign * v1 <= 0.0:  # forward: v1 <= 0; backward: v1 >= 0
                break  # this step is the general path's full step: keep it
            t = t1
            x, v, a = x1, v1, a1  # (three names swap without building a tuple)
            t_append(t)
            x_append(x)
            v_append(v)
            a_append(a)
        else:
            if t >= t_end:
                break
            # the last step, shortened to end at t_end
            s, final = t_end - t, True
            t1 = t + s
            x1, v1, a1 = newmark_stepper(s, c)(x, v, a, f * sin(omega * t1))

        # general path: the step that leaves the sign, or the last step
        if improved and ((v < 0.0 < v1) or (v > 0.0 > v1)):
            Tr = -v / (v1 - v) * s  # eq (9)
            t1 = t + Tr
            x1 = x + (x1 - x) * Tr / s  # eq (10)
            v1 = 0.0  # eq (11)
            a1 = a + (a1 - a) * Tr / s  # eq (12)
            crossing_rows.append(len(ts))
        elif final:
            t1 = t_end  # t + (t_end - t) can miss t_end by one rounding
        ts.append(t1)
        xs.append(x1)
        vs.append(v1)
        as_.append(a1)
        t, x, v, a = t1, x1, v1, a1
    return ts, xs, vs, as_, crossing_rows


def initial_acceleration(p: ModelParams) -> float:
    """Acceleration at t = 0 from eq (1), with the coefficient law (4) picks there."""
    force0 = p.f * math.sin(0.0)
    return force0 - friction_coefficient(p, p.v0, force0) * p.v0


def _to_array(values: list) -> np.ndarray:
    return np.fromiter(values, dtype=np.float64, count=len(values))
