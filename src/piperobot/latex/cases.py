r"""LaTeX of the cases: their tables, the numbers the text quotes, their figure floats.

Figures are numbered in one sequence (spec section 7,
:func:`piperobot.outputs.figure_numbers`), whatever page they are placed on.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import pandas as pd

from piperobot.config import METHODS, PAPER_CASES, Case, ModelParams, Sweep
from piperobot.config import case_id as id_of
from piperobot.latex.text import (
    case_tex,
    format_number,
    latex_escape,
    longtable,
    macros_tex,
    step_label,
)
from piperobot.outputs import FIGURE_KINDS, case_figure, sweep_figure, sweep_key

#: Caption of each figure of a case, by kind.
CASE_CAPTIONS = {
    "dynamics": "Time histories of displacement, velocity, acceleration and the product of "
    "the last two; wide light curves: the exact solution",
    "phase": "Phase-plane curves: velocity against displacement, acceleration against "
    "velocity, and velocity times acceleration against displacement; wide light curves: exact",
    "force": r"Friction force $P = f\sin\omega t - \ddot{x}$ applied by the integrator against "
    r"the velocity; wide light lines: the law~\eqref{eq:law}; crosses (where there are "
    "any): samples off the law{zero}; the inset spans the origin and every off-law sample",
}
#: What the force figure of an improved run shows besides (a conventional run has no such points).
ZERO_VELOCITY_POINTS = (
    "; circles: the zero-velocity points of the reduced steps, where the force is what "
    "the interpolated acceleration leaves, so that a cross inside a circle is a "
    "zero-velocity point off the law"
)
#: Ratios conventional / improved given for each step size with both methods.
RATIOS = (
    ("x_ratio", "max_abs_x_error"),
    ("force_ratio", "force_error_origin"),
    ("force_ratio_later", "force_error_later"),
    ("force_ratio_max", "force_error_max"),
)

#: Columns of the state table: metric, exact counterpart, header, format
#: (``digits``: as many decimals as tell the column's values apart, aligned on
#: the decimal point).
STATE_COLUMNS = (
    ("n_steps", None, "steps", "int"),
    (
        "n_crossings",
        "n_crossings_exact",
        r"\begin{tabular}[b]{@{}r@{}}sign\\changes\end{tabular}",
        "int",
    ),
    ("x_end", "x_end_exact", r"$x(t_\mathrm{end})$", "digits"),
    ("v_end", "v_end_exact", r"$\dot{x}(t_\mathrm{end})$", "digits"),
    ("drift_per_period", "drift_per_period_exact", "drift", "digits"),
)
#: Fewest and most decimals of a ``digits`` column.
DECIMALS = (2, 9)
#: The error tables: (title, ((metric, header), ...)), with their labels and captions.
ERROR_GROUPS = (
    (
        "Errors against the exact solution",
        (
            ("x_end_error", r"error in $x(t_\mathrm{end})$"),
            ("drift_per_period_error", "error in drift"),
            ("max_abs_x_error", r"max $|x - x_\mathrm{exact}|$"),
            ("max_abs_v_error", r"max $|\dot{x} - \dot{x}_\mathrm{exact}|$"),
            ("crossing_time_error", "switch-time error"),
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


ERROR_TABLES = ("tab:errors", "tab:residuals")
ERROR_CAPTIONS = (
    r"numerical minus exact at $t_\mathrm{end}$ and for the drift over the last period, "
    "the largest absolute differences over the samples, and the largest distance from a "
    "numerical switch to the nearest exact one (the method and step of each case are in "
    r"Table~\ref{tab:state}).",
    r"$|P - 2h\dot{x}|$, with $P = f\sin\omega t - \ddot{x}$ the force the integrator "
    r"applied and $2h$ from~\eqref{eq:improved-law}: the largest after the first step (at "
    "the switches), the largest after the first period (at the switches of the settled "
    "motion), and at the end of the first step (start-up).",
)


def case_figure_label(case_id: str, kind: str) -> str:
    """LaTeX label of one figure of a case."""
    return f"fig:{case_id}-{kind}"


def tables_tex(metrics: pd.DataFrame, cases: Mapping[str, Case]) -> str:
    """Three long tables, one row per case: the state at the end, the errors, the residuals.

    Parameters
    ----------
    metrics : pandas.DataFrame
        One row per case, column ``case`` then the metric names.
    cases : dict of str to Case
        The cases by id, in table order.

    Returns
    -------
    str
        Three ``longtable`` environments (they break across pages, so any
        number of cases fits), labelled ``tab:state``, ``tab:errors`` and
        ``tab:residuals``.
    """
    table = metrics.set_index("case").loc[list(cases)]
    exact_columns = [exact for _, exact, _, _ in STATE_COLUMNS if exact]
    shared_exact = all(table[c].nunique(dropna=False) == 1 for c in exact_columns)

    def case_cells(case_id: str) -> list[str]:
        case = cases[case_id]
        return [case_tex(case_id), case.method, step_label(case)]

    state_head = ["case", "method", "$T$"]
    state_columns = "lll"
    number: dict[str, Callable[[object], str]] = {}
    for name, exact, header, kind in STATE_COLUMNS:
        shown = [table[name], table[exact]] if exact else [table[name]]
        number[name], column = _column_format(pd.concat(shown).to_numpy(), kind)
        state_head.append(f"{{{header}}}" if column.startswith("S") else header)
        state_columns += column
    rows = []
    if shared_exact:
        exact_cells = ["exact solution", "", ""]
        for name, exact, _, _ in STATE_COLUMNS:
            exact_cells.append(number[name](table[exact].iloc[0]) if exact else "")
        rows += [" & ".join(exact_cells) + r" \\", r"\midrule"]
    for case_id in cases:
        cells = case_cells(case_id)
        exact_cells = ["", "exact", ""]
        for name, exact, _, _ in STATE_COLUMNS:
            cells.append(number[name](table.at[case_id, name]))
            exact_cells.append(number[name](table.at[case_id, exact]) if exact else "")
        rows.append(" & ".join(cells) + r" \\")
        if not shared_exact:  # a row of its own: in parentheses the table would not fit
            rows.append(" & ".join(exact_cells) + r" \\[2pt]")
    state_caption = (
        r"State of each case at $t_\mathrm{end}$: steps taken, sign changes of the velocity, "
        "displacement, velocity and drift over the last period"
        + (
            ", with the exact solution in the first row."
            if shared_exact
            else "; under each case, the exact solution of its model."
        )
    )
    state = longtable(
        state_columns,
        state_caption,
        "tab:state",
        [" & ".join(state_head) + r" \\"],
        rows,
    )

    errors = []
    for (title, group), label, caption in zip(
        ERROR_GROUPS, ERROR_TABLES, ERROR_CAPTIONS, strict=True
    ):
        # braced: a header is text, not a number, to siunitx
        head = [" & ".join(["case", *[f"{{{h}}}" for _, h in group]]) + r" \\"]
        rows = [
            " & ".join([case_tex(case_id)] + [_siunitx(table.at[case_id, n]) for n, _ in group])
            + r" \\"
            for case_id in cases
        ]
        # one format a column: mantissa and power of ten (10^0 too), aligned on the
        # decimal point
        columns = "l" + "S[table-format=-1.2e-2,print-zero-exponent]" * len(group)
        errors.append(longtable(columns, f"{title}: {caption}", label, head, rows))
    # narrower gaps: eight columns of up to nine decimals fit the text width
    state = "{\\setlength{\\tabcolsep}{3.5pt}%\n" + state + "}"
    return "\n".join([state, *errors])


def case_macros(
    metrics: pd.DataFrame, cases: Mapping[str, Case], model: ModelParams, switch_times: list
) -> dict[tuple[str, str], str]:
    r"""Collect the numbers of the cases that the text quotes.

    Keys: each case id with every metric; ``exact`` with ``switch1`` and
    ``switch2`` (the first switch times of the config's model); per case
    also ``drift_rel_percent`` (its drift error over the exact drift, in
    per cent); ``n<steps>``
    with ``x_ratio`` and ``force_ratio`` (conventional over improved error)
    for each step size that has both methods; ``<method>`` with ``x_ratio``,
    the error ratio between its first two step sizes; ``study`` with
    ``cases``, ``extra`` (cases beyond the paper's), ``periods`` and
    ``undefined`` (1 where a paper case has an undefined value, else 0);
    ``model`` with the config's parameters, ``origin`` (1 where they are
    the original study's, else 0) and ``drift`` (the direction of drift
    its asymmetry gives: 0 forward, 1 backward, 2 none); ``cost`` with
    ``n40_improved_vs_n80_conventional``, 1 where the improved calculation
    at 40 steps per period has a larger displacement error than the
    conventional one at 80, else 0. The text's ``\ifcase`` turns each
    choice into its sentence.
    """
    values: dict[tuple[str, str], str] = {}
    table = metrics.set_index("case")
    for case_id in cases:
        for name in table.columns:
            value = table.at[case_id, name]
            kind = "int" if name.startswith("n_") else "sci" if _is_error(name) else "num"
            values[case_id, name] = format_number(value, kind)
    for case_id in cases:
        drift, error = (
            float(table.at[case_id, n]) if table.at[case_id, n] is not None else math.nan
            for n in ("drift_per_period_exact", "drift_per_period_error")
        )
        ratio = 100.0 * error / drift if math.isfinite(error) and drift else math.nan
        values[case_id, "drift_rel_percent"] = (
            format_number(ratio, "num3") if math.isfinite(ratio) else "---"
        )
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
            "1" if table.at["n40-improved", "max_abs_x_error"] > finer else "0"
        )
    shown = table.loc[[i for i in PAPER_CASES if i in table.index]]
    values["study", "undefined"] = "1" if shown.isna().to_numpy().any() else "0"
    first = next(iter(cases.values()))
    values["study", "cases"] = str(len(cases))
    values["study", "extra"] = str(len([c for c in cases if c not in PAPER_CASES]))
    values["study", "periods"] = f"{first.periods:g}"
    for name, value in model.model_dump().items():
        values["model", name] = format_number(value)
    values["model", "origin"] = "1" if model == ModelParams() else "0"
    values["model", "drift"] = "0" if model.h2 < model.h1 else "1" if model.h2 > model.h1 else "2"
    return values


def figures_tex(cases: Mapping[str, Case], drawn: list[str], numbers: Mapping[str, int]) -> str:
    r"""Define ``\casefigures{<case id>}``: the three figures of a case, numbered by rule.

    Parameters
    ----------
    cases : dict of str to Case
        Every case, in config order.
    drawn : list of str
        Ids of the cases that have figures.
    numbers : dict of str to int
        :func:`piperobot.outputs.figure_numbers` of the paper.
    """
    lines = [
        "% The figures of each case; written by piperobot, do not edit.",
        r"\makeatletter",
        r"\newcommand{\casefigures}[1]{\ifcsname casefig@#1\endcsname"
        r"\csname casefig@#1\endcsname\else"
        r"\PackageError{piperobot}{No figures of case #1}{}\fi}",
        # floats in the text; in the appendix, where no text runs beside them, in order (H)
        r"\providecommand{\casefigurebegin}{\begin{figure}[tbp]}",
    ]
    for case_id, case in cases.items():
        if case_id not in drawn:
            continue
        where = (
            rf"$T = {step_label(case).strip('$')}$, {case.method} calculation of viscous "
            rf"friction; case {case_tex(case_id)}"
        )
        blocks = []
        for kind in FIGURE_KINDS:
            width = r"0.6\textwidth" if kind == "force" else r"\textwidth"
            path = case_figure(kind, "pdf", case_id)
            blocks.append(
                rf"\setcounter{{figure}}{{{numbers[f'{case_id}/{kind}'] - 1}}}"
                r"\casefigurebegin\centering"
                rf"\includegraphics[width={width}]{{{path}}}"
                rf"\caption{{{_caption(kind, case)} ({where}).}}"
                rf"\label{{{case_figure_label(case_id, kind)}}}"
                r"\end{figure}"
            )
        lines.append(rf"\@namedef{{casefig@{case_id}}}{{%")
        lines += [block + "%" for block in blocks]
        lines.append("}")
    lines += [r"\makeatother", ""]
    return "\n".join(lines)


def appendix_tex(
    cases: Mapping[str, Case],
    drawn: list[str],
    sweeps: Sequence[Sweep] = (),
    numbers: Mapping[str, int] | None = None,
) -> str:
    """Write the appendix: the figures of the drawn cases beyond the paper's four, the sweeps'.

    They are set in order where they stand (``H``), as many to a page as fit:
    as floats they would leave the heading alone on a page and most pages
    part-empty, with no text to fill them. A sweep's figures
    (:meth:`piperobot.config.Sweep.figure_axes`) need ``numbers``.
    """
    others = [i for i in cases if i in drawn and i not in PAPER_CASES]
    figures = [(sweep, x, rest) for sweep in sweeps for x, rest in sweep.figure_axes()]
    if not others and not figures:
        return "% No cases beyond the paper's own have figures.\n"
    lines = [
        r"\clearpage",
        r"\appendix",
        r"\renewcommand{\casefigurebegin}{\begin{figure}[H]}",
    ]
    if others:
        lines += [
            r"\section{Figures of the further cases}\label{sec:appendix}",
            "The figures of the cases beyond the paper's four, in the order of the config, "
            "numbered as the paper's rule continues.",
            "",
        ]
        lines += [rf"\casefigures{{{case_id}}}" for case_id in others]
    if figures:
        assert numbers is not None, "a sweep's figures need their numbers"
        lines += [
            "",
            r"\section{Figures of the sweeps}\label{sec:sweeps}",
            "Each sweep of the config is drawn against each of its swept values, its figures "
            "numbered after those of the further cases; the metrics of every case of a sweep, "
            "with its parameters, are rows of \\texttt{metrics.csv}.",
            "",
        ]
        for sweep, x, rest in figures:
            key = sweep_key(sweep.name, x)
            lines.append(
                rf"\setcounter{{figure}}{{{numbers[key] - 1}}}"
                r"\begin{figure}[H]\centering"
                rf"\includegraphics[width=\textwidth,height=0.85\textheight,keepaspectratio]"
                rf"{{{sweep_figure(sweep.name, x, 'pdf')}}}"
                rf"\caption{{{_sweep_caption(sweep, x, rest, cases)}}}"
                rf"\label{{fig:sweep-{sweep.name}-{x.removeprefix('model.')}}}"
                r"\end{figure}"
            )
    return "\n".join(lines) + "\n"


#: How a sweep's caption writes each parameter.
_PARAMETER_TEX = {
    "model.omega": r"\omega",
    "model.f": "f",
    "model.h1": "h_1",
    "model.h2": "h_2",
    "model.x0": "x_0",
    "model.v0": "v_0",
    "steps_per_period": "N",
    "T": "T",
}


def _sweep_caption(sweep: Sweep, x: str, rest: list[str], cases: Mapping[str, Case]) -> str:
    """Caption a sweep's figure: what it draws, against what, and the values it holds fixed."""
    first = cases[sweep.ids()[0]]
    swept = {name for name, values in sweep.axes() if len(values) > 1}
    fixed = [
        rf"${_PARAMETER_TEX[f'model.{name}']} = {format_number(value).strip('$')}$"
        for name, value in first.model.model_dump().items()
        if f"model.{name}" not in swept
    ]
    if "periods" not in swept:
        fixed.append(f"{format_number(first.periods)} periods")
    step = "steps per period" if sweep.step_axis == "steps_per_period" else "time step"
    rows = (
        " A row per value of " + ", ".join(f"${_PARAMETER_TEX.get(n, n)}$" for n in rest) + "."
        if rest
        else ""
    )
    return (
        rf"Sweep {case_tex(sweep.name)} ({sweep.size} cases): the absolute error of the drift per "
        r"period, the largest displacement error and the force-law residual at the switches "
        rf"against ${_PARAMETER_TEX.get(x, x)}$, a series per method and {step}, and, where "
        r"both methods ran, the conventional/improved ratio of each."
        f"{rows} Held fixed: {', '.join(fixed)}."
    )


def case_texts(
    metrics: pd.DataFrame,
    cases: Mapping[str, Case],
    model: ModelParams,
    drawn: list[str],
    switch_times: list[float],
    environment: str,
    numbers: Mapping[str, int],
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
    numbers : dict of str to int
        The figure numbers of the paper (:func:`piperobot.outputs.figure_numbers`).

    Returns
    -------
    dict of str to str
        ``tables``, ``macros`` and ``figures`` (:func:`appendix_tex` writes the appendix).
    """
    values = case_macros(metrics, cases, model, switch_times)
    values["build", "environment"] = latex_escape(environment)
    return {
        "tables": tables_tex(metrics, cases),
        "macros": macros_tex(values, "Numbers of the cases"),
        "figures": figures_tex(cases, drawn, numbers),
    }


def _caption(kind: str, case: Case) -> str:
    """Caption one figure of a case; the force figure names only what it draws."""
    zero = ZERO_VELOCITY_POINTS if case.method == "improved" else ""
    return CASE_CAPTIONS[kind].replace("{zero}", zero)


def _column_format(values, kind: str) -> tuple[Callable[[object], str], str]:
    """Choose a column's format and its column type: ``kind`` (right-aligned), or ``digits``.

    ``digits`` takes the fewest decimals (from 2 to 9) that tell the column's
    distinct values apart, the same for every row, in a siunitx ``S``
    column aligned on the decimal point.
    """
    if kind != "digits":
        return (lambda value: format_number(value, kind)), "r"
    finite = {float(v) for v in values if v is not None and math.isfinite(v)}
    low, high = DECIMALS
    decimals = next(
        (d for d in range(low, high + 1) if len({f"{v:.{d}f}" for v in finite}) == len(finite)),
        high,
    )

    def cell(value: object) -> str:
        if value is None or not math.isfinite(float(value)):  # type: ignore[arg-type]
            return "{---}"
        text = f"{float(value):.{decimals}f}"  # type: ignore[arg-type]
        # "-0.000" would read as a value below zero
        return text.removeprefix("-") if float(text) == 0 else text

    shown = [cell(v) for v in finite]
    whole = max((len(t.split(".")[0].lstrip("-")) for t in shown), default=1)
    sign = "-" if any(t.startswith("-") for t in shown) else ""
    return cell, f"S[table-format={sign}{whole}.{decimals}]"


def _siunitx(value: object) -> str:
    """Write a number as siunitx reads it in an S column (three digits); a dash if missing."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "{---}"
    return f"{float(value):.2e}"  # type: ignore[arg-type]


def _ratio(numerator: float, denominator: float) -> str:
    """Format a ratio to about three digits: 155, 26 (for 25.8), 1.73."""
    if not denominator or math.isnan(numerator) or math.isnan(denominator):
        return "---"
    ratio = numerator / denominator
    return f"{ratio:.0f}" if ratio >= 10 else f"{ratio:.2f}"


def _is_error(name: str) -> bool:
    return name.endswith("_error") or name.startswith(("max_abs", "force_error"))


def _method_pairs(cases: Mapping[str, Case]) -> dict[int, dict[str, str]]:
    """Pair the cases ``n<N>-conventional`` and ``n<N>-improved`` of each step with both.

    Paired by id, not by step: a case of another name at the same step may
    have another model, and the text's ``n40`` ratios are of the cases it
    names.
    """
    pairs: dict[int, dict[str, str]] = {}
    for name, case in cases.items():
        steps = case.steps_per_period
        if steps is not None and name == id_of(steps, case.method):
            pairs.setdefault(steps, {})[case.method] = name
    return {n: p for n, p in pairs.items() if len(p) == 2}
