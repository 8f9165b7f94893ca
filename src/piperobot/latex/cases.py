r"""LaTeX of the cases: their tables, the numbers the text quotes, their figure floats.

Figures are numbered by the paper's rule (spec section 7): cases in config
order, three figures each, whatever page they are placed on.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from piperobot.config import METHODS, PAPER_CASES, Case, ModelParams
from piperobot.latex.text import (
    case_tex,
    format_number,
    latex_escape,
    longtable,
    macros_tex,
    step_label,
)
from piperobot.outputs import FIGURE_KINDS, case_figure, in_results

#: Caption of each figure of a case, by kind.
CASE_CAPTIONS = {
    "dynamics": "Time histories of displacement, velocity, acceleration and the product of "
    "the last two; wide light curves: the exact solution",
    "phase": "Phase-plane curves: velocity against displacement, acceleration against "
    "velocity, and velocity times acceleration against displacement; wide light curves: exact",
    "force": r"Friction force $P = f\sin\omega t - \ddot{x}$ applied by the integrator against "
    r"the velocity; wide light lines: the law~\eqref{eq:law}; crosses: samples off the "
    "law; circles: zero-velocity points; the inset spans every off-law sample",
}
#: Ratios conventional / improved given for each step size with both methods.
RATIOS = (
    ("x_ratio", "max_abs_x_error"),
    ("force_ratio", "force_error_origin"),
    ("force_ratio_later", "force_error_later"),
    ("force_ratio_max", "force_error_max"),
)

#: Columns of the state table: metric, exact counterpart, header, format.
STATE_COLUMNS = (
    ("n_steps", None, "steps", "int"),
    ("n_crossings", "n_crossings_exact", "sign changes", "int"),
    ("x_end", "x_end_exact", r"$x(t_\mathrm{end})$", "num3"),
    ("v_end", "v_end_exact", r"$\dot{x}(t_\mathrm{end})$", "num3"),
    ("drift_per_period", "drift_per_period_exact", "drift", "num3"),
)
#: Columns of the error table, in groups: (group header, ((metric, header), ...)).
ERROR_GROUPS = (
    (
        "Errors against the exact solution",
        (
            ("x_end_error", r"$x(t_\mathrm{end})$"),
            ("drift_per_period_error", "drift"),
            ("max_abs_x_error", r"max $|x|$"),
            ("max_abs_v_error", r"max $|\dot{x}|$"),
            ("crossing_time_error", "switch time"),
        ),
    ),
    (
        "Force-law residual",
        (
            ("force_error_origin", "switches"),
            ("force_error_later", "settled"),
            ("force_error_startup", "start-up"),
        ),
    ),
)


def case_figure_label(case_id: str, kind: str) -> str:
    """LaTeX label of one figure of a case."""
    return f"fig:{case_id}-{kind}"


def figure_number(index: int, kind: str) -> int:
    """Paper number of a figure: three per case, in case order (spec section 7)."""
    return 3 * index + FIGURE_KINDS.index(kind) + 1


def tables_tex(metrics: pd.DataFrame, cases: Mapping[str, Case]) -> str:
    """Two long tables, one row per case: the state at the end, and the errors.

    Parameters
    ----------
    metrics : pandas.DataFrame
        One row per case, column ``case`` then the metric names.
    cases : dict of str to Case
        The cases by id, in table order.

    Returns
    -------
    str
        Two ``longtable`` environments (they break across pages, so any
        number of cases fits), labelled ``tab:state`` and ``tab:errors``.
    """
    table = metrics.set_index("case").loc[list(cases)]
    exact_columns = [exact for _, exact, _, _ in STATE_COLUMNS if exact]
    shared_exact = all(table[c].nunique(dropna=False) == 1 for c in exact_columns)

    def case_cells(case_id: str) -> list[str]:
        case = cases[case_id]
        return [case_tex(case_id), case.method, step_label(case)]

    state_head = ["case", "method", "$T$", *[head for _, _, head, _ in STATE_COLUMNS]]
    rows = []
    if shared_exact:
        exact_cells = ["exact solution", "", ""]
        for _, exact, _, kind in STATE_COLUMNS:
            exact_cells.append(format_number(table[exact].iloc[0], kind) if exact else "")
        rows += [" & ".join(exact_cells) + r" \\", r"\midrule"]
    for case_id in cases:
        cells = case_cells(case_id)
        for name, exact, _, kind in STATE_COLUMNS:
            cell = format_number(table.at[case_id, name], kind)
            if exact and not shared_exact:
                cell += f" ({format_number(table.at[case_id, exact], kind)})"
            cells.append(cell)
        rows.append(" & ".join(cells) + r" \\")
    state_caption = (
        r"State of each case at $t_\mathrm{end}$: steps taken, sign changes of the velocity, "
        "displacement, velocity and drift over the last period"
        + (
            ", with the exact solution in the first row."
            if shared_exact
            else "; exact values in parentheses."
        )
    )
    state = longtable(
        "lll" + "r" * len(STATE_COLUMNS),
        state_caption,
        "tab:state",
        [" & ".join(state_head) + r" \\"],
        rows,
    )

    metrics_order = [name for _, group in ERROR_GROUPS for name, _ in group]
    group_head, rules, column = [""], [], 2
    for title, group in ERROR_GROUPS:
        group_head.append(rf"\multicolumn{{{len(group)}}}{{c}}{{{title}}}")
        rules.append(rf"\cmidrule(lr){{{column}-{column + len(group) - 1}}}")
        column += len(group)
    error_head = [
        " & ".join(group_head) + r" \\",
        "".join(rules),
        " & ".join(["case", *[h for _, g in ERROR_GROUPS for _, h in g]]) + r" \\",
    ]
    rows = [
        " & ".join(
            [case_tex(case_id)]
            + [format_number(table.at[case_id, name], "sci") for name in metrics_order]
        )
        + r" \\"
        for case_id in cases
    ]
    error_caption = (
        "Errors of each case (its method and step are in Table~\\ref{tab:state}): numerical "
        "minus exact for the end value and the drift, largest absolute differences over the "
        r"samples, and the force-law residual $|P - 2h\dot{x}|$ at the switches (after the "
        "first step), at the switches of the settled motion (after the first period) and at "
        "the end of the first step."
    )
    errors = longtable(
        "l" + "r" * len(metrics_order), error_caption, "tab:errors", error_head, rows
    )
    return state + "\n" + errors


def case_macros(
    metrics: pd.DataFrame, cases: Mapping[str, Case], model: ModelParams, switch_times: list
) -> dict[tuple[str, str], str]:
    """Collect the numbers of the cases that the text quotes.

    Keys: each case id with every metric; ``exact`` with ``switch1`` and
    ``switch2`` (the first switch times of the config's model); ``n<steps>``
    with ``x_ratio`` and ``force_ratio`` (conventional over improved error)
    for each step size that has both methods; ``<method>`` with ``x_ratio``,
    the error ratio between its first two step sizes; ``study`` with
    ``cases``, ``extra`` (cases beyond the paper's) and ``periods``;
    ``model`` with the config's parameters and ``drift`` (the direction of
    drift its asymmetry gives); ``cost`` with
    ``n40_improved_vs_n80_conventional``, whether the improved calculation
    at 40 steps per period has a larger or smaller displacement error than
    the conventional one at 80.
    """
    values: dict[tuple[str, str], str] = {}
    table = metrics.set_index("case")
    for case_id in cases:
        for name in table.columns:
            value = table.at[case_id, name]
            kind = "int" if name.startswith("n_") else "sci" if _is_error(name) else "num"
            values[case_id, name] = format_number(value, kind)
    values["exact", "switch1"], values["exact", "switch2"] = (
        format_number(t) for t in (list(switch_times) + [math.nan] * 2)[:2]
    )
    for steps, pair in _method_pairs(cases).items():
        conventional, improved = (table.loc[pair[m]] for m in METHODS)
        for name, metric in RATIOS:
            values[f"n{steps}", name] = _ratio(conventional[metric], improved[metric])
    for method in METHODS:
        by_steps = {
            c.steps_per_period: i
            for i, c in cases.items()
            if c.method == method and c.steps_per_period is not None
        }
        if len(by_steps) >= 2:
            coarse, fine = (by_steps[n] for n in sorted(by_steps)[:2])
            values[method, "x_ratio"] = _ratio(
                table.at[coarse, "max_abs_x_error"], table.at[fine, "max_abs_x_error"]
            )
    if {"n40-improved", "n80-conventional"} <= set(cases):
        finer = table.at["n80-conventional", "max_abs_x_error"]
        values["cost", "n40_improved_vs_n80_conventional"] = (
            "larger" if table.at["n40-improved", "max_abs_x_error"] > finer else "smaller"
        )
    shown = table.loc[[i for i in PAPER_CASES if i in table.index]]
    values["study", "undefined"] = (
        "A dash (---) marks a value that is undefined for its case: a drift over the last "
        "period of a run shorter than a period, a switch-time error where a solution never "
        "switches, or a residual after the first step or period of a run that has none."
        if shown.isna().to_numpy().any()
        else ""
    )
    first = next(iter(cases.values()))
    values["study", "cases"] = str(len(cases))
    values["study", "extra"] = str(len([c for c in cases if c not in PAPER_CASES]))
    values["study", "periods"] = f"{first.periods:g}"
    for name, value in model.model_dump().items():
        values["model", name] = format_number(value)
    values["model", "drift"] = (
        "forward"
        if model.h2 < model.h1
        else "backward"
        if model.h2 > model.h1
        else "nowhere on average"
    )
    return values


def figures_tex(cases: Mapping[str, Case], drawn: list[str]) -> str:
    r"""Define ``\casefigures{<case id>}``: the three figures of a case, numbered by rule.

    Parameters
    ----------
    cases : dict of str to Case
        Every case, in figure order (the order fixes the numbers).
    drawn : list of str
        Ids of the cases that have figures.
    """
    lines = [
        "% The figures of each case; written by piperobot, do not edit.",
        r"\makeatletter",
        r"\newcommand{\casefigures}[1]{\ifcsname casefig@#1\endcsname"
        r"\csname casefig@#1\endcsname\else"
        r"\PackageError{piperobot}{No figures of case #1}{}\fi}",
    ]
    for index, (case_id, case) in enumerate(cases.items()):
        if case_id not in drawn:
            continue
        where = (
            rf"$T = {step_label(case).strip('$')}$, {case.method} calculation of viscous "
            rf"friction; case {case_tex(case_id)}"
        )
        blocks = []
        for kind in FIGURE_KINDS:
            width = r"0.6\textwidth" if kind == "force" else r"\textwidth"
            path = in_results(case_figure(kind, "pdf", case_id))
            blocks.append(
                rf"\setcounter{{figure}}{{{figure_number(index, kind) - 1}}}"
                r"\begin{figure}[tbp]\centering"
                rf"\includegraphics[width={width}]{{{path}}}"
                rf"\caption{{{CASE_CAPTIONS[kind]} ({where}).}}"
                rf"\label{{{case_figure_label(case_id, kind)}}}"
                r"\end{figure}"
            )
        lines.append(rf"\@namedef{{casefig@{case_id}}}{{%")
        lines += [block + "%" for block in blocks]
        lines.append("}")
    lines += [r"\makeatother", ""]
    return "\n".join(lines)


def appendix_tex(cases: Mapping[str, Case], drawn: list[str]) -> str:
    """Write the appendix: the figures of every drawn case beyond the paper's four, a page each."""
    others = [i for i in cases if i in drawn and i not in PAPER_CASES]
    if not others:
        return "% No cases beyond the paper's own have figures.\n"
    lines = [
        r"\clearpage",
        r"\appendix",
        r"\section{Figures of the further cases}\label{sec:appendix}",
        "The figures of the cases beyond the paper's four, in the order of the config, "
        "numbered as the paper's rule continues.",
        "",
    ]
    for case_id in others:
        lines += [rf"\casefigures{{{case_id}}}", r"\clearpage"]
    return "\n".join(lines) + "\n"


def case_texts(
    metrics: pd.DataFrame,
    cases: Mapping[str, Case],
    model: ModelParams,
    drawn: list[str],
    switch_times: list[float],
    environment: str,
) -> dict[str, str]:
    """Everything the pipeline's table job writes as LaTeX, from the metrics of every case.

    Parameters
    ----------
    metrics : pandas.DataFrame
        One row per case (:func:`piperobot.metrics.metrics_frame`).
    cases : dict of str to Case
        Every case by id, in figure order.
    model : ModelParams
        The config's model.
    drawn : list of str
        Ids of the cases that have figures.
    switch_times : list of float
        The first switch times of the exact solution of ``model``.
    environment : str
        The environment the results were made in
        (:func:`piperobot.environment.environment_id`), for the PDF.

    Returns
    -------
    dict of str to str
        ``tables``, ``macros``, ``figures`` and ``appendix``.
    """
    values = case_macros(metrics, cases, model, switch_times)
    values["build", "environment"] = latex_escape(environment)
    return {
        "tables": tables_tex(metrics, cases),
        "macros": macros_tex(values, "Numbers of the cases"),
        "figures": figures_tex(cases, drawn),
        "appendix": appendix_tex(cases, drawn),
    }


def _ratio(numerator: float, denominator: float) -> str:
    """Format a ratio to about three digits: 155, 26 (for 25.8), 1.73."""
    if not denominator or math.isnan(numerator) or math.isnan(denominator):
        return "---"
    ratio = numerator / denominator
    return f"{ratio:.0f}" if ratio >= 10 else f"{ratio:.2f}"


def _is_error(name: str) -> bool:
    return name.endswith("_error") or name.startswith(("max_abs", "force_error"))


def _method_pairs(cases: Mapping[str, Case]) -> dict[int, dict[str, str]]:
    pairs: dict[int, dict[str, str]] = {}
    for case_id, case in cases.items():
        if case.steps_per_period is not None:
            pairs.setdefault(case.steps_per_period, {}).setdefault(case.method, case_id)
    return {n: p for n, p in pairs.items() if len(p) == 2}
