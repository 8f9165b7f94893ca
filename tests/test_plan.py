"""What a valid config makes: cases, chunks, figures, jobs and the paper's needs (plan)."""

import pytest

from piperobot import plan as plan_module
from piperobot.config import MAX_JOBS, ConfigError, PipelineConfig
from piperobot.plan import NO_TEX_NOTE, PaperFigures, Plan, builds_pdf, load_plan


def _plan(values: dict) -> Plan:
    return Plan(PipelineConfig.model_validate(values))


def _sweep(count: int, chunk_size: int = 50, figures: bool = False) -> Plan:
    extra = [
        {"name": f"s{k}", "steps_per_period": 40 + k, "method": "improved", "figures": figures}
        for k in range(count)
    ]
    return _plan({"cases": {"extra": extra, "chunk_size": chunk_size}})


def test_the_default_plan_is_the_papers():
    plan = Plan(PipelineConfig())
    assert plan.drawn == list(plan.cases) == plan.grid_cases
    assert plan.chunks == [] and plan.grid_steps == [40, 80] and plan.design_chunks == 1
    assert plan.figures.study_names[:3] == ["force-residuals", "errors-n40", "errors-n80"]
    assert plan.figures.numbers["errors-n40"] == 14  # after the paper's twelve and the residuals
    # four cases of three jobs, two errors figures, the residuals, six study jobs and
    # the work-precision study's seven parts, the design map's chunk and three more,
    # the tables, the PDF and `all`
    assert plan.job_count() == 12 + 2 + 1 + 6 + 7 + 4 + 1 + 1 + 1
    assert plan.job_count(pdf=False) == plan.job_count() - 1


def test_cases_without_figures_go_to_chunks_in_figure_order():
    plan = _plan(
        {
            "cases": {
                "grid": {"steps_per_period": [40], "figures": False},
                "extra": [
                    {"name": "drawn", "steps_per_period": 50, "method": "improved"},
                    *(
                        {"name": f"s{k}", "T": 0.1, "method": "improved", "figures": False}
                        for k in range(4)
                    ),
                ],
                "chunk_size": 3,
            }
        }
    )
    assert plan.drawn == ["drawn"]
    assert plan.chunks == [["n40-conventional", "n40-improved", "s0"], ["s1", "s2", "s3"]]
    assert plan.chunked == ["n40-conventional", "n40-improved", "s0", "s1", "s2", "s3"]
    jobs = plan.jobs()
    assert (jobs["simulate_chunk_0"], jobs["simulate_chunk_1"]) == (1, 1)
    assert "simulate_chunk_2" not in jobs and jobs["simulate_case"] == 1


def test_the_job_count_counts_a_chunk_as_one_job():
    drawn, chunked = _sweep(200, figures=True), _sweep(200)
    # a case with figures: simulate, score and draw; 200 without: 4 chunks
    assert drawn.job_count() - chunked.job_count() == 3 * 200 - 4
    assert _sweep(200, chunk_size=1).job_count() - chunked.job_count() == 200 - 4


@pytest.mark.parametrize(
    "grid", [{"steps_per_period": [40], "method": []}, {"steps_per_period": []}]
)
def test_a_grid_without_steps_or_methods_makes_no_step_of_its_own(grid):
    extra = [{"name": "mine", "steps_per_period": 30, "method": "improved"}]
    plan = _plan({"cases": {"grid": grid, "extra": extra}, "paper": {"pdf": "never"}})
    assert plan.grid_cases == [] and plan.grid_steps == [] and list(plan.cases) == ["mine"]
    assert not plan.figures.has_grid
    assert "force-residuals" not in plan.figures.study_names
    # no errors figure and no residual figure: no job without inputs
    assert {"plot_errors", "plot_force_residuals"}.isdisjoint(plan.jobs())
    assert plan.unplanned("step", "40") == "no step 40 in cases.grid (its steps_per_period: none)"


def test_make_tables_numbers_the_figures_as_the_plan_does():
    # make_tables gets drawn, grid_steps and timed as params; its figures are the plan's
    plan = _plan({"cases": {"grid": {"steps_per_period": [80, 40]}}})
    figures = plan.figures
    again = PaperFigures(list(figures.drawn), list(figures.grid_steps), bool(figures.timed))
    assert again.numbers == figures.numbers and again.study_files == figures.study_files
    assert figures.study_names[1:3] == ["errors-n80", "errors-n40"]  # in the grid's order
    timed = _plan({"studies": {"workprecision": {"timing": True}}}).figures.study_names
    untimed = Plan(PipelineConfig()).figures.study_names
    after = untimed.index("workprecision") + 1
    assert timed == [*untimed[:after], "workprecision-time", *untimed[after:]]


#: Two design chunks, one simulate chunk, a grid of one step: the plan of the messages below.
WILDCARD_PLAN = {
    "cases": {
        "grid": {"steps_per_period": [40], "method": ["improved"]},
        "extra": [
            {"name": "mine", "steps_per_period": 30, "method": "improved"},
            {"name": "quiet", "steps_per_period": 31, "method": "improved", "figures": False},
        ],
    },
    "studies": {"design": {"chunk_size": 800}},
    "paper": {"pdf": "never"},
}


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
    assert _plan(WILDCARD_PLAN).unplanned(kind, value) == expected


@pytest.mark.parametrize(
    "kind, value",
    [("case", "quiet"), ("drawn", "mine"), ("step", "40"), ("design", "1"), ("chunk", "0")],
)
def test_a_wildcard_inside_the_plan_passes(kind, value):
    assert _plan(WILDCARD_PLAN).unplanned(kind, value) is None


def test_a_config_without_chunks_says_it_makes_none():
    assert (
        Plan(PipelineConfig()).unplanned("chunk", "0")
        == "no simulate chunk 0: this config makes no simulate chunks"
    )


def test_a_config_of_too_many_jobs_is_refused_when_it_is_loaded():
    # 10,001 frequencies at 4 h ratios, a point to a chunk: 40,004 design jobs and 34 more
    values = {"studies": {"design": {"chunk_size": 1, "omega": {"num": 10_001}}}}
    with pytest.raises(ConfigError) as error:
        load_plan(values)
    assert str(error.value) == (
        f"the config makes about 40,038 jobs, over the limit of {MAX_JOBS:,}; use fewer "
        "cases or figures, or a larger cases.chunk_size or studies.design.chunk_size"
    )
    values["studies"]["design"]["omega"]["num"] = 9_900
    assert load_plan(values).job_count() == 4 * 9_900 + 34 <= MAX_JOBS


@pytest.mark.parametrize(
    "mode, has_tex, builds",
    [
        ("auto", True, True),
        ("auto", False, False),
        ("always", True, True),
        ("never", True, False),
        ("never", False, False),
    ],
)
def test_the_pdf_is_built_by_its_mode_and_latexmk(monkeypatch, mode, has_tex, builds):
    tex = "/usr/bin/latexmk" if has_tex else None
    monkeypatch.setattr(
        plan_module.shutil, "which", lambda name: tex if name == "latexmk" else None
    )
    assert builds_pdf(mode) is builds


def test_always_without_latexmk_is_refused_with_how_to_install_it(monkeypatch):
    monkeypatch.setattr(plan_module.shutil, "which", lambda name: None)
    with pytest.raises(ConfigError, match="paper.pdf is 'always' but latexmk is not installed"):
        builds_pdf("always")
    assert "apt-get install latexmk" in NO_TEX_NOTE


#: The issue's reproduction: the grid holds 80 only and extra items take the ids at 40.
AT_40 = {"name": "n40-conventional", "steps_per_period": 40, "method": "conventional"}


@pytest.mark.parametrize(
    "extra, expected",
    [
        (
            {
                "name": "n40-improved",
                "steps_per_period": 40,
                "method": "improved",
                "model": {"h1": 5.0, "f": 3.0},
            },
            "case n40-improved is one of the paper's four, but its model.f is 3.0, not the "
            "config's 1.0; give it another name (name: ...) or set paper: {pdf: never}",
        ),
        (
            {"name": "n40-improved", "steps_per_period": 40, "method": "conventional"},
            "case n40-improved is one of the paper's four, but its method is conventional, "
            "not improved",
        ),
        (
            {"name": "n40-improved", "T": 0.15, "method": "improved"},
            "its step is T 0.15, not steps_per_period 40",
        ),
        (
            {"name": "n40-improved", "steps_per_period": 80, "method": "improved"},
            "its step is 80, not steps_per_period 40",
        ),
        (
            {"steps_per_period": 40, "method": "improved", "simulation": {"periods": 5.0}},
            "case n40-improved is one of the paper's four, but its periods is 5.0, not "
            "simulation.periods 10.0",
        ),
        (
            {"steps_per_period": 40, "method": "improved", "model": {"v0": 1e-300}},
            "its model.v0 is 1e-300, not the config's 0.0",
        ),
    ],
)
def test_a_paper_case_is_checked_by_what_it_is_not_by_its_name(extra, expected):
    values = {"cases": {"grid": {"steps_per_period": [80]}, "extra": [AT_40, extra]}}
    problem = _plan(values).paper_problem()
    assert problem is not None and expected in problem and "\n" not in problem
    never = values | {"paper": {"pdf": "never"}}
    assert _plan(never).paper_problem() is None


def test_paper_cases_from_extra_items_that_match_the_text_are_accepted():
    extra = {"steps_per_period": 40, "method": "improved", "model": {"h1": 1.0}}
    values = {"cases": {"grid": {"steps_per_period": [80]}, "extra": [AT_40, extra]}}
    assert _plan(values).paper_problem() is None


def test_another_model_for_the_whole_paper_stays_a_feature():
    assert _plan({"model": {"h1": 0.2, "h2": 0.05, "f": 2.0}}).paper_problem() is None


def test_the_paper_needs_its_cases_drawn():
    values = {"cases": {"grid": {"figures": False}}}
    assert _plan(values).paper_problem() == (
        "paper.pdf: the paper's text shows the figures of case n40-conventional; "
        "set figures: true for it or set paper: {pdf: never}"
    )


def test_the_design_map_must_make_the_steps_the_text_quotes():
    plan = _plan({"studies": {"design": {"steps_per_period": [40]}}})
    assert plan.paper_problem() == (
        "paper.pdf: the paper's text quotes the design map at steps_per_period 40 and 80; "
        "add 80 to studies.design.steps_per_period or set paper: {pdf: never}"
    )


def test_a_sweeps_figures_are_planned_and_numbered_after_the_other_cases():
    sweep = {"name": "scan", "model": {"omega": [0.5, 1.0, 2.0], "f": [1.0, 2.0]}, "T": 0.1}
    extra = [{"name": "mine", "steps_per_period": 30, "method": "improved"}]
    plan = _plan({"cases": {"extra": extra, "sweep": [sweep]}})
    # against omega a row per f, against f a row per omega
    assert plan.sweep_figures == {
        "sweeps/scan/omega": (plan.config.cases.sweep[0], "model.omega", ["model.f"]),
        "sweeps/scan/f": (plan.config.cases.sweep[0], "model.f", ["model.omega"]),
    }
    numbers = plan.figures.numbers
    assert numbers["sweeps/scan/omega"] == numbers["mine/force"] + 1
    assert numbers["sweeps/scan/f"] == max(numbers.values())
    assert plan.jobs()["plot_sweep"] == 2
