"""The metrics of one case (metrics)."""

import math

import numpy as np
import pandas as pd
import pytest

from piperobot.config import Case, ExactRun, ModelParams, PipelineConfig
from piperobot.metrics import (
    METRIC_NAMES,
    compute_metrics,
    crossing_times,
    metrics_frame,
)
from piperobot.numerics.exact import exact_samples, solve_exact
from piperobot.numerics.methods import simulate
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


@pytest.fixture(scope="module")
def paper_metrics():
    cases = PipelineConfig().case_list()
    rows = {i: compute_metrics(simulate(c), c) for i, c in cases.items()}
    return cases, metrics_frame(rows)


def test_metrics_frame_keeps_the_order_of_the_cases(paper_metrics):
    cases, metrics = paper_metrics
    assert list(metrics.case) == list(cases)
    assert isinstance(metrics, pd.DataFrame)


def test_last_switch_offsets_are_the_last_switches_positions_in_their_steps():
    p = ModelParams()
    exact = solve_exact(p, 10 * p.period)
    T = p.period / 40
    backward, forward = last_switch_offsets(exact, T)
    # the phase that starts at a switch tells its direction
    switches, coefs = exact.switch_times, exact.coefs[1:]
    last_back = switches[coefs == 2 * p.h1][-1]
    last_fwd = switches[coefs == 2 * p.h2][-1]
    assert backward == pytest.approx(last_back / T - np.floor(last_back / T), abs=1e-12)
    assert forward == pytest.approx(last_fwd / T - np.floor(last_fwd / T), abs=1e-12)
    assert 0 <= backward < 1 and 0 <= forward < 1
    # a run too short for any switch has none
    early = solve_exact(p, 1.0)
    assert all(math.isnan(v) for v in last_switch_offsets(early, T))
