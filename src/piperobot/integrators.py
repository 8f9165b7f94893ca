"""One time step of x'' + c x' = f sin(w t) with c held constant.

The step is a pure function of plain floats,
``step(t0, x0, v0, a0, s, c, f, omega) -> (t1, x1, v1, a1)``. It is the
definition of spec section 2; the stepping loop in :mod:`piperobot.methods`
writes the same arithmetic out for speed and is tested against it.
Another integrator would add its step here, a value of
:data:`piperobot.config.Integrator` and its branch in the loop.
"""

from __future__ import annotations

import math

# Newmark's average-acceleration parameters (spec section 2).
BETA = 0.25
GAMMA = 0.5


def newmark_step(
    t0: float, x0: float, v0: float, a0: float, s: float, c: float, f: float, omega: float
) -> tuple[float, float, float, float]:
    """Advance one Newmark step (beta = 1/4, gamma = 1/2), spec section 2.

    Parameters
    ----------
    t0, x0, v0, a0 : float
        Time, displacement, velocity and acceleration at the start.
    s : float
        Step length.
    c : float
        Friction coefficient 2h, held over the step.
    f, omega : float
        Amplitude and frequency of the forcing f sin(omega t).

    Returns
    -------
    tuple of float
        ``(t1, x1, v1, a1)`` at the end of the step.
    """
    t1 = t0 + s
    a1 = (f * math.sin(omega * t1) - c * (v0 + (1.0 - GAMMA) * s * a0)) / (1.0 + GAMMA * s * c)
    v1 = v0 + s * ((1.0 - GAMMA) * a0 + GAMMA * a1)
    x1 = x0 + s * v0 + s * s * ((0.5 - BETA) * a0 + BETA * a1)
    return t1, x1, v1, a1
