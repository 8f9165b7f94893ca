"""Step sensitivity (spec section 10): how the conventional/improved ratios vary with the step.

The paper's two steps, 2*pi/40 and 2*pi/80, are nested grids commensurate with
the forcing: in the settled motion every switch falls at the same offset
inside its step, period after period. This study runs both methods at every
integer number of steps per period in a range, and at non-integer numbers
spaced logarithmically inside it (where the offsets drift from period to
period), all in one call of the batch solver against one exact solution, and
summarises the conventional/improved ratio of five error metrics over each
of the two sets.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from piperobot.config import METHODS, Case, ModelParams, SensitivityStudy
from piperobot.fit import log_slope
from piperobot.metrics import compute_metrics
from piperobot.numerics.batch import simulate_batch
from piperobot.numerics.exact import ExactSolution, solve_exact
from piperobot.numerics.stepping import step_offset

#: Metrics whose conventional/improved ratio the study reports (spec section 10).
RATIO_METRICS = (
    "force_error_origin",
    "force_error_later",
    "max_abs_x_error",
    "drift_per_period_error",
    "crossing_time_error",
)
#: A logarithmically spaced step within this relative distance of an integer
#: is that integer up to the rounding of ``np.geomspace``: a commensurate step.
INTEGER_TOLERANCE = 1e-9
#: Percentiles of the summary, by numpy's default (linear) interpolation.
PERCENTILES = (10, 50, 90)


def sensitivity_steps(study: SensitivityStudy) -> tuple[np.ndarray, np.ndarray]:
    """Return the steps per period of the study's two sets.

    Returns
    -------
    commensurate : ndarray of int, shape (stop - start + 1,)
        Every integer from ``start`` to ``stop``.
    incommensurate : ndarray of float, shape (m,)
        ``np.geomspace(start, stop, incommensurate + 2)[1:-1]``, strictly
        inside the range, less any value within :data:`INTEGER_TOLERANCE`
        (relative) of an integer (such as 8 in ``geomspace(4, 16, 3)``): that
        step is already in the commensurate set, so ``m`` may fall short of
        ``incommensurate``.
    """
    start, stop = study.steps_per_period.start, study.steps_per_period.stop
    commensurate = np.arange(start, stop + 1)
    inner = np.geomspace(start, stop, study.incommensurate + 2)[1:-1]
    integer = np.abs(inner - np.round(inner)) <= INTEGER_TOLERANCE * inner
    return commensurate, inner[~integer]


def sensitivity_cases(
    study: SensitivityStudy, model: ModelParams
) -> list[tuple[float, bool, Case]]:
    """List ``(steps_per_period, commensurate, case)``, steps ascending, methods inner.

    An integer step is given to :class:`~piperobot.config.Case` as
    ``steps_per_period``, a non-integer one N as ``T = period / N``
    (= 2 pi / (w N)).
    """
    commensurate, incommensurate = sensitivity_steps(study)
    steps = [(float(n), True) for n in commensurate] + [(float(n), False) for n in incommensurate]
    cases = []
    for n, integer in sorted(steps):
        step = {"steps_per_period": int(n)} if integer else {"T": model.period / n}
        for method in METHODS:
            case = Case(model=model, method=method, periods=study.periods, **step)
            cases.append((n, integer, case))
    return cases


def sensitivity_ratios(study: SensitivityStudy, model: ModelParams) -> pd.DataFrame:
    """Both methods' metrics and their ratios at every step of the study.

    Every case goes through one call of
    :func:`~piperobot.numerics.batch.simulate_batch` (the same samples as
    :func:`~piperobot.numerics.methods.simulate`), scored by
    :func:`~piperobot.metrics.compute_metrics` against one exact solution.

    Parameters
    ----------
    study : SensitivityStudy
        Step range, number of non-integer steps, periods.
    model : ModelParams
        The model (the config's).

    Returns
    -------
    pandas.DataFrame
        One row per step, steps per period ascending: ``T`` (time units),
        ``steps_per_period`` (float), ``commensurate`` (bool), then for each
        metric m of :data:`RATIO_METRICS` the ratio ``m_ratio`` =
        |conventional m| / |improved m|, then ``conventional_m`` and
        ``improved_m``, each method's value (``drift_per_period_error``
        signed, numerical minus exact), then ``offset_backward`` and
        ``offset_forward``: where the run's last switch into each phase
        falls inside its conventional step, as a fraction of T
        (:func:`last_switch_offsets`). On a commensurate
        step the settled switches fall there every period.
    """
    listed = sensitivity_cases(study, model)
    cases = [case for _, _, case in listed]
    exact = solve_exact(model, study.periods * model.period)
    scores = [
        compute_metrics(samples, case, exact)
        for samples, case in zip(simulate_batch(cases), cases, strict=True)
    ]
    by_method = {
        method: pd.DataFrame([s for s, c in zip(scores, cases, strict=True) if c.method == method])
        for method in METHODS
    }
    firsts = listed[:: len(METHODS)]
    frame = pd.DataFrame(
        {
            "T": [case.time_step for _, _, case in firsts],
            "steps_per_period": [n for n, _, _ in firsts],
            "commensurate": [integer for _, integer, _ in firsts],
        }
    )
    conventional, improved = (by_method[m] for m in METHODS)
    for metric in RATIO_METRICS:
        ratio = conventional[metric].abs() / improved[metric].abs()
        frame[f"{metric}_ratio"] = ratio.to_numpy()
    for method in METHODS:
        for metric in RATIO_METRICS:
            frame[f"{method}_{metric}"] = by_method[method][metric].to_numpy()
    offsets = [last_switch_offsets(exact, T) for T in frame["T"]]
    frame["offset_backward"] = [backward for backward, _ in offsets]
    frame["offset_forward"] = [forward for _, forward in offsets]
    return frame


def sensitivity_summary(ratios: pd.DataFrame) -> pd.DataFrame:
    """Spread of each ratio over the commensurate and the incommensurate steps.

    Parameters
    ----------
    ratios : pandas.DataFrame
        The frame of :func:`sensitivity_ratios`.

    Returns
    -------
    pandas.DataFrame
        One row per (metric, set), metrics in :data:`RATIO_METRICS` order,
        ``commensurate`` before ``incommensurate``: ``metric``, ``set``,
        ``count`` (finite ratios used; a NaN or infinite ratio, from an
        undefined or zero metric, is left out), ``min``, ``p10``, ``median``,
        ``p90``, ``max`` (``np.percentile`` with its default linear
        interpolation), ``steps_per_period_at_min`` and
        ``steps_per_period_at_max`` (the first such step, ascending);
        ``slope``, the least-squares slope of log(ratio) against log(N),
        with ``slope_low`` and ``slope_high`` its 95 % confidence interval
        (Student's t with count - 2 degrees of freedom; NaN below three
        ratios), since a ratio that grows with N has a median set by the
        window of N; and ``median_per_n``, the median of ratio / N. A set
        without finite ratios has count 0 and NaN elsewhere.
    """
    rows = []
    for metric in RATIO_METRICS:
        for name, commensurate in (("commensurate", True), ("incommensurate", False)):
            part = ratios[ratios["commensurate"] == commensurate]
            values = part[f"{metric}_ratio"].to_numpy(dtype=float)
            steps = part["steps_per_period"].to_numpy(dtype=float)
            finite = np.isfinite(values)
            values, steps = values[finite], steps[finite]
            row = {"metric": metric, "set": name, "count": len(values)}
            if len(values):
                p10, median, p90 = np.percentile(values, PERCENTILES)
                row |= {
                    "min": values.min(),
                    "p10": p10,
                    "median": median,
                    "p90": p90,
                    "max": values.max(),
                    "steps_per_period_at_min": steps[np.argmin(values)],
                    "steps_per_period_at_max": steps[np.argmax(values)],
                    "median_per_n": float(np.median(values / steps)),
                }
                row |= log_slope(steps, values)
            rows.append(row)
    columns = ["metric", "set", "count", "min", "p10", "median", "p90", "max"]
    columns += ["steps_per_period_at_min", "steps_per_period_at_max"]
    columns += ["slope", "slope_low", "slope_high", "median_per_n"]
    return pd.DataFrame(rows, columns=columns)


def sensitivity_study(study: SensitivityStudy, model: ModelParams) -> dict[str, pd.DataFrame]:
    """Run the study: frames ``ratios`` (:func:`sensitivity_ratios`) and ``summary``."""
    ratios = sensitivity_ratios(study, model)
    return {"ratios": ratios, "summary": sensitivity_summary(ratios)}


def last_switch_offsets(exact: ExactSolution, T: float) -> tuple[float, float]:
    """Where the last switches of the exact solution fall inside steps of length ``T`` from 0.

    A conventional run's steps end at the multiples of T (the last one
    aside). A step that holds a switch keeps the old coefficient from the
    switch to its end, for (1 - offset) T, with offset the switch's position
    in its step as a fraction of T.

    Parameters
    ----------
    exact : ExactSolution
        The exact solution of the run.
    T : float
        The time step.

    Returns
    -------
    tuple of float
        The offset in [0, 1) of the last switch into the backward phase
        (v turns negative, 2h = 2 h1) and of the last one into the forward
        phase; NaN where there is none.
    """
    backward, forward = exact.last_switches()
    return step_offset(backward, T), step_offset(forward, T)
