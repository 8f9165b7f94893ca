"""Straight-line fits on log-log axes, with the 95 % interval of the slope."""

from __future__ import annotations

import numpy as np


def log_slope(x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """Fit log(y) = a + b log(x) by least squares: b and its 95 % confidence interval.

    Parameters
    ----------
    x, y : ndarray
        Positive values; pairs where ``y`` is not positive are left out.

    Returns
    -------
    dict
        ``slope`` (b, from ``np.polyfit``), ``slope_low`` and ``slope_high``
        (b -+ t s_b, with t the 97.5 % quantile of Student's t at n - 2
        degrees of freedom and s_b the standard error of b); NaN where
        fewer than three pairs are left or ``x`` does not vary.
    """
    positive = y > 0
    log_x, log_y = np.log(x[positive]), np.log(y[positive])
    if len(log_x) < 3 or np.ptp(log_x) == 0:
        return {"slope": np.nan, "slope_low": np.nan, "slope_high": np.nan}
    # scipy only here: the jobs that fit nothing do not import it
    from scipy.stats import t as student

    slope, intercept = np.polyfit(log_x, log_y, 1)
    residuals = log_y - (intercept + slope * log_x)
    centred = log_x - log_x.mean()
    spread = np.sqrt(residuals @ residuals / (len(log_x) - 2) / (centred @ centred))
    half = float(student.ppf(0.975, len(log_x) - 2)) * spread
    return {"slope": float(slope), "slope_low": slope - half, "slope_high": slope + half}
