"""The design map (studies.design): grid, forcings, rows against single runs, refinement."""

import math

import numpy as np
import pandas as pd
import pytest

from piperobot.config import Case, DesignStudy, ModelParams
from piperobot.numerics.exact import solve_exact
from piperobot.numerics.interpolation import hermite_displacement
from piperobot.numerics.methods import simulate
from piperobot.numerics.model import quasi_static_velocity
from piperobot.studies.design import (
    DESIGN_COLUMNS,
    SCALED_COLUMNS,
    chunk_points,
    design_omegas,
    design_points,
    design_table,
    every_other_frequency,
    largest_errors,
    point_model,
    refine_largest_errors,
    refine_largest_errors_of,
    scales_from_constant,
    switch_offsets,
    velocity_trends,
)

SMALL = DesignStudy(
    omega={"start": 0.3, "stop": 4.0, "num": 5},
    h_ratio=[0.0, 0.1, 0.5],
    periods=12,
    chunk_size=4,
)


@pytest.fixture(scope="module")
def small_table():
    return design_table(SMALL, ModelParams(), design_points(SMALL))


def _single_run_drift(row, model: ModelParams) -> float:
    """The drift over the last period of the row's case, by the single-case loop."""
    case = Case(
        model=model,
        steps_per_period=int(row.steps_per_period),
        method=row.method,
        periods=int(row.periods),
    )
    samples = simulate(case)
    t, x, v = (samples[c].to_numpy() for c in ("t", "x", "v"))
    return x[-1] - hermite_displacement(t, x, v, case.t_end - model.period)


def test_the_default_grid_is_logarithmic_and_linear_on_request():
    omegas = design_omegas(DesignStudy())
    assert omegas[0] == pytest.approx(0.1) and omegas[-1] == pytest.approx(5.0)
    np.testing.assert_allclose(np.diff(np.log(omegas)), math.log(50) / (len(omegas) - 1))
    linear = design_omegas(DesignStudy(omega={"num": 5, "spacing": "linear"}))
    np.testing.assert_allclose(linear, [0.1, 1.325, 2.55, 3.775, 5.0])


def test_table_has_the_spec_columns_one_row_per_point_forcing_step_and_method(small_table):
    assert tuple(small_table.columns) == DESIGN_COLUMNS
    assert len(small_table) == 5 * 3 * 2 * 2 * 2
    first = small_table.iloc[:8]
    assert first.forcing.tolist() == ["constant"] * 4 + ["unbalance"] * 4
    assert first.method.tolist() == ["conventional", "improved"] * 4
    assert first.steps_per_period.tolist() == [40, 40, 80, 80] * 2
    assert np.allclose(small_table.h2, small_table.h_ratio * small_table.h1)
    expected = small_table.drift_steady_exact * small_table.omega / (2 * math.pi)
    np.testing.assert_allclose(small_table.mean_velocity_exact, expected, rtol=1e-15)
    unbalance = small_table[small_table.forcing == "unbalance"]
    np.testing.assert_allclose(unbalance.f, unbalance.omega**2, rtol=1e-15)


def test_chunks_give_the_same_table_as_one_job(small_table):
    chunks = [design_table(SMALL, ModelParams(), chunk_points(SMALL, k)) for k in range(4)]
    assert SMALL.n_chunks == 4 and [len(c) for c in chunks] == [32, 32, 32, 24]
    joined = pd.concat(chunks, ignore_index=True)
    pd.testing.assert_frame_equal(joined, small_table, check_exact=True)


@pytest.mark.parametrize("i", [0, 7, 13, 58, 111])
def test_a_row_equals_its_single_case_run(small_table, i):
    row = small_table.iloc[i]
    model = point_model(ModelParams(), row.omega, row.h_ratio, row.forcing)
    assert model.f == row.f
    drift = _single_run_drift(row, model)
    # the batch does the single loop's arithmetic; allow the last bits of np.sin
    # (and, for an unbalance row, of the scaling by omega^2)
    assert row.drift == pytest.approx(drift, rel=1e-11, abs=1e-14)
    exact = solve_exact(model, row.periods * model.period)
    x = exact(np.array([exact.t_end - model.period, exact.t_end]))[0]
    assert row.drift_exact == pytest.approx(x[1] - x[0], rel=1e-11)
    assert row.drift_rel_error == pytest.approx(
        (row.drift - row.drift_exact) / row.drift_exact, rel=1e-9
    )


def test_unbalance_from_rest_is_the_constant_map_scaled_by_omega_squared(small_table):
    constant = small_table[small_table.forcing == "constant"].reset_index(drop=True)
    unbalance = small_table[small_table.forcing == "unbalance"].reset_index(drop=True)
    factor = constant.omega.to_numpy() ** 2
    for name in SCALED_COLUMNS:
        np.testing.assert_array_equal(unbalance[name], constant[name].to_numpy() * factor)
    np.testing.assert_array_equal(unbalance.drift_rel_error, constant.drift_rel_error)


def test_away_from_rest_the_unbalance_rows_are_runs_of_their_own():
    moving = ModelParams(v0=0.3)
    assert scales_from_constant(ModelParams()) and not scales_from_constant(moving)
    study = SMALL.model_copy(update={"h_ratio": [0.1], "steps_per_period": [40]})
    table = design_table(study, moving, design_points(study))
    unbalance = table[table.forcing == "unbalance"]
    for row in unbalance.iloc[[1, 6]].itertuples():
        model = point_model(moving, row.omega, row.h_ratio, "unbalance")
        assert row.drift == pytest.approx(_single_run_drift(row, model), rel=1e-11)
    # the scaling would be wrong here: v0 is not scaled with f
    constant = table[table.forcing == "constant"]
    scaled = constant.drift.to_numpy() * constant.omega.to_numpy() ** 2
    assert not np.allclose(unbalance.drift.to_numpy(), scaled, rtol=1e-6)


def test_the_mean_velocity_falls_with_omega_at_constant_f_and_rises_with_unbalance():
    study = DesignStudy(
        omega={"start": 0.02, "stop": 5.0, "num": 12},
        h_ratio=[0.2, 0.5],
        steps_per_period=[40],
        method=["improved"],
        periods=3,
    )
    table = design_table(study, ModelParams(), design_points(study))
    constant = table[table.forcing == "constant"]
    for ratio, group in constant.groupby("h_ratio"):
        velocity = group.sort_values("omega").mean_velocity_exact.to_numpy()
        assert np.all(np.diff(velocity) < 0)  # no best frequency in this model
        limit = quasi_static_velocity(1.0, 1.0, ratio)
        # second order in omega / 2 h2 (tests/test_batch.py); at 0.02 within 1 %
        assert velocity[0] == pytest.approx(limit, rel=0.01)
    trends = velocity_trends(table).set_index(["forcing", "h_ratio"])
    assert (trends.loc["constant", "trend"] == "falls").all()
    assert (trends.loc["unbalance", "trend"] == "rises").all()
    assert (trends.loc["unbalance", "omega_best"] == table.omega.max()).all()


def test_a_velocity_with_an_interior_maximum_is_reported_as_a_peak():
    table = pd.DataFrame(
        {
            "forcing": "constant",
            "h_ratio": 0.1,
            "omega": [1.0, 2.0, 3.0, 4.0],
            "mean_velocity_exact": [1.0, 3.0, 2.0, 0.5],
        }
    )
    (row,) = velocity_trends(table).itertuples()
    assert (row.trend, row.omega_best, row.velocity_best) == ("peaks", 2.0, 3.0)


def test_largest_errors_are_the_grid_maxima(small_table):
    largest = largest_errors(small_table)
    assert len(largest) == 8
    for row in largest.itertuples():
        part = small_table[
            (small_table.forcing == row.forcing)
            & (small_table.method == row.method)
            & (small_table.steps_per_period == row.steps_per_period)
        ]
        assert abs(row.drift_rel_error) == part.drift_rel_error.abs().max()


#: A reduced map for the refinement: the conventional method, whose error is
#: a sawtooth in omega, on a stretch of frequencies that holds several teeth.
REDUCED = DesignStudy(
    omega={"start": 2.2, "stop": 3.2, "num": 12},
    h_ratio=[0.2],
    steps_per_period=[40],
    method=["conventional"],
    forcing=["constant"],
    periods=30,
)


def _refined(num: int) -> pd.DataFrame:
    study = REDUCED.model_copy(update={"omega": REDUCED.omega.model_copy(update={"num": num})})
    table = design_table(study, ModelParams(), design_points(study))
    return table, refine_largest_errors(table, study, ModelParams())


def test_refinement_finds_at_least_the_grid_maximum_and_moves_under_one_percent():
    coarse_table, coarse = _refined(REDUCED.omega.num)
    _, fine = _refined(2 * REDUCED.omega.num)
    (a,), (b,) = coarse.itertuples(), fine.itertuples()
    assert abs(a.drift_rel_error) >= abs(a.drift_rel_error_grid)
    assert a.drift_rel_error_grid == largest_errors(coarse_table).drift_rel_error.iloc[0]
    # the quoted number is the refined one: doubling num moves it by < 1 %
    assert abs(b.drift_rel_error / a.drift_rel_error - 1) < 0.01
    assert b.omega == pytest.approx(a.omega, rel=0.01)
    # where it is found, a single run gives that error
    model = point_model(ModelParams(), a.omega, a.h_ratio)
    row = pd.Series({"steps_per_period": 40, "method": "conventional", "periods": 30})
    drift = _single_run_drift(row, model)
    exact = solve_exact(model, 30 * model.period)
    x = exact(np.array([exact.t_end - model.period, exact.t_end]))[0]
    assert (drift - (x[1] - x[0])) / (x[1] - x[0]) == pytest.approx(a.drift_rel_error, rel=1e-9)


def test_refinements_sharing_their_runs_give_what_each_gives_alone(small_table):
    # the full and the half grid advance in one batch run a round: no
    # search may see the other's runs
    half = every_other_frequency(small_table)
    together = refine_largest_errors_of([small_table, half], SMALL, ModelParams())
    alone = [refine_largest_errors(t, SMALL, ModelParams()) for t in (small_table, half)]
    for got, expected in zip(together, alone, strict=True):
        pd.testing.assert_frame_equal(got, expected)
    assert not together[0].equals(together[1])  # the two grids refine to other places


def test_refined_unbalance_rows_repeat_the_constant_ones_from_rest(small_table):
    refined = refine_largest_errors(small_table, SMALL, ModelParams())
    assert len(refined) == 8
    by = refined.set_index(["forcing", "method", "steps_per_period"])
    for method in ("conventional", "improved"):
        for n in (40, 80):
            assert by.loc[("unbalance", method, n)].equals(by.loc[("constant", method, n)])
            assert abs(by.loc[("constant", method, n), "drift_rel_error"]) >= abs(
                by.loc[("constant", method, n), "drift_rel_error_grid"]
            )


def test_switch_offsets_are_positions_of_exact_switches_in_their_steps(small_table):
    offsets = switch_offsets(small_table, SMALL, ModelParams(), 0.1)
    assert len(offsets) == 5 * 2
    assert offsets[["offset_backward", "offset_forward"]].stack().between(0, 1).all()
    row = offsets.iloc[3]
    model = point_model(ModelParams(), row.omega, 0.1)
    exact = solve_exact(model, SMALL.periods * model.period)
    T = model.period / row.steps_per_period
    backward = exact.switch_times[exact.coefs[1:] == 2 * model.h1][-1]
    assert row.offset_backward == pytest.approx(backward / T - math.floor(backward / T))
    table = small_table.set_index(["omega", "h_ratio", "forcing", "steps_per_period", "method"])
    key = (row.omega, 0.1, "constant", row.steps_per_period, "conventional")
    assert row.conventional_error == table.loc[key, "drift_rel_error"]


def test_a_map_without_force_has_undefined_errors_not_a_crash():
    # f = 0: no drift, so no relative error; the largest error is undefined, not a failure
    study = DesignStudy(omega={"num": 3}, h_ratio=[0.1, 0.5], periods=5)
    table = design_table(study, ModelParams(f=0.0), design_points(study))
    assert table["drift_exact"].eq(0.0).all() and table["drift_rel_error"].isna().all()
    largest = largest_errors(table)
    # two forcings, two methods, two step sizes
    assert len(largest) == 8 and largest["drift_rel_error"].isna().all()
    assert list(largest.columns) == [
        "forcing",
        "method",
        "steps_per_period",
        "drift_rel_error",
        "omega",
        "h_ratio",
    ]
    # nothing to refine either
    refined = refine_largest_errors(table, study, ModelParams(f=0.0))
    assert len(refined) == 8 and refined["drift_rel_error"].isna().all()


@pytest.mark.parametrize("model", [ModelParams(), ModelParams(x0=0.5)], ids=["scaled", "computed"])
def test_progress_counts_the_steps_of_one_unsplit_run_and_changes_no_row(model):
    # mistakes caught: a table that differs with progress (the runs split or
    # reordered), a count that goes back, passes its total or never ends on it
    study = SMALL.model_copy(update={"forcing": ["constant", "unbalance"], "periods": 30})
    calls = []
    table = design_table(study, model, design_points(study), lambda *call: calls.append(call))
    pd.testing.assert_frame_equal(table, design_table(study, model, design_points(study)))
    runs = 1 if scales_from_constant(model) else 2  # unbalance rows scaled, or run again
    total = runs * max(study.steps_per_period) * study.periods
    assert {t for _, t in calls} == {total} and calls[-1] == (total, total)
    done = [d for d, _ in calls]
    assert done == sorted(done) and len(done) >= runs * (total // runs // 256)


def test_weak_advantage_lists_the_stretches_where_the_factor_is_below_the_threshold():
    from piperobot.studies.design import weak_advantage

    omega = [0.5, 1.0, 1.5, 2.0, 2.5]
    conventional = [-0.02, -0.011, -0.012, -0.03, -0.013]
    improved = [-0.01, -0.01, -0.01, -0.01, -0.01]
    rows = [
        {
            "forcing": "constant",
            "steps_per_period": 40,
            "h_ratio": 0.1,
            "omega": w,
            "method": m,
            "drift_rel_error": e,
        }
        for m, errors in (("conventional", conventional), ("improved", improved))
        for w, e in zip(omega, errors, strict=True)
    ]
    weak = weak_advantage(pd.DataFrame(rows))
    # factors 2, 1.1, 1.2, 3, 1.3: two stretches below 1.5
    assert weak[["omega_from", "omega_to", "points"]].values.tolist() == [
        [1.0, 1.5, 2],
        [2.5, 2.5, 1],
    ]
    assert weak["smallest_factor"].tolist() == pytest.approx([1.1, 1.3])
    assert weak["omega_at_smallest"].tolist() == [1.0, 2.5]
