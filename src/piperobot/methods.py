"""The conventional and the improved stepping loops (spec section 3).

Both loops take full steps of length T, the last one shortened to end at
t_end. The improved loop additionally replaces any step across which the
velocity changes sign by a reduced step that ends at the zero-velocity
point (paper eqs 9-12), and stores that point as a sample.
"""

from __future__ import annotations

import math

import pandas as pd

from piperobot.config import Case
from piperobot.integrators import INTEGRATORS
from piperobot.model import friction_coefficient
from piperobot.samples import samples_frame

#: A full step that would stop closer than this fraction of T short of t_end
#: is stretched to end at t_end instead, so rounding in t never leaves a
#: vanishing last step.
MERGE_FRACTION = 1e-9


def simulate(case: Case) -> pd.DataFrame:
    """Integrate one case and return its samples.

    Parameters
    ----------
    case : Case
        Model, time step, method, integrator and duration.

    Returns
    -------
    pandas.DataFrame
        One row per sample (the initial state, the end of every step and,
        for the improved method, every zero-velocity point), columns
        :data:`piperobot.samples.COLUMNS`.
    """
    t, x, v, a, coef, crossing = step_loop(case)
    return samples_frame(case.model, t, x, v, a, coef, crossing)


def step_loop(case: Case) -> tuple[list, list, list, list, list, list]:
    """Run the stepping loop of ``case.method`` on plain floats.

    Returns
    -------
    tuple of list
        ``(t, x, v, a, coef, crossing)``: per-sample values, where ``coef`` is
        the coefficient of the step that ended at the sample (at t = 0, the one
        chosen for the first step) and ``crossing`` flags inserted
        zero-velocity points.
    """
    p = case.model
    step = INTEGRATORS[case.integrator]
    improved = case.method == "improved"
    T, t_end = case.time_step, case.t_end
    f, omega = p.f, p.omega
    c_forward, c_backward = 2.0 * p.h2, 2.0 * p.h1
    last_full_start = t_end - T - MERGE_FRACTION * T

    t, x, v = 0.0, p.x0, p.v0
    force0 = f * math.sin(0.0)
    a = force0 - friction_coefficient(p, v, force0) * v
    ts, xs, vs, as_, cs, flags = [t], [x], [v], [a], [friction_coefficient(p, v, a)], [False]
    while t < t_end:
        # eq (4), chosen from the state at the start of the step
        c = c_forward if (v > 0.0 or (v == 0.0 and a > 0.0)) else c_backward
        final = t > last_full_start
        s = t_end - t if final else T
        t1, x1, v1, a1 = step(t, x, v, a, s, c, f, omega)
        crossed = improved and ((v < 0.0 < v1) or (v > 0.0 > v1))
        if crossed:
            Tr = -v / (v1 - v) * s  # eq (9)
            t1 = t + Tr
            x1 = x + (x1 - x) * Tr / s  # eq (10)
            v1 = 0.0  # eq (11)
            a1 = a + (a1 - a) * Tr / s  # eq (12)
        elif final:
            t1 = t_end  # t + (t_end - t) can miss t_end by one rounding
        ts.append(t1)
        xs.append(x1)
        vs.append(v1)
        as_.append(a1)
        cs.append(c)
        flags.append(crossed)
        t, x, v, a = t1, x1, v1, a1
    return ts, xs, vs, as_, cs, flags
