"""Metrics of one case (spec section 6): pure functions of samples and exact solution."""

from __future__ import annotations

import json
import math
from typing import Annotated

import numpy as np
import pandas as pd
from pydantic import Field

from piperobot.config import GRID_POINTS, Case, ExactRun, ModelParams, StrictModel
from piperobot.numerics.exact import ExactSolution, solve_exact
from piperobot.numerics.interpolation import hermite_displacement, hermite_displacements
from piperobot.numerics.model import friction_coefficient

Count = Annotated[int, Field(ge=0)]
Value = Annotated[float, Field(allow_inf_nan=False)]
Size = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


class CaseMetrics(StrictModel):
    """The metrics of one case as a metrics file holds them: names, types and signs.

    ``None`` (``null`` in the file) is a value the case does not have: a
    drift for a run shorter than a period, a switch-time error where either
    solution has no switch, a residual after the first step or period for a
    run of one step or one period. Every other metric is always there.
    """

    n_steps: Annotated[int, Field(ge=1)]
    n_crossings: Count
    n_crossings_exact: Count
    x_end: Value
    x_end_exact: Value
    x_end_error: Value
    v_end: Value
    v_end_exact: Value
    drift_per_period: Value | None
    drift_per_period_exact: Value | None
    drift_per_period_error: Value | None
    max_abs_x_error: Size
    max_abs_v_error: Size
    crossing_time_error: Size | None
    force_error_origin: Size | None
    force_error_startup: Size
    force_error_max: Size
    force_error_later: Size | None


#: Names of the metrics, in the order they are reported.
METRIC_NAMES = tuple(CaseMetrics.model_fields)


def compute_metrics(
    samples: pd.DataFrame, case: Case | ExactRun, exact: ExactSolution | None = None
) -> dict[str, float | int]:
    """Compute every metric of :data:`METRIC_NAMES` for one case.

    Parameters
    ----------
    samples : pandas.DataFrame
        Stored samples of the case (columns of spec section 4).
    case : Case or ExactRun
        What produced them (its model and end time are used).
    exact : ExactSolution, optional
        Exact solution on ``[0, case.t_end]``; solved here when omitted.

    Returns
    -------
    dict
        Flat mapping from metric name to value. ``crossing_time_error`` is
        NaN where either solution has no crossing, ``drift_per_period`` NaN
        where the run is shorter than one period.
    """
    p = case.model
    if exact is None:
        exact = solve_exact(p, case.t_end)
    t = samples["t"].to_numpy()
    x = samples["x"].to_numpy()
    v = samples["v"].to_numpy()
    t_end, period = t[-1], p.period
    x_exact, v_exact, _ = exact(t)
    x_back_exact = exact(np.array([t_end - period]))[0][0] if t_end >= period else math.nan
    drift = x[-1] - hermite_displacement(t, x, v, t_end - period)
    drift_exact = x_exact[-1] - x_back_exact
    crossings = crossing_times(samples)
    switches = exact.switch_times[exact.switch_times <= t_end]
    return {
        "n_steps": len(t) - 1,
        "n_crossings": len(crossings),
        "n_crossings_exact": len(switches),
        "x_end": float(x[-1]),
        "x_end_exact": float(x_exact[-1]),
        "x_end_error": float(x[-1] - x_exact[-1]),
        "v_end": float(v[-1]),
        "v_end_exact": float(v_exact[-1]),
        "drift_per_period": float(drift),
        "drift_per_period_exact": float(drift_exact),
        "drift_per_period_error": float(drift - drift_exact),
        "max_abs_x_error": float(np.max(np.abs(x - x_exact))),
        "max_abs_v_error": float(np.max(np.abs(v - v_exact))),
        "crossing_time_error": _nearest_distance(crossings, switches),
        **force_errors(force_law_residual(p, samples), t, period),
    }


def common_grid(exact: ExactSolution, t_end: float, points: int = GRID_POINTS) -> np.ndarray:
    """Return the times at which every method of a comparison is scored: one grid for all.

    ``points`` evenly spaced times over ``[0, t_end]`` and the exact switch
    times in it, sorted. Each method is evaluated there through its own
    interpolant, so a method with few output points is not scored only
    where it chose to stop.
    """
    switches = exact.switch_times[exact.switch_times <= t_end]
    return np.unique(np.concatenate([np.linspace(0.0, t_end, points), switches]))


def grid_x_error(samples: pd.DataFrame, grid: np.ndarray, x_exact: np.ndarray) -> float:
    """Largest |x - x_exact| over ``grid``, x by cubic Hermite interpolation of the samples.

    The interpolant of the metrics (spec section 6), on (x, v) of the
    stored samples; ``grid`` must lie within the samples' time span and
    ``x_exact`` holds the exact displacement there.
    """
    t = samples["t"].to_numpy()
    x = hermite_displacements(t, samples["x"].to_numpy(), samples["v"].to_numpy(), grid)
    return float(np.max(np.abs(x - x_exact)))


def force_errors(residual: np.ndarray, t: np.ndarray, period: float) -> dict[str, float]:
    """Split the force-law residual of the samples by where it arises (spec section 6).

    Parameters
    ----------
    residual : ndarray, shape (n,)
        |P - 2h(v, a) v| per sample, from :func:`force_law_residual`.
    t : ndarray, shape (n,)
        Sample times.
    period : float
        Excitation period 2 pi / w.

    Returns
    -------
    dict
        ``force_error_origin``: the largest residual after the first step
        (the switches, next to the origin of the force-velocity plot; NaN
        for a run of one step); ``force_error_startup``: the residual at the
        end of the first step, where (4) picks 2 h1 at rest;
        ``force_error_max``: the larger of the two; and
        ``force_error_later``: the largest residual after the first
        excitation period, at the switches of the settled motion (NaN for a
        run of one period or less). The largest switch residual is often the
        first switch's, where the motion has not settled; this one says what
        the switches give once it has.
    """
    origin = float(np.max(residual[2:])) if len(residual) > 2 else math.nan
    later = residual[t > period]
    return {
        "force_error_origin": origin,
        "force_error_startup": float(residual[1]),
        "force_error_max": float(np.max(residual)),
        "force_error_later": float(np.max(later)) if later.size else math.nan,
    }


def crossing_times(samples: pd.DataFrame) -> np.ndarray:
    """Return the times where the velocity changes sign.

    Inserted zero-velocity samples count at their own time; a strict sign
    change between two consecutive samples counts at the time found by
    linear interpolation of v between them.
    """
    t = samples["t"].to_numpy()
    v = samples["v"].to_numpy()
    inserted = t[samples["crossing"].to_numpy()]
    # compare signs, not a product, which underflows for tiny velocities
    sign = np.sign(v)
    i = np.flatnonzero(sign[:-1] * sign[1:] < 0.0)
    between = t[i] - v[i] * (t[i + 1] - t[i]) / (v[i + 1] - v[i])
    return np.sort(np.concatenate((inserted, between)))


#: A sample lies on the friction law when |P - 2h v| is at most this fraction
#: of the largest |P| of its run: rounding leaves about 1e-16 of it, the
#: smallest defect of a switch in the studies is about 1e-6.
ON_LAW_RTOL = 1e-9


def off_law(residual: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Which samples leave the friction law (see :data:`ON_LAW_RTOL`)."""
    scale = float(np.max(np.abs(force))) if len(force) else 0.0
    return residual > ON_LAW_RTOL * (scale or 1.0)


def force_law_residual(p: ModelParams, samples: pd.DataFrame) -> np.ndarray:
    """|P - 2h(v, a) v| per sample, with 2h from law (4)."""
    v = samples["v"].to_numpy()
    c = friction_coefficient(p, v, samples["a"].to_numpy())
    return np.abs(samples["P"].to_numpy() - c * v)


def _nearest_distance(times: np.ndarray, reference: np.ndarray) -> float:
    """Max over ``times`` of the distance to the nearest ``reference`` time."""
    if not len(times) or not len(reference):
        return math.nan
    j = np.clip(np.searchsorted(reference, times), 1, len(reference) - 1)
    if len(reference) == 1:
        return float(np.max(np.abs(times - reference[0])))
    nearest = np.minimum(np.abs(times - reference[j - 1]), np.abs(times - reference[j]))
    return float(np.max(nearest))


def metrics_json(values: dict[str, float | int], case: Case | None = None) -> str:
    """Metrics as a JSON object; NaN and infinities become ``null`` (valid JSON).

    With ``case``, its parameters (:func:`case_parameters`) come first, so
    that a metrics file says what it scored.
    """
    shown = ({} if case is None else case_parameters(case)) | values
    clean = {
        k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in shown.items()
    }
    return json.dumps(clean, indent=1, allow_nan=False) + "\n"


def errors_in_time(samples: pd.DataFrame, exact: ExactSolution) -> pd.DataFrame:
    """Per sample: ``t``, ``x_error`` = x - x_exact(t) and ``v_error`` = v - v_exact(t)."""
    t = samples["t"].to_numpy()
    x_exact, v_exact, _ = exact(t)
    return pd.DataFrame(
        {
            "t": t,
            "x_error": samples["x"].to_numpy() - x_exact,
            "v_error": samples["v"].to_numpy() - v_exact,
        }
    )


#: What a case is, in the columns of a metrics table before its metrics.
PARAMETER_COLUMNS = (
    "omega",
    "f",
    "h1",
    "h2",
    "x0",
    "v0",
    "T",
    "steps_per_period",
    "method",
    "periods",
)


def case_parameters(case: Case) -> dict[str, float | int | str | None]:
    """Return the model, step, method and duration of a case, by :data:`PARAMETER_COLUMNS`.

    ``steps_per_period`` is None for a case given by its time step ``T``.
    """
    p = case.model
    return {
        "omega": p.omega,
        "f": p.f,
        "h1": p.h1,
        "h2": p.h2,
        "x0": p.x0,
        "v0": p.v0,
        "T": case.time_step,
        "steps_per_period": case.steps_per_period,
        "method": case.method,
        "periods": case.periods,
    }


def case_description(case: Case) -> str:
    """Describe a case in one plain line: its model, time step, method and duration."""
    p = case.model
    model = ", ".join(f"{name} = {value:g}" for name, value in p.model_dump().items())
    if case.steps_per_period is not None:
        step = f"T = {case.time_step:.6g} ({case.steps_per_period} steps per period)"
    else:
        step = f"T = {case.time_step:.6g}"
    return f"{model}; {step}; {case.method} method; {case.periods:g} periods"


def metrics_frame(rows: dict[str, dict], cases: dict[str, Case] | None = None) -> pd.DataFrame:
    """One row per case: column ``case``, the case's parameters if ``cases`` is given, the metrics.

    With ``cases``, :data:`PARAMETER_COLUMNS` (:func:`case_parameters`)
    come between ``case`` and :data:`METRIC_NAMES`, so that a sweep's rows
    say what each case was.
    """
    frame = pd.DataFrame.from_dict(rows, orient="index", columns=list(METRIC_NAMES))
    frame = frame.rename_axis("case").reset_index()
    if cases is None:
        return frame
    parameters = pd.DataFrame(
        [case_parameters(cases[case]) for case in frame["case"]], columns=list(PARAMETER_COLUMNS)
    )
    parameters["steps_per_period"] = parameters["steps_per_period"].astype("Int64")
    return pd.concat([frame[["case"]], parameters, frame[list(METRIC_NAMES)]], axis=1)
