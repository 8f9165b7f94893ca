r"""LaTeX of the studies: their tables, the numbers the text quotes, their figure floats.

Each function takes the frames a study computed (:mod:`piperobot.studies`)
and only writes text. The study figures are floats of the ``studyfigure``
environment of ``paper/main.tex``, placed there by name with
``\studyfloat{<name>}``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from piperobot.config import ConvergenceStudy, DesignStudy
from piperobot.latex.text import format_number
from piperobot.outputs import STUDY_FIGURES, in_results, study_figure, study_figure_names
from piperobot.studies.convergence import ORDER_METRICS

#: Width and caption of each study figure, by the name in :data:`piperobot.outputs.STUDY_FIGURES`
#: (``{steps}`` stands for the step size of a grid figure).
STUDY_CAPTIONS = {
    "force-residuals": (
        r"\textwidth",
        r"Force-law residual $|P - 2h\dot{x}|$ of every sample of the grid cases, "
        r"with $P = f\sin\omega t - \ddot{x}$ the force the integrator applied and $2h$ "
        r"from~\eqref{eq:improved-law}. Residuals at or below the dashed line "
        r"($10^{-9}$ of the largest $|P|$) count as on the law and are drawn on it.",
    ),
    "errors-n{steps}": (
        r"\textwidth",
        r"Errors against the exact solution in time at $T = 2\pi/{steps}$: "
        r"displacement (top) and velocity (bottom), for each method of the grid; "
        r"thin vertical lines mark the exact switch times.",
    ),
    "convergence": (
        r"\textwidth",
        r"Errors against the time step $T$ for both methods, with reference "
        r"slopes 1 (dotted) and 2 (dashed).",
    ),
    "design-velocity": (
        r"0.62\textwidth",
        r"Exact mean velocity against the excitation frequency, one curve per "
        r"friction ratio $h_2/h_1$; dashed, the quasi-static limit of each.",
    ),
    "design-errors": (
        r"\textwidth",
        r"Size of the relative error of the drift over the last period, "
        r"numerical against exact, in per cent, for each method (colour) and number "
        r"of steps per period $N$ (line style), against the excitation frequency; "
        r"one panel per friction ratio. A dip to small values marks a change of "
        r"sign of the error.",
    ),
}


def study_figures_tex(grid_steps: list[int], has_grid: bool) -> str:
    r"""Define ``\studyfloat{<name>}`` for every study figure, and ``\errorfigures``.

    ``\studyfloat{errors}`` places the floats of every grid step size;
    ``\errorfigures`` is a reference to them for the text.
    """
    lines = [
        "% The study figures; written by piperobot, do not edit.",
        r"\makeatletter",
        r"\newcommand{\studyfloat}[1]{\ifcsname studyfig@#1\endcsname"
        r"\csname studyfig@#1\endcsname\else"
        r"\PackageError{piperobot}{No study figure #1}{}\fi}",
    ]
    made = set(study_figure_names(grid_steps, has_grid))
    for figure in STUDY_FIGURES:
        width, caption = STUDY_CAPTIONS[figure.name]
        per_step = "{steps}" in figure.name
        floats = []
        for steps in grid_steps if per_step else [None]:
            name = figure.name.format(steps=steps) if per_step else figure.name
            if name not in made:
                continue
            floats.append(
                r"\begin{studyfigure}\centering"
                rf"\includegraphics[width={width}]{{{in_results(study_figure(name, 'pdf'))}}}"
                rf"\caption{{{caption.replace('{steps}', str(steps))}}}"
                rf"\label{{{figure.label.format(steps=steps)}}}\end{{studyfigure}}"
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
    """Booktabs table of the observed orders: one row per metric, one column per method."""
    methods = list(dict.fromkeys(orders["method"]))
    table = orders.set_index(["metric", "method"])["order"]
    lines = [
        r"\begin{tabular}{@{}l" + "r" * len(methods) + "@{}}",
        r"\toprule",
        " & ".join(["metric", *methods]) + r" \\",
        r"\midrule",
    ]
    for metric, label in ORDER_METRICS:
        cells = [_order(table.get((metric, m), math.nan)) for m in methods]
        lines.append(" & ".join([label, *cells]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}", ""]
    return "\n".join(lines)


def convergence_macros(
    orders: pd.DataFrame, ratios: pd.DataFrame, study: ConvergenceStudy
) -> dict[tuple[str, str], str]:
    """Numbers of the convergence study for the text: key ``conv``.

    Names: ``<method>_<metric>`` for each order; ``fit_from``, ``coarsest``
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
    for (method, metric), group in ratios.groupby(["method", "metric"], sort=False):
        values["conv", f"{method}_{metric}_ratios"] = ", ".join(
            format_number(r, "num3") for r in group["ratio"]
        )
    return values


def design_macros(
    largest: pd.DataFrame, quasi_static: np.ndarray, study: DesignStudy
) -> dict[tuple[str, str], str]:
    """Numbers of the design map for the text: key ``design``.

    Names: ``points``, ``omega_start``, ``omega_stop``, ``periods``,
    ``h_ratios``; for each method and step size ``<method>_n<N>`` (the
    largest relative drift error, in per cent) and ``<method>_n<N>_where``;
    ``largest``, all of them as one phrase; ``qs_lowest`` and ``qs_highest``,
    the smallest and largest ratio of the exact mean velocity at the lowest
    omega to its quasi-static limit over the h_ratio values.

    Parameters
    ----------
    largest : pandas.DataFrame
        :func:`piperobot.studies.design.largest_errors`.
    quasi_static : ndarray
        :func:`piperobot.studies.design.quasi_static_ratios`.
    study : DesignStudy
        The study's settings.
    """
    values = {
        ("design", "points"): str(study.n_points),
        ("design", "omega_start"): format_number(study.omega.start),
        ("design", "omega_stop"): format_number(study.omega.stop),
        ("design", "periods"): str(study.periods),
        ("design", "h_ratios"): ", ".join(format_number(r) for r in study.h_ratio),
    }
    phrases: dict[str, list[str]] = {}
    for row in largest.itertuples():
        name = f"{row.method}_n{row.steps_per_period}"
        percent = format_number(100.0 * row.drift_rel_error, "num3")
        where = (
            rf"$\omega = {format_number(row.omega, 'num3')}$, "
            rf"$h_2/h_1 = {format_number(row.h_ratio, 'num3')}$"
        )
        values["design", name] = percent
        values["design", f"{name}_where"] = where
        phrases.setdefault(str(row.method), []).append(
            rf"{percent}\,\% at $N = {row.steps_per_period}$ ({where})"
        )
    values["design", "largest"] = "; ".join(
        f"{method}: " + ", ".join(items) for method, items in phrases.items()
    )
    values["design", "qs_lowest"] = format_number(float(np.min(quasi_static)), "num3")
    values["design", "qs_highest"] = format_number(float(np.max(quasi_static)), "num3")
    return values


def _order(value: float) -> str:
    return "---" if math.isnan(value) else f"{value:.2f}"
