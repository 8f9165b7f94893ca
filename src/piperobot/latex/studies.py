r"""LaTeX of the studies: their tables, the numbers the text quotes, their figure floats.

Each function takes the frames a study computed (:mod:`piperobot.studies`),
and what the study decided from them, and only writes text: numbers, lists
of numbers and places, and choices (0, 1, 2) among the sentences that
``paper/main.tex`` holds and picks with ``\ifcase``. The study figures are
floats of the ``studyfigure`` environment of ``paper/main.tex``, placed
there by name with ``\studyfloat{<name>}``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from piperobot.config import (
    PAPER_STEPS,
    ConvergenceStudy,
    DesignStudy,
    SensitivityStudy,
    WorkPrecisionStudy,
)
from piperobot.latex.text import format_number, latex_escape, macros_tex
from piperobot.outputs import STUDY_FIGURES, study_figure, study_figure_names
from piperobot.studies.convergence import ORDER_METRICS
from piperobot.studies.design import (
    REFINE_CANDIDATES,
    REFINE_POINTS,
    REFINE_ROUNDS,
    WEAK_ADVANTAGE,
    DesignFindings,
    design_findings,
)
from piperobot.studies.sensitivity import RATIO_METRICS
from piperobot.studies.workprecision import ADAPTIVE, IMPROVED_LABEL, workprecision_summary

#: Width and caption of each study figure, by the name in :data:`piperobot.outputs.STUDY_FIGURES`
#: (``{steps}`` stands for the step size of a grid figure).
STUDY_CAPTIONS = {
    "force-residuals": (
        r"\textwidth",
        r"Force-law residual $|P - 2h\dot{x}|$ of every sample of both methods at both steps, "
        r"with $P = f\sin\omega t - \ddot{x}$ the force the integrator applied and $2h$ "
        r"from~\eqref{eq:improved-law}. Residuals at or below the dashed line "
        r"($10^{-9}$ of the largest $|P|$) count as on the law and are drawn on it.",
    ),
    "errors-n{steps}": (
        r"\textwidth",
        r"Errors against the exact solution in time at $T = 2\pi/{steps}$: "
        r"displacement (top) and velocity (bottom), for each method; "
        r"thin vertical lines mark the exact switch times.",
    ),
    "convergence": (
        r"\textwidth",
        r"Errors against the time step $T$ for both methods, with reference "
        r"slopes 1 (dotted) and 2 (dashed).",
    ),
    "sensitivity": (
        r"\textwidth",
        r"Ratio of the conventional to the improved method's error against the time "
        r"step $T$, one panel per metric: filled circles, the commensurate steps "
        r"$T = 2\pi/(N\omega)$ with integer $N$ from \pr{sens}{start} to \pr{sens}{stop}; "
        r"open triangles, \pr{sens}{count_incommensurate} steps with non-integer $N$ "
        r"between them. Dashed lines mark the original study's steps $2\pi/40$ and "
        r"$2\pi/80$.",
    ),
    "workprecision": (
        r"\textwidth",
        r"Error against cost over \pr{wp}{periods} periods: the largest displacement "
        r"error on the common grid of \pr{wp}{grid_points} times (left) and the size "
        r"of the relative error of the drift over the last "
        r"period (right) against the calls of the right-hand side (for Newmark, one "
        r"force evaluation a step). Orange and blue: conventional and improved Newmark "
        r"over the ladder of steps; each other colour a solver of \texttt{solve\_ivp} "
        r"over the ladder of tolerances, solid with an event at $\dot{x} = 0$, dashed "
        r"without; diamonds, CVODE's methods with a root function on $\dot{x}$. The "
        r"batch runs of the improved method (open rings) cost the same per case in "
        r"calls and lie on its curve.",
    ),
    "workprecision-time": (
        r"\textwidth",
        r"As Figure~\ref{fig:workprecision}, against the CPU time of one run (for the "
        r"batch solver, per case), the median of \pr{wp}{repeats} runs on "
        r"\pr{wp}{cpu}.",
    ),
    "design-velocity": (
        r"\textwidth",
        r"Exact mean velocity against the excitation frequency, one curve per "
        r"friction ratio $h_2/h_1$: left, at constant force amplitude $f$, with "
        r"the quasi-static limit of each curve dashed; right, under the force "
        r"$f\omega^2$ of an unbalanced rotor, which from rest is the left panel's "
        r"velocity times $\omega^2$ (Section~\ref{sec:design}).",
    ),
    "design-errors": (
        r"0.86\textwidth",
        r"Relative error of the drift over the last period, numerical minus exact "
        r"over exact, in per cent, with its sign, for each method (colour) and number "
        r"of steps per period $N$ (line style), against the excitation frequency, "
        r"at constant force amplitude (under the unbalance forcing from rest the "
        r"relative errors are the same); one panel per friction ratio. The vertical "
        r"axis is logarithmic in the size of the error on either side of a linear "
        r"band around zero, so a change of sign crosses the zero line "
        r"(Section~\ref{sec:design} lists where).",
    ),
    "design-sawtooth": (
        r"0.86\textwidth",
        r"Why the conventional drift error is a sawtooth in $\omega$, at "
        r"$h_2/h_1 = \pr{design}{sawtooth_h_ratio}$. Top: the relative drift error of "
        r"both methods in per cent. Bottom: where the run's last switch into the "
        r"backward phase (squares) and into the forward phase (circles) falls inside "
        r"its conventional step, as a fraction of the step. Each jump of the "
        r"conventional error comes where a switch passes the end of a step.",
    ),
}


def study_figures_tex(
    grid_steps: list[int], has_grid: bool, timed: bool, numbers: Mapping[str, int]
) -> str:
    r"""Define ``\studyfloat{<name>}`` for every study figure, and ``\errorfigures``.

    ``\studyfloat{errors}`` places the floats of every step size of the
    grid; ``\errorfigures`` is a reference to them for the text. A figure
    the config does not make (the timed work-precision figure without
    ``timing``) is defined empty, so that the text may place it anyway.
    Each float carries its number of :func:`piperobot.outputs.figure_numbers`.
    """
    lines = [
        "% The study figures; written by piperobot, do not edit.",
        r"\makeatletter",
        r"\newcommand{\studyfloat}[1]{\ifcsname studyfig@#1\endcsname"
        r"\csname studyfig@#1\endcsname\else"
        r"\PackageError{piperobot}{No study figure #1}{}\fi}",
    ]
    made = set(study_figure_names(grid_steps, has_grid, timed))
    for figure in STUDY_FIGURES:
        width, caption = STUDY_CAPTIONS[figure.name]
        per_step = "{steps}" in figure.name
        floats = []
        for steps in grid_steps if per_step else [None]:
            name = figure.name.format(steps=steps) if per_step else figure.name
            if name not in made:
                continue
            floats.append(
                rf"\setcounter{{figure}}{{{numbers[name] - 1}}}"
                r"\begin{figure}[tbp]\centering"
                rf"\includegraphics[width={width}]{{{study_figure(name, 'pdf')}}}"
                rf"\caption{{{caption.replace('{steps}', str(steps))}}}"
                rf"\label{{{figure.label.format(steps=steps)}}}\end{{figure}}"
            )
        key = figure.name.split("-n{steps}")[0]
        lines += [rf"\@namedef{{studyfig@{key}}}{{%", *[f + "%" for f in floats], "}"]
    lines += [r"\makeatother", error_figures_ref(grid_steps)]
    return "\n".join(lines)


def error_figures_ref(grid_steps: list[int]) -> str:
    r"""Define ``\errorfigures``: a reference to the error figures of the grid."""
    labels = [rf"\ref{{fig:errors-n{n}}}" for n in grid_steps]
    if not labels:
        text = "no error figures: the grid is empty"
    elif len(labels) == 1:
        text = rf"Figure~{labels[0]}"
    else:
        text = rf"Figures~{labels[0]}--{labels[-1]}"
    return rf"\newcommand{{\errorfigures}}{{{text}}}" + "\n"


def orders_table_tex(orders: pd.DataFrame) -> str:
    """Booktabs table of the observed orders: one row per metric, one column per method.

    A cell is the order to two digits and the half-width of its 95 % interval.
    """
    methods = list(dict.fromkeys(orders["method"]))
    table = orders.set_index(["metric", "method"])
    lines = [
        r"\begin{tabular}{@{}l" + "r" * len(methods) + "@{}}",
        r"\toprule",
        " & ".join(["metric", *methods]) + r" \\",
        r"\midrule",
    ]
    for metric, label in ORDER_METRICS:
        cells = [
            _order_interval(table.loc[(metric, m)]) if (metric, m) in table.index else "---"
            for m in methods
        ]
        lines.append(" & ".join([label, *cells]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    return "\n".join(lines)


def convergence_macros(
    orders: pd.DataFrame, ratios: pd.DataFrame, study: ConvergenceStudy
) -> dict[tuple[str, str], str]:
    """Numbers of the convergence study for the text: key ``conv``.

    Names: ``<method>_<metric>`` for each order (two digits) and
    ``<method>_<metric>_pm``, the half-width of its 95 % interval; ``fit_from``, ``coarsest``
    and ``finest`` (steps per period); ``<method>_<metric>_ratios``, the
    error ratios per halving over the fitted step sizes, as a list.

    Parameters
    ----------
    orders : pandas.DataFrame
        :func:`piperobot.studies.convergence.observed_orders`.
    ratios : pandas.DataFrame
        :func:`piperobot.studies.convergence.halving_ratios`.
    study : ConvergenceStudy
        The study's settings.
    """
    values = {
        ("conv", "fit_from"): str(study.fit_from),
        ("conv", "coarsest"): str(min(study.steps_per_period)),
        ("conv", "finest"): str(max(study.steps_per_period)),
    }
    for row in orders.itertuples():
        values["conv", f"{row.method}_{row.metric}"] = _order(row.order)
        half = (row.order_high - row.order_low) / 2
        values["conv", f"{row.method}_{row.metric}_pm"] = (
            "---" if math.isnan(half) else f"{half:.2f}"
        )
    for (method, metric), group in ratios.groupby(["method", "metric"], sort=False):
        values["conv", f"{method}_{metric}_ratios"] = ", ".join(
            format_number(r, "num3") for r in group["ratio"]
        )
    return values


#: Short names of the sensitivity ratios in the macros, by metric.
SENSITIVITY_NAMES = {
    "force_error_origin": "origin",
    "force_error_later": "later",
    "max_abs_x_error": "x",
    "drift_per_period_error": "drift",
    "crossing_time_error": "switch",
}
#: Short names of the two sets of steps of the sensitivity study.
SENSITIVITY_SETS = {"commensurate": "comm", "incommensurate": "incomm"}


def sensitivity_macros(
    ratios: pd.DataFrame, summary: pd.DataFrame, study: SensitivityStudy
) -> dict[tuple[str, str], str]:
    r"""Numbers of the step sensitivity study for the text: key ``sens``.

    Names: ``start``, ``stop``, ``periods``, ``count_commensurate`` and
    ``count_incommensurate`` (steps in each set); for each ratio (short
    name ``origin``, ``later``, ``x``, ``drift`` or ``switch``, see
    :data:`SENSITIVITY_NAMES`) and set (``comm``, ``incomm``):
    ``<ratio>_<set>_<stat>`` with stat ``min``, ``p10``, ``median``,
    ``p90``, ``max``, ``at_min`` and ``at_max`` (the steps per period
    there), ``slope``, ``slope_low`` and ``slope_high`` (the trend of log
    ratio against log N and its 95 % interval, two decimals) and ``per_n``
    (the median of ratio / N), and ``trend``: 1 where the slope's interval
    lies above zero (the ratio grows with N), 2 below, 0 where it holds
    zero (the text's ``\ifcase``); ``origin_first_count`` and
    ``origin_settled_count``, the integer N where the conventional method's
    largest residual after the first step lies in the first period or at a
    settled switch, and ``origin_first_n<N>`` (1 or 0) for the original's
    steps; ``smallest`` (the smallest ratio of all), ``smallest_what``
    (its metric, by its place in :data:`SENSITIVITY_NAMES`: the text's
    ``\ifcase`` names it) and ``smallest_at`` (the steps per period there),
    and ``exceeds_one`` (1 where every ratio is above one, else 0); for each
    of the original study's steps N: ``<ratio>_n<N>`` (its
    ratio) and ``<ratio>_n<N>_rank`` (the per cent of the commensurate
    steps with a smaller ratio), and ``held_backward_n<N>`` and
    ``held_forward_n<N>``: how long the conventional step that holds the
    run's last switch into each phase keeps the old coefficient, (1 -
    offset) T, in units of time, and ``heldshare_<phase>_n<N>``, the same in
    per cent of T; ``heldshare_max``, the largest of those shares.

    Parameters
    ----------
    ratios, summary : pandas.DataFrame
        :func:`piperobot.studies.sensitivity.sensitivity_ratios` and its
        :func:`~piperobot.studies.sensitivity.sensitivity_summary`.
    study : SensitivityStudy
        The study's settings.
    """
    commensurate = ratios[ratios["commensurate"]]
    values = {
        ("sens", "start"): str(study.steps_per_period.start),
        ("sens", "stop"): str(study.steps_per_period.stop),
        ("sens", "periods"): f"{study.periods:g}",
        ("sens", "count_commensurate"): str(len(commensurate)),
        ("sens", "count_incommensurate"): str(len(ratios) - len(commensurate)),
    }
    for row in summary.itertuples():
        name = f"{SENSITIVITY_NAMES[row.metric]}_{SENSITIVITY_SETS[row.set]}"
        for stat in ("min", "p10", "median", "p90", "max"):
            values["sens", f"{name}_{stat}"] = _ratio_text(getattr(row, stat))
        for stat in ("at_min", "at_max"):
            values["sens", f"{name}_{stat}"] = _steps(getattr(row, f"steps_per_period_{stat}"))
        for stat in ("slope", "slope_low", "slope_high"):
            values["sens", f"{name}_{stat}"] = _signed(getattr(row, stat))
        values["sens", f"{name}_trend"] = _trend(row.slope_low, row.slope_high)
        values["sens", f"{name}_per_n"] = format_number(row.median_per_n, "num3")
    # where the conventional method's largest residual after the first step is:
    # in the first period (the first switches) or at a settled switch
    first = (
        commensurate["conventional_force_error_origin"]
        > (commensurate["conventional_force_error_later"])
    )
    values["sens", "origin_first_count"] = str(int(first.sum()))
    values["sens", "origin_settled_count"] = str(int((~first).sum()))
    if summary["count"].sum():
        lowest = summary.loc[summary["min"].idxmin()]
        values["sens", "smallest"] = _ratio_text(lowest["min"])
        values["sens", "smallest_what"] = str(list(SENSITIVITY_NAMES).index(lowest["metric"]))
        values["sens", "smallest_at"] = _steps(lowest["steps_per_period_at_min"])
        values["sens", "exceeds_one"] = "1" if lowest["min"] > 1.0 else "0"
    by_steps = ratios.set_index("steps_per_period")
    shares: list[float] = []
    for n in PAPER_STEPS:
        if float(n) not in by_steps.index:
            continue
        row = by_steps.loc[float(n)]
        for metric in RATIO_METRICS:
            name = f"{SENSITIVITY_NAMES[metric]}_n{n}"
            ratio = float(row[f"{metric}_ratio"])
            below = (commensurate[f"{metric}_ratio"] < ratio).mean()
            values["sens", name] = format_number(ratio, "num3")
            values["sens", f"{name}_rank"] = f"{100.0 * below:.0f}"
        held_first = row["conventional_force_error_origin"] > row["conventional_force_error_later"]
        values["sens", f"origin_first_n{n}"] = "1" if held_first else "0"
        for phase in ("backward", "forward"):
            share = 1.0 - float(row[f"offset_{phase}"])
            values["sens", f"held_{phase}_n{n}"] = format_number(share * float(row["T"]), "num3")
            values["sens", f"heldshare_{phase}_n{n}"] = f"{100.0 * share:.0f}"
            shares.append(share)
    if shares:
        values["sens", "heldshare_max"] = f"{100.0 * max(shares):.0f}"
    return values


#: Names of the error targets of the work-precision macros.
TARGET_NAMES = {1e-2: "t2", 1e-3: "t3", 1e-4: "t4", 1e-5: "t5", 1e-6: "t6", 1e-8: "t8"}


def workprecision_macros(
    cost: pd.DataFrame,
    reach: pd.DataFrame,
    study: WorkPrecisionStudy,
    timings: pd.DataFrame | None = None,
    reach_time: pd.DataFrame | None = None,
    search: pd.DataFrame | None = None,
    startup: pd.DataFrame | None = None,
) -> dict[tuple[str, str], str]:
    r"""Numbers of the work-precision study for the text, and its choices: key ``wp``.

    What the text says is decided by
    :func:`piperobot.studies.workprecision.workprecision_summary`; the
    sentences are ``paper/main.tex``'s, which reads the choices below.

    Names: ``periods``, ``solvers`` (a list), ``cvode`` (CVODE's methods, a
    list) and ``cvode_count``, ``rtol_loosest``,
    ``rtol_tightest``, ``atol_factor``, ``coarsest``, ``finest``,
    ``batch_cases``, ``batch_finest``, ``fewest_settings`` (the fewest
    settings of any series); ``who_wins``, per error target of ``reach``
    that some series reaches, ``\wpwin{<bound>}{<best>}{<its calls>}{<case>}
    {<other calls>}{<other>}{<factor>}`` (case 0: the best is the improved
    Newmark, set beside the cheapest solver of ``solve_ivp``; 1: the same
    with no such solver; 2: the improved Newmark's calls beside the best's;
    3: the improved Newmark does not reach it), ``; ``-separated, and
    ``who_wins_count``, their number; for each target name of
    :data:`TARGET_NAMES`, ``best_<t>``, ``best_<t>_calls``,
    ``improved_<t>_calls`` and ``factor_<t>`` (the improved Newmark's calls
    over the best), ``ivp_best_<t>`` and ``ivp_best_<t>_calls``, where
    nothing reaches the target the phrases ``\wpnoseries``, ``\wpnothing``,
    ``\wpnotreached`` and ``\wpnosolver`` of the text; ``x_ratios``,
    ``x_ratio_min`` and ``x_ratio_max`` (conventional over improved Newmark
    displacement error at each step of the ladder); ``event_share_min``
    and ``event_share_max`` (event-function calls per right-hand-side call,
    in per cent); ``events_smallest`` (each event-located solver's smallest
    displacement error, a list) and ``events_smallest_worst`` (the largest
    of them); ``improved_smallest``, the
    improved Newmark's smallest error on its ladder; ``verdict``, 1 where a
    Newmark method is the cheapest in calls at some target, then listed in
    ``newmark_targets``, else 0. With ``timings``: ``cpu``, ``repeats``,
    ``time_who_wins`` and ``time_who_wins_count`` (the same in CPU time)
    and the ``time_`` counterparts of the names per target in ``ms``.

    The scoring and the search: ``grid_points``, ``points_min`` and
    ``points_max`` (the fewest and most output points of a row),
    ``own_points_factor_max`` (the largest common-grid error over the error
    at a row's own points); with ``search``, ``search_runs`` (its runs off
    the ladder) and, per target name ``<t>`` and Newmark method ``<m>``
    (``conv``, ``impr``), ``<m>_<t>_steps``, ``<m>_<t>_calls`` (the
    search's) and ``<m>_<t>_ladder`` (the ladder's calls). ``beat_improved``
    and its ``_count``: the series that reach every target the improved
    Newmark reaches with fewer calls, of ``adaptive_count`` solver series;
    ``events_cheaper`` and its ``_count``:
    the solvers that need fewer calls with events at every target both
    ways reach; ``events_dearer``, the others, each with the targets where
    events cost more (``\wpnothing`` if none). With ``startup``, per step
    count ``<N>`` of the pair, ``startup_n<N>`` (the relative change of the
    improved Newmark's largest displacement error when it starts as the
    solvers do, in per cent, signed) and ``startup_drift`` (the largest
    change of the drift's relative error, a number).

    Parameters
    ----------
    cost, reach : pandas.DataFrame
        The frames ``cost`` and ``reach`` of
        :func:`piperobot.studies.workprecision.workprecision_study`.
    study : WorkPrecisionStudy
        The study's settings.
    timings, reach_time : pandas.DataFrame, optional
        Its frames ``timings`` and ``reach_time``, when it was timed.
    search, startup : pandas.DataFrame, optional
        Its frames ``search`` and ``startup``.
    """
    timed = timings is not None and reach_time is not None
    summary = workprecision_summary(cost, reach, study, reach_time if timed else None)
    values = {
        ("wp", "periods"): f"{study.periods:g}",
        ("wp", "solvers"): _words([str(solver) for solver in study.solvers]),
        ("wp", "cvode"): _words([str(method) for method in study.cvode]),
        ("wp", "cvode_count"): str(len(study.cvode)),
        ("wp", "rtol_loosest"): _power(max(study.rtol)),
        ("wp", "rtol_tightest"): _power(min(study.rtol)),
        ("wp", "atol_factor"): _power(study.atol_factor),
        ("wp", "coarsest"): str(min(study.steps_per_period)),
        ("wp", "finest"): str(max(study.steps_per_period)),
        ("wp", "batch_cases"): f"{study.batch_cases:,}".replace(",", "{,}"),
        ("wp", "batch_finest"): str(
            max(
                (n for n in study.steps_per_period if n <= study.batch_max_steps_per_period),
                default=0,
            )
        ),
        ("wp", "fewest_settings"): str(summary.fewest_settings),
    }
    values |= _who_wins(summary.winners, "", _calls)
    values |= _best_per_target(summary.winners, "", "calls", _calls)
    if summary.x_ratios is not None:
        ratio = summary.x_ratios
        values["wp", "x_ratios"] = ", ".join(format_number(r, "num3") for r in ratio)
        values["wp", "x_ratio_min"] = format_number(float(np.min(ratio)), "num3")
        values["wp", "x_ratio_max"] = format_number(float(np.max(ratio)), "num3")
    if len(summary.event_shares):
        values["wp", "event_share_min"] = f"{summary.event_shares.min():.0f}"
        values["wp", "event_share_max"] = f"{summary.event_shares.max():.0f}"
        smallest = summary.events_smallest
        values["wp", "events_smallest"] = _words(
            [f"{format_number(e, 'sci')} ({m})" for m, e in smallest.items()]
        )
        values["wp", "events_smallest_worst"] = format_number(float(smallest.max()), "sci")
    if summary.improved_smallest is not None:
        values["wp", "improved_smallest"] = format_number(summary.improved_smallest, "sci")
    values["wp", "grid_points"] = f"{study.grid_points:,}".replace(",", "{,}")
    values["wp", "points_min"] = f"{int(cost['n_points'].min()):,}".replace(",", "{,}")
    values["wp", "points_max"] = f"{int(cost['n_points'].max()):,}".replace(",", "{,}")
    values["wp", "own_points_factor_max"] = format_number(
        float(np.nanmax(summary.own_points_factor)), "num3"
    )
    if search is not None:
        values |= _search_macros(search, reach, cost)
    if startup is not None:
        values |= _startup_macros(startup)
    values |= _listed("beat_improved", [_series_tex(label) for label in summary.beat_improved])
    adaptive = reach[reach["integrator"].isin(ADAPTIVE)]["label"]
    values["wp", "adaptive_count"] = str(adaptive.nunique())
    cheaper, dearer = [], []
    for method, rows in summary.events_at_cost.groupby("method", sort=False):
        worse = rows[rows["with_events"] >= rows["without_events"]]
        if worse.empty:
            cheaper.append(rf"\texttt{{{method}}}")
        else:
            at = _words([f"${_power(t)}$" for t in worse["target"]])
            dearer.append(rf"\texttt{{{method}}} (at {at})")
    values |= _listed("events_cheaper", cheaper)
    values |= _listed("events_dearer", dearer)
    values["wp", "verdict"] = "1" if summary.newmark_targets else "0"
    values["wp", "newmark_targets"] = _words([f"${_power(t)}$" for t in summary.newmark_targets])
    if timings is not None and summary.time_winners is not None:
        values["wp", "cpu"] = latex_escape(" ".join(str(timings["cpu"].iloc[0]).split()))
        values["wp", "repeats"] = str(int(timings["repeats"].iloc[0]))
        values |= _who_wins(summary.time_winners, "time_", _milliseconds)
        values |= _best_per_target(summary.time_winners, "time_", "ms", _milliseconds)
    return values


def _listed(name: str, items: list[str]) -> dict[tuple[str, str], str]:
    r"""Write macros ``name`` (the items in words, or ``\wpnothing``) and ``name_count``."""
    return {
        ("wp", name): _words(items) if items else r"\wpnothing",
        ("wp", f"{name}_count"): str(len(items)),
    }


def _startup_macros(startup: pd.DataFrame) -> dict[tuple[str, str], str]:
    """Per step count, the change of the largest error from the law's start to the force's."""
    values = {}
    pairs = startup.pivot(index="steps_per_period", columns="start")
    for n, row in pairs.iterrows():
        law, force = row["max_abs_x_error"]["law"], row["max_abs_x_error"]["force"]
        values["wp", f"startup_n{n}"] = format_number(100.0 * (force - law) / law, "num3")
    drift = pairs["drift_rel_error"]
    values["wp", "startup_drift"] = format_number(
        float((drift["force"] - drift["law"]).abs().max()), "sci"
    )
    return values


def _search_macros(
    search: pd.DataFrame, reach: pd.DataFrame, cost: pd.DataFrame
) -> dict[tuple[str, str], str]:
    """Count the search's runs off the ladder; per Newmark method and target, its answer."""
    ladder = cost[cost["integrator"] == "newmark"]
    on_ladder = set(zip(ladder["method"], ladder["steps_per_period"].astype(int), strict=True))
    made = set(zip(search["method"], search["steps_per_period"].astype(int), strict=True))
    values = {("wp", "search_runs"): str(len(made - on_ladder))}
    for method, short in (("conventional", "conv"), ("improved", "impr")):
        rows = reach[reach["label"] == f"{method} Newmark"].set_index("target")
        for target, name in TARGET_NAMES.items():
            found = target in rows.index and bool(rows.loc[target, "reached"])
            row = rows.loc[target] if found else None
            values["wp", f"{short}_{name}_steps"] = (
                f"{int(row['steps_per_period']):,}".replace(",", "{,}") if found else r"\wpnothing"  # type: ignore[index]
            )
            for key, column in (("calls", "cost"), ("ladder", "ladder_cost")):
                values["wp", f"{short}_{name}_{key}"] = (
                    _calls(float(row[column])) if found else r"\wpnothing"  # type: ignore[index]
                )
    return values


def _best_per_target(
    winners: pd.DataFrame, prefix: str, unit: str, show: Callable[[float], str]
) -> dict[tuple[str, str], str]:
    r"""Name the cheapest series at each target, its cost and the improved Newmark's.

    Macros ``<prefix>best_<t>``, ``<prefix>best_<t>_<unit>``,
    ``<prefix>improved_<t>_<unit>``, ``<prefix>factor_<t>``, and
    ``<prefix>ivp_best_<t>`` and ``<prefix>ivp_best_<t>_<unit>`` for the
    cheapest solver of ``solve_ivp``, from
    :func:`piperobot.studies.workprecision.target_winners`; what nothing
    reaches is one of the text's phrases ``\wpnoseries``, ``\wpnosolver``,
    ``\wpnothing`` and ``\wpnotreached``.
    """
    values: dict[tuple[str, str], str] = {}
    by_target = winners.set_index("target")
    for target, name in TARGET_NAMES.items():
        row = by_target.loc[target] if target in by_target.index else None
        best = math.nan if row is None else float(row["best_cost"])
        mine = math.nan if row is None else float(row["improved_cost"])
        for key, label, cost, nobody in (
            ("best", "best_label", "best_cost", r"\wpnoseries"),
            ("ivp_best", "ivp_label", "ivp_cost", r"\wpnosolver"),
        ):
            found = row is not None and pd.notna(row[label])
            values["wp", f"{prefix}{key}_{name}"] = (
                _series_tex(str(row[label])) if found else nobody  # type: ignore[index]
            )
            values["wp", f"{prefix}{key}_{name}_{unit}"] = (
                show(float(row[cost])) if found else r"\wpnothing"  # type: ignore[index]
            )
        values["wp", f"{prefix}improved_{name}_{unit}"] = (
            r"\wpnotreached" if math.isnan(mine) else show(mine)
        )
        values["wp", f"{prefix}factor_{name}"] = (
            "---" if math.isnan(mine) else format_number(mine / best, "num3")
        )
    return values


def workprecision_tex(values: dict[tuple[str, str], str], timed: bool) -> str:
    r"""Write the macros file of the work-precision study, with the switch ``\ifwptimed``.

    The text reads ``\ifwptimed ... \else ... \fi`` to say the measured CPU
    times only when the build measured them.
    """
    switch = r"\newif\ifwptimed" + ("\n" + r"\wptimedtrue" if timed else "") + "\n"
    return macros_tex(values, "Numbers of the work-precision study") + switch


def reach_table_tex(reach: pd.DataFrame) -> str:
    """Booktabs table: right-hand-side calls of each series to reach each error target.

    One row per series, one column per target; a cell is the fewest calls
    of a setting at or below the target, with the setting under it, or a
    dash where no setting of the series reaches it. The fewest calls of a
    column are set in bold.
    """
    targets = list(dict.fromkeys(reach["target"]))
    labels = list(dict.fromkeys(reach["label"]))
    table = reach.set_index(["label", "target"])
    best = {t: reach[(reach["target"] == t) & reach["reached"]]["cost"].min() for t in targets}
    lines = [
        r"\begin{tabular}{@{}l" + "r" * len(targets) + "@{}}",
        r"\toprule",
        " & ".join(["series", *[f"$\\le {_power(t)}$" for t in targets]]) + r" \\",
        r"\midrule",
    ]
    for label in labels:
        cells = [_series_tex(label)]
        for t in targets:
            row = table.loc[(label, t)]
            if not row["reached"]:
                cells.append("---")
                continue
            calls = f"{float(row['cost']):,.0f}".replace(",", "{,}")
            cells.append(rf"\textbf{{{calls}}}" if row["cost"] == best[t] else calls)
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    return "\n".join(lines)


def _who_wins(
    winners: pd.DataFrame, prefix: str, show: Callable[[float], str]
) -> dict[tuple[str, str], str]:
    r"""Per target some series reaches: ``\wpwin`` with the cheapest and the improved Newmark.

    Macros ``<prefix>who_wins`` (the items, ``; ``-separated) and
    ``<prefix>who_wins_count``; the sentence of an item is the text's
    ``\wpwin``, whose fourth argument chooses it (see
    :func:`workprecision_macros`).
    """
    parts = []
    for row in winners[winners["best_label"].notna()].itertuples():
        best = float(row.best_cost)
        bound, label = _power(row.target), _series_tex(str(row.best_label))
        head = rf"{{$\le {bound}$}}{{{label}}}{{{show(best)}}}"
        if row.best_label == IMPROVED_LABEL and pd.notna(row.ivp_label):
            tail = f"{{0}}{{{show(row.ivp_cost)}}}{{{_series_tex(str(row.ivp_label))}}}"
            tail += f"{{{format_number(row.ivp_cost / best, 'num3')}}}"
        elif row.best_label == IMPROVED_LABEL:
            tail = "{1}{}{}{}"
        elif not math.isnan(row.improved_cost):
            tail = f"{{2}}{{{show(row.improved_cost)}}}{{}}"
            tail += f"{{{format_number(row.improved_cost / best, 'num3')}}}"
        else:
            tail = "{3}{}{}{}"
        parts.append(rf"\wpwin{head}{tail}")
    return {
        ("wp", f"{prefix}who_wins"): "; ".join(parts),
        ("wp", f"{prefix}who_wins_count"): str(len(parts)),
    }


def _series_tex(label: str) -> str:
    """Write a series label for the text: ``RK45, events`` as RK45 (typewriter) with events."""
    solver, _, events = label.partition(", ")
    if events.startswith("batch of "):
        cases = int(events.removeprefix("batch of "))
        return f"{solver}, batch of " + f"{cases:,}".replace(",", "{,}")
    if events in ("events", "no events"):
        return rf"\texttt{{{solver}}} {'with' if events == 'events' else 'without'} events"
    return label


def _power(value: float) -> str:
    """Write a tolerance or a target: ``10^{-3}`` for a power of ten, else as ``sci``."""
    exponent = math.floor(math.log10(value))
    if math.isclose(value, 10.0**exponent, rel_tol=1e-12):
        return rf"\ensuremath{{10^{{{exponent}}}}}"
    return format_number(value, "sci")


def _trend(low: float, high: float) -> str:
    """Say whether a slope's 95 % interval lies above zero (1), below it (2) or holds it (0)."""
    if math.isfinite(low) and low > 0:
        return "1"
    if math.isfinite(high) and high < 0:
        return "2"
    return "0"


def _signed(value: float) -> str:
    r"""Write a fitted slope to two decimals, its minus sign in math: ``\ensuremath{-0.17}``."""
    if not math.isfinite(value):
        return "---"
    return rf"\ensuremath{{{value:.2f}}}"


def _ratio_text(value: float) -> str:
    """Write a ratio to three digits, one of a thousand or more as a whole number: 2{,}111."""
    if math.isfinite(value) and abs(value) >= 1000:
        return f"{value:,.0f}".replace(",", "{,}")
    return format_number(value, "num3")


def _steps(value: float) -> str:
    """Write steps per period: an integer as such, another number to three digits."""
    return str(int(value)) if float(value).is_integer() else format_number(value, "num3")


def _calls(value: float) -> str:
    return f"{value:,.0f}".replace(",", "{,}") + " calls"


def _milliseconds(value: float) -> str:
    return f"{format_number(1e3 * value, 'num3')} ms"


def _words(items: list[str]) -> str:
    """Join words as ``a``, ``a and b``, ``a, b and c``."""
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def design_macros(
    summary: dict[str, pd.DataFrame],
    quasi_static: np.ndarray,
    study: DesignStudy,
    h1: float = 1.0,
) -> dict[tuple[str, str], str]:
    r"""Numbers of the design map for the text, and its choices: key ``design``.

    What the text says is decided by
    :func:`piperobot.studies.design.design_findings`; the sentences are
    ``paper/main.tex``'s, which reads the choices below.

    Names: ``points``, ``num``, ``spacing`` (0 logarithmically, 1 evenly),
    ``omega_start``, ``omega_stop``, ``periods``, ``h_ratios``,
    ``steps`` (the numbers of steps per period, a list); for each method
    and step size at constant forcing, ``<method>_n<N>`` (the largest
    relative drift error after refinement, in per cent),
    ``<method>_n<N>_where``, ``<method>_n<N>_grid`` (the grid's largest,
    before refinement) and ``<method>_n<N>_grid_where``; ``largest`` and
    ``largest_grid``, each a list by method; ``half_shift`` (the largest
    relative change, in per cent, of a refined value when it is refined
    from every other frequency instead); ``unbalance_same`` (1 where the
    unbalance maxima equal the constant ones, else 0); ``refine_rounds``,
    ``refine_points``, ``refine_candidates``; ``sign_text``, per method
    ``\designsign{<method>}{<sign>}{<places>}`` (see :func:`_signs`);
    ``<forcing>_trend`` (0: the mean velocity falls with omega for every
    friction ratio, 1: rises, 2: neither, then
    ``<forcing>_trend_list`` says per ratio with ``\designtrendat``);
    ``best_frequency`` (1 where a velocity peaks inside the map, at
    ``best_frequency_places``, else 0); for the
    sawtooth, ``sawtooth_h_ratio`` and, per step size,
    ``wraps_backward_n<N>`` and ``wraps_forward_n<N>`` (how often each
    switch passes a step end across the map); ``edge_count`` and ``edge``,
    the largest errors that lie on the map's edge in omega, each with
    2 h1 T there (``h1``, the model's), and ``edge_oscillates`` (1 where
    2 h1 T > 2 at each of them, else 0); ``weak_count``, ``weak_share``,
    ``weak_smallest`` and ``weak_smallest_where`` (the stretches of omega
    where the conventional over improved drift error is below
    ``weak_threshold``, at constant forcing); ``qs_lowest`` and
    ``qs_highest``, the smallest and largest ratio of the exact mean
    velocity at the lowest omega to its quasi-static limit (constant
    forcing) over the h_ratio values.

    Parameters
    ----------
    summary : dict of str to pandas.DataFrame
        :func:`piperobot.studies.design.design_summary`.
    quasi_static : ndarray
        :func:`piperobot.studies.design.quasi_static_ratios`.
    study : DesignStudy
        The study's settings.
    h1 : float
        The model's backward coefficient h1 (for 2 h1 T at the map's edge).
    """
    values = {
        ("design", "points"): str(study.n_points),
        ("design", "num"): str(study.omega.num),
        ("design", "spacing"): "0" if study.omega.spacing == "log" else "1",
        ("design", "omega_start"): format_number(study.omega.start),
        ("design", "omega_stop"): format_number(study.omega.stop),
        ("design", "periods"): str(study.periods),
        ("design", "h_ratios"): ", ".join(format_number(r) for r in study.h_ratio),
        ("design", "steps"): _words([str(n) for n in study.steps_per_period]),
        ("design", "refine_rounds"): str(REFINE_ROUNDS),
        ("design", "refine_points"): str(REFINE_POINTS),
        ("design", "refine_candidates"): str(REFINE_CANDIDATES),
    }
    found = design_findings(summary, study)
    phrases: dict[str, dict[str, list[str]]] = {"refined": {}, "grid": {}}
    for row in found.shown.itertuples():
        name = f"{row.method}_n{row.steps_per_period}"
        for kind, error, omega in (
            ("refined", row.drift_rel_error, row.omega),
            ("grid", row.drift_rel_error_grid, row.omega_grid),
        ):
            percent = format_number(100.0 * error, "num3")
            where = (
                rf"$\omega = {format_number(omega, 'num3')}$, "
                rf"$h_2/h_1 = {format_number(row.h_ratio)}$"
            )
            suffix = "" if kind == "refined" else "_grid"
            values["design", f"{name}{suffix}"] = percent
            values["design", f"{name}{suffix}_where"] = where
            phrases[kind].setdefault(str(row.method), []).append(
                rf"{percent}\,\% at $N = {row.steps_per_period}$ ({where})"
            )
    for kind, suffix in (("refined", ""), ("grid", "_grid")):
        values["design", f"largest{suffix}"] = "; ".join(
            f"{method}: " + ", ".join(items) for method, items in phrases[kind].items()
        )
    # a largest error on the map's edge: at the lowest omega the step is
    # longest, and where 2 h1 T > 2 Newmark's damping factor turns negative
    edge = [
        (row, 2 * h1 * 2 * math.pi / (row.steps_per_period * row.omega))
        for row in found.shown.itertuples()
        if math.isclose(row.omega, study.omega.start) or math.isclose(row.omega, study.omega.stop)
    ]
    values["design", "edge_count"] = str(len(edge))
    # 1 where every such point has 2 h1 T > 2, where the text's explanation holds
    values["design", "edge_oscillates"] = "1" if all(damping > 2 for _, damping in edge) else "0"
    values["design", "edge"] = _words(
        [
            rf"{row.method}, $N = {row.steps_per_period}$, "
            rf"$\omega = {format_number(row.omega, 'num3')}$, where $2h_1T = "
            rf"{format_number(damping, 'num3')}$"
            for row, damping in edge
        ]
    )
    values |= _weak_macros(summary.get("weak"), study)
    values["design", "half_shift"] = format_number(100.0 * found.half_shift, "num3")
    if found.unbalance_same is not None:
        values["design", "unbalance_same"] = "1" if found.unbalance_same else "0"
    values["design", "sign_text"] = _signs(found)
    for forcing, part in found.trends.items():
        values["design", f"{forcing}_trend"] = str(TREND_CODES[found.monotonic[forcing]])
        values["design", f"{forcing}_trend_list"] = _words(
            [
                rf"\designtrendat{{{TREND_CODES[r.trend]}}}{{{format_number(r.h_ratio, 'num3')}}}"
                rf"{{{format_number(r.omega_best, 'num3')}}}"
                for r in part.itertuples()
            ]
        )
    values["design", "best_frequency"] = "0" if found.interior.empty else "1"
    values["design", "best_frequency_places"] = _words(
        [
            rf"$\omega = {format_number(r.omega_best, 'num3')}$ ({r.forcing}, "
            rf"$h_2/h_1 = {format_number(r.h_ratio)}$)"
            for r in found.interior.itertuples()
        ]
    )
    offsets = summary["offsets"]
    if len(offsets):
        values["design", "sawtooth_h_ratio"] = format_number(float(offsets["h_ratio"].iloc[0]))
        for (n, phase), count in found.wraps.items():
            values["design", f"wraps_{phase}_n{n}"] = str(count)
    values["design", "qs_lowest"] = format_number(float(np.min(quasi_static)), "num3")
    values["design", "qs_highest"] = format_number(float(np.max(quasi_static)), "num3")
    return values


def _weak_macros(weak: pd.DataFrame | None, study: DesignStudy) -> dict[tuple[str, str], str]:
    """Where the improved method's advantage is below 1.5, at constant forcing (or the first)."""
    if weak is None:
        return {("design", "weak_count"): "0"}
    forcing = "constant" if "constant" in study.forcing else study.forcing[0]
    part = weak[weak["forcing"] == forcing]
    values = {
        ("design", "weak_count"): str(len(part)),
        ("design", "weak_threshold"): format_number(WEAK_ADVANTAGE, "num"),
        ("design", "weak_share"): format_number(
            100.0 * part["points"].sum() / (study.n_points * len(study.steps_per_period)), "num3"
        ),
    }
    if len(part):
        row = part.loc[part["smallest_factor"].idxmin()]
        values["design", "weak_smallest"] = format_number(float(row["smallest_factor"]), "num3")
        values["design", "weak_smallest_where"] = (
            rf"$N = {int(row['steps_per_period'])}$, "
            rf"$h_2/h_1 = {format_number(float(row['h_ratio']))}$, "
            rf"$\omega = {format_number(float(row['omega_at_smallest']), 'num3')}$"
        )
    return values


#: The choice of ``\designtrend`` and ``\designtrendat`` in the text, by trend
#: (None: no one trend for every friction ratio).
TREND_CODES = {"falls": 0, "rises": 1, "peaks": 2, None: 2}


def _signs(found: DesignFindings) -> str:
    r"""Per method, ``\designsign{<method>}{<sign>}{<places>}``, ``; ``-separated.

    Sign 0 and 1: the error is negative or positive everywhere; 2: it
    changes sign at the places.
    """
    parts = []
    for method, sign in found.everywhere.items():
        places = [
            rf"$\omega = {format_number(r.omega, 'num3')}$ ($N = {r.steps_per_period}$, "
            rf"$h_2/h_1 = {format_number(r.h_ratio)}$)"
            for r in found.sign_changes[method].itertuples()
        ]
        code = {-1: 0, 1: 1, 0: 2}[sign]
        parts.append(rf"\designsign{{{method}}}{{{code}}}{{{_words(places)}}}")
    return "; ".join(parts)


def _order(value: float) -> str:
    """Write an observed order to two significant digits (1.9, 0.91)."""
    return "---" if math.isnan(value) else f"{value:#.2g}"


def _order_interval(row: pd.Series) -> str:
    r"""Write an order with the half-width of its 95 % interval: ``1.9 $\pm$ 0.53``."""
    if math.isnan(row["order"]):
        return "---"
    if math.isnan(row["order_high"]):
        return _order(row["order"])
    half = (row["order_high"] - row["order_low"]) / 2
    return rf"{_order(row['order'])} $\pm$ {half:.2f}"
