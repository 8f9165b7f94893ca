r"""LaTeX text generated from the metrics: the table, the numbers, the figure list.

Every number in the paper comes from :func:`macros_tex`, which defines
``\pr{<key>}{<name>}``; an unknown key stops the LaTeX run with an error
instead of printing nothing.
"""

from __future__ import annotations

import math

import pandas as pd

from piperobot.config import Case, ModelParams

#: Rows of the metrics table: metric, its exact counterpart, label, format.
TABLE_ROWS = (
    ("n_steps", None, "Steps taken", "int"),
    ("n_crossings", "n_crossings_exact", r"Sign changes of $\dot{x}$", "int"),
    ("x_end", "x_end_exact", r"$x(t_\mathrm{end})$", "num"),
    ("v_end", "v_end_exact", r"$\dot{x}(t_\mathrm{end})$", "num"),
    ("drift_per_period", "drift_per_period_exact", "Drift in the last period", "num"),
    ("x_end_error", None, r"Error of $x(t_\mathrm{end})$", "sci"),
    ("drift_per_period_error", None, "Error of the drift", "sci"),
    ("max_abs_x_error", None, r"$\max |x - x_\mathrm{exact}|$", "sci"),
    ("max_abs_v_error", None, r"$\max |\dot{x} - \dot{x}_\mathrm{exact}|$", "sci"),
    ("crossing_time_error", None, "Error of the crossing times", "sci"),
    ("force_error_origin", None, "Force error at the origin", "sci"),
)
FIGURE_KINDS = (
    ("dynamics", "Dynamics of the pipe robot"),
    ("phase", "Phase trajectories of the pipe robot"),
    ("force", "Force of viscous friction as function of velocity"),
)
#: Ratios conventional / improved given for each step size with both methods.
RATIOS = (("x_ratio", "max_abs_x_error"), ("force_ratio", "force_error_origin"))


def format_number(value: float | int, kind: str = "num") -> str:
    r"""Format a number for LaTeX text.

    ``int`` as is, ``num`` with 6 significant digits, ``sci`` as
    ``1.23\times10^{-4}`` in math mode; NaN as an em dash.
    """
    if isinstance(value, float) and math.isnan(value):
        return "---"
    if kind == "int":
        return str(int(value))
    if kind == "num":
        return rf"\ensuremath{{{value:.6g}}}" if value < 0 else f"{value:.6g}"
    if value == 0:
        return "0"
    mantissa, exponent = f"{value:.2e}".split("e")
    return rf"\ensuremath{{{mantissa}\times10^{{{int(exponent)}}}}}"


def step_label(case: Case) -> str:
    r"""``$T = 2\pi/40$`` or ``$T = 0.05$``."""
    if case.steps_per_period is not None:
        return rf"$T = 2\pi/{case.steps_per_period}$"
    return rf"$T = {case.T:g}$"


def figure_numbers(index: int) -> dict[str, str]:
    """Two-digit figure numbers of the case at position ``index`` (0-based)."""
    return {kind: f"{3 * index + k + 1:02d}" for k, (kind, _) in enumerate(FIGURE_KINDS)}


def metrics_table_tex(metrics: pd.DataFrame, cases: dict[str, Case]) -> str:
    """Booktabs table: one column per case and, where they agree, one exact column.

    Parameters
    ----------
    metrics : pandas.DataFrame
        One row per case, column ``case`` then the metric names.
    cases : dict of str to Case
        The cases by id, in table order.

    Returns
    -------
    str
        A ``tabular`` environment.
    """
    metrics = metrics.set_index("case").loc[list(cases)]
    exact_columns = [exact for _, exact, _, _ in TABLE_ROWS if exact]
    shared_exact = all(metrics[c].nunique(dropna=False) == 1 for c in exact_columns)
    header_steps = [step_label(case) for case in cases.values()]
    header_methods = [case.method for case in cases.values()]
    if shared_exact:
        header_steps.append("exact")
        header_methods.append("solution")
    lines = [
        r"\begin{tabular}{l" + "r" * len(header_steps) + "}",
        r"\toprule",
        " & ".join(["", *header_steps]) + r" \\",
        " & ".join(["", *header_methods]) + r" \\",
        r"\midrule",
    ]
    for metric, exact, label, kind in TABLE_ROWS:
        cells = [format_number(metrics.at[i, metric], kind) for i in cases]
        if shared_exact:
            exact_value = metrics[exact].iloc[0] if exact else math.nan
            cells.append(format_number(exact_value, kind))
        lines.append(" & ".join([label, *cells]) + r" \\")
        if exact and not shared_exact:
            cells = [format_number(metrics.at[i, exact], kind) for i in cases]
            lines.append(" & ".join([label + ", exact", *cells]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    return "\n".join(lines)


def macros_tex(
    metrics: pd.DataFrame, cases: dict[str, Case], model: ModelParams, switch_times: list[float]
) -> str:
    r"""Define ``\pr{key}{name}`` for every number the paper's text uses.

    Keys: each case id with every metric; ``exact`` with ``switch1``,
    ``switch2`` (the first switch times of the default model); ``n<steps>``
    with ``x_ratio`` and ``force_ratio`` (conventional over improved error)
    for each step size that has both methods; ``<method>`` with
    ``x_ratio``, the error ratio between the first two step sizes; and
    ``study`` with ``cases`` and ``periods``; ``model`` with the shared
    model's parameters.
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
            values[f"n{steps}", name] = f"{conventional[metric] / improved[metric]:.1f}"
    for method in ("conventional", "improved"):
        by_steps = {
            c.steps_per_period: i
            for i, c in cases.items()
            if c.method == method and c.steps_per_period is not None
        }
        if len(by_steps) >= 2:
            coarse, fine = (by_steps[n] for n in sorted(by_steps)[:2])
            ratio = table.at[coarse, "max_abs_x_error"] / table.at[fine, "max_abs_x_error"]
            values[method, "x_ratio"] = f"{ratio:.2f}"
    first = next(iter(cases.values()))
    values["study", "cases"] = str(len(cases))
    values["study", "periods"] = f"{first.periods:g}"
    for name, value in model.model_dump().items():
        values["model", name] = format_number(value)
    lines = ["% Generated by piperobot from the metrics; do not edit.", r"\makeatletter"]
    lines += [rf"\@namedef{{pr@{key}@{name}}}{{{text}}}" for (key, name), text in values.items()]
    lines += [
        r"\makeatother",
        r"\providecommand{\pr}[2]{\ifcsname pr@#1@#2\endcsname\csname pr@#1@#2\endcsname"
        r"\else\PackageError{piperobot}{No number #1/#2 in macros.tex}{}\fi}",
        "",
    ]
    return "\n".join(lines)


def figures_tex(cases: dict[str, Case]) -> str:
    """Figure environments for every case, three per case, in figure order."""
    blocks = []
    for index, (case_id, case) in enumerate(cases.items()):
        numbers = figure_numbers(index)
        where = f"{step_label(case)}, {case.method} calculation of viscous friction"
        for kind, caption in FIGURE_KINDS:
            width = r"0.62\textwidth" if kind == "force" else r"\textwidth"
            blocks.append(
                "\n".join(
                    [
                        r"\begin{figure}[tbp]",
                        r"\centering",
                        rf"\includegraphics[width={width}]{{fig{numbers[kind]}.pdf}}",
                        rf"\caption{{{caption} ({where}; case \texttt{{{case_id}}}).}}",
                        rf"\label{{fig:{numbers[kind]}}}",
                        r"\end{figure}",
                    ]
                )
            )
    return "\n\n".join(blocks) + "\n"


def _is_error(name: str) -> bool:
    return name.endswith("_error") or name.startswith("max_abs") or name == "force_error_origin"


def _method_pairs(cases: dict[str, Case]) -> dict[int, dict[str, str]]:
    pairs: dict[int, dict[str, str]] = {}
    for case_id, case in cases.items():
        if case.steps_per_period is not None:
            pairs.setdefault(case.steps_per_period, {}).setdefault(case.method, case_id)
    return {n: p for n, p in pairs.items() if len(p) == 2}
