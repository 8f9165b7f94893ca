"""The LaTeX of the cases (latex.cases): tables, numbers, figure floats."""

import json
import math
import re

import pytest

from piperobot.config import Case, ModelParams, PipelineConfig
from piperobot.latex.cases import (
    appendix_tex,
    case_macros,
    case_texts,
    figures_tex,
    tables_tex,
)
from piperobot.latex.text import latex_escape, macros_tex, step_label
from piperobot.metrics import compute_metrics, metrics_frame, metrics_json
from piperobot.numerics.methods import simulate
from piperobot.outputs import figure_numbers


@pytest.fixture(scope="module")
def paper_metrics():
    cases = PipelineConfig().case_list()
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    return cases, metrics_frame(rows)


def test_tables_have_one_row_per_case_in_long_tables(paper_metrics):
    cases, metrics = paper_metrics
    text = tables_tex(metrics, cases)
    assert text.count(r"\begin{longtable}") == 3
    for label in ("tab:state", "tab:errors", "tab:residuals"):
        assert rf"\label{{{label}}}" in text
    for case_id in cases:
        assert text.count(rf"\texttt{{{case_id}}}") == 3
    # the errors in siunitx columns: one format a column, headers braced as text
    assert text.count("S[table-format=-1.2e-2,print-zero-exponent]") == 8
    assert r"{max $|x - x_\mathrm{exact}|$}" in text
    exact_row = next(line for line in text.splitlines() if line.startswith("exact solution"))
    assert f"{metrics.drift_per_period_exact.iloc[0]:.4g}" in exact_row


def test_the_state_table_shows_the_digits_that_tell_the_cases_apart(paper_metrics):
    cases, metrics = paper_metrics
    state_table = tables_tex(metrics, cases).split(r"\end{longtable}")[0]
    state = [
        line.removesuffix(r" \\").split(" & ")
        for line in state_table.splitlines()
        if line.startswith(("exact solution", r"\texttt"))
    ]
    assert len(state) == 5  # the exact solution, then the four cases
    for column in (5, 6, 7):  # x(t_end), v(t_end), drift
        shown = [cells[column] for cells in state]
        # the cases' values differ, so their cells do, all with the same number of digits
        assert len(set(shown[1:])) == 4, shown
        digits = {len(re.sub(r"\D", "", cell)) for cell in shown}
        assert len(digits) == 1, shown


def test_case_names_with_underscores_are_escaped():
    assert latex_escape("my_case.v2") == r"my\_case.v2"
    cases = {"my_case": Case(steps_per_period=40)}
    numbers = figure_numbers(["my_case"], [])
    assert r"\texttt{my\_case}" in figures_tex(cases, ["my_case"], numbers)
    assert r"\casefigures{my_case}" in appendix_tex(cases, ["my_case"])


def test_macros_give_the_switch_ratio_not_the_start_up(paper_metrics):
    cases, metrics = paper_metrics
    values = case_macros(metrics, cases, PipelineConfig().model, [4.892471586, 6.72210754])
    table = metrics.set_index("case")
    for n in (40, 80):
        ratio = (
            table.at[f"n{n}-conventional", "force_error_origin"]
            / table.at[f"n{n}-improved", "force_error_origin"]
        )
        assert values[f"n{n}", "force_ratio"] == f"{ratio:.0f}"
        # counted with the start-up sample, which both methods share, the
        # factor would be smaller: the macro is the switches' own
        with_startup = (
            table.at[f"n{n}-conventional", "force_error_max"]
            / table.at[f"n{n}-improved", "force_error_max"]
        )
        assert with_startup < ratio and values[f"n{n}", "force_ratio_max"] == (
            f"{with_startup:.0f}" if with_startup >= 10 else f"{with_startup:.2f}"
        )
        later = (
            table.at[f"n{n}-conventional", "force_error_later"]
            / table.at[f"n{n}-improved", "force_error_later"]
        )
        assert values[f"n{n}", "force_ratio_later"] == f"{later:.0f}"
    larger = (
        table.at["n40-improved", "max_abs_x_error"]
        > table.at["n80-conventional", "max_abs_x_error"]
    )
    # the text's \ifcase: 0 smaller, 1 larger
    assert values["cost", "n40_improved_vs_n80_conventional"] == ("1" if larger else "0")
    assert values["exact", "switch1"] == "4.89247"
    # the drift error in per cent of the exact drift: the issue's -0.542 and -0.319
    assert values["n40-conventional", "drift_rel_percent"] == r"\ensuremath{-0.542}"
    assert values["n40-improved", "drift_rel_percent"] == r"\ensuremath{-0.319}"
    assert values["study", "cases"] == "4" and values["study", "extra"] == "0"
    # the choices of the text's \ifcase: forward (0), and the original study's values (1)
    assert values["model", "drift"] == "0" and values["model", "origin"] == "1"
    assert values["study", "undefined"] == "0"
    backward = case_macros(metrics, cases, ModelParams(h1=0.1, h2=1.0), [])
    assert backward["model", "drift"] == "1" and backward["model", "origin"] == "0"
    assert case_macros(metrics, cases, ModelParams(h2=1.0), [])["model", "drift"] == "2"
    text = macros_tex(values, "test")
    assert r"\@namedef{pr@model@h2}{0.1}" in text and r"\PackageError" in text


def test_figures_tex_numbers_figures_by_the_papers_rule():
    cases = PipelineConfig().case_list()
    drawn = list(cases)[1:]  # the first case draws nothing
    text = figures_tex(cases, drawn, figure_numbers(drawn, []))
    assert r"\@namedef{casefig@n40-conventional}" not in text
    assert r"\setcounter{figure}{0}\casefigurebegin" in text  # n40-improved
    assert r"\includegraphics[width=\textwidth]{figures/n80-improved/dynamics.pdf}" in text
    assert r"\label{fig:n80-improved-force}" in text


@pytest.mark.parametrize(
    "overrides",
    [
        {"model": {"f": 0.0, "v0": 5.0}},
        {"model": {"h1": 0.0, "h2": 0.0}},
        {"model": {"omega": 1.0e100}},
        {"model": {"x0": 1.0e100, "v0": -1.0e100}},
        {"simulation": {"periods": 0.001}},
    ],
    ids=["no force", "no friction", "fast", "far", "short"],
)
def test_undefined_values_print_as_a_dash_and_the_text_says_so(overrides):
    config = PipelineConfig.model_validate(overrides)
    cases = config.case_list()
    rows = {}
    for case_id, case in cases.items():
        # the metrics as the pipeline's JSON holds them: null where undefined
        rows[case_id] = json.loads(metrics_json(compute_metrics(simulate(case), case)))
    metrics = metrics_frame(rows)
    numbers = figure_numbers(list(cases), [])
    texts = case_texts(metrics, cases, config.model, list(cases), [], "unlocked", numbers)
    undefined = metrics.drop(columns="case").isna().to_numpy().any()
    assert undefined, "each of these configs leaves some metric undefined"
    assert "---" in texts["tables"] + texts["macros"]
    # the text's sentence on undefined values is chosen
    assert r"\@namedef{pr@study@undefined}{1}" in texts["macros"]


def test_a_step_per_period_is_written_with_the_cases_omega():
    fast = Case(steps_per_period=40, model={"omega": 3.0})
    slow = Case(steps_per_period=40, model={"omega": 0.3})
    # the steps per period stay visible: 40 at omega = 0.3 is not 12 at omega = 1
    assert step_label(fast) == r"$2\pi/(40 \times 3)$"
    assert step_label(slow) == r"$2\pi/(40 \times 0.3)$"
    assert fast.time_step == pytest.approx(2 * math.pi / 120, rel=1e-15)
    assert step_label(Case(steps_per_period=40)) == r"$2\pi/40$"


def test_cases_of_other_models_have_their_exact_values_in_a_row_below():
    cases = {
        "slow": Case(steps_per_period=40, model={"omega": 0.5}),
        "fast": Case(steps_per_period=40, model={"omega": 2.0}),
    }
    metrics = metrics_frame({i: compute_metrics(simulate(c), c) for i, c in cases.items()})
    state = tables_tex(metrics, cases).split(r"\end{longtable}")[0]
    rows = [r for r in state.splitlines() if r.startswith((r"\texttt", " & exact"))]
    assert [r.split(" & ")[1] for r in rows] == ["improved", "exact"] * 2
    # no values in parentheses, which widen the table (the step's own aside)
    assert "(" not in "".join(rows).replace(r"$2\pi/(40 \times", "")
    for case_id, row in zip(cases, rows[1::2], strict=True):
        assert row.split(" & ")[4] == str(
            int(metrics.set_index("case").at[case_id, "n_crossings_exact"])
        )


def test_the_appendix_sets_its_figures_in_order_without_a_page_each():
    cases = {"a": Case(steps_per_period=40), "b": Case(steps_per_period=80)}
    text = appendix_tex(cases, ["a", "b"])
    assert r"\renewcommand{\casefigurebegin}{\begin{figure}[H]}" in text
    assert text.index(r"\casefigurebegin}{") < text.index(r"\casefigures{a}")
    assert text.count(r"\clearpage") == 1  # before the appendix only


def test_the_appendix_places_each_sweep_figure_with_its_number_and_fixed_values():
    config = PipelineConfig.model_validate(
        {
            "cases": {
                "grid": {"steps_per_period": [40], "method": ["improved"]},
                "sweep": [
                    {
                        "name": "w_scan",
                        "model": {"omega": [0.5, 1.0, 2.0], "f": [1.0, 2.0], "h1": 0.2},
                        "steps_per_period": 40,
                    }
                ],
            }
        }
    )
    cases = config.case_list()
    sweeps = config.cases.sweep
    keys = ["sweeps/w_scan/omega", "sweeps/w_scan/f"]
    numbers = figure_numbers(["n40-improved"], [], keys)
    text = appendix_tex(cases, ["n40-improved"], sweeps, numbers)
    assert r"\section{Figures of the sweeps}" in text
    assert "Figures of the further cases" not in text  # the grid's case is the paper's own
    assert r"\setcounter{figure}{3}" in text and r"\setcounter{figure}{4}" in text
    assert "{figures/sweeps/w_scan/omega.pdf}" in text and "{figures/sweeps/w_scan/f.pdf}" in text
    # a label as the cases' are, the name as it is (an escaped _ would break \label)
    assert r"\label{fig:sweep-w_scan-omega}" in text
    caption = text.split(r"\caption{")[1]
    assert r"\texttt{w\_scan} (12 cases)" in caption and r"against $\omega$" in caption
    assert "$h_1 = 0.2$" in caption and r"\omega =" not in caption.split("Held fixed")[1]


def test_the_step_ratios_pair_the_cases_their_ids_name(paper_metrics):
    cases, metrics = paper_metrics
    # a case of another name and model at step 40, ahead of the paper's own
    mine = Case(steps_per_period=40, method="improved", model=ModelParams(h1=5.0, f=3.0))
    both = {"mine": mine, **cases}
    frame = metrics_frame({i: compute_metrics(simulate(c), c) for i, c in both.items()})
    values = case_macros(frame, both, PipelineConfig().model, [4.892471586, 6.72210754])
    alone = case_macros(metrics, cases, PipelineConfig().model, [4.892471586, 6.72210754])
    for name in ("force_ratio", "force_ratio_later", "x_ratio"):
        assert values["n40", name] == alone["n40", name]
