"""Step sensitivity: the two sets of steps, rows against single-case runs, the summary, config."""

import math

import numpy as np
import pytest
from pydantic import ValidationError

from piperobot.config import Case, ModelParams, PipelineConfig, SensitivityStudy
from piperobot.fit import log_slope
from piperobot.metrics import compute_metrics
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.methods import simulate
from piperobot.studies.sensitivity import (
    RATIO_METRICS,
    sensitivity_cases,
    sensitivity_ratios,
    sensitivity_steps,
    sensitivity_summary,
)

SMALL = SensitivityStudy(steps_per_period={"start": 30, "stop": 36}, incommensurate=4, periods=3)


@pytest.fixture(scope="module")
def small_ratios():
    return sensitivity_ratios(SMALL, ModelParams())


def test_commensurate_steps_are_every_integer_of_the_range():
    commensurate, _ = sensitivity_steps(SensitivityStudy())
    assert commensurate.tolist() == list(range(30, 161))


def test_incommensurate_steps_are_logarithmic_strictly_inside_and_not_integers():
    _, inner = sensitivity_steps(SensitivityStudy())
    assert len(inner) == 50
    assert np.all((inner > 30) & (inner < 160))
    assert np.all(inner != np.round(inner))
    # equal ratios between neighbours, and between the ends and their neighbours
    ratios = np.diff(np.log(np.concatenate(([30.0], inner, [160.0]))))
    np.testing.assert_allclose(ratios, math.log(160 / 30) / 51, rtol=1e-9)


def test_a_logarithmic_step_that_is_an_integer_is_left_out():
    # geomspace(4, 16, 5) = 4, 5.66, 8, 11.3, 16: the 8 is a commensurate step
    study = SensitivityStudy(steps_per_period={"start": 4, "stop": 16}, incommensurate=3)
    _, inner = sensitivity_steps(study)
    np.testing.assert_allclose(inner, [4 * 2**0.5, 8 * 2**0.5], rtol=1e-12)
    one = SensitivityStudy(steps_per_period={"start": 4, "stop": 16}, incommensurate=1)
    assert sensitivity_steps(one)[1].size == 0


def test_cases_give_integer_steps_as_steps_per_period_and_others_as_time_steps():
    model = ModelParams(omega=2.0)
    listed = sensitivity_cases(SMALL, model)
    assert len(listed) == 2 * (7 + 4)
    assert [case.method for _, _, case in listed[:2]] == ["conventional", "improved"]
    for n, commensurate, case in listed:
        assert case.periods == 3 and case.model == model
        assert case.time_step == pytest.approx(2 * math.pi / (2.0 * n), rel=1e-15)
        assert (case.steps_per_period == n) if commensurate else case.steps_per_period is None


def test_rows_one_per_step_ascending_with_the_spec_columns(small_ratios):
    assert len(small_ratios) == 11
    assert small_ratios["steps_per_period"].is_monotonic_increasing
    assert small_ratios["commensurate"].sum() == 7
    expected_t = 2 * math.pi / small_ratios["steps_per_period"]
    np.testing.assert_allclose(small_ratios["T"], expected_t, rtol=1e-15)
    for metric in RATIO_METRICS:
        for name in (f"{metric}_ratio", f"conventional_{metric}", f"improved_{metric}"):
            assert name in small_ratios.columns


@pytest.mark.parametrize("row", [2, 3, 10])
def test_a_row_is_the_ratio_of_single_case_runs(small_ratios, row):
    step = small_ratios.iloc[row]
    n = step["steps_per_period"]
    exact = solve_exact(ModelParams(), 3 * 2 * math.pi)
    values = {}
    for method in ("conventional", "improved"):
        if step["commensurate"]:
            case = Case(steps_per_period=int(n), method=method, periods=3)
        else:
            case = Case(T=2 * math.pi / n, method=method, periods=3)
        values[method] = compute_metrics(simulate(case), case, exact)
    # the batch solver reproduces the single-case samples to 1e-12 (spec section 9)
    for metric in RATIO_METRICS:
        conventional, improved = values["conventional"][metric], values["improved"][metric]
        assert step[f"conventional_{metric}"] == pytest.approx(conventional, rel=1e-9)
        assert step[f"improved_{metric}"] == pytest.approx(improved, rel=1e-9)
        ratio = abs(conventional) / abs(improved)
        assert step[f"{metric}_ratio"] == pytest.approx(ratio, rel=1e-9)


def test_offsets_of_nested_grids_leave_the_same_time_to_the_step_end():
    """A switch in the second half of a step of 2 pi/N ends its step of 2 pi/(2N) at the same time.

    The grids are nested, so the end of the coarse step is an end of the
    fine one, and no other fine step end lies between the switch and it.
    """
    study = SensitivityStudy(steps_per_period={"start": 40, "stop": 80}, incommensurate=0)
    ratios = sensitivity_ratios(study, ModelParams()).set_index("steps_per_period")
    assert ratios[["offset_backward", "offset_forward"]].stack().between(0, 1).all()
    coarse, fine = ratios.loc[40.0], ratios.loc[80.0]
    for phase in ("backward", "forward"):
        offset = coarse[f"offset_{phase}"]
        if offset > 0.5:
            held = (1 - offset) * coarse["T"]
            assert (1 - fine[f"offset_{phase}"]) * fine["T"] == pytest.approx(held, rel=1e-9)
        else:
            assert fine[f"offset_{phase}"] == pytest.approx(2 * offset, rel=1e-9)


def test_summary_is_numpy_on_each_set(small_ratios):
    summary = sensitivity_summary(small_ratios)
    assert len(summary) == 2 * len(RATIO_METRICS)
    for row in summary.itertuples():
        part = small_ratios[small_ratios["commensurate"] == (row.set == "commensurate")]
        values = part[f"{row.metric}_ratio"].to_numpy()
        assert row.count == len(values)
        assert row.min == values.min() and row.max == values.max()
        assert row.median == np.median(values)
        assert row.p10 == np.percentile(values, 10) and row.p90 == np.percentile(values, 90)
        steps = part["steps_per_period"].to_numpy()
        assert row.steps_per_period_at_min == steps[np.argmin(values)]
        assert row.steps_per_period_at_max == steps[np.argmax(values)]


def test_summary_of_an_empty_set_has_count_zero(small_ratios):
    summary = sensitivity_summary(small_ratios[small_ratios["commensurate"]])
    empty = summary[summary["set"] == "incommensurate"]
    assert (empty["count"] == 0).all() and empty["median"].isna().all()


def test_a_power_law_has_its_exponent_for_slope_and_a_noisy_one_an_interval_around_it():
    steps = np.arange(30.0, 161.0)
    exact = log_slope(steps, 0.5 * steps**0.9)
    assert exact["slope"] == pytest.approx(0.9, rel=1e-12)
    assert exact["slope_high"] - exact["slope_low"] == pytest.approx(0.0, abs=1e-9)
    # multiplicative noise: the 95 % interval holds the exponent in most draws
    rng = np.random.default_rng(7)
    held = [
        (fit := log_slope(steps, steps**0.9 * np.exp(rng.normal(0, 0.5, steps.size))))["slope_low"]
        <= 0.9
        <= fit["slope_high"]
        for _ in range(200)
    ]
    assert 0.9 <= np.mean(held) <= 0.99
    assert math.isnan(log_slope(steps[:2], steps[:2])["slope"])


def test_default_study_gives_the_spec_reference_medians():
    # spec section 10: commensurate set, N = 30..160, the paper's model
    summary = sensitivity_summary(sensitivity_ratios(SensitivityStudy(), ModelParams()))
    # the factor at the switches grows with N (about N^0.87), the others do not
    slopes = summary[summary["set"] == "commensurate"].set_index("metric")
    assert 0.6 < slopes.loc["force_error_origin", "slope_low"] < 0.87
    assert (
        slopes.loc["max_abs_x_error", "slope_low"]
        < 0
        < slopes.loc["max_abs_x_error", "slope_high"]
    )
    medians = summary[summary["set"] == "commensurate"].set_index("metric")["median"]
    reference = {
        "force_error_origin": 151,
        "force_error_later": 130,
        "max_abs_x_error": 3.6,
        "drift_per_period_error": 4.0,
    }
    for metric, value in reference.items():
        assert float(f"{medians[metric]:.2g}") == float(f"{value:.2g}"), metric


def test_config_defaults_and_place():
    study = PipelineConfig().studies.sensitivity
    assert study == SensitivityStudy()
    assert (study.steps_per_period.start, study.steps_per_period.stop) == (30, 160)
    assert study.incommensurate == 50 and study.periods == 10


@pytest.mark.parametrize(
    "values",
    [
        {"steps_per_period": {"start": 80, "stop": 80}},
        {"steps_per_period": {"start": 90, "stop": 80}},
        {"steps_per_period": {"start": 1, "stop": 80}},
        {"steps_per_period": {"start": 30.5, "stop": 80}},
        {"incommensurate": -1},
        {"periods": 1},
        {"method": ["improved"]},
        {"steps_per_period": {"start": 30, "stop": 160, "step": 2}},
        {"steps_per_period": {"start": 30, "stop": 20_000}},
    ],
)
def test_bad_configs_are_rejected(values):
    with pytest.raises(ValidationError):
        SensitivityStudy.model_validate(values)
