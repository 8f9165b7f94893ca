"""The convergence study (spec section 9): errors over a ladder of step sizes, and their orders.

For every (steps_per_period, method) of ``studies.convergence`` the metrics of
section 6 are computed against the exact solution; the observed order of a
metric is the least-squares slope of log|error| against log T over the step
sizes with at least ``fit_from`` steps per period.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from piperobot.config import Case, ConvergenceStudy, ModelParams, case_id
from piperobot.fit import log_slope
from piperobot.metrics import common_grid, compute_metrics, grid_x_error, metrics_frame
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.methods import simulate

#: Metrics whose order is fitted, with their labels in tables and figures.
ORDER_METRICS = (
    ("max_abs_x_error", "largest displacement error"),
    ("max_abs_v_error", "largest velocity error"),
    ("x_end_error", r"$|x(t_\mathrm{end})$ error$|$"),
    ("drift_per_period_error", "$|$drift error$|$"),
    ("crossing_time_error", "switch-time error"),
    ("force_error_origin", "force residual at the switches"),
)


def convergence_cases(study: ConvergenceStudy, model: ModelParams) -> dict[str, Case]:
    """List the study's cases by id (``n<steps>-<method>``), step sizes outer."""
    return {
        case_id(n, method): Case(
            model=model, steps_per_period=n, method=method, periods=study.periods
        )
        for n in study.steps_per_period
        for method in study.method
    }


def convergence_errors(study: ConvergenceStudy, model: ModelParams) -> pd.DataFrame:
    """Metrics of every case of the study against one exact solution.

    Returns
    -------
    pandas.DataFrame
        One row per case: ``case``, the metrics of
        :data:`piperobot.metrics.METRIC_NAMES`, ``max_abs_x_error_grid``
        (the largest displacement error on the common grid of the
        work-precision study, :func:`piperobot.metrics.common_grid`), then
        ``steps_per_period``, ``method`` and ``T``.
    """
    cases = convergence_cases(study, model)
    exact = solve_exact(model, study.periods * model.period)
    # the ladder's cases differ 256-fold in length: advanced in lock step, the
    # batch solver would spend 15 times longer on numpy calls over two or three
    # cases than the single-case loop needs (1.2 s against 0.08 s); the samples
    # are the same (tests/test_batch.py)
    runs = [simulate(case) for case in cases.values()]
    rows = {
        case_id: compute_metrics(samples, case, exact)
        for (case_id, case), samples in zip(cases.items(), runs, strict=True)
    }
    frame = metrics_frame(rows)
    t_end = study.periods * model.period
    grid = common_grid(exact, t_end)
    x_grid = exact(grid)[0]
    frame["max_abs_x_error_grid"] = [grid_x_error(samples, grid, x_grid) for samples in runs]
    frame["steps_per_period"] = [c.steps_per_period for c in cases.values()]
    frame["method"] = [c.method for c in cases.values()]
    frame["T"] = [c.time_step for c in cases.values()]
    return frame


def observed_orders(errors: pd.DataFrame, fit_from: int) -> pd.DataFrame:
    """Least-squares slopes of log|error| against log T, per method and metric.

    A metric that is zero or NaN at a fitted step size has no order (NaN).

    Returns
    -------
    pandas.DataFrame
        Columns ``method``, ``metric``, ``order``, ``order_low`` and
        ``order_high`` (its 95 % interval, :func:`piperobot.fit.log_slope`;
        NaN with fewer than three step sizes), ``points`` (step sizes
        fitted), ``fit_from``.
    """
    rows = []
    fitted = errors[errors["steps_per_period"] >= fit_from]
    for method, group in fitted.groupby("method", sort=False):
        T = group["T"].to_numpy()
        for metric, _ in ORDER_METRICS:
            values = np.abs(group[metric].to_numpy(dtype=float))
            if np.all(np.isfinite(values)) and np.all(values > 0):
                order = float(np.polyfit(np.log(T), np.log(values), 1)[0])
                fit = log_slope(T, values)
                low, high = fit["slope_low"], fit["slope_high"]
            else:
                order = low = high = math.nan
            rows.append((method, metric, order, low, high, len(group), fit_from))
    columns = ["method", "metric", "order", "order_low", "order_high", "points", "fit_from"]
    return pd.DataFrame(rows, columns=columns)


def halving_ratios(errors: pd.DataFrame, fit_from: int) -> pd.DataFrame:
    """Error ratios per halving of the step, over the fitted step sizes, coarsest first.

    Returns
    -------
    pandas.DataFrame
        Columns ``method``, ``metric``, ``steps_per_period`` (of the coarser
        step) and ``ratio``, the absolute error at T over that at the next
        finer step, for each metric of :data:`ORDER_METRICS`.
    """
    rows = []
    for method, group in errors.groupby("method", sort=False):
        group = group[group["steps_per_period"] >= fit_from].sort_values("T", ascending=False)
        steps = group["steps_per_period"].to_numpy()
        for metric, _ in ORDER_METRICS:
            y = np.abs(group[metric].to_numpy(dtype=float))
            ratios = y[:-1] / y[1:]
            rows += [
                (method, metric, int(n), float(r)) for n, r in zip(steps, ratios, strict=False)
            ]
    return pd.DataFrame(rows, columns=["method", "metric", "steps_per_period", "ratio"])
