"""What the pipeline writes, and where (outputs)."""

from piperobot.config import PAPER_CASES
from piperobot.outputs import (
    FIGURE_KINDS,
    STUDY_FIGURES,
    case_figure,
    figure_numbers,
    in_results,
    log,
    study_figure_names,
    study_outputs,
)


def test_study_figures_follow_the_grid_in_the_papers_order():
    studies = ["sensitivity", "convergence", "workprecision"]
    design = ["design-velocity", "design-errors", "design-sawtooth"]
    assert study_figure_names([40, 80], True) == [
        "force-residuals",
        "errors-n40",
        "errors-n80",
        *studies,
        *design,
    ]
    assert study_figure_names([], False) == [*studies, *design]
    timed = study_figure_names([], False, timed=True)
    assert timed == [*studies, "workprecision-time", *design]
    assert len({f.name for f in STUDY_FIGURES}) == len(STUDY_FIGURES)


def test_the_latex_finds_figures_relative_to_results():
    assert (
        in_results(case_figure("force", "pdf", "n40-improved")) == "figures/n40-improved/force.pdf"
    )


def test_figures_are_numbered_in_one_sequence():
    studies = study_figure_names([40, 80], True)
    # an extra case before the paper's in the config, and one after
    numbers = figure_numbers(["n20-improved", *PAPER_CASES, "mine"], studies)
    assert [numbers[f"n40-conventional/{k}"] for k in FIGURE_KINDS] == [1, 2, 3]
    assert numbers["n80-improved/force"] == 12
    assert [numbers[name] for name in studies] == list(range(13, 13 + len(studies)))
    after = 12 + len(studies)
    assert [numbers[f"n20-improved/{k}"] for k in FIGURE_KINDS] == [
        after + 1,
        after + 2,
        after + 3,
    ]
    assert numbers["mine/dynamics"] == after + 4
    assert sorted(numbers.values()) == list(range(1, len(numbers) + 1))


def test_a_log_is_one_per_rule_or_one_per_job_of_a_rule():
    assert log("make_tables") == "results/logs/make_tables.log"
    assert log("plot_case", "{case}") == "results/logs/plot_case/{case}.log"


def test_the_timings_are_a_work_precision_output_only_when_timed():
    timed = study_outputs("compute_workprecision", timed=True)
    assert list(timed) == ["timings", "cost", "reach", "search", "table", "macros"]
    assert list(study_outputs("compute_workprecision", timed=False)) == list(timed)[1:]
    assert study_outputs("gather_design") == {"table": "results/studies/design/design.parquet"}
