"""One time step of x'' + c x' = f sin(w t) with c held constant.

Each integrator is a pure function of plain floats with the signature
``step(t0, x0, v0, a0, s, c, f, omega) -> (t1, x1, v1, a1)``, so that the
stepping loops in :mod:`piperobot.methods` pay no per-step object cost.
"""

from __future__ import annotations

import math
from collections.abc import Callable

# Newmark's average-acceleration parameters (spec section 2).
BETA = 0.25
GAMMA = 0.5

Step = Callable[[float, float, float, float, float, float, float, float], tuple]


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


def rk4_step(
    t0: float, x0: float, v0: float, a0: float, s: float, c: float, f: float, omega: float
) -> tuple[float, float, float, float]:
    """Advance one classical Runge-Kutta step of (x, v), c held over the step.

    Same parameters and return value as :func:`newmark_step`; ``a0`` is not
    needed by the scheme and the returned acceleration is f sin(w t1) - c v1.
    """

    def accel(t: float, v: float) -> float:
        return f * math.sin(omega * t) - c * v

    half = 0.5 * s
    k1x, k1v = v0, accel(t0, v0)
    k2x, k2v = v0 + half * k1v, accel(t0 + half, v0 + half * k1v)
    k3x, k3v = v0 + half * k2v, accel(t0 + half, v0 + half * k2v)
    k4x, k4v = v0 + s * k3v, accel(t0 + s, v0 + s * k3v)
    t1 = t0 + s
    x1 = x0 + s / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
    v1 = v0 + s / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return t1, x1, v1, accel(t1, v1)


INTEGRATORS: dict[str, Step] = {"newmark": newmark_step, "rk4": rk4_step}
