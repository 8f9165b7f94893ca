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

from piperobot.config import Case, ConvergenceStudy, ModelParams
from piperobot.latex.cases import format_number
from piperobot.metrics import compute_metrics, metrics_frame
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.methods import simulate

#: Metrics whose order is fitted, with their labels in tables and figures.
ORDER_METRICS = (
    ("max_abs_x_error", "largest displacement error"),
    ("max_abs_v_error", "largest velocity error"),
    ("x_end_error", r"$|x(t_\mathrm{end})$ error$|$"),
    ("drift_per_period_error", "$|$drift error$|$"),
    ("crossing_time_error", "switch time error"),
    ("force_error_origin", "force residual at the switches"),
)


def convergence_cases(study: ConvergenceStudy, model: ModelParams) -> dict[str, Case]:
    """List the study's cases by id (``n<steps>-<method>``), step sizes outer."""
    return {
        f"n{n}-{method}": Case(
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
        :data:`piperobot.metrics.METRIC_NAMES`, then ``steps_per_period``,
        ``method`` and ``T``.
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
        Columns ``method``, ``metric``, ``order``, ``points`` (step sizes
        fitted), ``fit_from``.
    """
    rows = []
    fitted = errors[errors["steps_per_period"] >= fit_from]
    for method, group in fitted.groupby("method", sort=False):
        log_T = np.log(group["T"].to_numpy())
        for metric, _ in ORDER_METRICS:
            values = np.abs(group[metric].to_numpy(dtype=float))
            if np.all(np.isfinite(values)) and np.all(values > 0):
                order = float(np.polyfit(log_T, np.log(values), 1)[0])
            else:
                order = math.nan
            rows.append((method, metric, order, len(group), fit_from))
    return pd.DataFrame(rows, columns=["method", "metric", "order", "points", "fit_from"])


def orders_table_tex(orders: pd.DataFrame) -> str:
    """Booktabs table of the observed orders: one row per metric, one column per method."""
    methods = list(dict.fromkeys(orders["method"]))
    table = orders.set_index(["metric", "method"])["order"]
    lines = [
        r"\begin{tabular}{@{}l" + "r" * len(methods) + "@{}}",
        r"\toprule",
        " & ".join(["metric", *methods]) + r" \\",
        r"\midrule",
    ]
    for metric, label in ORDER_METRICS:
        cells = [_order(table.get((metric, m), math.nan)) for m in methods]
        lines.append(" & ".join([label, *cells]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    return "\n".join(lines)


def convergence_macros(
    errors: pd.DataFrame, orders: pd.DataFrame, study: ConvergenceStudy
) -> dict[tuple[str, str], str]:
    """Numbers of the study for the text: key ``conv``.

    Names: ``<method>_<metric>`` for each order; ``fit_from``, ``coarsest``
    and ``finest`` (steps per period); ``<method>_<metric>_ratios``, the
    error ratios per halving over the fitted step sizes, as a list.
    """
    values = {
        ("conv", "fit_from"): str(study.fit_from),
        ("conv", "coarsest"): str(min(study.steps_per_period)),
        ("conv", "finest"): str(max(study.steps_per_period)),
    }
    for row in orders.itertuples():
        values["conv", f"{row.method}_{row.metric}"] = _order(row.order)
    for method, group in errors.groupby("method", sort=False):
        # coarsest first: each ratio is the error at T over the error at T/2
        group = group[group["steps_per_period"] >= study.fit_from].sort_values(
            "T", ascending=False
        )
        for metric, _ in ORDER_METRICS:
            y = np.abs(group[metric].to_numpy(dtype=float))
            ratios = y[:-1] / y[1:]
            values["conv", f"{method}_{metric}_ratios"] = ", ".join(
                format_number(r, "num3") for r in ratios
            )
    return values


def _order(value: float) -> str:
    return "---" if math.isnan(value) else f"{value:.2f}"
