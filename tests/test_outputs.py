"""What the pipeline writes, and where (outputs)."""

import pytest

from piperobot.config import PAPER_CASES
from piperobot.outputs import (
    FIGURE_KINDS,
    STUDY_FIGURES,
    case_figure,
    figure_numbers,
    in_results,
    study_figure_names,
    unplanned,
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


PLAN = dict(
    cases=["n40-improved", "mine", "quiet"],
    drawn=["n40-improved", "mine"],
    grid_steps=[40],
    case_chunks=1,
    design_chunks=2,
)


@pytest.mark.parametrize(
    "kind, value, expected",
    [
        ("case", "zzz", "no case zzz in this config (its cases: n40-improved, mine, quiet)"),
        ("drawn", "quiet", "case quiet draws no figures (figures: false)"),
        (
            "drawn",
            "zzz",
            "no case zzz with figures in this config (those with: n40-improved, mine)",
        ),
        ("step", "999", "no step 999 in cases.grid (its steps_per_period: 40)"),
        ("step", "040", "no step 040 in cases.grid (its steps_per_period: 40)"),
        ("design", "2", "no design chunk 2: this config makes design chunks 0-1"),
        ("design", "01", "no design chunk 01: this config makes design chunks 0-1"),
        ("chunk", "1", "no simulate chunk 1: this config makes simulate chunk 0 only"),
    ],
)
def test_a_wildcard_outside_the_plan_is_named_with_the_plans_range(kind, value, expected):
    assert unplanned(kind, value, **PLAN) == expected


@pytest.mark.parametrize(
    "kind, value",
    [("case", "quiet"), ("drawn", "mine"), ("step", "40"), ("design", "1"), ("chunk", "0")],
)
def test_a_wildcard_inside_the_plan_passes(kind, value):
    assert unplanned(kind, value, **PLAN) is None


def test_a_config_without_chunks_says_it_makes_none():
    plan = PLAN | {"case_chunks": 0}
    assert (
        unplanned("chunk", "0", **plan)
        == "no simulate chunk 0: this config makes no simulate chunks"
    )
