"""Figures, LaTeX text, studies and the baseline comparison, without running the pipeline."""

import math

import numpy as np
import pandas as pd
import pytest

from piperobot.cli import main
from piperobot.config import Case, ConvergenceStudy, ModelParams, PipelineConfig
from piperobot.latex.cases import (
    appendix_tex,
    case_macros,
    figure_number,
    figures_tex,
    format_number,
    latex_escape,
    macros_tex,
    tables_tex,
)
from piperobot.metrics import compute_metrics, force_law_residual, metrics_frame
from piperobot.numerics.methods import simulate
from piperobot.plotting.figures import (
    case_figures,
    force_figure,
    off_law,
    save_figure,
)
from piperobot.studies.convergence import convergence_errors, observed_orders, orders_table_tex


@pytest.fixture(scope="module")
def paper_metrics():
    cases = PipelineConfig().case_list()
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    return cases, metrics_frame(rows)


@pytest.fixture(scope="module")
def convergence():
    study = ConvergenceStudy()
    errors = convergence_errors(study, ModelParams())
    return errors, observed_orders(errors, study.fit_from)


def test_case_figures_have_the_papers_panels_and_stable_bytes(tmp_path):
    case = PipelineConfig().case_list()["n40-improved"]
    figures = case_figures(simulate(case), case)
    dynamics, phase, force = figures["dynamics"], figures["phase"], figures["force"]
    captions = [t.get_text() for ax in dynamics.axes for t in ax.texts]
    assert captions == [
        "a) displacement",
        "b) velocity",
        "c) acceleration",
        "d) velocity times acceleration",
    ]
    assert [t.get_text().split("\n")[0] for ax in phase.axes for t in ax.texts] == [
        "a) velocity against displacement",
        "b) acceleration against velocity",
        "c) velocity times acceleration",
    ]
    # each panel draws the exact curve under the computed one
    assert all(len(ax.lines) == 2 for ax in dynamics.axes)
    main_axes = force.axes[0]
    assert main_axes.get_xlabel() == r"$\dot{x}$" and main_axes.get_ylabel() == "$P$"
    assert len(main_axes.child_axes) == 1  # zoom on the origin
    for name, fig in figures.items():
        save_figure(fig, tmp_path / f"{name}.pdf", tmp_path / f"{name}.png")
        save_figure(fig, tmp_path / f"{name}2.pdf", tmp_path / f"{name}2.png")
        for ext in ("pdf", "png"):
            first = (tmp_path / f"{name}.{ext}").read_bytes()
            assert first == (tmp_path / f"{name}2.{ext}").read_bytes()
    assert b"CreationDate" not in (tmp_path / "dynamics.pdf").read_bytes()


@pytest.mark.parametrize("case_id", ["n40-conventional", "n40-improved", "n80-conventional"])
def test_force_inset_holds_every_off_law_sample(case_id):
    case = PipelineConfig().case_list()[case_id]
    samples = simulate(case)
    residual = force_law_residual(case.model, samples)
    off = off_law(residual, samples["P"].to_numpy())
    assert off.sum() >= 2  # the start-up sample and at least one switch
    inset = force_figure(samples, case.model, residual).axes[0].child_axes[0]
    (v_lo, v_hi), (p_lo, p_hi) = inset.get_xlim(), inset.get_ylim()
    v, force = samples["v"].to_numpy()[off], samples["P"].to_numpy()[off]
    assert np.all((v_lo < v) & (v < v_hi)) and np.all((p_lo < force) & (force < p_hi))
    # the largest defect of Fig 3 (conventional, T = 2 pi/40) sits at v = -0.129
    if case_id == "n40-conventional":
        assert v_lo < -0.129


def test_law_is_drawn_under_the_samples_lighter_and_wider():
    case = PipelineConfig().case_list()["n40-conventional"]
    samples = simulate(case)
    ax = force_figure(samples, case.model, force_law_residual(case.model, samples)).axes[0]
    law = next(line for line in ax.lines if line.get_label() == "law (2)")
    computed = next(line for line in ax.lines if line.get_label() == "computed")
    assert law.get_zorder() < computed.get_zorder()
    assert law.get_linewidth() > 2 * computed.get_linewidth()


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


def test_numbers_in_tables_have_three_significant_digits():
    assert format_number(34.70478163939056, "num3") == "34.7"
    assert format_number(0.0014950079, "sci") == r"\ensuremath{1.50\times10^{-3}}"
    assert format_number(0.2316855, "sci") == "0.232"
    assert format_number(-0.01911, "sci") == r"\ensuremath{-0.0191}"
    assert format_number(math.nan) == "---"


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
        assert 140 < ratio < 170  # about 150: the paper's claim, at the first switch
        assert values[f"n{n}", "force_ratio"] == f"{ratio:.0f}"
        later = (
            table.at[f"n{n}-conventional", "force_error_later"]
            / table.at[f"n{n}-improved", "force_error_later"]
        )
        assert 20 < later < 70  # the switches of the settled motion: 26 and 57
        assert values[f"n{n}", "force_ratio_later"] == f"{later:.0f}"
    assert values["cost", "n40_improved_vs_n80_conventional"] == "larger"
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


def test_improved_force_residual_falls_as_t_squared_conventional_as_t(convergence):
    errors, orders = convergence
    order = orders.set_index(["method", "metric"])["order"]
    assert 1.8 < order["improved", "force_error_origin"] < 2.2
    assert 0.7 < order["conventional", "force_error_origin"] < 1.3
    # the conventional residual stalls from one halving to the next: it moves in steps
    conventional = errors[errors.method == "conventional"].sort_values("T")
    ratios = conventional.force_error_origin.to_numpy()[1:] / conventional.force_error_origin[:-1]
    assert np.min(np.abs(ratios.to_numpy() - 1.0)) < 0.01


def test_orders_table_says_about_two_for_improved_displacement(convergence):
    _, orders = convergence
    text = orders_table_tex(orders)
    row = next(line for line in text.splitlines() if line.startswith("largest displacement"))
    cells = row.removesuffix(r" \\").split("&")[1:]
    conventional, improved = (float(cell) for cell in cells)
    assert abs(improved - 2.0) < 0.1
    assert 1.8 < conventional < 2.4  # about 2 by least squares, with irregular ratios


def _write(frame, path):
    frame.to_csv(path, index=False)
    return str(path)


def test_compare_metrics_flags_a_perturbed_value(tmp_path, paper_metrics, capsys):
    _, metrics = paper_metrics
    baseline = _write(metrics, tmp_path / "baseline.csv")
    assert main(["compare-metrics", baseline, baseline]) == 0
    perturbed = metrics.copy()
    perturbed.loc[1, "force_error_origin"] *= 1 + 1e-6
    new = _write(perturbed, tmp_path / "new.csv")
    capsys.readouterr()
    assert main(["compare-metrics", new, baseline]) == 1
    out = capsys.readouterr().out
    assert "1 values moved" in out
    assert "n40-improved force_error_origin" in " ".join(out.split())
    # a looser tolerance lets it pass
    assert main(["compare-metrics", new, baseline, "--rtol", "1e-5"]) == 0


def test_compare_metrics_reports_missing_cases(tmp_path, paper_metrics, capsys):
    _, metrics = paper_metrics
    baseline = _write(metrics, tmp_path / "baseline.csv")
    shorter = _write(metrics.iloc[:3], tmp_path / "shorter.csv")
    capsys.readouterr()
    assert main(["compare-metrics", shorter, baseline]) == 1
    assert "n80-improved" in capsys.readouterr().out


def test_compare_metrics_treats_nan_as_equal_to_nan(tmp_path, paper_metrics):
    _, metrics = paper_metrics
    with_nan = metrics.assign(crossing_time_error=math.nan)
    path = _write(with_nan, tmp_path / "nan.csv")
    assert main(["compare-metrics", path, path]) == 0


def test_compare_metrics_compares_text_columns_exactly(tmp_path, convergence, capsys):
    errors, _ = convergence
    path = _write(errors, tmp_path / "errors.csv")
    assert main(["compare-metrics", path, path]) == 0
    other = _write(errors.assign(method=errors.method.str.upper()), tmp_path / "other.csv")
    capsys.readouterr()
    assert main(["compare-metrics", other, path]) == 1
    assert "method" in capsys.readouterr().out


def test_metrics_frame_keeps_the_order_of_the_cases(paper_metrics):
    cases, metrics = paper_metrics
    assert list(metrics.case) == list(cases)
    assert isinstance(metrics, pd.DataFrame)
