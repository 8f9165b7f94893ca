"""What the figures of the cases and of the grid show besides each case's samples.

A case's figures draw the exact solution under the computed samples and
mark the samples off the friction law; the two grid figures compare the
methods at each step size (errors in time) and over all grid cases (the
force-law residual of every sample). The frames are computed here; the
figures only draw them (:mod:`piperobot.plotting`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np
import pandas as pd

from piperobot.config import Case, ModelParams
from piperobot.metrics import ON_LAW_RTOL, errors_in_time, force_law_residual, off_law
from piperobot.numerics.exact import exact_samples, solve_exact

#: Samples per period of the exact curves drawn under the computed ones.
EXACT_POINTS_PER_PERIOD = 400


class CaseFigureData(NamedTuple):
    """What the three figures of a case draw.

    Attributes
    ----------
    samples : pandas.DataFrame
        The computed samples.
    exact : pandas.DataFrame
        The exact solution on a fine grid, with the same columns.
    off_law : ndarray of bool
        The samples off the friction law.
    """

    samples: pd.DataFrame
    exact: pd.DataFrame
    off_law: np.ndarray


def case_figure_data(samples: pd.DataFrame, case: Case) -> CaseFigureData:
    """Collect what the figures of ``case`` draw besides its ``samples``."""
    exact = exact_samples(solve_exact(case.model, case.t_end), EXACT_POINTS_PER_PERIOD)
    residual = force_law_residual(case.model, samples)
    return CaseFigureData(samples, exact, off_law(residual, samples["P"].to_numpy()))


def first_switch_times(model: ModelParams, count: int = 2) -> list[float]:
    """Return the first ``count`` switch times of the exact solution (fewer if it has fewer)."""
    switches = solve_exact(model, count * model.period).switch_times
    return [float(t) for t in switches[:count]]


class TimeErrors(NamedTuple):
    """Errors in time of the methods at one step size.

    Attributes
    ----------
    by_method : dict of str to pandas.DataFrame
        Per method: ``t``, ``x_error``, ``v_error`` at its samples.
    switch_times : ndarray
        The exact switch times.
    case : Case
        One of the runs (they share the model and the time step).
    """

    by_method: dict[str, pd.DataFrame]
    switch_times: np.ndarray
    case: Case


def time_errors(runs: Sequence[tuple[pd.DataFrame, Case]]) -> TimeErrors:
    """Errors against the exact solution in time of runs that share model and time step."""
    cases = [case for _, case in runs]
    exact = solve_exact(cases[0].model, max(c.t_end for c in cases))
    by_method: dict[str, pd.DataFrame] = {
        case.method: errors_in_time(samples, exact) for samples, case in runs
    }
    return TimeErrors(by_method, exact.switch_times, cases[0])


class Residuals(NamedTuple):
    """The force-law residual of every sample of several cases.

    Attributes
    ----------
    by_case : dict of str to (ndarray, ndarray)
        Per case id: the sample times and |P - 2h v| at them.
    floor : float
        :data:`piperobot.metrics.ON_LAW_RTOL` of the largest |P| over the
        cases: residuals at or below it count as on the law.
    """

    by_case: dict[str, tuple[np.ndarray, np.ndarray]]
    floor: float


def residuals(runs: Mapping[str, tuple[pd.DataFrame, Case]]) -> Residuals:
    """Force-law residuals of every sample of ``runs`` (case id -> samples and case)."""
    by_case = {
        case_id: (samples["t"].to_numpy(), force_law_residual(case.model, samples))
        for case_id, (samples, case) in runs.items()
    }
    scale = max(float(np.max(np.abs(s["P"].to_numpy()))) for s, _ in runs.values())
    return Residuals(by_case, ON_LAW_RTOL * (scale or 1.0))
