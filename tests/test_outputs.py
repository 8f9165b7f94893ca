"""Figures, LaTeX text and the baseline comparison, without running the pipeline."""

import math

import pandas as pd
import pytest

from piperobot.cli import main
from piperobot.config import PipelineConfig
from piperobot.latex import figure_numbers, figures_tex, macros_tex, metrics_table_tex
from piperobot.methods import simulate
from piperobot.metrics import compute_metrics, metrics_frame
from piperobot.plotting import dynamics_figure, force_figure, phase_figure, save_figure


@pytest.fixture(scope="module")
def paper_metrics():
    cases = PipelineConfig().case_list()
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    return cases, metrics_frame(rows)


def test_figures_have_the_papers_panels(tmp_path):
    case = PipelineConfig().case_list()["n40-improved"]
    samples = simulate(case)
    dynamics, phase, force = (
        dynamics_figure(samples),
        phase_figure(samples),
        force_figure(samples, case.model),
    )
    captions = [t.get_text() for ax in dynamics.axes for t in ax.texts]
    assert captions == [
        "a) Displacement as function of time",
        "b) Velocity as function of time",
        "c) Acceleration as function of time",
        "d) Velocity multiplied by acceleration as function of time",
    ]
    assert [t.get_text().split("\n")[0] for ax in phase.axes for t in ax.texts] == [
        "a) Velocity as function of displacement",
        "b) Acceleration as function of velocity",
        "c) Velocity multiplied by acceleration",
    ]
    main_axes = force.axes[0]
    assert main_axes.get_xlabel() == r"$\dot{x}$" and main_axes.get_ylabel() == "$P$"
    assert len(force.axes) == 1 and len(main_axes.child_axes) == 1  # zoom on the origin
    for name, fig in (("a", dynamics), ("b", phase), ("c", force)):
        save_figure(fig, tmp_path / f"{name}.pdf", tmp_path / f"{name}.png")
        save_figure(fig, tmp_path / f"{name}2.pdf", tmp_path / f"{name}2.png")
        for ext in ("pdf", "png"):
            first = (tmp_path / f"{name}.{ext}").read_bytes()
            assert first == (tmp_path / f"{name}2.{ext}").read_bytes()
    assert b"CreationDate" not in (tmp_path / "a.pdf").read_bytes()


def test_figure_numbers_continue_three_per_case():
    assert figure_numbers(0) == {"dynamics": "01", "phase": "02", "force": "03"}
    assert figure_numbers(4) == {"dynamics": "13", "phase": "14", "force": "15"}


def test_table_puts_cases_side_by_side_with_the_exact_values(paper_metrics):
    cases, metrics = paper_metrics
    table = metrics_table_tex(metrics, cases)
    assert r"\toprule" in table and r"\bottomrule" in table
    assert table.splitlines()[0] == r"\begin{tabular}{lrrrrr}"
    assert r"$T = 2\pi/40$ & $T = 2\pi/40$ & $T = 2\pi/80$ & $T = 2\pi/80$ & exact" in table
    row = next(line for line in table.splitlines() if line.startswith("Drift in the last"))
    assert row.endswith(f"& {metrics.drift_per_period_exact.iloc[0]:.6g} \\\\")


def test_table_without_shared_exact_values_lists_them_per_case(paper_metrics):
    cases, metrics = paper_metrics
    metrics = metrics.copy()
    metrics.loc[0, "x_end_exact"] += 1.0
    table = metrics_table_tex(metrics, cases)
    assert r"$x(t_\mathrm{end})$, exact" in table
    assert "exact \\\\" not in table.splitlines()[2]


def test_macros_define_every_number_the_paper_uses(paper_metrics):
    cases, metrics = paper_metrics
    text = macros_tex(metrics, cases, PipelineConfig().model, [4.892471586, 6.72210754])
    assert r"\@namedef{pr@exact@switch1}{4.89247}" in text
    ratio = metrics.force_error_origin[0] / metrics.force_error_origin[1]
    assert rf"\@namedef{{pr@n40@force_ratio}}{{{ratio:.1f}}}" in text
    assert r"\@namedef{pr@model@h2}{0.1}" in text
    assert r"\PackageError" in text
    figures = figures_tex(cases)
    assert figures.count(r"\begin{figure}") == 12
    assert r"\includegraphics[width=\textwidth]{fig01.pdf}" in figures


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


def test_compare_metrics_ignores_runtime_and_reports_missing_cases(
    tmp_path, paper_metrics, capsys
):
    _, metrics = paper_metrics
    baseline = _write(metrics.assign(runtime_s=1.0), tmp_path / "baseline.csv")
    timed = _write(metrics.assign(runtime_s=2.5), tmp_path / "timed.csv")
    assert main(["compare-metrics", timed, baseline]) == 0
    shorter = _write(metrics.iloc[:3], tmp_path / "shorter.csv")
    capsys.readouterr()
    assert main(["compare-metrics", shorter, baseline]) == 1
    assert "n80-improved" in capsys.readouterr().out


def test_compare_metrics_treats_nan_as_equal_to_nan(tmp_path, paper_metrics):
    _, metrics = paper_metrics
    with_nan = metrics.assign(crossing_time_error=math.nan)
    path = _write(with_nan, tmp_path / "nan.csv")
    assert main(["compare-metrics", path, path]) == 0


def test_compare_metrics_rejects_bad_input(tmp_path, capsys):
    assert main(["compare-metrics", str(tmp_path / "nope.csv"), str(tmp_path / "x.csv")]) == 2
    assert "NEW: cannot read" in capsys.readouterr().err
    pd.DataFrame({"a": [1]}).to_csv(tmp_path / "plain.csv", index=False)
    plain = str(tmp_path / "plain.csv")
    assert main(["compare-metrics", plain, plain]) == 2
    assert main(["compare-metrics", plain, plain, "--rtol", "nan"]) == 2
