"""The design map (spec section 9): the robot's speed over frequency and friction asymmetry.

At every point (omega, h_ratio) of ``studies.design`` the model takes h1 and
f from the config, h2 = h_ratio * h1, and x0 and v0 from the config. The
exact solution gives the steady drift per period (the fixed point of the
period map) and the drift over the last of ``periods`` periods; each
numerical method and step size gives its own drift over that same last
period, computed for all points at once by the batch solver. The table has
one row per (omega, h_ratio, forcing, steps_per_period, method).

Two forcings share the map: ``constant`` keeps the amplitude f at every
omega, ``unbalance`` uses f * omega^2, the force of an unbalanced rotor.
From rest the second needs no runs of its own (:func:`scales_from_constant`).

Beyond the table: each largest error refined in omega
(:func:`refine_largest_errors`), the position of the last period's switches
inside the conventional steps (:func:`switch_offsets`, which explains the
sawtooth of the conventional error), and whether the mean velocity has an
interior maximum in omega (:func:`velocity_trends`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from piperobot.config import Case, DesignStudy, Forcing, Method, ModelParams
from piperobot.numerics.batch import drift_last_period_batch
from piperobot.numerics.model import quasi_static_velocity
from piperobot.numerics.steady import exact_drifts_batch, last_switches_batch
from piperobot.numerics.stepping import step_offset

#: Columns of the design table, in order (spec section 9, and ``forcing``).
DESIGN_COLUMNS = (
    "omega",
    "h_ratio",
    "h1",
    "h2",
    "f",
    "forcing",
    "steps_per_period",
    "method",
    "periods",
    "drift",
    "drift_exact",
    "drift_rel_error",
    "drift_steady_exact",
    "mean_velocity_exact",
)
#: Columns that scale with the force amplitude (the others do not change with it).
SCALED_COLUMNS = ("f", "drift", "drift_exact", "drift_steady_exact", "mean_velocity_exact")
#: The local refinement of a largest error: the grid's largest local maxima
#: of |error| that are refined (over all friction ratios), the rounds of the
#: search, and the frequencies evaluated per round between the neighbours of
#: the best point so far. Each round narrows the bracket by (points - 1) / 2.
REFINE_CANDIDATES = 3
REFINE_ROUNDS = 4
REFINE_POINTS = 16


def design_omegas(study: DesignStudy) -> np.ndarray:
    """Return the map's frequencies: ``num`` from start to stop, spaced as ``spacing`` says."""
    w = study.omega
    space = np.geomspace if w.spacing == "log" else np.linspace
    return space(w.start, w.stop, w.num)


def design_points(study: DesignStudy) -> list[tuple[float, float]]:
    """All (omega, h_ratio) points of the map, omega outer, in table order."""
    return [(float(w), float(r)) for w in design_omegas(study) for r in study.h_ratio]


def chunk_points(study: DesignStudy, chunk: int) -> list[tuple[float, float]]:
    """Return the points of chunk number ``chunk`` (0-based), ``chunk_size`` at a time."""
    start = chunk * study.chunk_size
    return design_points(study)[start : start + study.chunk_size]


def chunk_description(study: DesignStudy, chunk: int) -> str:
    """Describe a chunk for its file: the study's settings and the chunk's number."""
    return json.dumps({"study": study.model_dump(mode="json"), "chunk": chunk}, sort_keys=True)


def chunk_problem(frame: pd.DataFrame, study: DesignStudy, chunk: int) -> str | None:
    """Say why ``frame`` is not chunk ``chunk`` of the map, or return None if it is.

    A chunk holds one row per point of :func:`chunk_points`, forcing, step
    size and method, in that order: the chunks of a map together cover it
    exactly.
    """
    points = chunk_points(study, chunk)
    variants = len(study.forcing) * len(study.steps_per_period) * len(study.method)
    if len(frame) != len(points) * variants:
        return f"{len(frame)} rows; chunk {chunk} has {len(points) * variants}"
    omega = np.repeat([w for w, _ in points], variants)
    h_ratio = np.repeat([r for _, r in points], variants)
    forcing = np.tile(np.repeat(study.forcing, variants // len(study.forcing)), len(points))
    if not (
        np.array_equal(frame["omega"].to_numpy(), omega)
        and np.array_equal(frame["h_ratio"].to_numpy(), h_ratio)
        and np.array_equal(frame["forcing"].to_numpy(), forcing)
    ):
        return f"its points are not those of chunk {chunk} of the map"
    return None


def forcing_amplitude(f: float, omega: float, forcing: Forcing) -> float:
    """Force amplitude at ``omega``: ``f`` (constant) or ``f * omega**2`` (unbalance)."""
    return f if forcing == "constant" else f * omega**2


def point_model(
    model: ModelParams, omega: float, h_ratio: float, forcing: Forcing = "constant"
) -> ModelParams:
    """Return the model at one point of the map: omega, h2 = h_ratio * h1, f by ``forcing``."""
    update = {"omega": omega, "h2": h_ratio * model.h1}
    return model.model_copy(update=update | {"f": forcing_amplitude(model.f, omega, forcing)})


def scales_from_constant(model: ModelParams) -> bool:
    """Whether the unbalance rows follow from the constant ones by scaling (x0 = v0 = 0).

    With the signs of v fixed, eqs (1)-(4) and (9)-(12), Newmark's step and
    the exact phases are linear in (f, x0, v0, x, v, a), and law (4) and the
    reduced step look only at signs and at ratios of velocities. From
    x0 = v0 = 0, multiplying f by lam = omega^2 > 0 multiplies every state of
    every run, exact or numerical, by lam and keeps every switch time: the
    drifts and the mean velocity scale by omega^2 and each relative error is
    unchanged. A non-zero v0 would have to be scaled too, so the rows are
    computed directly then.
    """
    return model.x0 == 0.0 and model.v0 == 0.0


def design_table(
    study: DesignStudy,
    model: ModelParams,
    points: list[tuple[float, float]],
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Compute the design table at ``points``: one row per point, forcing, step size and method.

    Parameters
    ----------
    study : DesignStudy
        Step sizes, methods, forcings and periods.
    model : ModelParams
        The config's model (h1, f, x0, v0).
    points : list of (omega, h_ratio)
        Where to evaluate, e.g. :func:`chunk_points`.
    progress : callable, optional
        Called as ``progress(done, total)`` in steps of the batch runs, every
        few hundred steps and once at the end; the runs are not split for it.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`DESIGN_COLUMNS`; points in the order given, then the
        forcings of ``study.forcing``, then step sizes, then methods. Where
        :func:`scales_from_constant` holds, the unbalance rows are the
        constant ones with :data:`SCALED_COLUMNS` times omega^2 and the same
        relative error; otherwise they are runs of their own.
    """
    if not points:
        return pd.DataFrame({name: [] for name in DESIGN_COLUMNS})
    scaled = scales_from_constant(model)
    computed: list[Forcing] = ["constant"] if scaled else list(study.forcing)
    # one batch run per computed forcing, each as long as its longest run's full steps
    steps = max(study.steps_per_period) * study.periods
    total = len(computed) * steps

    def reporter(k: int) -> Callable[[int], None] | None:
        if progress is None:
            return None
        return lambda done: progress(k * steps + min(done, steps), total)

    frames = {
        f: _forcing_rows(study, model, points, f, reporter(k)) for k, f in enumerate(computed)
    }
    if scaled:
        frames["unbalance"] = scale_to_unbalance(frames["constant"])
    if progress:
        progress(total, total)
    per_point = len(study.steps_per_period) * len(study.method)
    parts = [frames[f] for f in study.forcing]
    rows = np.arange(len(points) * per_point)
    # point outer, then forcing, then the variants of the point
    order = np.lexsort(
        (
            np.tile(rows % per_point, len(parts)),
            np.repeat(np.arange(len(parts)), len(rows)),
            np.tile(rows // per_point, len(parts)),
        )
    )
    return pd.concat(parts, ignore_index=True).iloc[order].reset_index(drop=True)


def _forcing_rows(
    study: DesignStudy,
    model: ModelParams,
    points: list,
    forcing: Forcing,
    progress: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """Rows of ``points`` for one forcing, computed: point outer, then step size, then method."""
    models = [point_model(model, w, r, forcing) for w, r in points]
    variants = [(n, m) for n in study.steps_per_period for m in study.method]
    runs = [(p, n, m) for p in models for n, m in variants]
    drift, last, steady = drift_runs(runs, study.periods, progress)
    k = len(variants)
    omega = np.repeat([w for w, _ in points], k)
    return pd.DataFrame(
        {
            "omega": omega,
            "h_ratio": np.repeat([r for _, r in points], k),
            "h1": model.h1,
            "h2": np.repeat([p.h2 for p in models], k),
            "f": np.repeat([p.f for p in models], k),
            "forcing": forcing,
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


def drift_runs(
    runs: Sequence[tuple[ModelParams, int, Method]],
    periods: int,
    progress: Callable[[int], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Numerical and exact drifts over the last period of many runs at once.

    Parameters
    ----------
    runs : sequence of (model, steps_per_period, method)
        One numerical run each, all advanced together by the batch solver.
    periods : int
        Length of every run, in periods.
    progress : callable, optional
        Handed to :func:`~piperobot.numerics.batch.drift_last_period_batch`.

    Returns
    -------
    drift, drift_exact, drift_steady_exact : ndarray, shape (len(runs),)
        The run's drift over its last period, the exact drift over the same
        period, and the exact steady drift (each computed once per distinct
        model, all at once by
        :func:`~piperobot.numerics.steady.exact_drifts_batch`).
    """
    models = list(dict.fromkeys(p for p, _, _ in runs))
    where = {p: i for i, p in enumerate(models)}
    index = np.array([where[p] for p, _, _ in runs], dtype=np.int64)
    last, settled = exact_drifts_batch(models, periods)
    cases = [Case(model=p, steps_per_period=n, method=m, periods=periods) for p, n, m in runs]
    drift = drift_last_period_batch(cases, progress)
    return drift, last[index], settled[index]


def scale_to_unbalance(constant: pd.DataFrame) -> pd.DataFrame:
    """Derive the unbalance rows from the constant ones (where :func:`scales_from_constant`).

    Every column of :data:`SCALED_COLUMNS` is multiplied by omega^2; the
    relative error is kept as it is, being the same number.
    """
    scaled = constant.copy()
    factor = scaled["omega"].to_numpy() ** 2
    for name in SCALED_COLUMNS:
        scaled[name] = scaled[name].to_numpy() * factor
    scaled["forcing"] = "unbalance"
    return scaled


def _relative(difference: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``difference / reference``, NaN where the reference is 0 (f = 0: no drift to err on)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(reference != 0.0, difference / reference, np.nan)


def largest_errors(table: pd.DataFrame) -> pd.DataFrame:
    """Per forcing, method and step size: the largest |drift_rel_error| of the grid, and where.

    NaN throughout for a series whose errors are all undefined.
    """
    rows = []
    keys = ["forcing", "method", "steps_per_period"]
    for (forcing, method, steps), group in table.groupby(keys, sort=False):
        size = group["drift_rel_error"].abs()
        i = None if size.isna().all() else size.idxmax()
        rows.append(
            {
                "forcing": forcing,
                "method": method,
                "steps_per_period": steps,
                **{
                    name: math.nan if i is None else float(table.at[i, name])
                    for name in ("drift_rel_error", "omega", "h_ratio")
                },
            }
        )
    return pd.DataFrame(rows)


def refine_largest_errors(
    table: pd.DataFrame, study: DesignStudy, model: ModelParams
) -> pd.DataFrame:
    """Each largest error of the grid, refined locally in omega.

    For each (forcing, method, step size), the :data:`REFINE_CANDIDATES`
    largest local maxima of |drift_rel_error| along omega (over all friction
    ratios; an end of the range counts) are each searched between their two
    grid neighbours: :data:`REFINE_ROUNDS` rounds, each evaluating
    :data:`REFINE_POINTS` evenly spaced frequencies of the bracket and
    keeping the neighbours of the largest as the next bracket. Every
    evaluation of a round goes through one call of :func:`drift_runs`. The
    largest of the refined values is the result; from rest the unbalance
    rows repeat the constant ones, whose relative errors they share. Where
    the error jumps (the
    conventional method's sawtooth) the search closes in on the jump from
    the side of the larger values, so the result is the supremum there.

    Parameters
    ----------
    table : pandas.DataFrame
        The design table (:data:`DESIGN_COLUMNS`).
    study : DesignStudy
        Its settings (periods).
    model : ModelParams
        The config's model.

    Returns
    -------
    pandas.DataFrame
        One row per (forcing, method, steps_per_period), in the order of
        :func:`largest_errors`: ``forcing``, ``method``,
        ``steps_per_period``, ``h_ratio``, ``omega`` and
        ``drift_rel_error`` (refined), ``omega_grid`` and
        ``drift_rel_error_grid`` (the grid's largest), and
        ``evaluations`` (runs the search took for this row).
    """
    return refine_largest_errors_of([table], study, model)[0]


def refine_largest_errors_of(
    tables: Sequence[pd.DataFrame], study: DesignStudy, model: ModelParams
) -> list[pd.DataFrame]:
    """Compute :func:`refine_largest_errors` of several tables at once.

    The searches of all tables advance together: each round's runs go
    through a single call of :func:`drift_runs`, whose cost is mostly its
    time steps, not its runs.

    Parameters
    ----------
    tables : sequence of pandas.DataFrame
        Design tables (say, the map and every other frequency of it).
    study : DesignStudy
        Their settings (periods).
    model : ModelParams
        The config's model.

    Returns
    -------
    list of pandas.DataFrame
        :func:`refine_largest_errors` of each table, in order.
    """
    searches = [_refine_candidates(table, model) for table in tables]
    evaluations = [dict.fromkeys([search.key for search in found], 0) for found in searches]
    every = [(k, search) for k, found in enumerate(searches) for search in found]
    for _ in range(REFINE_ROUNDS):
        grids = [np.linspace(search.lo, search.hi, REFINE_POINTS) for _, search in every]
        runs = [
            (
                point_model(model, float(w), search.h_ratio, search.forcing),
                search.steps,
                search.method,
            )
            for (_, search), grid in zip(every, grids, strict=True)
            for w in grid
        ]
        drift, last, _ = drift_runs(runs, study.periods)
        errors = _relative(drift - last, last).reshape(len(every), REFINE_POINTS)
        for (k, search), grid, error in zip(every, grids, errors, strict=True):
            evaluations[k][search.key] += REFINE_POINTS
            j = int(np.argmax(np.nan_to_num(np.abs(error), nan=-np.inf)))
            if abs(error[j]) > abs(search.error):
                search.omega, search.error = float(grid[j]), float(error[j])
            # the next bracket: the neighbours of the best point of the round
            search.lo, search.hi = grid[max(j - 1, 0)], grid[min(j + 1, REFINE_POINTS - 1)]
    return [
        _refined_rows(table, model, found, counted)
        for table, found, counted in zip(tables, searches, evaluations, strict=True)
    ]


@dataclass
class _Search:
    """One local maximum of |drift_rel_error| being refined in omega (mutable: it narrows).

    Attributes
    ----------
    key : tuple
        The series, ``(forcing, method, steps_per_period)``.
    h_ratio : float
        The friction ratio of the maximum.
    lo, hi : float
        The bracket in omega searched next.
    omega, error : float
        The largest error found so far, and where.
    """

    key: tuple[Forcing, Method, int]
    h_ratio: float
    lo: float
    hi: float
    omega: float
    error: float

    @property
    def forcing(self) -> Forcing:
        return self.key[0]

    @property
    def method(self) -> Method:
        return self.key[1]

    @property
    def steps(self) -> int:
        return int(self.key[2])


def _copies_constant(table: pd.DataFrame, model: ModelParams) -> bool:
    """Whether the unbalance rows of ``table`` repeat the constant ones' relative errors.

    From rest they do (:func:`scales_from_constant`), and only the constant
    rows are searched.
    """
    return scales_from_constant(model) and {"constant", "unbalance"} <= set(table["forcing"])


def _refine_candidates(table: pd.DataFrame, model: ModelParams) -> list[_Search]:
    """Return the local maxima of each series to refine, the largest first."""
    searched = table[table["forcing"] == "constant"] if _copies_constant(table, model) else table
    searches = []
    for key, group in searched.groupby(["forcing", "method", "steps_per_period"], sort=False):
        found = []
        for ratio, line in group.groupby("h_ratio", sort=False):
            line = line.sort_values("omega")
            w = line["omega"].to_numpy()
            e = line["drift_rel_error"].to_numpy()
            size = np.nan_to_num(np.abs(e), nan=-np.inf)  # an undefined error is no maximum
            padded = np.concatenate(([-np.inf], size, [-np.inf]))
            peaks = np.flatnonzero((size >= padded[:-2]) & (size >= padded[2:]) & (size > -np.inf))
            for i in peaks:
                lo, hi = w[max(i - 1, 0)], w[min(i + 1, len(w) - 1)]
                found.append(_Search(key, float(ratio), lo, hi, float(w[i]), float(e[i])))
        found.sort(key=lambda search: -abs(search.error))
        searches += found[:REFINE_CANDIDATES]
    return searches


def _refined_rows(
    table: pd.DataFrame, model: ModelParams, searches: list[_Search], evaluations: dict
) -> pd.DataFrame:
    """Return the rows of :func:`refine_largest_errors` from its finished searches."""
    copied = _copies_constant(table, model)
    rows = []
    for row in largest_errors(table).itertuples():
        key = ("constant" if copied else row.forcing, row.method, row.steps_per_period)
        found = [search for search in searches if search.key == key]
        # a series whose errors are all undefined has nothing to refine
        best = (
            max(found, key=lambda search: abs(search.error))
            if found
            else _Search(key, *[math.nan] * 5)  # type: ignore[arg-type]
        )
        rows.append(
            {
                "forcing": row.forcing,
                "method": row.method,
                "steps_per_period": row.steps_per_period,
                "h_ratio": best.h_ratio,
                "omega": best.omega,
                "drift_rel_error": best.error,
                "omega_grid": row.omega,
                "drift_rel_error_grid": row.drift_rel_error,
                "evaluations": evaluations.get(key, 0),
            }
        )
    return pd.DataFrame(rows)


def switch_offsets(
    table: pd.DataFrame, study: DesignStudy, model: ModelParams, h_ratio: float
) -> pd.DataFrame:
    """Where the last switches of each run fall inside the conventional steps, along omega.

    The conventional method's steps end at the multiples of T = 2 pi / (N
    omega); a step that holds a switch keeps the old coefficient for
    (1 - offset) T (:func:`piperobot.studies.sensitivity.last_switch_offsets`). The
    error this leaves in the drift grows with that time and jumps back when
    a switch passes a step's end as omega changes: the sawtooth of the
    conventional error.

    Parameters
    ----------
    table : pandas.DataFrame
        The design table; its constant-forcing rows at ``h_ratio`` are used.
    study : DesignStudy
        Its settings (periods).
    model : ModelParams
        The config's model.
    h_ratio : float
        The friction ratio to show (one of the map's).

    Returns
    -------
    pandas.DataFrame
        One row per (omega, steps_per_period), omega ascending: ``omega``,
        ``h_ratio``, ``steps_per_period``, ``offset_backward`` and
        ``offset_forward`` (offset in [0, 1) of the last switch of the run
        into the backward phase, and into the forward one), and
        ``conventional_error`` and ``improved_error`` (drift_rel_error of
        each method where the map has it, else NaN).
    """
    part = table[(table["h_ratio"] == h_ratio) & (table["forcing"] == "constant")]
    # one row per (omega, steps_per_period), both ascending, a column per method
    errors = (
        part.set_index(["omega", "steps_per_period", "method"])["drift_rel_error"]
        .unstack("method")
        .reindex(columns=["conventional", "improved"])
    )
    omegas, run_of_row = np.unique(errors.index.get_level_values("omega"), return_inverse=True)
    models = [point_model(model, float(omega), h_ratio) for omega in omegas]
    backward, forward = last_switches_batch(models, study.periods)
    rows = []
    for (omega, n), i, (conventional, improved) in zip(
        errors.index, run_of_row, errors.itertuples(index=False), strict=True
    ):
        T = models[i].period / n
        rows.append(
            {
                "omega": float(omega),
                "h_ratio": h_ratio,
                "steps_per_period": int(n),
                "offset_backward": step_offset(float(backward[i]), T),
                "offset_forward": step_offset(float(forward[i]), T),
                "conventional_error": float(conventional),
                "improved_error": float(improved),
            }
        )
    return pd.DataFrame(rows)


def velocity_trends(table: pd.DataFrame) -> pd.DataFrame:
    """How the exact mean velocity changes with omega, per forcing and friction ratio.

    Returns
    -------
    pandas.DataFrame
        One row per (forcing, h_ratio): ``trend`` (``falls`` or ``rises``
        where the velocity is monotonic over the map's omegas, else
        ``peaks``), ``omega_best`` and ``velocity_best`` (where the mean
        velocity is largest on the map, an end of the range included), and
        ``velocity_low`` and ``velocity_high`` at the two ends.
    """
    points = table.drop_duplicates(["forcing", "h_ratio", "omega"])
    rows = []
    for (forcing, ratio), group in points.groupby(["forcing", "h_ratio"], sort=False):
        group = group.sort_values("omega")
        velocity = group["mean_velocity_exact"].to_numpy()
        steps = np.diff(velocity)
        trend = "falls" if np.all(steps < 0) else "rises" if np.all(steps > 0) else "peaks"
        best = int(np.argmax(velocity))
        rows.append(
            {
                "forcing": forcing,
                "h_ratio": float(ratio),
                "trend": trend,
                "omega_best": float(group["omega"].iloc[best]),
                "velocity_best": float(velocity[best]),
                "velocity_low": float(velocity[0]),
                "velocity_high": float(velocity[-1]),
            }
        )
    return pd.DataFrame(rows)


def sign_changes(table: pd.DataFrame) -> pd.DataFrame:
    """Where the relative drift error changes sign along omega, per series of the map.

    Returns
    -------
    pandas.DataFrame
        One row per change: ``forcing``, ``method``, ``steps_per_period``,
        ``h_ratio`` and ``omega``, the zero of the error by linear
        interpolation between the two grid frequencies around it.
    """
    rows = []
    keys = ["forcing", "method", "steps_per_period", "h_ratio"]
    for key, group in table.groupby(keys, sort=False):
        group = group.sort_values("omega")
        w = group["omega"].to_numpy()
        e = group["drift_rel_error"].to_numpy()
        for i in np.flatnonzero(np.sign(e[:-1]) * np.sign(e[1:]) < 0):
            zero = w[i] - e[i] * (w[i + 1] - w[i]) / (e[i + 1] - e[i])
            rows.append(dict(zip(keys, key, strict=True)) | {"omega": float(zero)})
    return pd.DataFrame(rows, columns=[*keys, "omega"])


#: Below this factor (conventional over improved drift error) the advantage is weak.
WEAK_ADVANTAGE = 1.5
#: Columns of :func:`weak_advantage`.
WEAK_COLUMNS = (
    "forcing",
    "steps_per_period",
    "h_ratio",
    "omega_from",
    "omega_to",
    "points",
    "smallest_factor",
    "omega_at_smallest",
)


def weak_advantage(table: pd.DataFrame, threshold: float = WEAK_ADVANTAGE) -> pd.DataFrame:
    """Where the improved method's advantage in the drift falls below ``threshold``.

    The factor at a grid point is |conventional drift error| / |improved
    drift error| at the same forcing, step and friction ratio.

    Returns
    -------
    pandas.DataFrame
        One row per stretch of consecutive grid frequencies where the factor
        is below ``threshold`` (:data:`WEAK_COLUMNS`): its first and last
        frequency, the number of grid points, and the smallest factor in it
        and where.
    """
    rows = []
    keys = ["forcing", "steps_per_period", "h_ratio"]
    both = table.pivot_table(
        index=[*keys, "omega"], columns="method", values="drift_rel_error", sort=True
    )
    if not {"conventional", "improved"} <= set(both.columns):
        return pd.DataFrame(columns=list(WEAK_COLUMNS))
    factor = (both["conventional"].abs() / both["improved"].abs()).rename("factor")
    for key, series in factor.groupby(level=keys, sort=False):
        omega = series.index.get_level_values("omega").to_numpy()
        values = series.to_numpy()
        weak = values < threshold
        # the starts and ends of the runs of weak points
        edges = np.flatnonzero(np.diff(np.concatenate([[0], weak.astype(int), [0]])))
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            k = start + int(np.argmin(values[start:stop]))
            rows.append(
                dict(zip(keys, key, strict=True))
                | {
                    "omega_from": float(omega[start]),
                    "omega_to": float(omega[stop - 1]),
                    "points": int(stop - start),
                    "smallest_factor": float(values[k]),
                    "omega_at_smallest": float(omega[k]),
                }
            )
    return pd.DataFrame(rows, columns=list(WEAK_COLUMNS))


def every_other_frequency(table: pd.DataFrame) -> pd.DataFrame:
    """Keep the rows of the map at every other frequency of its grid (the first one kept)."""
    omegas = np.sort(table["omega"].unique())
    return table[table["omega"].isin(omegas[::2])].reset_index(drop=True)


def design_summary(
    table: pd.DataFrame, study: DesignStudy, model: ModelParams
) -> dict[str, pd.DataFrame]:
    """Compute what the text and the figures take from the map beyond the table itself.

    Returns
    -------
    dict of str to pandas.DataFrame
        ``largest`` (:func:`refine_largest_errors` on the map),
        ``largest_half`` (the same refined from :func:`every_other_frequency`,
        the grid with half the frequencies), ``offsets``
        (:func:`switch_offsets` at the model's own h2/h1 where the map has
        it, else at its first friction ratio), ``trends``
        (:func:`velocity_trends`), ``signs`` (:func:`sign_changes`) and
        ``weak`` (:func:`weak_advantage`).
    """
    own = model.h2 / model.h1 if model.h1 else math.nan
    ratio = own if own in study.h_ratio else study.h_ratio[0]
    largest, largest_half = refine_largest_errors_of(
        [table, every_other_frequency(table)], study, model
    )
    return {
        "largest": largest,
        "largest_half": largest_half,
        "offsets": switch_offsets(table, study, model, ratio),
        "trends": velocity_trends(table),
        "signs": sign_changes(table),
        "weak": weak_advantage(table),
    }


def quasi_static_ratios(table: pd.DataFrame) -> np.ndarray:
    """Exact mean velocity at the lowest omega over its quasi-static limit, per h_ratio.

    Constant forcing only: under unbalance forcing the limit is zero.
    """
    table = table[table["forcing"] == "constant"]
    lowest = table[table["omega"] == table["omega"].min()].drop_duplicates("h_ratio")
    limits = [quasi_static_velocity(r.f, r.h1, r.h2) for r in lowest.itertuples()]
    return _relative(lowest["mean_velocity_exact"].to_numpy(), np.array(limits))


@dataclass(frozen=True)
class DesignFindings:
    """What the text says of the design map, decided from :func:`design_summary`.

    Attributes
    ----------
    shown : pandas.DataFrame
        The rows of ``largest`` the text quotes: constant forcing, or the
        first forcing of a map without it.
    half_shift : float
        The largest relative change of a refined largest error when refined
        from every other frequency instead.
    unbalance_same : bool or None
        Whether the largest errors under the unbalance forcing equal the
        constant ones (None unless the map has both).
    everywhere : dict of str to int
        Per method of the study, the sign (-1 or +1) its error has
        everywhere at constant forcing, or 0 where it changes sign.
    sign_changes : dict of str to pandas.DataFrame
        Per method, the rows of ``signs`` at constant forcing where it does.
    monotonic : dict of str to str or None
        Per forcing of ``trends``: ``falls`` or ``rises`` where the mean
        velocity does so for every friction ratio, else None.
    trends : dict of str to pandas.DataFrame
        Per forcing, its rows of ``trends``.
    interior : pandas.DataFrame
        The rows of ``trends`` whose velocity peaks inside the map.
    wraps : dict of (int, str) to int
        Per (steps per period, phase) of ``offsets``: how often that switch
        passes a step end across the map (a jump of its offset by more than
        half a step).
    """

    shown: pd.DataFrame
    half_shift: float
    unbalance_same: bool | None
    everywhere: dict[str, int]
    sign_changes: dict[str, pd.DataFrame]
    monotonic: dict[str, str | None]
    trends: dict[str, pd.DataFrame]
    interior: pd.DataFrame
    wraps: dict[tuple[int, str], int]


def design_findings(summary: dict[str, pd.DataFrame], study: DesignStudy) -> DesignFindings:
    """Decide what the text says of the map: the maxima it quotes, signs, trends, wraps.

    Parameters
    ----------
    summary : dict of str to pandas.DataFrame
        :func:`design_summary`.
    study : DesignStudy
        The study's settings (its methods).

    Returns
    -------
    DesignFindings
    """
    largest = summary["largest"]
    shown = largest[largest["forcing"] == "constant"]
    if shown.empty:
        shown = largest[largest["forcing"] == largest["forcing"].iloc[0]]
    keys = ["forcing", "method", "steps_per_period"]
    half = summary["largest_half"].set_index(keys)
    full = largest.set_index(keys)
    shift = (half["drift_rel_error"] / full["drift_rel_error"] - 1.0).abs().max()
    by_forcing = {f: g.set_index(keys[1:]) for f, g in largest.groupby("forcing")}
    same = None
    if {"constant", "unbalance"} <= set(by_forcing):
        same = bool(
            np.array_equal(
                by_forcing["constant"]["drift_rel_error"].to_numpy(),
                by_forcing["unbalance"]["drift_rel_error"].to_numpy(),
            )
        )
    signs = summary["signs"]
    signs = signs[signs["forcing"] == "constant"] if len(signs) else signs
    sizes = dict(zip(shown["method"], shown["drift_rel_error"], strict=True))
    changes, everywhere = {}, {}
    for method in study.method:
        part = signs[signs["method"] == method] if len(signs) else signs
        changes[str(method)] = part
        # a method that never changes sign has that of its largest error everywhere
        everywhere[str(method)] = 0 if len(part) else -1 if sizes.get(method, 0.0) < 0 else 1
    trends = summary["trends"]
    by_trend = {
        forcing: trends[trends["forcing"] == forcing]
        for forcing in ("constant", "unbalance")
        if (trends["forcing"] == forcing).any()
    }
    monotonic = {}
    for forcing, part in by_trend.items():
        kinds = set(part["trend"])
        monotonic[forcing] = kinds.pop() if kinds in ({"falls"}, {"rises"}) else None
    wraps = {}
    for n, group in summary["offsets"].groupby("steps_per_period"):
        for phase in ("backward", "forward"):
            jumps = np.abs(np.diff(group[f"offset_{phase}"].to_numpy())) > 0.5
            wraps[int(n), phase] = int(jumps.sum())
    return DesignFindings(
        shown=shown,
        half_shift=float(shift),
        unbalance_same=same,
        everywhere=everywhere,
        sign_changes=changes,
        monotonic=monotonic,
        trends=by_trend,
        interior=trends[trends["trend"] == "peaks"],
        wraps=wraps,
    )
