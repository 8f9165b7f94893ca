"""Work-precision (spec section 11): error against cost for Newmark and scipy's ``solve_ivp``.

Rows of the study, each a method at one setting on the model over
``periods`` excitation periods:

- conventional and improved Newmark at each step of the ladder
  (:func:`piperobot.numerics.methods.simulate`);
- the improved method through the batch solver at ``batch_cases``
  identical cases (:func:`piperobot.numerics.batch.drift_last_period_batch`,
  the history-free path of the design map), cost per case;
- SUNDIALS CVODE (scikit-sundae) with its Adams and BDF methods and a root
  function on v (:func:`piperobot.numerics.cvode.cvode_solve`), at each rtol;
- ``solve_ivp`` with each solver at each rtol (atol = rtol * atol_factor),
  event-located and without events (:func:`piperobot.numerics.ivp.ivp_solve`
  gives the recipe).

Error: max |x - x_exact| on one common grid of times for every method
(:func:`piperobot.metrics.common_grid`: ``grid_points`` even times and the
exact switch times), each method through its own interpolant (Newmark: the
cubic Hermite of the metrics; ``solve_ivp`` and CVODE: their dense output); the same
over the method's own output points as a second column; and the relative
error of the drift over the last period. The cost of an error target is
that of a run that was made: for Newmark, the fewest steps per period that
reach it, found by bisection between the ladder's rungs
(:func:`newmark_search`); for a solver, its cheapest setting that reaches
it. Cost, in separate
columns because the solvers count differently: ``nfev`` as each solver
reports it (Radau leaves out the right-hand-side calls of its
finite-difference Jacobian, LSODA counts them in), ``njev_x_dim``
(Jacobian evaluations times the dimension, 2: what one finite-difference
Jacobian costs in calls), ``nlu`` (LU decompositions), ``n_event_calls``
(calls of the event function, counted by a wrapper: they evaluate the
solver's interpolant, not the right-hand side) and ``rhs_calls`` (every
call of the right-hand side, counted by a wrapper, Jacobians included).
Newmark makes one force evaluation a step, so its ``nfev`` and
``rhs_calls`` are its ``n_steps``. The counts are reproducible for one
scipy version on one machine; CPU times, which are not, go to a separate
frame (:func:`workprecision_timings`).
"""

from __future__ import annotations

import json
import math
import platform
import statistics
import time
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np
import pandas as pd

from piperobot.config import METHODS, PAPER_STEPS, Case, Method, ModelParams, WorkPrecisionStudy
from piperobot.metrics import common_grid, compute_metrics, crossing_times, grid_x_error
from piperobot.numerics.batch import drift_last_period_batch
from piperobot.numerics.exact import ExactSolution, solve_exact
from piperobot.numerics.ivp import ivp_solve
from piperobot.numerics.methods import simulate

#: Dimension of the first-order system (x, v).
DIMENSION = 2
#: The integrators of adaptive step (their setting is rtol).
ADAPTIVE = ("solve_ivp", "cvode")

COST_COLUMNS = (
    "label",
    "method",
    "integrator",
    "events",
    "setting",
    "steps_per_period",
    "rtol",
    "atol",
    "batch_cases",
    "max_abs_x_error",
    "max_abs_x_error_points",
    "drift",
    "drift_exact",
    "drift_rel_error",
    "switch_time_error",
    "n_switches",
    "nfev",
    "njev_x_dim",
    "nlu",
    "n_event_calls",
    "rhs_calls",
    "n_steps",
    "n_points",
    "n_segments",
)
TIMING_COLUMNS = (
    "label",
    "method",
    "integrator",
    "events",
    "steps_per_period",
    "rtol",
    "atol",
    "batch_cases",
    "max_abs_x_error",
    "drift_rel_error",
    "repeats",
    "cpu_seconds",
    "cpu_seconds_per_case",
    "cpu",
)


@dataclass(frozen=True)
class Setting:
    """One row of the study: a method at one step size or tolerance.

    ``integrator`` is ``newmark``, ``newmark-batch``, ``solve_ivp`` or ``cvode``;
    the fields that do not apply are NaN (floats) or False.
    """

    label: str
    method: str
    integrator: str
    events: bool = False
    steps_per_period: float = math.nan
    rtol: float = math.nan
    atol: float = math.nan
    batch_cases: int = 1

    def case(self, model: ModelParams, periods: float) -> Case:
        """Return the Newmark case of this setting."""
        return Case(
            model=model,
            steps_per_period=int(self.steps_per_period),
            method=cast(Method, self.method),  # a Newmark setting's method
            periods=periods,
        )


def workprecision_settings(study: WorkPrecisionStudy) -> list[Setting]:
    """Every row of the study, in output order.

    Newmark (conventional, then improved, steps ascending), the batch rows
    (steps up to ``batch_max_steps_per_period``, none when ``batch_cases``
    is 0), then each solver with events and without, rtol descending.
    """
    steps = sorted(study.steps_per_period)
    rows = [
        Setting(f"{method} Newmark", method, "newmark", steps_per_period=float(n))
        for method in METHODS
        for n in steps
    ]
    if study.batch_cases:
        rows += [
            Setting(
                f"improved Newmark, batch of {study.batch_cases}",
                "improved",
                "newmark-batch",
                steps_per_period=float(n),
                batch_cases=study.batch_cases,
            )
            for n in steps
            if n <= study.batch_max_steps_per_period
        ]
    for solver in study.solvers:
        for events in (True, False):
            label = f"{solver}, {'events' if events else 'no events'}"
            rows += [
                Setting(label, solver, "solve_ivp", events, rtol=rtol, atol=study.atol(rtol))
                for rtol in sorted(study.rtol, reverse=True)
            ]
    for method in study.cvode:
        rows += [
            Setting(
                f"CVODE {method}, events", method, "cvode", True, rtol=rtol, atol=study.atol(rtol)
            )
            for rtol in sorted(study.rtol, reverse=True)
        ]
    return rows


def run_setting(setting: Setting, model: ModelParams, periods: float):
    """Do the work of one setting (what the timings measure) and return its raw output.

    A samples frame (Newmark), the drifts of the batch's cases (an ndarray
    of shape (batch_cases,)), or an :class:`~piperobot.numerics.ivp.IvpRun`.
    """
    if setting.integrator == "cvode":
        from piperobot.numerics.cvode import cvode_solve

        return cvode_solve(
            model, periods * model.period, setting.method, setting.rtol, setting.atol
        )
    if setting.integrator == "solve_ivp":
        return ivp_solve(
            model,
            periods * model.period,
            setting.method,
            setting.rtol,
            setting.atol,
            setting.events,
        )
    case = setting.case(model, periods)
    if setting.integrator == "newmark-batch":
        return drift_last_period_batch([case] * setting.batch_cases)
    return simulate(case)


def score_setting(
    setting: Setting,
    output,
    model: ModelParams,
    periods: float,
    exact: ExactSolution,
    grid: np.ndarray,
    x_grid: np.ndarray,
) -> dict:
    """Score one setting's raw output: its row of the cost frame (:data:`COST_COLUMNS`).

    ``grid`` is the common grid of times (:func:`piperobot.metrics.common_grid`)
    on which ``max_abs_x_error`` is taken, against ``x_grid``, the exact
    displacement there; ``max_abs_x_error_points`` is the same at the
    method's own output points.

    A batch row takes max_abs_x_error, the switch-time error and the counts
    from the single-case run of its case: the batch solver reproduces that
    run's samples (to the last bit wherever ``np.sin`` and ``math.sin``
    agree; ``tests/test_batch.py``), and its history-free path keeps none
    of its own. Its drift is the batch's own, that of the case farthest from
    the exact drift.
    """
    t_end = periods * model.period
    x_exact_ends = exact(np.array([t_end, t_end - model.period]))[0]
    drift_exact = float(x_exact_ends[0] - x_exact_ends[1])
    row = {name: getattr(setting, name) for name in COST_COLUMNS if hasattr(setting, name)}
    adaptive = setting.integrator in ADAPTIVE
    row["setting"] = "rtol" if adaptive else "steps_per_period"
    row["drift_exact"] = drift_exact
    if adaptive:
        x_exact = exact(output.t)[0]
        if setting.events:
            crossings = output.switches
        else:
            frame = pd.DataFrame({"t": output.t, "v": output.v, "crossing": False})
            crossings = crossing_times(frame)
        row |= {
            "max_abs_x_error": float(np.max(np.abs(output.x_at(grid) - x_grid))),
            "max_abs_x_error_points": float(np.max(np.abs(output.x - x_exact))),
            "drift": output.drift,
            "switch_time_error": _switch_time_error(crossings, exact.switch_times),
            "n_switches": len(crossings),
            "nfev": output.nfev,
            "njev_x_dim": output.njev * DIMENSION,
            "nlu": output.nlu,
            "n_event_calls": output.n_event_calls,
            "rhs_calls": output.rhs_calls,
            "n_steps": len(output.t) - 1,
            "n_points": len(output.t),
            "n_segments": len(output.segment_coefficients),
        }
    else:
        case = setting.case(model, periods)
        samples = output if setting.integrator == "newmark" else simulate(case)
        metrics = compute_metrics(samples, case, exact)
        if setting.integrator == "newmark":
            drift = metrics["drift_per_period"]
        else:
            drift = float(output[np.argmax(np.abs(output - drift_exact))])
        n_steps = int(metrics["n_steps"])
        row |= {
            "max_abs_x_error": grid_x_error(samples, grid, x_grid),
            "max_abs_x_error_points": metrics["max_abs_x_error"],
            "drift": drift,
            "switch_time_error": metrics["crossing_time_error"],
            "n_switches": int(metrics["n_crossings"]),
            "nfev": n_steps,
            "njev_x_dim": 0,
            "nlu": 0,
            "n_event_calls": 0,
            "rhs_calls": n_steps,
            "n_steps": n_steps,
            "n_points": n_steps + 1,
            "n_segments": 1,
        }
    row["drift_rel_error"] = (row["drift"] - drift_exact) / drift_exact
    return row


def _switch_time_error(times: np.ndarray, switches: np.ndarray) -> float:
    """Largest distance from a numerical switch to the nearest exact one (NaN if none)."""
    if not len(times) or not len(switches):
        return math.nan
    return float(np.max(np.min(np.abs(times[:, None] - switches[None, :]), axis=1)))


def workprecision_cost(
    study: WorkPrecisionStudy, model: ModelParams, settings: list[Setting] | None = None
) -> pd.DataFrame:
    """Error and cost counts of every setting of the study (no timing).

    Parameters
    ----------
    study : WorkPrecisionStudy
        Ladder of steps, tolerances, solvers, batch size.
    model : ModelParams
        The model (the paper's).
    settings : list of Setting, optional
        The rows to run (one job's part of :func:`workprecision_settings`);
        all by default.

    Returns
    -------
    pandas.DataFrame
        One row per setting of :func:`workprecision_settings`, columns
        :data:`COST_COLUMNS`:

        - ``label`` (the series), ``method`` (Newmark method or solver),
          ``integrator`` (``newmark``, ``newmark-batch``, ``solve_ivp``, ``cvode``),
          ``events`` (solve_ivp's event location; False for Newmark, whose
          improved method finds its switches by eq (9)), ``setting`` (the
          name of the varied parameter), ``steps_per_period`` or ``rtol``
          and ``atol`` (NaN where they do not apply), ``batch_cases``;
        - ``max_abs_x_error`` (max |x - x_exact| on the common grid of
          ``study.grid_points`` times and the exact switch times, in units
          of x), ``max_abs_x_error_points`` (the same over the method's own
          output points), ``drift`` and ``drift_exact`` (x(t_end) - x(t_end -
          period)), ``drift_rel_error`` ((drift - drift_exact) / drift_exact),
          ``switch_time_error`` (largest distance in time from a numerical
          switch to the nearest exact one: event times; without events,
          and for Newmark, crossings of v read off consecutive output points
          by linear interpolation, as in spec section 6) and ``n_switches``;
        - the counts of the module docstring, ``n_steps`` (accepted steps),
          ``n_points`` (output points, the initial one included) and
          ``n_segments`` (integrations: one more than the restarts). A
          batch row's counts are per case.
    """
    exact = solve_exact(model, study.periods * model.period)
    grid = common_grid(exact, study.periods * model.period, study.grid_points)
    x_grid = exact(grid)[0]
    settings = workprecision_settings(study) if settings is None else settings
    rows = [
        score_setting(
            s, run_setting(s, model, study.periods), model, study.periods, exact, grid, x_grid
        )
        for s in settings
    ]
    return pd.DataFrame(rows, columns=list(COST_COLUMNS))


#: Columns of :func:`startup_pair`.
STARTUP_COLUMNS = ("steps_per_period", "start", "max_abs_x_error", "drift_rel_error")


def startup_pair(study: WorkPrecisionStudy, model: ModelParams) -> pd.DataFrame:
    """Run the improved Newmark method started both ways, at the original's steps per period.

    Law (4) picks the first coefficient from the state at t = 0, which
    from rest with no force there gives 2 h1; the exact solution and the
    event-located solvers take the direction the motion leaves rest in
    (2 h2 for the paper's model). These runs measure what that difference
    of start-up alone changes, scored as the study scores every row.

    Returns
    -------
    pandas.DataFrame
        Per step count of :data:`~piperobot.config.PAPER_STEPS` and start
        (``law``, then ``force``; see :func:`~piperobot.numerics.methods.simulate`),
        the largest displacement error on the common grid and the relative
        error of the drift over the last period: :data:`STARTUP_COLUMNS`.
    """
    t_end = study.periods * model.period
    exact = solve_exact(model, t_end)
    grid = common_grid(exact, t_end, study.grid_points)
    x_grid = exact(grid)[0]
    rows = []
    for n in PAPER_STEPS:
        case = Case(model=model, steps_per_period=n, method="improved", periods=study.periods)
        for start in ("law", "force"):
            samples = simulate(case, start)
            metrics = compute_metrics(samples, case, exact)
            rows.append(
                {
                    "steps_per_period": n,
                    "start": start,
                    "max_abs_x_error": grid_x_error(samples, grid, x_grid),
                    "drift_rel_error": metrics["drift_per_period_error"]
                    / metrics["drift_per_period_exact"],
                }
            )
    return pd.DataFrame(rows, columns=list(STARTUP_COLUMNS))


#: Columns of :func:`newmark_search`, one row per run it made.
SEARCH_COLUMNS = (
    "method",
    "target",
    "steps_per_period",
    "max_abs_x_error",
    "rhs_calls",
    "reaches",
)


def newmark_search(
    study: WorkPrecisionStudy,
    model: ModelParams,
    cost: pd.DataFrame,
    targets: tuple[float, ...] | None = None,
) -> pd.DataFrame:
    """Search, per Newmark method and error target, the fewest steps per period that reach it.

    The error is the common-grid ``max_abs_x_error`` of :func:`workprecision_cost`.
    The ladder's rungs bracket the answer: the smallest rung that reaches the
    target (``hi``) and the rung below it (``lo``, which does not); bisection
    over the integers between them runs the case at each probe, so the answer
    is a run that was made, with ``hi - 1`` not reaching it. Below the
    ladder's first rung the steps are halved until one does not reach it.
    Where the error does not fall monotonically between two rungs a smaller
    number could reach the target too; the search does not look for it. A
    target below the ladder's finest rung's error is not searched (the
    ladder must reach it first).

    Parameters
    ----------
    study, model
        As for :func:`workprecision_cost`.
    cost : pandas.DataFrame
        That function's frame (its Newmark ladder rows bracket the search).
    targets : tuple of float, optional
        Error targets; :data:`REACH_TARGETS` by default.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`SEARCH_COLUMNS`: every probe of every search, in the
        order made (a rung of the ladder is not run again), with its error,
        its calls and whether it ``reaches`` the target it was made for.
    """
    targets = REACH_TARGETS if targets is None else targets
    t_end = study.periods * model.period
    exact = solve_exact(model, t_end)
    grid = common_grid(exact, t_end, study.grid_points)
    x_grid = exact(grid)[0]
    rows = []
    newmark = cost[cost["integrator"] == "newmark"]
    for method in cast(list[Method], list(dict.fromkeys(newmark["method"]))):
        ladder = newmark[newmark["method"] == method]
        known = {
            int(n): (float(e), int(c))
            for n, e, c in ladder[["steps_per_period", "max_abs_x_error", "rhs_calls"]].to_numpy()
        }

        def run(n: int, method: Method = method) -> tuple[float, int]:
            case = Case(model=model, steps_per_period=n, method=method, periods=study.periods)
            samples = simulate(case)
            return grid_x_error(samples, grid, x_grid), len(samples) - 1

        for target in targets:
            rows += [(method, target, *probe) for probe in _bisect(known, target, run)]
    return pd.DataFrame(rows, columns=list(SEARCH_COLUMNS))


def _bisect(known: dict[int, tuple[float, int]], target: float, run) -> list[tuple]:
    """Probes (steps, error, calls, reaches) of one search; ``known`` caches runs by steps."""
    probes: dict[int, tuple] = {}

    def reaches(n: int) -> bool:
        if n not in known:
            known[n] = run(n)
        error, calls = known[n]
        probes.setdefault(n, (n, error, calls, error <= target))
        return error <= target

    rungs = sorted(known)
    reaching = [n for n in rungs if known[n][0] <= target]
    if not reaching:
        return []
    hi = reaching[0]
    below = [n for n in rungs if n < hi]
    lo = below[-1] if below else 0
    while not below and hi > 1:
        # under the first rung: halve until a run misses the target
        if not reaches(hi // 2):
            lo = hi // 2
            break
        hi //= 2
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if reaches(mid):
            hi = mid
        else:
            lo = mid
    reaches(hi)
    return list(probes.values())


def searched_reach(reach: pd.DataFrame, search: pd.DataFrame, cost: pd.DataFrame) -> pd.DataFrame:
    """Replace the Newmark rows of a ``reach`` frame by the search's answers.

    Each (target, Newmark series) row takes the fewest steps per period of
    :func:`newmark_search` that reach the target, its error and its calls
    (``cost``); ``ladder_cost`` keeps what the doubling ladder alone gives,
    and ``loglog_cost`` the calls read off the ladder by log-log
    interpolation between its two rungs around the target (NaN where no
    two rungs bracket it), for comparison.
    """
    reach = reach.copy()
    reach["ladder_cost"] = reach["cost"]
    reach["loglog_cost"] = math.nan
    for i, row in reach[reach["integrator"] == "newmark"].iterrows():
        method = cost.loc[cost["label"] == row["label"], "method"].iloc[0]
        found = search[
            (search["method"] == method) & (search["target"] == row["target"]) & search["reaches"]
        ]
        if found.empty:
            continue
        best = found.loc[found["steps_per_period"].idxmin()]
        reach.loc[i, ["steps_per_period", "max_abs_x_error", "cost"]] = [
            float(best["steps_per_period"]),
            float(best["max_abs_x_error"]),
            float(best["rhs_calls"]),
        ]
        ladder = cost[cost["label"] == row["label"]].sort_values("rhs_calls")
        reach.loc[i, "loglog_cost"] = _loglog_calls(ladder, float(row["target"]))
    return reach


def _loglog_calls(ladder: pd.DataFrame, target: float) -> float:
    """Interpolate the calls at ``target`` log-log between the rungs around it (else NaN)."""
    errors, calls = ladder["max_abs_x_error"].to_numpy(), ladder["rhs_calls"].to_numpy()
    for k in range(len(errors) - 1):
        if errors[k] > target >= errors[k + 1]:
            share = math.log(errors[k] / target) / math.log(errors[k] / errors[k + 1])
            return float(calls[k] * (calls[k + 1] / calls[k]) ** share)
    return math.nan


def cpu_name() -> str:
    """Return the CPU's model name from /proc/cpuinfo, else ``platform.processor()``."""
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def time_settings(
    settings: list[Setting], model: ModelParams, periods: float, repeats: int
) -> list[float]:
    """Median CPU seconds (``time.process_time``) of each setting's :func:`run_setting`.

    The repeats are interleaved (each round runs every setting once), so a
    slow moment of the machine hits all settings alike.
    """
    times: list[list[float]] = [[] for _ in settings]
    for _ in range(repeats):
        for spent, setting in zip(times, settings, strict=True):
            start = time.process_time()
            run_setting(setting, model, periods)
            spent.append(time.process_time() - start)
    return [statistics.median(spent) for spent in times]


def workprecision_timings(
    study: WorkPrecisionStudy,
    model: ModelParams,
    cost: pd.DataFrame,
    settings: list[Setting] | None = None,
) -> pd.DataFrame:
    """CPU time of every setting, the median of ``study.repeats`` runs.

    Parameters
    ----------
    study, model, settings
        As for :func:`workprecision_cost`.
    cost : pandas.DataFrame
        That function's frame, whose errors the rows repeat.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`TIMING_COLUMNS`: ``cpu_seconds`` for the whole
        setting (a batch row: all its cases), ``cpu_seconds_per_case`` the
        same over ``batch_cases``, and ``cpu`` the processor's name.
    """
    settings = workprecision_settings(study) if settings is None else settings
    seconds = time_settings(settings, model, study.periods, study.repeats)
    frame = cost[[c for c in TIMING_COLUMNS if c in cost.columns]].copy()
    frame["repeats"] = study.repeats
    frame["cpu_seconds"] = seconds
    frame["cpu_seconds_per_case"] = frame["cpu_seconds"] / frame["batch_cases"]
    frame["cpu"] = cpu_name()
    return frame[list(TIMING_COLUMNS)]


#: Targets of max |x - x_exact| at which the series are compared.
REACH_TARGETS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-8)
REACH_COLUMNS = (
    "target",
    "label",
    "integrator",
    "reached",
    "steps_per_period",
    "rtol",
    "max_abs_x_error",
    "cost",
    "n_event_calls",
)
#: :data:`REACH_COLUMNS` and the two comparisons of :func:`searched_reach`.
SEARCHED_REACH_COLUMNS = (*REACH_COLUMNS, "ladder_cost", "loglog_cost")


def cheapest_to_reach(
    frame: pd.DataFrame, cost: str, targets: tuple[float, ...] = REACH_TARGETS
) -> pd.DataFrame:
    """Find the cheapest setting of each series whose max |x error| is at or below a target.

    No interpolation between settings: a series reaches a target only
    through a setting it ran, and a target below its whole ladder is not
    reached.

    Parameters
    ----------
    frame : pandas.DataFrame
        The cost frame (:func:`workprecision_cost`) or the timings frame
        (:func:`workprecision_timings`).
    cost : str
        The column to minimise: ``rhs_calls`` or ``cpu_seconds_per_case``.
    targets : tuple of float
        Error targets, in units of x.

    Returns
    -------
    pandas.DataFrame
        One row per (target, series), targets as given and series in the
        frame's order, columns :data:`REACH_COLUMNS`: ``reached`` (bool)
        and, where reached, the chosen setting (``steps_per_period`` or
        ``rtol``), its ``max_abs_x_error``, its ``cost`` and its
        ``n_event_calls`` (NaN or 0 elsewhere).
    """
    rows = []
    for target in targets:
        for label, series in frame.groupby("label", sort=False):
            good = series[series["max_abs_x_error"] <= target]
            row = {"target": target, "label": label, "integrator": series["integrator"].iloc[0]}
            if good.empty:
                row |= {"reached": False, "steps_per_period": math.nan, "rtol": math.nan}
                row |= {"max_abs_x_error": math.nan, "cost": math.nan, "n_event_calls": 0}
            else:
                best = good.loc[good[cost].idxmin()]
                row |= {
                    "reached": True,
                    "steps_per_period": best["steps_per_period"],
                    "rtol": best["rtol"],
                    "max_abs_x_error": best["max_abs_x_error"],
                    "cost": best[cost],
                    "n_event_calls": best.get("n_event_calls", 0),
                }
            rows.append(row)
    return pd.DataFrame(rows, columns=list(REACH_COLUMNS))


def part_of(setting: Setting) -> str:
    """Name the job (``study.parts``) that runs a setting."""
    if setting.integrator == "solve_ivp":
        return setting.method
    if setting.integrator == "cvode":
        return f"CVODE-{setting.method}"
    return "newmark"


def part_description(study: WorkPrecisionStudy, model: ModelParams, part: str) -> str:
    """Describe one job's part for its file: the study, the model and the part's name."""
    return json.dumps(
        {
            "study": study.model_dump(mode="json"),
            "model": model.model_dump(mode="json"),
            "part": part,
        },
        sort_keys=True,
    )


def workprecision_part(
    study: WorkPrecisionStudy, model: ModelParams, part: str
) -> dict[str, pd.DataFrame]:
    """Run one part of the study (``study.parts``): its rows, timed where asked.

    Returns
    -------
    dict of str to pandas.DataFrame
        ``cost``, the part's rows of :func:`workprecision_cost`, and with
        ``study.timing`` its ``timings`` (:func:`workprecision_timings`,
        interleaved within the part).
    """
    settings = [s for s in workprecision_settings(study) if part_of(s) == part]
    cost = workprecision_cost(study, model, settings)
    frames = {"cost": cost}
    if study.timing:
        frames["timings"] = workprecision_timings(study, model, cost, settings)
    return frames


def gather_workprecision(
    study: WorkPrecisionStudy, model: ModelParams, parts: list[dict[str, pd.DataFrame]]
) -> dict[str, pd.DataFrame]:
    """Join the parts (in ``study.parts`` order), search Newmark's costs, pick per target.

    Returns
    -------
    dict of str to pandas.DataFrame
        ``cost`` (:func:`workprecision_cost`), ``search``
        (:func:`newmark_search`) and ``reach`` (the fewest right-hand-side
        calls to each target: :func:`cheapest_to_reach` with the Newmark
        rows from the search, :func:`searched_reach`; the batch series,
        whose calls per case are the improved Newmark's, is left out),
        ``startup`` (:func:`startup_pair`); with
        ``study.timing`` also ``timings`` (:func:`workprecision_timings`)
        and ``reach_time`` (the cheapest setting run in CPU seconds per case).
    """
    cost = pd.concat([part["cost"] for part in parts], ignore_index=True)
    search = newmark_search(study, model, cost)
    # in calls a batch row is its single run's row: the search answers for both
    single = cost[cost["integrator"] != "newmark-batch"]
    reach = searched_reach(cheapest_to_reach(single, "rhs_calls"), search, cost)
    frames = {
        "cost": cost,
        "search": search,
        "reach": reach,
        "startup": startup_pair(study, model),
    }
    if study.timing:
        timings = pd.concat([part["timings"] for part in parts], ignore_index=True)
        frames["timings"] = timings
        frames["reach_time"] = cheapest_to_reach(timings, "cpu_seconds_per_case")
    return frames


def workprecision_study(study: WorkPrecisionStudy, model: ModelParams) -> dict[str, pd.DataFrame]:
    """Run the whole study in this process: every part, then :func:`gather_workprecision`."""
    parts = [workprecision_part(study, model, part) for part in study.parts]
    return gather_workprecision(study, model, parts)


#: The series whose cost the text sets beside the cheapest one's.
IMPROVED_LABEL = "improved Newmark"
#: Columns of :func:`target_winners`.
WINNER_COLUMNS = ("target", "best_label", "best_cost", "improved_cost", "ivp_label", "ivp_cost")


def target_winners(reach: pd.DataFrame) -> pd.DataFrame:
    """Pick, per error target, the cheapest series, the improved Newmark's and solve_ivp's best.

    Parameters
    ----------
    reach : pandas.DataFrame
        :func:`cheapest_to_reach` (in calls or in CPU time).

    Returns
    -------
    pandas.DataFrame
        One row per target of ``reach``, in its order, columns
        :data:`WINNER_COLUMNS`: ``best_label`` and ``best_cost`` of the
        cheapest series that reaches the target (the first of a tie),
        ``improved_cost`` of the improved Newmark, and ``ivp_label`` and
        ``ivp_cost`` of the cheapest solver of ``solve_ivp``; missing (NaN)
        where no such series reaches it.
    """
    rows = []
    for target in dict.fromkeys(reach["target"]):
        at = reach[(reach["target"] == target) & reach["reached"]]
        mine = at[at["label"] == IMPROVED_LABEL]
        best, ivp = (_cheapest(rows) for rows in (at, at[at["integrator"] == "solve_ivp"]))
        rows.append(
            {
                "target": target,
                "best_label": None if best is None else str(best["label"]),
                "best_cost": math.nan if best is None else float(best["cost"]),
                "improved_cost": float(mine["cost"].iloc[0]) if len(mine) else math.nan,
                "ivp_label": None if ivp is None else str(ivp["label"]),
                "ivp_cost": math.nan if ivp is None else float(ivp["cost"]),
            }
        )
    return pd.DataFrame(rows, columns=list(WINNER_COLUMNS))


def _cheapest(rows: pd.DataFrame, cost: str = "cost") -> pd.Series | None:
    """Return the row of least ``cost`` (the first of a tie), or None of no rows with one."""
    priced = rows[rows[cost].notna()]
    return None if priced.empty else priced.loc[priced[cost].idxmin()]


def newmark_targets(reach: pd.DataFrame) -> list[float]:
    """List the targets at which a Newmark series (not an adaptive solver) is the cheapest."""
    winners = reach[reach["reached"]].loc[
        lambda r: r.groupby("target")["cost"].transform("min") == r["cost"]
    ]
    return sorted(set(winners[~winners["integrator"].isin(ADAPTIVE)]["target"]))


def beat_improved(reach: pd.DataFrame) -> list[str]:
    """List the series that reach every target the improved Newmark reaches, with fewer calls.

    In the frame's order; empty where the improved Newmark reaches nothing.
    """
    reached = reach[reach["reached"]]
    mine = reached[reached["label"] == IMPROVED_LABEL].set_index("target")["cost"]
    if mine.empty:
        return []
    found = []
    for label, series in reached.groupby("label", sort=False):
        costs = series.set_index("target")["cost"]
        if label != IMPROVED_LABEL and all(
            t in costs.index and costs[t] < c for t, c in mine.items()
        ):
            found.append(str(label))
    return found


def events_at_cost(reach: pd.DataFrame, cost: pd.DataFrame) -> pd.DataFrame:
    """Set each solver's calls to reach each target with events beside those without.

    One row per solver run both ways and target both reach, solvers in the
    order of ``cost``: ``method``, ``target``, ``with_events``,
    ``without_events``.
    """
    ivp = cost[cost["integrator"] == "solve_ivp"]
    labels = ivp.drop_duplicates("label").set_index("label")
    at = reach[reach["reached"] & reach["label"].isin(labels.index)].copy()
    at["method"] = labels.loc[at["label"], "method"].to_numpy()
    at["events"] = labels.loc[at["label"], "events"].to_numpy()
    rows = []
    for method in dict.fromkeys(ivp["method"]):
        mine = at[at["method"] == method]
        both = mine.pivot(index="target", columns="events", values="cost").dropna()
        if {True, False} <= set(both.columns):
            rows += [(method, t, float(r[True]), float(r[False])) for t, r in both.iterrows()]
    return pd.DataFrame(rows, columns=["method", "target", "with_events", "without_events"])


@dataclass(frozen=True)
class WorkPrecisionSummary:
    """What the text says of the work-precision study, decided from its frames.

    Attributes
    ----------
    fewest_settings : int
        The fewest settings of any series.
    winners : pandas.DataFrame
        :func:`target_winners` in right-hand-side calls.
    newmark_targets : list of float
        :func:`newmark_targets` in calls: empty where an event-located
        adaptive solver is cheapest at every target.
    x_ratios : ndarray or None
        Conventional over improved Newmark displacement error at each step
        of the ladder (None without both methods).
    event_shares : ndarray
        Event-function calls per right-hand-side call of each event-located
        run, in per cent.
    events_smallest : pandas.Series
        Each event-located solver's smallest displacement error.
    improved_smallest : float or None
        The improved Newmark's smallest displacement error on its ladder.
    time_winners : pandas.DataFrame or None
        :func:`target_winners` in CPU time, when the study was timed.
    beat_improved : list of str
        The series that reach every target the improved Newmark reaches,
        each with fewer calls than it.
    events_at_cost : pandas.DataFrame
        Per solver run both ways and target both reach, in the study's
        order: ``method``, ``target``, ``with_events`` and ``without_events``
        (the calls to reach it).
    own_points_factor : ndarray
        Each row's common-grid error over its error at its own points.
    """

    fewest_settings: int
    winners: pd.DataFrame
    newmark_targets: list[float]
    x_ratios: np.ndarray | None
    event_shares: np.ndarray
    events_smallest: pd.Series
    improved_smallest: float | None
    time_winners: pd.DataFrame | None
    beat_improved: list[str]
    events_at_cost: pd.DataFrame
    own_points_factor: np.ndarray


def workprecision_summary(
    cost: pd.DataFrame,
    reach: pd.DataFrame,
    study: WorkPrecisionStudy,
    reach_time: pd.DataFrame | None = None,
) -> WorkPrecisionSummary:
    """Decide what the text says of the study: winners, ratios, the effect of events.

    Parameters
    ----------
    cost, reach : pandas.DataFrame
        The frames ``cost`` and ``reach`` of :func:`workprecision_study`.
    study : WorkPrecisionStudy
        The study's settings.
    reach_time : pandas.DataFrame, optional
        Its frame ``reach_time``, when it was timed.

    Returns
    -------
    WorkPrecisionSummary
    """
    newmark = cost[cost["integrator"] == "newmark"]
    by_step = newmark.pivot(index="steps_per_period", columns="method", values="max_abs_x_error")
    x_ratios = None
    if {"conventional", "improved"} <= set(by_step.columns):
        x_ratios = (by_step["conventional"] / by_step["improved"]).to_numpy()
    adaptive = cost[cost["integrator"].isin(ADAPTIVE)]
    located = adaptive[adaptive["events"].astype(bool)]
    improved = newmark[newmark["method"] == "improved"]
    return WorkPrecisionSummary(
        beat_improved=beat_improved(reach),
        events_at_cost=events_at_cost(reach, cost),
        own_points_factor=(cost["max_abs_x_error"] / cost["max_abs_x_error_points"]).to_numpy(),
        fewest_settings=int(cost.groupby("label", sort=False).size().min()),
        winners=target_winners(reach),
        newmark_targets=newmark_targets(reach),
        x_ratios=x_ratios,
        event_shares=(100.0 * located["n_event_calls"] / located["rhs_calls"]).to_numpy(),
        events_smallest=located.groupby(located["label"].str.removesuffix(", events"), sort=False)[
            "max_abs_x_error"
        ].min(),
        improved_smallest=float(improved["max_abs_x_error"].min()) if len(improved) else None,
        time_winners=None if reach_time is None else target_winners(reach_time),
    )


#: The error targets of ``piperobot advise``, in units of x.
ADVICE_TARGETS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
#: Columns of :func:`advice`.
ADVICE_COLUMNS = (
    "target",
    "label",
    "integrator",
    "calls_setting",
    "rhs_calls",
    "calls_error",
    "time_setting",
    "cpu_seconds_per_case",
    "time_error",
)


def _setting_text(row: pd.Series) -> str:
    """``N = 96`` or ``rtol = 1e-05``: a series' setting, as a reader would give it."""
    if not row["reached"]:
        return ""
    if row["integrator"].startswith("newmark"):
        return f"N = {int(row['steps_per_period'])}"
    return f"rtol = {row['rtol']:.0e}"


def advice(reach: pd.DataFrame, reach_time: pd.DataFrame) -> pd.DataFrame:
    """Per error target and series, the cheapest setting in calls and in CPU time.

    Parameters
    ----------
    reach : pandas.DataFrame
        The study's fewest calls to each target (:func:`gather_workprecision`'s ``reach``).
    reach_time : pandas.DataFrame
        Its least CPU seconds per case to each (``reach_time``).

    Returns
    -------
    pandas.DataFrame
        One row per (target of :data:`ADVICE_TARGETS`, series), columns
        :data:`ADVICE_COLUMNS`; a setting is empty and its cost NaN where
        the series does not reach the target (the batch series has no calls
        of its own: they are the improved Newmark's).
    """
    rows = []
    calls = reach.set_index(["target", "label"])
    for _, timed in reach_time[reach_time["target"].isin(ADVICE_TARGETS)].iterrows():
        key = (timed["target"], timed["label"])
        # the batch series has no row of calls: its calls per case are the improved Newmark's
        reached = key in calls.index and bool(calls.loc[key, "reached"])
        called = calls.loc[key] if reached else None
        rows.append(
            {
                "target": timed["target"],
                "label": timed["label"],
                "integrator": timed["integrator"],
                "calls_setting": "" if called is None else _setting_text(called),
                "rhs_calls": math.nan if called is None else called["cost"],
                "calls_error": math.nan if called is None else called["max_abs_x_error"],
                "time_setting": _setting_text(timed),
                "cpu_seconds_per_case": timed["cost"] if timed["reached"] else math.nan,
                "time_error": timed["max_abs_x_error"] if timed["reached"] else math.nan,
            }
        )
    return pd.DataFrame(rows, columns=list(ADVICE_COLUMNS))


def advice_verdicts(table: pd.DataFrame) -> list[str]:
    """One sentence per target of :func:`advice`: the cheapest series in calls and in CPU time.

    Each names the improved Newmark's own costs beside them, so that a
    reader sees by how much it wins or loses.
    """
    sentences = []
    for target, rows in table.groupby("target", sort=False):
        calls, time = _cheapest(rows, "rhs_calls"), _cheapest(rows, "cpu_seconds_per_case")
        mine = rows[rows["label"] == IMPROVED_LABEL]
        head = f"To {target:.0e}:"
        if calls is None and time is None:
            sentences.append(f"{head} no series reaches it; lengthen their ladders.")
            continue
        parts = []
        if calls is not None:
            parts.append(
                f"fewest calls {calls['label']} ({calls['calls_setting']}, "
                f"{calls['rhs_calls']:,.0f})"
            )
        if time is not None:
            parts.append(
                f"least CPU time {time['label']} ({time['time_setting']}, "
                f"{time['cpu_seconds_per_case'] * 1e3:.3g} ms)"
            )
        if len(mine) and not math.isnan(mine["rhs_calls"].iloc[0]):
            own = mine.iloc[0]
            spent = f"{own['rhs_calls']:,.0f} calls"
            if not math.isnan(own["cpu_seconds_per_case"]):
                spent += f", {own['cpu_seconds_per_case'] * 1e3:.3g} ms"
            parts.append(f"the improved Newmark {spent}")
        else:
            parts.append("the improved Newmark does not reach it")
        sentences.append(f"{head} {'; '.join(parts)}.")
    return sentences
