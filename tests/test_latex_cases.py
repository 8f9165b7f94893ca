"""The LaTeX of the cases (latex.cases): tables, numbers, figure floats."""

import json

import pytest

from piperobot.config import Case, PipelineConfig
from piperobot.latex.cases import (
    appendix_tex,
    case_macros,
    case_texts,
    figure_number,
    figures_tex,
    tables_tex,
)
from piperobot.latex.text import latex_escape, macros_tex
from piperobot.metrics import compute_metrics, metrics_frame, metrics_json
from piperobot.numerics.methods import simulate


@pytest.fixture(scope="module")
def paper_metrics():
    cases = PipelineConfig().case_list()
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    return cases, metrics_frame(rows)


def test_figure_numbers_continue_three_per_case():
    assert [figure_number(0, k) for k in ("dynamics", "phase", "force")] == [1, 2, 3]
    assert figure_number(3, "force") == 12
    assert figure_number(4, "dynamics") == 13


def test_tables_have_one_row_per_case_in_long_tables(paper_metrics):
    cases, metrics = paper_metrics
    text = tables_tex(metrics, cases)
    assert text.count(r"\begin{longtable}") == 2
    assert r"\label{tab:state}" in text and r"\label{tab:errors}" in text
    for case_id in cases:
        assert text.count(rf"\texttt{{{case_id}}}") == 2
    # grouped headers over the error columns
    assert r"\multicolumn{5}{c}{Errors against the exact solution}" in text
    assert r"\multicolumn{3}{c}{Force-law residual}" in text
    exact_row = next(line for line in text.splitlines() if line.startswith("exact solution"))
    assert f"{metrics.drift_per_period_exact.iloc[0]:.3g}" in exact_row


def test_case_names_with_underscores_are_escaped():
    assert latex_escape("my_case.v2") == r"my\_case.v2"
    cases = {"my_case": Case(steps_per_period=40)}
    assert r"\texttt{my\_case}" in figures_tex(cases, ["my_case"])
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
    assert values["cost", "n40_improved_vs_n80_conventional"] == (
        "larger" if larger else "smaller"
    )
    assert values["exact", "switch1"] == "4.89247"
    assert values["study", "cases"] == "4" and values["study", "extra"] == "0"
    assert values["model", "drift"] == "forward"
    text = macros_tex(values, "test")
    assert r"\@namedef{pr@model@h2}{0.1}" in text and r"\PackageError" in text


def test_figures_tex_numbers_figures_by_case_position():
    cases = PipelineConfig().case_list()
    text = figures_tex(cases, list(cases)[1:])  # the first case draws nothing
    assert r"\@namedef{casefig@n40-conventional}" not in text
    assert r"\setcounter{figure}{3}\begin{figure}" in text  # n40-improved: Fig 4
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
    texts = case_texts(metrics, cases, config.model, list(cases), [], "unlocked")
    undefined = metrics.drop(columns="case").isna().to_numpy().any()
    assert undefined, "each of these configs leaves some metric undefined"
    assert "---" in texts["tables"] + texts["macros"]
    assert "undefined for its case" in texts["macros"]
