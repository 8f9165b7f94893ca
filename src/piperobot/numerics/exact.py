"""Exact piecewise solution of eqs (1)-(2) (spec section 5).

The phases come from the engine of :mod:`piperobot.numerics.phases` (the
closed form of a phase and the rule that finds its end); the solution is
stored as breakpoints plus the state and direction at each, and evaluated
at any times with ``searchsorted``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from piperobot.config import ModelParams
from piperobot.numerics.model import forcing
from piperobot.numerics.phases import iter_phases, state_of_phase
from piperobot.numerics.samples import as_frame, sample_columns

if TYPE_CHECKING:
    import pandas as pd


@dataclass(frozen=True)
class ExactSolution:
    """Piecewise closed-form solution on ``[0, t_end]``.

    Attributes
    ----------
    params : ModelParams
        The model solved.
    t_end : float
        End of the solved interval.
    starts, x_starts, v_starts, coefs : ndarray, shape (m,)
        Start time, state and coefficient of each of the m phases.
    signs : ndarray of int, shape (m,)
        Direction of each phase: +1 forward (c = 2 h2), -1 backward (2 h1).
    """

    params: ModelParams
    t_end: float
    starts: np.ndarray
    x_starts: np.ndarray
    v_starts: np.ndarray
    coefs: np.ndarray
    signs: np.ndarray

    @property
    def switch_times(self) -> np.ndarray:
        """Times where the velocity changes sign, shape (m - 1,)."""
        return self.starts[1:]

    def last_switches(self) -> tuple[float, float]:
        """Return the times of the last switches into the backward and the forward phase.

        Returns
        -------
        backward, forward : float
            The last switch into the backward phase (2h = 2 h1), and the
            last one into the forward phase; NaN where there is none.
        """
        backward = self.signs[1:] < 0
        last = [
            float(times[-1]) if times.size else math.nan
            for times in (self.switch_times[backward], self.switch_times[~backward])
        ]
        return last[0], last[1]

    def phase_index(self, t, side: Literal["left", "right"] = "right") -> np.ndarray:
        """Index of the phase in force at ``t``.

        ``side="right"`` picks the phase that starts at a switch time,
        ``side="left"`` the one that ends there.
        """
        i = np.searchsorted(self.starts, np.asarray(t, dtype=np.float64), side=side) - 1
        return np.clip(i, 0, len(self.starts) - 1)

    def __call__(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Evaluate displacement, velocity and acceleration at times ``t``.

        Parameters
        ----------
        t : array_like of float
            Times in ``[0, t_end]``.

        Returns
        -------
        x, v, a : ndarray
            Same shape as ``t``; a = f sin(w t) - c v.
        """
        t = np.asarray(t, dtype=np.float64)
        i = self.phase_index(t)
        p = self.params
        x, v = state_of_phase(
            p.omega, p.f, self.starts[i], self.x_starts[i], self.v_starts[i], self.coefs[i], t
        )
        a = forcing(self.params, t) - self.coefs[i] * v
        return x, v, a


def solve_exact(p: ModelParams, t_end: float) -> ExactSolution:
    """Build the exact solution of the model on ``[0, t_end]``.

    Parameters
    ----------
    p : ModelParams
        Model and initial state.
    t_end : float
        End time (> 0).

    Returns
    -------
    ExactSolution
        Phases with switches located to machine precision.
    """
    phases = list(iter_phases(p, t_end, p.x0, p.v0))
    return ExactSolution(
        params=p,
        t_end=t_end,
        starts=np.array([ph.t0 for ph in phases]),
        x_starts=np.array([ph.x0 for ph in phases]),
        v_starts=np.array([ph.v0 for ph in phases]),
        coefs=np.array([ph.c for ph in phases]),
        signs=np.array([ph.sign for ph in phases]),
    )


def exact_samples(solution: ExactSolution, points_per_period: int) -> pd.DataFrame:
    """Sample the exact solution on a uniform grid plus every switch point.

    Parameters
    ----------
    solution : ExactSolution
        The solution to sample.
    points_per_period : int
        Uniform samples per excitation period.

    Returns
    -------
    pandas.DataFrame
        The columns of :data:`piperobot.numerics.samples.COLUMNS`; switch points have
        v = 0 and ``crossing`` set, and ``coef`` is the coefficient of the
        phase that ends at each sample.
    """
    return as_frame(exact_columns(solution, points_per_period))


def exact_columns(solution: ExactSolution, points_per_period: int) -> dict[str, np.ndarray]:
    """Return the samples of :func:`exact_samples` as arrays, for a writer needing no frame."""
    p = solution.params
    n = max(1, math.ceil(solution.t_end / p.period * points_per_period))
    switches = solution.switch_times
    t = np.union1d(np.linspace(0.0, solution.t_end, n + 1), switches)
    crossing = np.isin(t, switches)
    x, v, _ = solution(t)
    v[crossing] = 0.0
    coef = solution.coefs[solution.phase_index(t, side="left")]
    a = forcing(p, t) - coef * v
    return sample_columns(p, t, x, v, a, coef, crossing)
