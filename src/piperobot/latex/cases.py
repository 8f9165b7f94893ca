r"""LaTeX text generated from the results: the tables, the numbers, the figures.

Every number in the paper comes from a macros file, which defines
``\pr{<key>}{<name>}``; an unknown key stops the LaTeX run with an error
instead of printing nothing. Figures are numbered by the paper's rule
(spec section 7): cases in config order, three figures each, whatever page
they are placed on; study figures are numbered S1, S2, ...
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from piperobot.config import PAPER_CASES, Case, ModelParams

FIGURE_KINDS = (
    (
        "dynamics",
        "Time histories of displacement, velocity, acceleration and the product of the last "
        "two; wide light curves: the exact solution",
    ),
    (
        "phase",
        "Phase-plane curves: velocity against displacement, acceleration against velocity, "
        "and velocity times acceleration against displacement; wide light curves: exact",
    ),
    (
        "force",
        r"Friction force $P = f\sin\omega t - \ddot{x}$ applied by the integrator against "
        r"the velocity; wide light lines: the law~\eqref{eq:law}; crosses: samples off the "
        "law; circles: zero-velocity points; the inset spans every off-law sample",
    ),
)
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


def latex_escape(text: str) -> str:
    r"""Escape the characters a case id or a path may hold (``_`` to ``\_``, ...)."""
    for char, escaped in (
        ("\\", r"\textbackslash{}"),
        ("_", r"\_"),
        ("&", r"\&"),
        ("%", r"\%"),
        ("#", r"\#"),
        ("$", r"\$"),
        ("{", r"\{"),
        ("}", r"\}"),
        ("~", r"\textasciitilde{}"),
        ("^", r"\textasciicircum{}"),
    ):
        if char == "\\":
            text = text.replace(char, "\0")
        else:
            text = text.replace(char, escaped)
    return text.replace("\0", r"\textbackslash{}")


def case_tex(case_id: str) -> str:
    r"""Write a case id as LaTeX: ``\texttt{n40\_x}``."""
    return rf"\texttt{{{latex_escape(case_id)}}}"


def format_number(value: float | int, kind: str = "num") -> str:
    r"""Format a number for LaTeX text.

    ``int`` as is; ``num`` with 6 significant digits and ``num3`` with 3;
    ``sci`` with 3 significant digits, as ``1.23\times10^{-4}`` in math mode
    outside [0.01, 1000). NaN prints as an em dash.
    """
    if isinstance(value, float) and math.isnan(value):
        return "---"
    if kind == "int":
        return str(int(value))
    if kind in ("num", "num3"):
        # '#' keeps trailing zeros (0.0110, 3.00): three digits are three digits
        text = f"{value:#.{6 if kind == 'num' else 3}g}".rstrip(".")
        if kind == "num":
            text = f"{value:.6g}"
        if "e" in text:
            return format_number(value, "sci")
        return rf"\ensuremath{{{text}}}" if value < 0 else text
    if value == 0:
        return "0"
    if 1e-2 <= abs(value) < 1e3:
        return format_number(value, "num3")
    mantissa, exponent = f"{value:.2e}".split("e")
    return rf"\ensuremath{{{mantissa}\times10^{{{int(exponent)}}}}}"


def step_label(case: Case) -> str:
    r"""``$2\pi/40$`` or ``$0.05$``: the time step T of a case."""
    if case.steps_per_period is not None:
        return rf"$2\pi/{case.steps_per_period}$"
    return rf"${case.T:g}$"


def figure_label(case_id: str, kind: str) -> str:
    """LaTeX label of one figure of a case."""
    return f"fig:{case_id}-{kind}"


def figure_number(index: int, kind: str) -> int:
    """Paper number of a figure: three per case, in case order (spec section 7)."""
    return 3 * index + [k for k, _ in FIGURE_KINDS].index(kind) + 1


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
    state = _longtable(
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
    errors = _longtable(
        "l" + "r" * len(metrics_order), error_caption, "tab:errors", error_head, rows
    )
    return state + "\n" + errors


def _longtable(columns: str, caption: str, label: str, head: list[str], rows: list[str]) -> str:
    """Build a booktabs ``longtable`` that repeats its header on every page."""
    lines = [
        rf"\begin{{longtable}}{{@{{}}{columns}@{{}}}}",
        rf"\caption{{{caption}}}\label{{{label}}}\\",
        r"\toprule",
        *head,
        r"\midrule",
        r"\endfirsthead",
        r"\toprule",
        *head,
        r"\midrule",
        r"\endhead",
        r"\bottomrule",
        r"\endfoot",
        *rows,
        r"\end{longtable}",
        "",
    ]
    return "\n".join(lines)


def macros_tex(values: Mapping[tuple[str, str], str], comment: str) -> str:
    r"""Define ``\pr{key}{name}`` for each ``(key, name) -> text`` of ``values``."""
    lines = [f"% {comment}; written by piperobot, do not edit.", r"\makeatletter"]
    lines += [rf"\@namedef{{pr@{key}@{name}}}{{{text}}}" for (key, name), text in values.items()]
    lines += [
        r"\makeatother",
        r"\providecommand{\pr}[2]{\ifcsname pr@#1@#2\endcsname\csname pr@#1@#2\endcsname"
        r"\else\PackageError{piperobot}{No number #1/#2 in the macros}{}\fi}",
        "",
    ]
    return "\n".join(lines)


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
        conventional, improved = (table.loc[pair[m]] for m in ("conventional", "improved"))
        for name, metric in RATIOS:
            values[f"n{steps}", name] = _ratio(conventional[metric], improved[metric])
    for method in ("conventional", "improved"):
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
        for kind, caption in FIGURE_KINDS:
            width = r"0.6\textwidth" if kind == "force" else r"\textwidth"
            blocks.append(
                rf"\setcounter{{figure}}{{{figure_number(index, kind) - 1}}}"
                r"\begin{figure}[tbp]\centering"
                rf"\includegraphics[width={width}]{{figures/{case_id}/{kind}.pdf}}"
                rf"\caption{{{caption} ({where}).}}\label{{{figure_label(case_id, kind)}}}"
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


RESIDUALS_FLOAT = (
    r"\begin{studyfigure}\centering"
    r"\includegraphics[width=\textwidth]{figures/studies/force-residuals.pdf}"
    r"\caption{Force-law residual $|P - 2h\dot{x}|$ of every sample of the grid cases, "
    r"with $P = f\sin\omega t - \ddot{x}$ the force the integrator applied and $2h$ "
    r"from~\eqref{eq:improved-law}. Residuals at or below the dashed line "
    r"($10^{-9}$ of the largest $|P|$) count as on the law and are drawn on "
    r"it.}\label{fig:residuals}\end{studyfigure}"
)


def study_figures_tex(grid_steps: list[int], has_grid: bool) -> str:
    """Figure floats of the errors in time (one per grid step size) and of the residuals."""
    blocks = []
    if has_grid:  # discussed first, so numbered first
        blocks.append(RESIDUALS_FLOAT)
    for n in grid_steps:
        blocks.append(
            r"\begin{studyfigure}\centering"
            rf"\includegraphics[width=\textwidth]{{figures/studies/errors-n{n}.pdf}}"
            rf"\caption{{Errors against the exact solution in time at $T = 2\pi/{n}$: "
            r"displacement (top) and velocity (bottom), for each method of the grid; "
            r"thin vertical lines mark the exact switch times.}"
            rf"\label{{fig:errors-n{n}}}\end{{studyfigure}}"
        )
    return (
        "% The study figures of the grid; written by piperobot, do not edit.\n"
        + "\n".join(blocks)
        + "\n"
    )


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


def paper_tex(
    rows: Mapping[str, dict],
    cases: Mapping[str, Case],
    model: ModelParams,
    drawn: list[str],
    grid_steps: list[int],
) -> tuple[pd.DataFrame, dict[str, str]]:
    """Everything the pipeline's table job writes, from the metrics of every case.

    Returns
    -------
    metrics : pandas.DataFrame
        One row per case (the CSV).
    texts : dict of str to str
        ``tables``, ``macros``, ``figures``, ``appendix`` and ``studyfigures``.
    """
    from piperobot.metrics import metrics_frame
    from piperobot.numerics.exact import solve_exact

    metrics = metrics_frame(dict(rows))
    switches = solve_exact(model, 2 * model.period).switch_times
    values = case_macros(metrics, cases, model, list(switches))
    texts = {
        "tables": tables_tex(metrics, cases),
        "macros": macros_tex(values, "Numbers of the cases"),
        "figures": figures_tex(cases, drawn) + error_figures_ref(grid_steps),
        "appendix": appendix_tex(cases, drawn),
        "studyfigures": study_figures_tex(grid_steps, bool(grid_steps)),
    }
    return metrics, texts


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
