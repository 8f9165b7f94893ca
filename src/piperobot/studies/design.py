"""The design map (spec section 9): the robot's speed over frequency and friction asymmetry.

At every point (omega, h_ratio) of ``studies.design`` the model takes h1 and
f from the config, h2 = h_ratio * h1, and x0 and v0 from the config. The
exact solution gives the steady drift per period (the fixed point of the
period map) and the drift over the last of ``periods`` periods; each
numerical method and step size gives its own drift over that same last
period, computed for all points at once by the batch solver. The table has
one row per (omega, h_ratio, steps_per_period, method).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable

import numpy as np
import pandas as pd

from piperobot.config import Case, DesignStudy, ModelParams
from piperobot.numerics.batch import drift_last_period_batch
from piperobot.numerics.model import quasi_static_velocity
from piperobot.numerics.steady import exact_drifts_batch

#: Columns of the design table, in order (spec section 9).
DESIGN_COLUMNS = (
    "omega",
    "h_ratio",
    "h1",
    "h2",
    "f",
    "steps_per_period",
    "method",
    "periods",
    "drift",
    "drift_exact",
    "drift_rel_error",
    "drift_steady_exact",
    "mean_velocity_exact",
)
#: Points handed to the batch solver at once when progress is reported.
PROGRESS_BLOCK = 64


def design_points(study: DesignStudy) -> list[tuple[float, float]]:
    """All (omega, h_ratio) points of the map, omega outer, in table order."""
    omegas = np.linspace(study.omega.start, study.omega.stop, study.omega.num)
    return [(float(w), float(r)) for w in omegas for r in study.h_ratio]


def chunk_points(study: DesignStudy, chunk: int) -> list[tuple[float, float]]:
    """Return the points of chunk number ``chunk`` (0-based), ``chunk_size`` at a time."""
    start = chunk * study.chunk_size
    return design_points(study)[start : start + study.chunk_size]


def chunk_description(study: DesignStudy, chunk: int) -> str:
    """Describe a chunk for its file: the study's settings and the chunk's number."""
    return json.dumps({"study": study.model_dump(mode="json"), "chunk": chunk}, sort_keys=True)


def chunk_problem(frame: pd.DataFrame, study: DesignStudy, chunk: int) -> str | None:
    """Say why ``frame`` is not chunk ``chunk`` of the map, or return None if it is.

    A chunk holds one row per point of :func:`chunk_points`, step size and
    method, in that order: the chunks of a map together cover it exactly.
    """
    points = chunk_points(study, chunk)
    variants = len(study.steps_per_period) * len(study.method)
    if len(frame) != len(points) * variants:
        return f"{len(frame)} rows; chunk {chunk} has {len(points) * variants}"
    omega = np.repeat([w for w, _ in points], variants)
    h_ratio = np.repeat([r for _, r in points], variants)
    if not (
        np.array_equal(frame["omega"].to_numpy(), omega)
        and np.array_equal(frame["h_ratio"].to_numpy(), h_ratio)
    ):
        return f"its points are not those of chunk {chunk} of the map"
    return None


def point_model(model: ModelParams, omega: float, h_ratio: float) -> ModelParams:
    """Return the model at one point of the map: omega given, h2 = h_ratio * h1."""
    return model.model_copy(update={"omega": omega, "h2": h_ratio * model.h1})


def design_table(
    study: DesignStudy,
    model: ModelParams,
    points: list[tuple[float, float]],
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Compute the design table at ``points``: one row per point, step size and method.

    Parameters
    ----------
    study : DesignStudy
        Step sizes, methods and periods.
    model : ModelParams
        The config's model (h1, f, x0, v0).
    points : list of (omega, h_ratio)
        Where to evaluate, e.g. :func:`chunk_points`.
    progress : callable, optional
        Called as ``progress(done, total)`` in points after each block.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`DESIGN_COLUMNS`.
    """
    blocks = []
    step = PROGRESS_BLOCK if progress else max(len(points), 1)
    for start in range(0, len(points), step):
        blocks.append(_block(study, model, points[start : start + step]))
        if progress:
            progress(min(start + step, len(points)), len(points))
    if not blocks:
        return pd.DataFrame({name: [] for name in DESIGN_COLUMNS})
    return pd.concat(blocks, ignore_index=True)


def _block(study: DesignStudy, model: ModelParams, points: list) -> pd.DataFrame:
    models = [point_model(model, w, r) for w, r in points]
    exact = np.column_stack(exact_drifts_batch(models, study.periods))
    variants = [(n, m) for n in study.steps_per_period for m in study.method]
    cases = [
        Case(model=p, steps_per_period=n, method=m, periods=study.periods)
        for p in models
        for n, m in variants
    ]
    drift = drift_last_period_batch(cases)
    k = len(variants)
    last, steady = np.repeat(exact[:, 0], k), np.repeat(exact[:, 1], k)
    omega = np.repeat([w for w, _ in points], k)
    return pd.DataFrame(
        {
            "omega": omega,
            "h_ratio": np.repeat([r for _, r in points], k),
            "h1": model.h1,
            "h2": np.repeat([p.h2 for p in models], k),
            "f": model.f,
            "steps_per_period": np.tile([n for n, _ in variants], len(points)).astype(np.int64),
            "method": np.tile([m for _, m in variants], len(points)),
            "periods": np.int64(study.periods),
            "drift": drift,
            "drift_exact": last,
            "drift_rel_error": _relative(drift - last, last),
            "drift_steady_exact": steady,
            "mean_velocity_exact": steady * omega / (2.0 * math.pi),
        },
        columns=list(DESIGN_COLUMNS),
    )


def _relative(difference: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``difference / reference``, NaN where the reference is 0 (f = 0: no drift to err on)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(reference != 0.0, difference / reference, np.nan)


def largest_errors(table: pd.DataFrame) -> pd.DataFrame:
    """Per method and step size: the largest |drift_rel_error| and where it occurs.

    NaN throughout for a method and step size whose errors are all undefined.
    """
    rows = []
    for (method, steps), group in table.groupby(["method", "steps_per_period"], sort=False):
        size = group["drift_rel_error"].abs()
        i = None if size.isna().all() else size.idxmax()
        rows.append(
            {
                "method": method,
                "steps_per_period": steps,
                **{
                    name: math.nan if i is None else float(table.at[i, name])
                    for name in ("drift_rel_error", "omega", "h_ratio")
                },
            }
        )
    return pd.DataFrame(rows)


def quasi_static_ratios(table: pd.DataFrame) -> np.ndarray:
    """Exact mean velocity at the lowest omega over its quasi-static limit, per h_ratio."""
    lowest = table[table["omega"] == table["omega"].min()].drop_duplicates("h_ratio")
    limits = [quasi_static_velocity(r.f, r.h1, r.h2) for r in lowest.itertuples()]
    return _relative(lowest["mean_velocity_exact"].to_numpy(), np.array(limits))
