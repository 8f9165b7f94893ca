"""Every figure of the package as a journal would print it (tests/figure_checks.py).

Each figure is drawn from data the package computes, for the default config
and for cases of other steps and models, and must have no text outside the
canvas, no two texts on each other, no legend or inset over data, no axis
offset text and no tick a hair inside an axis corner.
"""

import math

import numpy as np
import pandas as pd
import pytest
from checkout import REPO
from figure_checks import figure_defects

from piperobot.casedata import case_figure_data, residuals, time_errors
from piperobot.config import (
    PAPER_CASES,
    PAPER_STEPS,
    ConvergenceStudy,
    DesignStudy,
    ModelParams,
    PipelineConfig,
    SensitivityStudy,
    WorkPrecisionStudy,
)
from piperobot.configfile import load_config_files
from piperobot.numerics.methods import simulate
from piperobot.plan import Plan
from piperobot.plotting.cases import case_figures
from piperobot.plotting.studies import (
    convergence_figure,
    design_error_figure,
    design_velocity_figure,
    residuals_figure,
    sawtooth_figure,
    sensitivity_figure,
    time_errors_figure,
    workprecision_figure,
)
from piperobot.studies.convergence import ORDER_METRICS, convergence_errors
from piperobot.studies.design import design_points, design_table, switch_offsets
from piperobot.studies.sensitivity import sensitivity_ratios
from piperobot.studies.workprecision import workprecision_cost

#: The paper with 26 extra cases of other steps and models (the issue's config).
EXTRA_CONFIG = REPO / "configs" / "extra-cases.yaml"
CONFIG = load_config_files([REPO / "config.yaml", EXTRA_CONFIG]).case_list()
#: Further cases at the edges of what a figure must hold: values of 10^-3 or of
#: 10^3, a start far from rest, long and coarse runs, no forward friction.
EDGE_CASES = [
    {"name": "t02", "T": 0.2, "method": "conventional", "model": {"omega": 0.5}},
    {"name": "t001", "T": 0.01, "method": "improved", "model": {"omega": 2.0},
     "simulation": {"periods": 5}},
    {"name": "tiny", "steps_per_period": 40, "method": "improved", "model": {"f": 0.002}},
    {"name": "tiny_c", "steps_per_period": 40, "method": "conventional",
     "model": {"f": 0.002}},
    {"name": "far", "steps_per_period": 40, "method": "conventional",
     "model": {"x0": -1000.0}},
    {"name": "kick", "steps_per_period": 60, "method": "improved", "model": {"v0": 5.0}},
    {"name": "kick_back", "steps_per_period": 60, "method": "conventional",
     "model": {"v0": -3.0, "x0": 2.0}},
    {"name": "f20", "steps_per_period": 40, "method": "conventional",
     "model": {"f": 20.0, "h1": 5.0}},
    {"name": "back_fast", "steps_per_period": 100, "method": "improved",
     "model": {"f": -3.0, "omega": 2.0}},
    {"name": "coarse", "steps_per_period": 20, "method": "conventional", "model": {"f": 5.0}},
    {"name": "long", "steps_per_period": 25, "method": "conventional",
     "simulation": {"periods": 40}},
    {"name": "free", "steps_per_period": 80, "method": "conventional",
     "model": {"h1": 2.0, "h2": 0.0}},
]  # fmt: skip
EDGE = PipelineConfig(cases={"extra": EDGE_CASES}).case_list()
CASES = {**CONFIG, **EDGE}


def _case_figures(case):
    return case_figures(case_figure_data(simulate(case), case), case)


#: The cases the quick loop draws: the paper's four and three edges (a tiny
#: force, a start far from rest, no forward friction); the rest are a sweep.
QUICK_CASES = [*PAPER_CASES, "tiny", "far", "free"]


@pytest.mark.parametrize(
    "case_id",
    [
        pytest.param(case_id, marks=[] if case_id in QUICK_CASES else pytest.mark.sweep)
        for case_id in CASES
    ],
)
def test_case_figures_print_cleanly(case_id):
    for kind, fig in _case_figures(CASES[case_id]).items():
        assert figure_defects(fig) == [], (case_id, kind)


def test_the_config_has_26_extra_cases_with_figures():
    config = load_config_files([REPO / "config.yaml", EXTRA_CONFIG])
    assert len(config.cases.extra) == 26
    assert len(Plan(config).drawn) == len(CONFIG) == 30


def _grid_runs(model: ModelParams, steps: list[int]):
    config = PipelineConfig(model=model, cases={"grid": {"steps_per_period": steps}})
    cases = config.case_list()
    return {case_id: (simulate(case), case) for case_id, case in cases.items()}


@pytest.mark.parametrize(
    "model, steps",
    [
        (ModelParams(), list(PAPER_STEPS)),
        (ModelParams(f=-2.0, h1=5.0, v0=0.3), [20, 160]),
        (ModelParams(f=0.002), [40, 80, 160]),
    ],
)
def test_grid_figures_print_cleanly(model, steps):
    runs = _grid_runs(model, steps)
    assert figure_defects(residuals_figure(residuals(runs))) == []
    for n in steps:
        at_n = [run for case_id, run in runs.items() if case_id.startswith(f"n{n}-")]
        assert figure_defects(time_errors_figure(time_errors(at_n))) == [], n


def test_convergence_figure_prints_cleanly():
    study = ConvergenceStudy(steps_per_period=[20, 40, 80, 160, 320], periods=5)
    errors = convergence_errors(study, ModelParams())
    for count in (2, 3, 4, 6):  # full rows and a half-empty one
        assert figure_defects(convergence_figure(errors, ORDER_METRICS[:count])) == [], count


def test_sensitivity_figure_prints_cleanly():
    study = SensitivityStudy(steps_per_period={"start": 30, "stop": 90}, incommensurate=8)
    ratios = sensitivity_ratios(study, ModelParams())
    assert figure_defects(sensitivity_figure(ratios, PAPER_STEPS)) == []


def test_workprecision_figure_prints_cleanly():
    study = WorkPrecisionStudy(
        periods=4,
        steps_per_period=[20, 80, 320],
        rtol=[1e-3, 1e-6],
        solvers=["RK45", "LSODA"],
        batch_cases=3,
        batch_max_steps_per_period=80,
    )
    cost = workprecision_cost(study, ModelParams())
    assert figure_defects(workprecision_figure(cost, "rhs_calls", "calls (one run)")) == []
    cost["cpu_seconds_per_case"] = 1e-5 * cost["rhs_calls"]
    fig = workprecision_figure(cost, "cpu_seconds_per_case", "CPU seconds a run")
    assert figure_defects(fig) == []


@pytest.mark.parametrize(
    "omega, ratios, forcing",
    [
        ({"start": 0.1, "stop": 5.0, "num": 40}, [0.05, 0.1, 0.2, 0.5], ["constant", "unbalance"]),
        ({"start": 0.01, "stop": 100.0, "num": 30}, [0.1, 0.3, 0.6], ["constant"]),
        ({"start": 0.5, "stop": 2.0, "num": 20}, [0.2], ["unbalance"]),
    ],
)
def test_design_figures_print_cleanly(omega, ratios, forcing):
    study = DesignStudy(omega=omega, h_ratio=ratios, forcing=forcing, periods=20)
    model = ModelParams()
    table = design_table(study, model, design_points(study))
    assert figure_defects(design_velocity_figure(table)) == []
    assert figure_defects(design_error_figure(table)) == []
    if "constant" in forcing:
        offsets = switch_offsets(table, study, model, ratios[0])
        assert figure_defects(sawtooth_figure(offsets)) == []


def test_figures_of_hand_made_frames_print_cleanly():
    # a study that spans a fraction of a decade, with a negative drift error
    steps = np.array([39.0, 40.0, 40.5, 41.0])
    ratios = pd.DataFrame(
        {"T": 2 * math.pi / steps, "steps_per_period": steps, "commensurate": steps % 1 == 0}
    )
    for metric in ("force_error_origin", "force_error_later", "max_abs_x_error"):
        ratios[f"{metric}_ratio"] = [3.0, 3.5, 4.0, 4.2]
    for metric in ("drift_per_period_error", "crossing_time_error"):
        ratios[f"{metric}_ratio"] = [1.1, 1.2, 1.15, 1.3]
    assert figure_defects(sensitivity_figure(ratios, [40])) == []


def test_the_checks_find_each_defect():
    """The checks fail on the defects they are for (a legend, an offset, a cut label)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(3.0, 2.0))
    ax = fig.subplots()
    ax.plot([0.0, 1.0], [2e-5, 0.0], label="data")  # through the upper left corner
    ax.legend(loc="upper left")
    ax.set_xlabel("a label far below the axes", labelpad=60)
    defects = figure_defects(fig)
    assert any("offset text" in d for d in defects)
    assert any("covers" in d for d in defects)
    assert any("outside the canvas" in d for d in defects)


def test_an_inset_is_labelled_in_the_units_of_its_panel():
    fig = _case_figures(CASES["tiny"])["force"]  # forces of 10^-4 and below
    figure_defects(fig)  # draws it
    main = fig.axes[0]
    inset = main.child_axes[0]
    assert main.get_ylabel().endswith(r"($\times 10^{-3}$)")
    labels = [t.get_text() for t in inset.yaxis.get_ticklabels() if t.get_text()]
    assert labels and all(len(label.lstrip("\N{MINUS SIGN}")) <= 4 for label in labels), labels
