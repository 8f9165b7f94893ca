"""The metrics of one case (metrics)."""

import math

import numpy as np
import pandas as pd
import pytest

from piperobot.config import Case, ExactRun, ModelParams
from piperobot.metrics import (
    METRIC_NAMES,
    PARAMETER_COLUMNS,
    compute_metrics,
    crossing_times,
    metrics_frame,
)
from piperobot.numerics.exact import exact_samples, solve_exact
from piperobot.numerics.methods import simulate
from piperobot.numerics.stepping import step_offset
from piperobot.studies.sensitivity import last_switch_offsets


def test_metric_names_are_exactly_the_documented_ones():
    case = Case(steps_per_period=40, method="improved")
    assert tuple(compute_metrics(simulate(case), case)) == METRIC_NAMES


def test_crossing_times_interpolate_v_linearly():
    samples = pd.DataFrame(
        {"t": [0.0, 1.0, 2.0, 3.0], "v": [1.0, -3.0, -1.0, 1.0], "crossing": [False] * 4}
    )
    assert np.allclose(crossing_times(samples), [0.25, 2.5])


def test_exact_samples_score_zero_error():
    run = ExactRun(periods=10, points_per_period=200)
    samples = exact_samples(solve_exact(run.model, run.t_end), run.points_per_period)
    metrics = compute_metrics(samples, run)
    assert metrics["x_end_error"] == 0.0
    assert metrics["max_abs_x_error"] == 0.0
    assert metrics["crossing_time_error"] == 0.0
    switches = solve_exact(run.model, run.t_end).switch_times
    assert metrics["n_crossings"] == metrics["n_crossings_exact"] == len(switches)
    assert metrics["force_error_origin"] < 1e-14


def test_paper_case_metrics_are_consistent():
    case = Case(steps_per_period=40, method="improved")
    samples = simulate(case)
    m = compute_metrics(samples, case)
    assert m["n_steps"] == len(samples) - 1
    assert m["n_crossings"] == int(samples.crossing.sum()) == m["n_crossings_exact"]
    assert m["x_end"] == samples.x.iloc[-1]
    assert m["x_end_error"] == m["x_end"] - m["x_end_exact"]
    assert m["drift_per_period_exact"] == pytest.approx(3.4356, abs=5e-4)
    assert m["drift_per_period_error"] == m["drift_per_period"] - m["drift_per_period_exact"]
    assert 0 < m["crossing_time_error"] < case.time_step


def test_force_error_of_conventional_is_the_wrong_coefficient():
    case = Case(steps_per_period=40, method="conventional")
    samples = simulate(case)
    m = compute_metrics(samples, case)
    v = samples.v.to_numpy()
    after_change = np.flatnonzero(v[:-1] * v[1:] < 0) + 1
    # at a sample just past a sign change P = 2h_old v while the law wants 2h_new v
    expected = np.max(np.abs(2.0 - 0.2) * np.abs(v[after_change]))
    assert m["force_error_origin"] == pytest.approx(expected, rel=1e-12)


def test_short_runs_have_no_drift():
    case = Case(steps_per_period=40, periods=0.5)
    m = compute_metrics(simulate(case), case)
    assert math.isnan(m["drift_per_period"]) and math.isnan(m["drift_per_period_exact"])


def test_metrics_frame_is_one_row_a_case_in_the_given_order():
    # no simulation needed: the mistakes caught are rows sorted by name (the
    # paper's tables follow the config's order), a metric in the wrong row or
    # column, a column lost, or a metric that is not a table column let in
    rows = {
        "zeta": {**dict.fromkeys(METRIC_NAMES, 1.0), "n_steps": 40, "bogus": 9.0},
        "alpha": {**dict.fromkeys(METRIC_NAMES, 2.0), "n_steps": 80},
    }
    frame = metrics_frame(rows)
    assert list(frame.columns) == ["case", *METRIC_NAMES]
    assert list(frame.case) == ["zeta", "alpha"]
    assert list(frame.n_steps) == [40, 80]
    assert list(frame.x_end) == [1.0, 2.0]


@pytest.mark.parametrize(
    "t, T, offset",
    [
        (0.0, 0.5, 0.0),
        (0.25, 1.0, 0.25),
        (1.25, 0.5, 0.5),  # 2.5 steps in
        (0.6875, 0.25, 0.75),  # 2.75 steps in
        (4.0, 1.0, 0.0),  # on a step's end: the start of the next, never 1
        (3.0, 2.0, 0.5),
    ],
)
def test_step_offset_is_the_fraction_of_its_step(t, T, offset):
    # hand-computed, in binary fractions that are exact: the mistakes caught
    # are an offset in time units instead of steps, one counted from the
    # step's end, or 1 for a time on a step's end
    assert step_offset(t, T) == offset


def test_step_offset_of_no_time_is_nan():
    assert math.isnan(step_offset(math.nan, 0.5))


class _Switches:
    """An exact solution reduced to its last switches (backward, forward)."""

    def __init__(self, backward, forward):
        self.switches = backward, forward

    def last_switches(self):
        return self.switches


def test_last_switch_offsets_are_backward_then_forward():
    # hand-computed: 2.3 is 4.6 steps of 0.5 in, 3.05 is 6.1; the mistake
    # caught is the two directions swapped
    backward, forward = last_switch_offsets(_Switches(2.3, 3.05), 0.5)
    assert backward == pytest.approx(0.6, abs=1e-12)
    assert forward == pytest.approx(0.1, abs=1e-12)


def test_last_switches_of_the_paper_model_are_its_last_two_of_each_direction():
    # the direction by the velocity, not by the code's own coefficient table:
    # just after the backward switch v < 0, just after the forward one v > 0
    p = ModelParams()
    exact = solve_exact(p, 10 * p.period)
    backward, forward = exact.last_switches()
    assert {backward, forward} == set(exact.switch_times[-2:])
    _, v, _ = exact(np.array([backward, forward]) + 1e-6 * p.period)
    assert v[0] < 0 < v[1]
    offsets = last_switch_offsets(exact, p.period / 40)
    assert all(0 <= offset < 1 for offset in offsets)
    # a run too short for any switch has none
    early = solve_exact(p, 1.0)
    assert all(math.isnan(v) for v in last_switch_offsets(early, p.period / 40))


def test_a_metrics_table_says_what_each_case_was_before_its_metrics():
    cases = {
        "n40-improved": Case(steps_per_period=40, method="improved", periods=2),
        "slow": Case(T=0.05, method="conventional", periods=2, model={"omega": 0.5, "h2": 0.05}),
    }
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    frame = metrics_frame(rows, cases)
    assert list(frame.columns) == ["case", *PARAMETER_COLUMNS, *METRIC_NAMES]
    slow = frame.set_index("case").loc["slow"]
    assert (slow["omega"], slow["h2"], slow["T"], slow["method"]) == (
        0.5,
        0.05,
        0.05,
        "conventional",
    )
    # a case given by its time step has no steps per period: an empty cell
    assert pd.isna(slow["steps_per_period"])
    assert frame.to_csv(index=False).splitlines()[2].split(",")[8] == ""
    assert frame.set_index("case").loc["n40-improved", "steps_per_period"] == 40
    # and the metrics are those of the frame without parameters
    pd.testing.assert_frame_equal(frame[["case", *METRIC_NAMES]], metrics_frame(rows))


def test_a_case_is_described_in_one_line_with_its_parameters():
    from piperobot.metrics import case_description

    said = case_description(Case(steps_per_period=40, method="improved"))
    assert said == (
        "omega = 1, f = 1, h1 = 1, h2 = 0.1, x0 = 0, v0 = 0; "
        "T = 0.15708 (40 steps per period); improved method; 10 periods"
    )
    assert "; T = 0.05; conventional" in case_description(Case(T=0.05, method="conventional"))
