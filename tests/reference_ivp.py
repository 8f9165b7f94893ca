"""An independent reference for the exact solution, built on scipy's solve_ivp.

Used by the tests and by ``benchmarks/bench_core.py``.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from piperobot.config import ModelParams


def solve_ivp_reference(
    p: ModelParams,
    t_end: float,
    t_eval: np.ndarray,
    rtol: float = 1e-11,
    atol: float | None = None,
):
    """Integrate eqs (1)-(2) phase by phase with terminal events at v = 0.

    Returns the switch times and (x, v) at ``t_eval``. The phase that
    follows a rest state is chosen from the sign of f sin(wt), or of its
    derivative where that is zero, as in spec section 5; after an event the
    other phase follows.
    """
    t0, state = 0.0, np.array([p.x0, p.v0])
    if p.v0 != 0.0:
        sign = 1 if p.v0 > 0 else -1
    else:
        force = p.f * np.sin(0.0)
        sign = 1 if (force > 0 or (force == 0 and p.f * p.omega > 0)) else -1
    switches, xs, vs = [], [], []
    remaining = np.asarray(t_eval, dtype=float)
    while True:
        c = 2 * p.h2 if sign > 0 else 2 * p.h1

        def rhs(t, y, c=c):
            return [y[1], p.f * np.sin(p.omega * t) - c * y[1]]

        def at_rest(t, y):
            return y[1]

        at_rest.terminal = True
        at_rest.direction = -sign
        sol = solve_ivp(
            rhs,
            (t0, t_end),
            state,
            method="DOP853",
            rtol=rtol,
            atol=rtol * 1e-2 if atol is None else atol,
            events=at_rest,
            dense_output=True,
        )
        t_stop = sol.t_events[0][0] if sol.status == 1 else t_end
        inside = remaining <= t_stop
        if inside.any():
            y = sol.sol(remaining[inside])
            xs.append(y[0])
            vs.append(y[1])
            remaining = remaining[~inside]
        if sol.status != 1:
            break
        switches.append(t_stop)
        t0, state, sign = t_stop, np.array([sol.y_events[0][0][0], 0.0]), -sign
    return np.array(switches), np.concatenate(xs), np.concatenate(vs)
