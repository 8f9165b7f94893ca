"""What the pipeline writes, and where (outputs)."""

from piperobot.outputs import STUDY_FIGURES, case_figure, in_results, study_figure_names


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
